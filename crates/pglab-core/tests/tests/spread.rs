//! The spread of estimates (the page's "Sample the estimator" and `pglab estimate --summary`)
//! and the seed band ("Several seeds"), each against a computation written here.

use pglab_core::estimators::estimate;
use pglab_core::exact::critic::Basis;
use pglab_core::instruments::spread::{
    quantile, settings_at_end, summarize, Accumulator, Sampling, SeedRuns,
};
use pglab_core::rng::generator;
use pglab_core::{
    evaluate, policy_gradient, Change, Critic, Edit, Features, Oracle, Policy, Settings,
    Simulation, World,
};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn summary_of_hand_made_estimates() {
    let grad = [1.0, 0.0];
    let est = vec![
        vec![1.0, 0.0],
        vec![0.0, 2.0],
        vec![0.0, 0.0],
        vec![-1.0, 1.0],
    ];
    let s = summarize(&est, &grad);
    assert_eq!(s.samples, 4);
    assert_eq!(s.undefined(), 1);
    assert_eq!(s.alignments[2], None);
    assert!(close(s.alignments[3].unwrap(), -0.5f64.sqrt(), 1e-15));
    let mean_alignment = (1.0 + 0.0 - 0.5f64.sqrt()) / 3.0;
    assert!(close(s.mean_alignment.unwrap(), mean_alignment, 1e-15));
    assert_eq!(s.mean, vec![0.0, 0.75]);
    // Squared distances from (0, 0.75): 1.5625, 1.5625, 0.5625, 1.0625.
    assert!(close(s.total_variance, 4.75 / 4.0, 1e-15));
    let none = summarize(&[], &grad);
    assert_eq!(
        (none.samples, none.mean_alignment, none.total_variance),
        (0, None, 0.0)
    );
}

/// REINFORCE estimates of the preset, estimates far from the origin with a small spread
/// (where E|g|^2 - |E g|^2 would lose eleven digits), and a spread set with some of norm 0:
/// the running sums give what a two-pass computation written here gives, to 1e-12 relative.
#[test]
fn the_accumulator_is_a_two_pass_computation_in_one_pass() {
    let (recipe, theta) = reinforce_at(20);
    let mut sampling = Sampling::reinforce(&recipe, &theta, false).unwrap();
    sampling.sample(300).unwrap();
    let grad = sampling.gradient().to_vec();
    let k = grad.len();
    // A deterministic generator of uniforms on [-0.5, 0.5).
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let far: Vec<Vec<f64>> = (0..500)
        .map(|_| {
            (0..k)
                .map(|j| 1e3 * (j as f64 + 1.0) + 1e-2 * next())
                .collect()
        })
        .collect();
    let with_zeros: Vec<Vec<f64>> = (0..400)
        .map(|i| {
            if i % 7 == 3 {
                vec![0.0; k]
            } else {
                (0..k).map(|j| (j % 5) as f64 - 2.0 + next()).collect()
            }
        })
        .collect();
    let sets = [sampling.estimates().to_vec(), far, with_zeros];
    for est in &sets {
        let mut acc = Accumulator::new(&grad);
        let alignments: Vec<Option<f64>> = est.iter().map(|g| acc.push(g)).collect();
        // Two passes: the mean, then the squared distances from it; the cosines written out.
        let m = est.len() as f64;
        let mean: Vec<f64> = (0..k)
            .map(|j| est.iter().map(|g| g[j]).sum::<f64>() / m)
            .collect();
        let variance = est
            .iter()
            .map(|g| {
                g.iter()
                    .zip(&mean)
                    .map(|(x, b)| (x - b) * (x - b))
                    .sum::<f64>()
            })
            .sum::<f64>()
            / m;
        let gn = grad.iter().map(|x| x * x).sum::<f64>().sqrt();
        let cosines: Vec<Option<f64>> = est
            .iter()
            .map(|g| {
                let n = g.iter().map(|x| x * x).sum::<f64>().sqrt();
                (n > 0.0).then(|| g.iter().zip(&grad).map(|(a, b)| a * b).sum::<f64>() / (n * gn))
            })
            .collect();
        let defined: Vec<f64> = cosines.iter().flatten().copied().collect();
        let mean_alignment = defined.iter().sum::<f64>() / defined.len() as f64;

        let rel = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
        assert_eq!(acc.samples(), est.len());
        assert_eq!(acc.undefined(), est.len() - defined.len());
        assert!(
            rel(acc.total_variance(), variance),
            "{} vs {variance}",
            acc.total_variance()
        );
        assert!(variance > 0.0);
        assert!(rel(acc.mean_alignment().unwrap(), mean_alignment));
        for (a, b) in acc.mean().iter().zip(&mean) {
            assert!(rel(*a, *b), "{a} vs {b}");
        }
        for (a, b) in alignments.iter().zip(&cosines) {
            assert_eq!(a.is_some(), b.is_some());
            if let (Some(a), Some(b)) = (a, b) {
                assert!((a - b).abs() <= 1e-12, "{a} vs {b}");
            }
        }
        // summarize is the same accumulator: the same numbers, bit for bit.
        let s = summarize(est, &grad);
        assert_eq!(s.alignments, alignments);
        assert_eq!(s.total_variance.to_bits(), acc.total_variance().to_bits());
        assert_eq!(s.mean_alignment, acc.mean_alignment());
        assert_eq!(s.mean, acc.mean());
    }
    // Nothing pushed: M = 0, no mean alignment, no variance, no mean.
    let none = Accumulator::new(&grad);
    assert_eq!(
        (none.samples(), none.mean_alignment(), none.total_variance()),
        (0, None, 0.0)
    );
    assert!(none.mean().is_empty());
}

/// The reinforce preset after `steps` steps: its description and theta.
fn reinforce_at(steps: u64) -> (pglab_core::Recipe, Vec<f64>) {
    let mut sim = Simulation::from_preset("reinforce", None).unwrap();
    sim.run(steps).unwrap();
    (sim.recipe(), sim.theta().to_vec())
}

#[test]
fn sampling_draws_what_estimate_draws_and_summarises_it() {
    let (recipe, theta) = reinforce_at(20);
    for baseline in [true, false] {
        let mut sampling = Sampling::reinforce(&recipe, &theta, baseline).unwrap();
        // In uneven chunks, as the worker draws them.
        let mut n = 0;
        for chunk in [7, 1, 50, 142] {
            n = sampling.sample(chunk).unwrap();
        }
        assert_eq!(n, 200);

        // By hand: the preset's K, H, seed; one generator; estimate() as the CLI calls it.
        let world = World::new(recipe.world.clone()).unwrap();
        let features = Features::new(recipe.features, &world);
        let policy = Policy::new(&world, &features, &theta).unwrap();
        let eval = evaluate(&world, &policy).unwrap();
        let grad = policy_gradient(&world, &features, &policy, &eval);
        let oracle = Oracle {
            world: &world,
            features: &features,
            policy: &policy,
            eval: &eval,
            grad: &grad,
        };
        let settings = Settings {
            critic: Critic::Sampled,
            baseline,
            ..recipe.start
        };
        let mut rng = generator(7);
        let by_hand: Vec<Vec<f64>> = (0..200)
            .map(|_| {
                estimate(
                    Critic::Sampled,
                    oracle,
                    Basis::Axes,
                    settings.sample_options(),
                    &mut rng,
                )
                .g_hat
            })
            .collect();
        assert_eq!(sampling.estimates(), by_hand.as_slice());
        assert_eq!(sampling.gradient(), grad.as_slice());

        // The summary, another way: the trace of the covariance as E|g|^2 - |E g|^2, and
        // the cosines written out.
        let s = sampling.summary();
        let m = by_hand.len() as f64;
        let sq: f64 = by_hand
            .iter()
            .map(|g| g.iter().map(|x| x * x).sum::<f64>())
            .sum::<f64>()
            / m;
        let mean_sq: f64 = (0..grad.len())
            .map(|j| {
                let b = by_hand.iter().map(|g| g[j]).sum::<f64>() / m;
                b * b
            })
            .sum();
        assert!(
            close(s.total_variance, sq - mean_sq, 1e-9),
            "{} vs {}",
            s.total_variance,
            sq - mean_sq
        );
        let gn = grad.iter().map(|x| x * x).sum::<f64>().sqrt();
        let cosines: Vec<f64> = by_hand
            .iter()
            .filter_map(|g| {
                let n = g.iter().map(|x| x * x).sum::<f64>().sqrt();
                (n > 0.0).then(|| g.iter().zip(&grad).map(|(a, b)| a * b).sum::<f64>() / (n * gn))
            })
            .collect();
        assert_eq!(s.samples - s.undefined(), cosines.len());
        let mean = cosines.iter().sum::<f64>() / cosines.len() as f64;
        assert!(close(s.mean_alignment.unwrap(), mean, 1e-12));
    }
}

#[test]
fn the_baseline_lowers_the_variance_at_the_start() {
    let (recipe, theta) = reinforce_at(0);
    let var = |baseline| {
        let mut s = Sampling::reinforce(&recipe, &theta, baseline).unwrap();
        s.sample(200).unwrap();
        s.summary()
    };
    let (on, off) = (var(true), var(false));
    assert!(
        on.total_variance < 0.9 * off.total_variance,
        "{} vs {}",
        on.total_variance,
        off.total_variance
    );
    assert!(on.mean_alignment.unwrap() > off.mean_alignment.unwrap());
}

#[test]
fn sampling_uses_the_settings_a_run_ends_with() {
    let mut sim = Simulation::from_preset("reinforce", None).unwrap();
    sim.run(3).unwrap();
    sim.set(Change::Episodes(9)).unwrap();
    sim.set(Change::Seed(11)).unwrap();
    sim.run(2).unwrap();
    let recipe = sim.recipe();
    let end = settings_at_end(&recipe);
    assert_eq!((end.episodes, end.seed), (9, 11));
    let s = Sampling::reinforce(&recipe, sim.theta(), false).unwrap();
    assert_eq!((s.settings().episodes, s.settings().seed), (9, 11));
    assert!(!s.settings().baseline);
    assert!(Sampling::reinforce(&recipe, &[0.0; 3], true).is_err());
    let mut bad = sim.theta().to_vec();
    bad[0] = f64::NAN;
    assert!(Sampling::reinforce(&recipe, &bad, true).is_err());
}

#[test]
fn seed_band_is_the_quartiles_of_ten_runs_by_hand() {
    let mut sim = Simulation::from_preset("reinforce", None).unwrap();
    sim.run(12).unwrap();
    sim.set(Change::Seed(40)).unwrap();
    sim.run(8).unwrap();
    let recipe = sim.recipe();

    let mut runs = SeedRuns::new(&recipe, 10).unwrap();
    assert_eq!(runs.remaining(), 200);
    while runs.advance(7).unwrap() > 0 {}
    assert_eq!(runs.steps(), 20);
    // Seed 0 is the run itself.
    assert_eq!(runs.returns(0).last().copied(), Some(sim.ret()));

    // By hand: the preset with seed 7 + i, stepped 12 times, the seed set to 40 + i, 8 more.
    let by_hand: Vec<Vec<f64>> = (0..10u64)
        .map(|i| {
            let mut s = Simulation::from_preset("reinforce", Some(7 + i)).unwrap();
            let mut j = vec![s.ret()];
            for k in 0..20 {
                if k == 12 {
                    s.set(Change::Seed(40 + i)).unwrap();
                }
                s.step().unwrap();
                j.push(s.ret());
            }
            j
        })
        .collect();
    for (i, j) in by_hand.iter().enumerate() {
        assert_eq!(runs.returns(i), j.as_slice(), "seed {i}");
    }
    let band = runs.band();
    assert_eq!(band.median.len(), 21);
    for k in 0..21 {
        let mut col: Vec<f64> = by_hand.iter().map(|j| j[k]).collect();
        col.sort_by(|a, b| a.partial_cmp(b).unwrap());
        // Ten values: the quartiles sit at positions 2.25 and 6.75, the median at 4.5.
        assert_eq!(band.lower[k], col[2] + 0.25 * (col[3] - col[2]));
        assert_eq!(band.median[k], col[4] + 0.5 * (col[5] - col[4]));
        assert_eq!(band.upper[k], col[6] + 0.75 * (col[7] - col[6]));
        assert!(band.lower[k] <= band.median[k] && band.median[k] <= band.upper[k]);
    }
    // The seeds differ: the band is not a line everywhere.
    assert!((1..21).any(|k| band.upper[k] > band.lower[k]));
    assert!(quantile(&[], 0.5).is_nan());
    assert_eq!(quantile(&[3.0], 0.25), 3.0);
}

#[test]
fn seed_band_follows_a_reset() {
    let mut sim = Simulation::from_preset("reinforce", None).unwrap();
    sim.run(5).unwrap();
    sim.apply(Edit::Reset).unwrap();
    sim.run(3).unwrap();
    let mut runs = SeedRuns::new(&sim.recipe(), 3).unwrap();
    runs.advance(u64::MAX).unwrap();
    let j0 = runs.returns(0);
    assert_eq!(j0.len(), 9);
    // After the reset every seed is back at theta = 0.
    assert!((0..3).all(|i| runs.returns(i)[5] == j0[0]));
}
