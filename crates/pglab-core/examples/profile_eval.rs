//! Profiling driver, deterministic under callgrind (instruction counts, not seconds):
//! `valgrind --tool=callgrind target/release/examples/profile_eval [eval|true|compatible|incompatible|sampled]`.
#![allow(missing_docs, clippy::unwrap_used)]
use pglab_core::{evaluate, Change, Critic, FeatureSet, Features, Policy, Simulation, World};

fn main() {
    let what = std::env::args().nth(1).unwrap_or_else(|| "eval".into());
    let reps = 20_000;
    if what == "eval" {
        let world = World::classic();
        let theta: Vec<f64> = (0..100).map(|i| (i as f64 * 0.37).sin()).collect();
        let features = Features::new(FeatureSet::Tabular, &world);
        let policy = Policy::new(&world, &features, &theta).unwrap();
        let mut acc = 0.0;
        for _ in 0..reps {
            acc += evaluate(&world, std::hint::black_box(&policy)).unwrap().j;
        }
        println!("{acc}");
        return;
    }
    let critic = Critic::from_name(&what).unwrap();
    let mut sim = Simulation::from_preset("true-gradient", None).unwrap();
    sim.set(Change::Alpha(1e-9)).unwrap(); // a fixed policy, so every step costs the same
    sim.run(1).unwrap();
    sim.set(Change::Critic(critic)).unwrap();
    sim.set(Change::Episodes(1)).unwrap();
    for _ in 0..reps {
        sim.step().unwrap();
    }
    println!("{}", sim.ret());
}
