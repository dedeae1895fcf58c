//! A preset with a chosen step size, printed every few steps (J, alignment, critic error,
//! the start cell's policy): `cargo run --release -p pglab-core --example trace_preset -- PRESET ALPHA STEPS`.
#![allow(missing_docs, clippy::unwrap_used)]
use pglab_core::{Change, Simulation};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let preset = &args[1];
    let alpha: f64 = args[2].parse().unwrap();
    let steps: u64 = args[3].parse().unwrap();
    let mut sim = Simulation::from_preset(preset, None).unwrap();
    sim.set(Change::Alpha(alpha)).unwrap();
    for k in 0..steps {
        match sim.step() {
            Ok(r) => {
                if k % (steps / 20).max(1) == 0 || k + 1 == steps {
                    println!(
                        "k {k} J {:.5} align {:?} cerr {:?} pi0 {:?}",
                        r.record.ret,
                        r.record.alignment.map(|a| (a * 1e4).round() / 1e4),
                        r.record.critic_error.map(|a| (a * 1e3).round() / 1e3),
                        sim.policy()
                            .row(sim.world().start_index())
                            .map(|p| (p * 1e4).round() / 1e4)
                    );
                }
            }
            Err(e) => {
                println!("k {k} error {e}; J {}", sim.ret());
                break;
            }
        }
    }
    println!(
        "J* {} reached {}",
        sim.optimal_return(),
        sim.reached_optimal()
    );
}
