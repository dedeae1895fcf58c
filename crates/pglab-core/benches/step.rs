//! One step of each estimator on the classic world, and the exact evaluation alone.
//! Run: `cargo bench -p pglab-core --bench step`.
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};
use pglab_core::{evaluate, Change, Critic, FeatureSet, Features, Policy, Simulation, World};

#[path = "../examples/bench_worlds/mod.rs"]
#[allow(dead_code)]
mod bench_worlds;

/// A mid-run state (20 steps of the true gradient), so every estimator sees a typical policy.
fn mid_run(preset: &str, features: FeatureSet, critic: Critic) -> Simulation {
    let mut r = pglab_core::Recipe::fresh(Some(pglab_core::preset(preset).unwrap()));
    r.features = features;
    let mut sim = Simulation::from_recipe(&r).unwrap();
    sim.set(Change::Critic(Critic::True)).unwrap();
    // The corridor's aliased policy overshoots into a policy that never finishes at 5.
    let alpha = if preset == "stochastic-optimum" {
        0.1
    } else {
        5.0
    };
    sim.set(Change::Alpha(alpha)).unwrap();
    sim.run(20).unwrap();
    sim.set(Change::Critic(critic)).unwrap();
    sim.set(Change::Episodes(1)).unwrap();
    if critic.learner().is_some() {
        // A TD step size (alpha = 5 makes the action values diverge).
        sim.set(Change::Alpha(0.1)).unwrap();
    }
    sim
}

/// The paper's motivation at size: a learner's step (one epsilon-greedy TD episode and the
/// exact solve of its new policy) and the sampled actor-critic's (K = 16 episodes), on the
/// classic world and a 20 x 20 maze, tabular features, after 20 steps of their own.
fn learners(c: &mut Criterion) {
    for (name, world) in [
        ("classic", World::classic()),
        ("maze 20x20", bench_worlds::maze(20, 20)),
    ] {
        for (critic, alpha, k) in [
            (Critic::Sarsa, 0.1, 1),
            (Critic::QLearning, 0.1, 1),
            (Critic::SampledCompatible, 5.0, 16),
        ] {
            let settings = pglab_core::Settings {
                critic,
                alpha,
                episodes: k,
                horizon: 1000,
                ..pglab_core::Settings::default()
            };
            let mut sim = Simulation::new(world.clone(), FeatureSet::Tabular, settings).unwrap();
            sim.run(20).unwrap();
            c.bench_function(&format!("learner step {name} {}", critic.name()), |b| {
                b.iter_batched_ref(|| sim.clone(), |s| s.step().unwrap(), BatchSize::SmallInput)
            });
        }
    }
}

fn benches(c: &mut Criterion) {
    let world = World::classic();
    let features = Features::new(FeatureSet::Tabular, &world);
    let theta = mid_run("true-gradient", FeatureSet::Tabular, Critic::True)
        .theta()
        .to_vec();
    c.bench_function("softmax policy", |b| {
        b.iter(|| Policy::new(&world, &features, black_box(&theta)).unwrap())
    });
    let policy = Policy::new(&world, &features, &theta).unwrap();
    c.bench_function("exact solve (given pi)", |b| {
        b.iter(|| evaluate(&world, black_box(&policy)).unwrap())
    });
    c.bench_function("exact evaluation", |b| {
        b.iter(|| {
            let policy = Policy::new(&world, &features, black_box(&theta)).unwrap();
            evaluate(&world, &policy).unwrap()
        })
    });
    // Every estimator on every feature set of the classic world, and the corridor.
    for (preset, features) in [
        ("true-gradient", FeatureSet::Tabular),
        ("true-gradient", FeatureSet::RowCol),
        ("true-gradient", FeatureSet::Coords),
        ("true-gradient", FeatureSet::Aliased),
        ("stochastic-optimum", FeatureSet::Aliased),
        ("stochastic-optimum", FeatureSet::Tabular),
    ] {
        for critic in Critic::ALL {
            let sim = mid_run(preset, features, critic);
            let world = if preset == "true-gradient" {
                "classic"
            } else {
                "corridor"
            };
            c.bench_function(
                &format!("step {world} {} {}", features.name(), critic.name()),
                |b| {
                    b.iter_batched_ref(|| sim.clone(), |s| s.step().unwrap(), BatchSize::SmallInput)
                },
            );
        }
    }
}

criterion_group!(name = step; config = Criterion::default().sample_size(60); targets = benches, learners);
criterion_main!(step);
