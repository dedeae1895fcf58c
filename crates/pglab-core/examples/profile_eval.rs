//! Profiling driver, deterministic under callgrind (instruction counts, not seconds):
//! `valgrind --tool=callgrind target/release/examples/profile_eval CRITIC [FEATURES]`, with
//! CRITIC `eval` (the exact solve alone) or an estimator name, FEATURES a feature set.
#![allow(missing_docs, clippy::unwrap_used)]
use pglab_core::{
    evaluate, Change, Critic, FeatureSet, Features, Policy, Recipe, Simulation, World,
};

fn main() {
    let what = std::env::args().nth(1).unwrap_or_else(|| "eval".into());
    let features = std::env::args().nth(2).unwrap_or_else(|| "tabular".into());
    let features = FeatureSet::from_name(&features).unwrap();
    let reps: usize = std::env::var("REPS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(20_000);
    if what == "eval" {
        let world = World::classic();
        let theta: Vec<f64> = (0..100).map(|i| (i as f64 * 0.37).sin()).collect();
        let f = Features::new(FeatureSet::Tabular, &world);
        let policy = Policy::new(&world, &f, &theta).unwrap();
        let mut acc = 0.0;
        for _ in 0..reps {
            acc += evaluate(&world, std::hint::black_box(&policy)).unwrap().j;
        }
        println!("{acc}");
        return;
    }
    let critic = Critic::from_name(&what).unwrap();
    let mut r = Recipe::fresh(Some(pglab_core::preset("true-gradient").unwrap()));
    r.features = features;
    let mut sim = Simulation::from_recipe(&r).unwrap();
    sim.set(Change::Alpha(1e-9)).unwrap(); // a fixed policy, so every step costs the same
    sim.run(1).unwrap();
    sim.set(Change::Critic(critic)).unwrap();
    sim.set(Change::Episodes(1)).unwrap();
    for _ in 0..reps {
        sim.step().unwrap();
    }
    println!("{}", sim.ret());
}
