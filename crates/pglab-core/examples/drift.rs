//! How far a compatible-critic run drifts from the true-gradient run, step by step:
//! `cargo run --release -p pglab-core --example drift`.
#![allow(missing_docs, clippy::unwrap_used)]
use pglab_core::Simulation;

fn main() {
    let mut a = Simulation::from_preset("true-gradient", None).unwrap();
    let mut b = Simulation::from_preset("compatible-critic", None).unwrap();
    let mut worst_rel = 0.0_f64;
    for k in 1..=5000u32 {
        a.step().unwrap();
        let r = b.step().unwrap();
        let err = r
            .estimate
            .iter()
            .zip(&r.grad)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt();
        let g = r.grad.iter().map(|y| y * y).sum::<f64>().sqrt();
        worst_rel = worst_rel.max(err / g);
        if [1, 10, 100, 200, 1000, 2000, 5000].contains(&k) {
            let d = a
                .theta()
                .iter()
                .zip(b.theta())
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            let t = a.theta().iter().fold(0.0f64, |m, x| m.max(x.abs()));
            println!("step {k:5}: max|theta_true - theta_compatible| = {d:.2e} (max|theta| {t:.2}); worst relative step error so far {worst_rel:.1e}");
        }
    }
}
