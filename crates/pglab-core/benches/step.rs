//! One step of each estimator on the classic world, and the exact evaluation alone.
//! Run: `cargo bench -p pglab-core --bench step`.
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};
use pglab_core::{evaluate, Critic, Policy, Simulation, World};

/// A mid-run state (20 steps of the true gradient), so every estimator sees a typical policy.
fn mid_run(critic: Critic) -> Simulation {
    let mut sim = Simulation::from_preset("true-gradient", None).unwrap();
    sim.set_alpha(5.0).unwrap();
    sim.run(20).unwrap();
    sim.set_critic(critic);
    sim.set_episodes(1).unwrap();
    sim
}

fn benches(c: &mut Criterion) {
    let world = World::classic();
    let theta = mid_run(Critic::True).theta().to_vec();
    c.bench_function("softmax policy", |b| {
        b.iter(|| Policy::from_theta(&world, black_box(&theta)).unwrap())
    });
    let policy = Policy::from_theta(&world, &theta).unwrap();
    c.bench_function("exact solve (given pi)", |b| {
        b.iter(|| evaluate(&world, black_box(&policy)).unwrap())
    });
    c.bench_function("exact evaluation", |b| {
        b.iter(|| {
            let policy = Policy::from_theta(&world, black_box(&theta)).unwrap();
            evaluate(&world, &policy).unwrap()
        })
    });
    for critic in Critic::ALL {
        let sim = mid_run(critic);
        c.bench_function(&format!("step {}", critic.name()), |b| {
            b.iter_batched_ref(|| sim.clone(), |s| s.step().unwrap(), BatchSize::SmallInput)
        });
    }
}

criterion_group!(name = step; config = Criterion::default().sample_size(60); targets = benches);
criterion_main!(step);
