//! Theorem 1 against finite differences; Theorem 2's equality and orthogonality; the
//! incompatible critic against its closed form.

use crate::util::*;
use pglab_core::critic::{fit_critic, AxisFeatures, CompatibleFeatures, StateFeatures};
use pglab_core::estimators::{critic_gradient, estimate, true_gradient};
use pglab_core::rng::generator;
use pglab_core::{Critic, Exact, SampleOptions, World, N_ACTIONS};

fn opts() -> SampleOptions {
    SampleOptions {
        episodes: 1,
        horizon: 200,
        baseline: true,
    }
}

#[test]
fn theorem_1_matches_central_finite_differences() {
    let w = World::classic();
    for seed in [1, 2, 3, 4, 5] {
        let theta = random_theta(&w, seed, 1.0);
        let (policy, eval) = solve(&w, &theta);
        let g = true_gradient(Exact {
            world: &w,
            policy: &policy,
            eval: &eval,
        });
        let h = 1e-5;
        for i in 0..theta.len() {
            let mut tp = theta.clone();
            let mut tm = theta.clone();
            tp[i] += h;
            tm[i] -= h;
            let fd = (j_of(&w, &tp) - j_of(&w, &tm)) / (2.0 * h);
            assert!(
                (fd - g[i]).abs() < 1e-8 + 1e-6 * g[i].abs(),
                "seed {seed}, component {i}: g* = {}, finite difference = {fd}",
                g[i]
            );
        }
    }
}

#[test]
fn theorem_2_compatible_critic_reproduces_the_gradient() {
    let w = World::classic();
    for seed in [11, 12, 13, 14] {
        let theta = random_theta(&w, seed, 2.0);
        let (policy, eval) = solve(&w, &theta);
        let exact = Exact {
            world: &w,
            policy: &policy,
            eval: &eval,
        };
        let g_star = true_gradient(exact);
        let est = estimate(Critic::Compatible, exact, opts(), &mut generator(0));
        let rel = norm(
            &est.g_hat
                .iter()
                .zip(&g_star)
                .map(|(a, b)| a - b)
                .collect::<Vec<_>>(),
        ) / norm(&g_star);
        assert!(rel < 1e-9, "seed {seed}: relative error {rel}");

        // The fit's residual Q - f_w is orthogonal, under d(s) pi(a|s), to every score feature.
        let fit = est.fit.expect("the compatible critic reports its fit");
        for s in (0..w.n_states()).filter(|&s| w.is_live(s)) {
            let pi_s = policy.row(s);
            for i in 0..N_ACTIONS {
                let mut inner = 0.0;
                let mut scale = 0.0;
                for a in 0..N_ACTIONS {
                    let psi = CompatibleFeatures.features(&pi_s, a);
                    let k = s * N_ACTIONS + a;
                    let wgt = eval.d[s] * pi_s[a];
                    inner += wgt * (eval.q[k] - fit.f[k]) * psi[i];
                    scale += wgt * eval.q[k].abs();
                }
                assert!(
                    inner.abs() <= 1e-12 * (1.0 + scale),
                    "state {s}, feature {i}: {inner}"
                );
            }
        }
    }
}

#[test]
fn compatible_fit_is_not_a_copy_of_the_gradient() {
    // Perturb Q by a per-state constant: the compatible critic's features cannot see it
    // (they average to zero), so its step is unchanged; a copy of g* would not even look at Q.
    let w = World::classic();
    let theta = random_theta(&w, 21, 1.0);
    let (policy, mut eval) = solve(&w, &theta);
    let base = fit_critic(&CompatibleFeatures, &w, &policy, &eval);
    // f_w is mean-zero under pi in every state: it approximates the advantage, not Q.
    for s in (0..w.n_states()).filter(|&s| w.is_live(s)) {
        let m: f64 = (0..4).map(|a| policy.prob(s, a) * base.f[s * 4 + a]).sum();
        assert!(m.abs() < 1e-12);
    }
    // Now corrupt Q in one action: the fit must change, which proves it reads Q.
    eval.q[20 * 4] += 1.0;
    let moved = fit_critic(&CompatibleFeatures, &w, &policy, &eval);
    assert!(max_abs_diff(&base.f, &moved.f) > 1e-3);
}

#[test]
fn incompatible_critic_is_the_group_average_and_biased() {
    let w = World::classic();
    for seed in [31, 32, 33] {
        let theta = random_theta(&w, seed, 1.0);
        let (policy, eval) = solve(&w, &theta);
        let exact = Exact {
            world: &w,
            policy: &policy,
            eval: &eval,
        };
        let fit = fit_critic(&AxisFeatures, &w, &policy, &eval);
        for s in (0..w.n_states()).filter(|&s| w.is_live(s)) {
            let p = policy.row(s);
            let q = |a: usize| eval.q[s * 4 + a];
            // Closed form: the pi-weighted mean of Q within {up, down} and within {right, left}.
            let vert = (p[0] * q(0) + p[2] * q(2)) / (p[0] + p[2]);
            let horiz = (p[1] * q(1) + p[3] * q(3)) / (p[1] + p[3]);
            for (a, want) in [(0, vert), (2, vert), (1, horiz), (3, horiz)] {
                assert!(
                    (fit.f[s * 4 + a] - want).abs() < 1e-12,
                    "state {s}, action {a}"
                );
            }
        }
        let g_hat = critic_gradient(exact, &fit.f);
        let g_star = true_gradient(exact);
        let cos = dot(&g_hat, &g_star) / (norm(&g_hat) * norm(&g_star));
        assert!(
            cos < 0.95,
            "seed {seed}: incompatible critic aligned at {cos}"
        );
    }
}
