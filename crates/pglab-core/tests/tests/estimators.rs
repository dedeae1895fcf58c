//! REINFORCE: unbiased in the mean (within standard errors) for tabular and few features,
//! alive on very long episodes, and the baseline lowers variance.

use crate::util::*;
use pglab_core::estimators::reinforce;
use pglab_core::rng::generator;
use pglab_core::{FeatureSet, SampleOptions, Sampler, Simulation, World};

/// Mean and per-component variance of M REINFORCE estimates.
fn moments(at: &At, baseline: bool, m: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let sampler = Sampler {
        world: &at.world,
        features: &at.features,
        policy: &at.policy,
        baseline: baseline.then_some(at.eval.v.as_slice()),
    };
    let opts = SampleOptions {
        episodes: 1,
        horizon: 200,
        baseline,
        discount_score: true,
    };
    let mut rng = generator(seed);
    let n = at.theta.len();
    let (mut sum, mut sq) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..m {
        let g = reinforce(sampler, opts, &mut rng);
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
    for (set, seed, baseline) in [
        (FeatureSet::Tabular, 41, true),
        (FeatureSet::Tabular, 42, false),
        (FeatureSet::RowCol, 43, true),
        (FeatureSet::RowCol, 44, false),
    ] {
        let at = At::random(&w, set, seed, 0.7);
        let m = 40_000;
        let (mean, var) = moments(&at, baseline, m, seed + 100);
        for i in 0..at.theta.len() {
            let se = (var[i] / m as f64).sqrt();
            // 5 standard errors per component; the cut's bias is below gamma^200 ~ 1e-9.
            assert!(
                (mean[i] - at.grad[i]).abs() <= 5.0 * se + 1e-9,
                "{} baseline {baseline}, component {i}: mean {} vs g* {} (se {se})",
                set.name(),
                mean[i],
                at.grad[i]
            );
        }
    }
}

#[test]
fn ten_thousand_step_episodes_still_give_an_estimate() {
    // Aliased features favouring down and left from the bottom-left corner: episodes bump
    // the edges for the whole cut of 10,000 steps, paying -0.02 a step at gamma = 0.9.
    // gamma^10000 underflows to 0, so a discount computed backwards from it zeroes everything.
    let mut spec = walled_world().spec().clone();
    spec.gamma = 0.9;
    let w = pglab_core::World::new(spec).unwrap();
    let at = At::new(&w, FeatureSet::Aliased, vec![-3.0, -3.0, 3.0, 3.0]);
    let sampler = Sampler {
        world: &at.world,
        features: &at.features,
        policy: &at.policy,
        baseline: None,
    };
    let opts = SampleOptions {
        episodes: 1,
        horizon: 10_000,
        baseline: false,
        discount_score: true,
    };
    let g = reinforce(sampler, opts, &mut generator(3));
    assert!(g.iter().all(|x| x.is_finite()));
    // Early steps: G ~ -0.02 / (1 - 0.9) = -0.2, scored against pi(up) ~ 1e-3.
    assert!(norm(&g) > 1e-6, "estimate {g:?}");
}

#[test]
fn baseline_lowers_variance_at_a_good_policy() {
    let mut sim = Simulation::from_preset("true-gradient", None).unwrap();
    sim.run(60).unwrap();
    let at = At::new(&World::classic(), FeatureSet::Tabular, sim.theta().to_vec());
    let (_, var_on) = moments(&at, true, 4000, 7);
    let (_, var_off) = moments(&at, false, 4000, 7);
    let (on, off): (f64, f64) = (var_on.iter().sum(), var_off.iter().sum());
    assert!(
        on < 0.5 * off,
        "total variance with baseline {on}, without {off}"
    );
}
