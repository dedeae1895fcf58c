//! Theorem 1 against finite differences for every feature set and world; Theorem 2 where the
//! critic is wrong; the natural gradient against an independent eigen-decomposition; the
//! biased critics; the corridor's stochastic optimum against its closed form.

use crate::util::*;
use pglab_core::estimators::estimate;
use pglab_core::exact::critic::{fit_critic, Basis, Weighting};
use pglab_core::rng::generator;
use pglab_core::{
    Critic, CriticBasis, FeatureSet, Features, SampleOptions, Settings, Simulation, World,
    N_ACTIONS,
};

fn opts() -> SampleOptions {
    SampleOptions {
        episodes: 1,
        horizon: 200,
        baseline: true,
        discount_score: true,
    }
}

fn est(at: &At, critic: Critic, basis: Basis<'_>) -> pglab_core::Estimate {
    estimate(critic, at.oracle(), basis, opts(), &mut generator(0))
}

fn worlds() -> [(&'static str, World); 5] {
    [
        ("classic", World::classic()),
        ("corridor", World::corridor()),
        ("walled", walled_world()),
        ("random 1", random_world(1)),
        ("random 2", random_world(2)),
    ]
}

#[test]
fn theorem_1_matches_central_finite_differences_for_every_feature_set() {
    for (name, w) in worlds() {
        for set in FeatureSet::ALL {
            for seed in [1, 2] {
                let at = At::random(&w, set, seed, 1.0);
                let h = 1e-5;
                let mut worst: f64 = 0.0;
                for i in 0..at.theta.len() {
                    let (mut tp, mut tm) = (at.theta.clone(), at.theta.clone());
                    tp[i] += h;
                    tm[i] -= h;
                    let fd =
                        (j_of(&w, &at.features, &tp) - j_of(&w, &at.features, &tm)) / (2.0 * h);
                    worst = worst.max((fd - at.grad[i]).abs());
                }
                assert!(
                    worst < 1e-7,
                    "{name}/{}, seed {seed}: max |g* - fd| = {worst}",
                    set.name()
                );
            }
        }
    }
}

#[test]
fn theorem_2_the_step_is_exact_while_the_critic_is_wrong() {
    for (name, w) in [("classic", World::classic()), ("walled", walled_world())] {
        for set in [FeatureSet::RowCol, FeatureSet::Aliased, FeatureSet::Coords] {
            for seed in [11, 12, 13] {
                let at = At::random(&w, set, seed, 1.0);
                let e = est(&at, Critic::Compatible, Basis::Axes);
                let rel = rel_diff(&e.g_hat, &at.grad);
                let fit = e.fit.expect("the compatible critic reports its fit");
                let err = fit.error.expect("A is not zero");
                assert!(
                    rel < 1e-9,
                    "{name}/{}, seed {seed}: step off by {rel}",
                    set.name()
                );
                assert!(
                    err > 0.1,
                    "{name}/{}, seed {seed}: critic error only {err}",
                    set.name()
                );
                // Its residual Q - f_w is orthogonal, under d pi, to every score feature.
                let mut inner = vec![0.0; at.features.dim()];
                let mut scale = 0.0;
                for &s in w.live_states() {
                    let pi = at.policy.row(s);
                    for a in 0..N_ACTIONS {
                        let k = s * N_ACTIONS + a;
                        let c = at.eval.d[s] * pi[a];
                        at.features
                            .add_score(&mut inner, &pi, s, a, c * (at.eval.q[k] - fit.f[k]));
                        scale += c * at.eval.q[k].abs();
                    }
                }
                assert!(
                    inner.iter().all(|x| x.abs() < 1e-11 * (1.0 + scale)),
                    "{inner:?}"
                );
            }
        }
    }
    // In the tabular case the compatible critic is A itself (the special case).
    let at = At::random(&World::classic(), FeatureSet::Tabular, 5, 1.0);
    let e = est(&at, Critic::Compatible, Basis::Axes);
    assert!(e.fit.unwrap().error.unwrap() < 1e-9);
}

#[test]
fn the_fit_reads_q() {
    // Corrupt Q in one action: the compatible fit must move (it is a fit, not a copy of g*).
    let w = World::classic();
    let mut at = At::random(&w, FeatureSet::RowCol, 21, 1.0);
    let base = fit_critic(
        Basis::Score(&at.features),
        Weighting::OnPolicy,
        &w,
        &at.policy,
        &at.eval,
    );
    at.eval.q[20 * 4] += 1.0;
    let moved = fit_critic(
        Basis::Score(&at.features),
        Weighting::OnPolicy,
        &w,
        &at.policy,
        &at.eval,
    );
    assert!(max_abs_diff(&base.f, &moved.f) > 1e-3);
    for &s in w.live_states() {
        let m: f64 = (0..4)
            .map(|a| at.policy.prob(s, a) * base.f[s * 4 + a])
            .sum();
        assert!(m.abs() < 1e-12, "f_w is centred");
    }
}

#[test]
fn incompatible_and_unweighted_critics_are_biased() {
    let w = World::classic();
    for seed in [31, 32, 33] {
        for set in [FeatureSet::Tabular, FeatureSet::RowCol] {
            let at = At::random(&w, set, seed, 1.0);
            let axes = est(&at, Critic::Incompatible, Basis::Axes);
            assert!(
                rel_diff(&axes.g_hat, &at.grad) > 1e-3,
                "axes on {}",
                set.name()
            );
            let unweighted = est(&at, Critic::Unweighted, Basis::Axes);
            assert!(
                rel_diff(&unweighted.g_hat, &at.grad) > 1e-3,
                "unweighted on {}",
                set.name()
            );
        }
        // Axes on tabular: the closed form, the pi-weighted mean of Q within each axis.
        let at = At::random(&w, FeatureSet::Tabular, seed, 1.0);
        let fit = est(&at, Critic::Incompatible, Basis::Axes).fit.unwrap();
        for &s in w.live_states() {
            let p = at.policy.row(s);
            let q = |a: usize| at.eval.q[s * 4 + a];
            let vert = (p[0] * q(0) + p[2] * q(2)) / (p[0] + p[2]);
            let horiz = (p[1] * q(1) + p[3] * q(3)) / (p[1] + p[3]);
            let mean = p[0] * vert + p[2] * vert + p[1] * horiz + p[3] * horiz;
            for (a, want) in [(0, vert), (2, vert), (1, horiz), (3, horiz)] {
                assert!(
                    (fit.f[s * 4 + a] - (want - mean)).abs() < 1e-12,
                    "state {s}, action {a}"
                );
            }
        }
        // A policy feature set used as the critic's (uncentred): rowcol phi is not the score.
        let at = At::random(&w, FeatureSet::RowCol, seed, 1.0);
        let phi = Features::new(FeatureSet::RowCol, &w);
        let e = est(&at, Critic::Incompatible, Basis::Phi(&phi));
        assert!(rel_diff(&e.g_hat, &at.grad) > 1e-3);
    }
}

/// F = sum_s d(s) sum_a pi psi psi^T, dense.
fn fisher(at: &At) -> Vec<f64> {
    let k = at.features.dim();
    let mut f = vec![0.0; k * k];
    for &s in at.world.live_states() {
        let pi = at.policy.row(s);
        for a in 0..N_ACTIONS {
            let mut psi = vec![0.0; k];
            at.features.add_score(&mut psi, &pi, s, a, 1.0);
            let c = at.eval.d[s] * pi[a];
            for i in 0..k {
                for j in 0..k {
                    f[i * k + j] += c * psi[i] * psi[j];
                }
            }
        }
    }
    f
}

#[test]
fn natural_gradient_solves_fisher_with_minimum_norm() {
    for (name, w) in worlds() {
        for set in [
            FeatureSet::RowCol,
            FeatureSet::Coords,
            FeatureSet::Aliased,
            FeatureSet::Tabular,
        ] {
            let at = At::random(&w, set, 7, 1.0);
            let wv = est(&at, Critic::Natural, Basis::Axes).g_hat;
            let k = wv.len();
            let f = fisher(&at);
            let fw: Vec<f64> = (0..k).map(|i| dot(&f[i * k..(i + 1) * k], &wv)).collect();
            assert!(
                rel_diff(&fw, &at.grad) < 1e-9,
                "{name}/{}: F w != g*",
                set.name()
            );
            // Minimum norm: w has no part along F's null space (from Jacobi, not the core).
            let (values, vectors) = jacobi_eigen(f, k);
            let top = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let mut nulls = 0;
            for (i, &l) in values.iter().enumerate() {
                if l.abs() < 1e-13 * top {
                    nulls += 1;
                    let along = dot(&vectors[i * k..(i + 1) * k], &wv);
                    assert!(
                        along.abs() < 1e-8 * norm(&wv),
                        "{name}/{}: w along a null direction: {along}",
                        set.name()
                    );
                }
            }
            assert!(
                nulls > 0,
                "{name}/{}: the score features always have a null direction",
                set.name()
            );
        }
    }
}

/// J of the aliased corridor policy that moves right with probability p and left otherwise,
/// from its three Bellman equations (start, swapped, last cell), solved densely.
fn corridor_return(p: f64) -> f64 {
    // V0 = -1 + p V1 + (1 - p) V0; V1 = -1 + p V0 + (1 - p) V2; V2 = -1 + (1 - p) V1.
    let a = vec![p, -p, 0.0, -p, 1.0, -(1.0 - p), 0.0, -(1.0 - p), 1.0];
    dense_solve(a, vec![-1.0; 3])[0]
}

#[test]
fn corridor_ascent_finds_the_best_stochastic_policy() {
    // The class optimum by golden-section search over p (up and down only waste steps).
    let (mut lo, mut hi) = (0.01, 0.99);
    let phi = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let (a, b) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
        if corridor_return(a) < corridor_return(b) {
            lo = a;
        } else {
            hi = b;
        }
    }
    let p_star = (lo + hi) / 2.0;
    let j_star = corridor_return(p_star);
    assert!(
        (p_star - (2.0 - 2f64.sqrt())).abs() < 1e-6,
        "closed form p* = 2 - sqrt 2, got {p_star}"
    );
    let mut sim = Simulation::from_preset("stochastic-optimum", None).unwrap();
    sim.run(2000).unwrap();
    let pi = sim.policy().row(0);
    let share = pi[1] / (pi[1] + pi[3]);
    assert!(
        (share - p_star).abs() < 0.02,
        "right share {share}, optimum {p_star}"
    );
    assert!(
        (sim.ret() - j_star).abs() < 0.01,
        "J = {}, class optimum {j_star}",
        sim.ret()
    );
    // No deterministic policy of the class finishes, and the world's own optimum is -3.
    assert!((sim.optimal_return() - -3.0).abs() < 1e-12);
}

#[test]
fn critic_features_as_a_setting() {
    let mut s = Settings {
        critic: Critic::Incompatible,
        ..Settings::default()
    };
    s.critic_features = CriticBasis::Set(FeatureSet::Aliased);
    let mut sim = Simulation::new(World::classic(), FeatureSet::Tabular, s).unwrap();
    sim.run(3).unwrap();
    let r = sim.last_record().unwrap();
    assert!(r.alignment.unwrap() < 0.999 && r.critic_error.unwrap() > 0.1);
}
