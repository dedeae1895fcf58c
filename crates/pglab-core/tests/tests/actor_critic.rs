//! Estimators from samples alone: REINFORCE with and without gamma^t, and the actor-critics
//! whose compatible critic is regressed on sampled returns.

use crate::util::{dot, norm, At};
use pglab_core::estimators::{cosine, estimate, reinforce};
use pglab_core::exact::critic::Basis;
use pglab_core::rng::generator;
use pglab_core::{Critic, FeatureSet, SampleOptions, Sampler, World};

fn opts(episodes: usize, baseline: bool, discount_score: bool) -> SampleOptions {
    SampleOptions {
        episodes,
        horizon: 200,
        baseline,
        discount_score,
    }
}

/// The largest |mean - g*| / se over the components of M single-episode estimates.
fn largest_z(at: &At, discount_score: bool, m: usize, seed: u64) -> f64 {
    let sampler = Sampler {
        world: &at.world,
        features: &at.features,
        policy: &at.policy,
        baseline: Some(at.eval.v.as_slice()),
    };
    let mut rng = generator(seed);
    let n = at.theta.len();
    let (mut sum, mut sq) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..m {
        let g = reinforce(sampler, opts(1, true, discount_score), &mut rng);
        for i in 0..n {
            sum[i] += g[i];
            sq[i] += g[i] * g[i];
        }
    }
    let mf = m as f64;
    (0..n)
        .map(|i| {
            let mean = sum[i] / mf;
            let var = (sq[i] / mf - mean * mean) * mf / (mf - 1.0);
            let se = (var / mf).sqrt();
            if se > 0.0 {
                (mean - at.grad[i]).abs() / se
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

#[test]
fn reinforce_without_the_discount_is_biased_and_with_it_is_not() {
    // The paper's REINFORCE line leaves gamma^t out: its mean is sum_t E[(G_t - b) psi], not
    // g* = sum_t gamma^t E[(G_t - b) psi]. With 40 000 episodes the difference is many
    // standard errors; with gamma^t every component is within 5 (100 components: a 5-sigma
    // excursion has probability below 1e-4 under the null).
    let at = At::random(&World::classic(), FeatureSet::Tabular, 51, 0.7);
    let m = 40_000;
    let with = largest_z(&at, true, m, 52);
    let without = largest_z(&at, false, m, 52);
    assert!(with < 5.0, "with gamma^t: largest z {with}");
    assert!(without > 15.0, "without gamma^t: largest z {without}");
}

/// Mean and root-mean-square spread (around the mean) of M estimates of `critic` with K
/// episodes each, one generator continued.
fn spread(at: &At, critic: Critic, k: usize, m: usize, seed: u64) -> (Vec<f64>, f64) {
    let mut rng = generator(seed);
    let estimates: Vec<Vec<f64>> = (0..m)
        .map(|_| {
            estimate(
                critic,
                at.oracle(),
                Basis::Axes,
                opts(k, false, true),
                &mut rng,
            )
            .g_hat
        })
        .collect();
    let n = at.theta.len();
    let mean: Vec<f64> = (0..n)
        .map(|i| estimates.iter().map(|g| g[i]).sum::<f64>() / m as f64)
        .collect();
    let ms = estimates
        .iter()
        .map(|g| {
            g.iter()
                .zip(&mean)
                .map(|(x, mu)| (x - mu) * (x - mu))
                .sum::<f64>()
        })
        .sum::<f64>()
        / m as f64;
    (mean, ms.sqrt())
}

/// Least-squares slope of log y against log x.
fn log_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

#[test]
fn the_sampled_compatible_critic_is_consistent_and_its_spread_shrinks_like_one_over_sqrt_k() {
    // Rows-and-columns features (40 parameters), so the critic is a real regression.
    let at = At::random(&World::classic(), FeatureSet::RowCol, 61, 0.5);
    // The exact natural gradient w* = F^+ g*, for the natural variant.
    let natural = estimate(
        Critic::Natural,
        at.oracle(),
        Basis::Axes,
        opts(1, false, true),
        &mut generator(0),
    )
    .g_hat;
    for (critic, target) in [
        (Critic::SampledCompatible, at.grad.clone()),
        (Critic::SampledNatural, natural),
    ] {
        let ks = [32.0, 128.0, 512.0, 2048.0];
        let mut spreads = Vec::new();
        let mut last_mean = Vec::new();
        for (i, &k) in ks.iter().enumerate() {
            let (mean, s) = spread(&at, critic, k as usize, 40, 70 + i as u64);
            spreads.push(s);
            last_mean = mean;
        }
        let slope = log_slope(&ks, &spreads);
        assert!(
            (-0.7..=-0.3).contains(&slope),
            "{}: spread {spreads:?}, slope {slope}",
            critic.name()
        );
        let c = cosine(&last_mean, &target).unwrap();
        assert!(
            c > 0.99,
            "{}: alignment of the mean at K = 2048: {c}",
            critic.name()
        );
        // And the mean's size is the target's (not only its direction).
        let ratio = dot(&last_mean, &target) / (norm(&target) * norm(&target));
        assert!((0.9..1.1).contains(&ratio), "{}: {ratio}", critic.name());
    }
}

#[test]
fn an_actor_critic_sees_no_exact_value() {
    // Corrupt every exact quantity the oracle carries: the sample-based estimate is the same
    // bits (only the world, the policy, its features and the episodes enter it).
    let at = At::random(&World::classic(), FeatureSet::RowCol, 81, 0.5);
    let mut bad = At::random(&World::classic(), FeatureSet::RowCol, 81, 0.5);
    for x in bad
        .eval
        .q
        .iter_mut()
        .chain(bad.eval.v.iter_mut())
        .chain(bad.eval.d.iter_mut())
        .chain(bad.eval.adv.iter_mut())
        .chain(bad.grad.iter_mut())
    {
        *x = f64::NAN;
    }
    for critic in [Critic::SampledCompatible, Critic::SampledNatural] {
        let o = opts(32, true, true);
        let a = estimate(critic, at.oracle(), Basis::Axes, o, &mut generator(5));
        let b = estimate(critic, bad.oracle(), Basis::Axes, o, &mut generator(5));
        let bits = |g: &[f64]| g.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a.g_hat), bits(&b.g_hat), "{}", critic.name());
        assert!(a.g_hat.iter().any(|x| *x != 0.0));
    }
}

/// sqrt(sum d pi x^2) over the live pairs, written out here apart from the crate's measure.
fn weighted_norm(at: &At, x: &[f64]) -> f64 {
    let mut sum = 0.0;
    for &s in at.world.live_states() {
        for a in 0..pglab_core::N_ACTIONS {
            let k = s * pglab_core::N_ACTIONS + a;
            sum += at.eval.d[s] * at.policy.prob(s, a) * x[k] * x[k];
        }
    }
    sum.sqrt()
}

#[test]
fn critic_error_is_the_plain_relative_error_for_projections_and_bounded_for_samples() {
    // The exact compatible fit is the d pi projection of A: |f_w| <= |A|, so the error is the
    // plain |f_w - A| / |A|, computed here from the fit's values and the exact A.
    for set in [FeatureSet::RowCol, FeatureSet::Coords, FeatureSet::Aliased] {
        for seed in [21, 22, 23] {
            let at = At::random(&World::classic(), set, seed, 1.0);
            let fit = pglab_core::exact::critic::fit_critic(
                Basis::Score(&at.features),
                pglab_core::exact::critic::Weighting::OnPolicy,
                &at.world,
                &at.policy,
                &at.eval,
            );
            let diff: Vec<f64> = fit.f.iter().zip(&at.eval.adv).map(|(f, a)| f - a).collect();
            let (nf, na) = (weighted_norm(&at, &fit.f), weighted_norm(&at, &at.eval.adv));
            assert!(
                nf <= na * (1.0 + 1e-9),
                "{set:?} {seed}: |f| {nf} > |A| {na}"
            );
            let plain = weighted_norm(&at, &diff) / na;
            let e = fit.error.unwrap();
            assert!(
                (e - plain).abs() <= 1e-9 * plain.max(1e-12),
                "{e} vs {plain}"
            );
        }
    }
    // The actor-critic preset settles on a nearly deterministic policy: A tends to 0 where the
    // policy acts, while a critic fitted to sampled returns keeps values of the order of V /
    // pi(a|s) on moves it almost never takes. The error stays within [0, 2] every step (it was
    // 8e90 relative to |A| alone at step 139), and reads 100% once the run has settled at J*.
    let mut sim = pglab_core::Simulation::from_preset("actor-critic", None).unwrap();
    let mut last = 0.0;
    for _ in 0..140 {
        let r = sim.step().unwrap().record;
        let e = r.critic_error.unwrap();
        assert!((0.0..=2.0).contains(&e), "step {}: {e}", r.step);
        last = e;
    }
    assert!(
        (sim.ret() - sim.optimal_return()).abs() < 1e-6,
        "J = {}",
        sim.ret()
    );
    assert!((last - 1.0).abs() < 1e-6, "settled error {last}");
}
