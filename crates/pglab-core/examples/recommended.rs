//! Every built-in world's recommended run for 2,000 steps: J(theta_0), the class best, the
//! step after which J had covered 90% of the way, and the fraction covered at the end.
//!
//! `cargo run --release -p pglab-core --example recommended [WORLD...]`
//!
//! The class best here is J* for tabular features (every policy is in the class) and the
//! closed form -(6 + 4 sqrt 2) for the aliased corridor (tests/tests/recommended.rs).
#![allow(missing_docs, clippy::unwrap_used)]

use pglab_core::settings::gallery::BUILTIN_WORLDS;
use pglab_core::{FeatureSet, Recipe, Simulation};

fn main() {
    let asked: Vec<String> = std::env::args().skip(1).collect();
    for (name, _) in BUILTIN_WORLDS {
        if !asked.is_empty() && !asked.iter().any(|a| a == name) {
            continue;
        }
        let recipe = Recipe::recommended(name).unwrap();
        let mut sim = Simulation::from_recipe(&recipe).unwrap();
        let j0 = sim.ret();
        let best = match recipe.features {
            FeatureSet::Aliased => -(6.0 + 4.0 * 2f64.sqrt()),
            _ => sim.optimal_return(),
        };
        let mut passed = None;
        for k in 1..=2000u64 {
            sim.step().unwrap();
            if passed.is_none() && (sim.ret() - j0) / (best - j0) >= 0.9 {
                passed = Some(k);
            }
        }
        let s = recipe.start;
        println!(
            "{name:<10} {} {} alpha {} H {}: J0 {j0:.5}, best {best:.5}, J(2000) {:.5}, {:.4} of the way, 90% after step {}",
            recipe.features.name(),
            s.critic.name(),
            s.alpha,
            s.horizon,
            sim.ret(),
            (sim.ret() - j0) / (best - j0),
            passed.map_or("never".to_string(), |k| k.to_string()),
        );
    }
}
