//! REINFORCE: unbiased in the mean (within standard errors), and the baseline lowers variance.

use crate::util::*;
use pglab_core::estimators::{reinforce, true_gradient};
use pglab_core::rng::generator;
use pglab_core::{Exact, SampleOptions, Simulation, World};

/// Mean and per-component variance of M REINFORCE estimates.
fn moments(w: &World, theta: &[f64], baseline: bool, m: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let (policy, eval) = solve(w, theta);
    let exact = Exact {
        world: w,
        policy: &policy,
        eval: &eval,
    };
    let opts = SampleOptions {
        episodes: 1,
        horizon: 200,
        baseline,
    };
    let mut rng = generator(seed);
    let n = theta.len();
    let (mut sum, mut sq) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..m {
        let g = reinforce(exact, opts, &mut rng);
        for i in 0..n {
            sum[i] += g[i];
            sq[i] += g[i] * g[i];
        }
    }
    let mf = m as f64;
    let mean: Vec<f64> = sum.iter().map(|s| s / mf).collect();
    let var = sq
        .iter()
        .zip(&mean)
        .map(|(q, mu)| (q / mf - mu * mu) * mf / (mf - 1.0))
        .collect();
    (mean, var)
}

#[test]
fn reinforce_mean_is_the_gradient_within_standard_errors() {
    let w = World::classic();
    for (seed, baseline) in [(41, true), (42, false)] {
        let theta = random_theta(&w, seed, 0.7);
        let (policy, eval) = solve(&w, &theta);
        let g_star = true_gradient(Exact {
            world: &w,
            policy: &policy,
            eval: &eval,
        });
        let m = 40_000;
        let (mean, var) = moments(&w, &theta, baseline, m, seed + 100);
        for i in 0..theta.len() {
            let se = (var[i] / m as f64).sqrt();
            // 5 standard errors over 100 components; the cut's bias is below gamma^200 ~ 1e-9.
            assert!(
                (mean[i] - g_star[i]).abs() <= 5.0 * se + 1e-9,
                "baseline {baseline}, component {i}: mean {} vs g* {} (se {se})",
                mean[i],
                g_star[i]
            );
        }
    }
}

#[test]
fn baseline_lowers_variance_at_a_good_policy() {
    let mut sim = Simulation::from_preset("true-gradient", None).unwrap();
    sim.run(60).unwrap();
    let theta = sim.theta().to_vec();
    let w = World::classic();
    let (_, var_on) = moments(&w, &theta, true, 4000, 7);
    let (_, var_off) = moments(&w, &theta, false, 4000, 7);
    let (on, off): (f64, f64) = (var_on.iter().sum(), var_off.iter().sum());
    assert!(
        on < 0.5 * off,
        "total variance with baseline {on}, without {off}"
    );
}
