//! Profiling driver: `valgrind --tool=callgrind target/release/examples/profile_eval`.
#![allow(missing_docs, clippy::unwrap_used)]
use pglab_core::{evaluate, Policy, World};
fn main() {
    let world = World::classic();
    let theta: Vec<f64> = (0..100).map(|i| (i as f64 * 0.37).sin()).collect();
    let policy = Policy::from_theta(&world, &theta).unwrap();
    let mut acc = 0.0;
    for _ in 0..20_000 {
        acc += evaluate(&world, std::hint::black_box(&policy)).unwrap().j;
    }
    println!("{acc}");
}
