//! The estimators of the "critic" control. Each returns an estimate g_hat of the policy
//! gradient g*; the simulation then steps theta <- theta + alpha g_hat.
//!
//! Adding an estimator means adding a [`Critic`] variant and one pure function here.

use rand_core::RngCore;

use crate::critic::{fit_critic, AxisFeatures, CompatibleFeatures, CriticFit};
use crate::error::{Error, Result};
use crate::exact::{policy_gradient, Evaluation};
use crate::policy::Policy;
use crate::rng::uniform01;
use crate::world::{World, N_ACTIONS};

/// Which estimator produces the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Critic {
    /// The exact gradient of Theorem 1.
    True,
    /// A compatible critic fit by weighted least squares (Theorem 2: the same step).
    Compatible,
    /// A critic on axis-lumped features: biased.
    Incompatible,
    /// REINFORCE from sampled episodes, with or without the exact value as baseline.
    Sampled,
}

impl Critic {
    /// Every critic, in menu order.
    pub const ALL: [Critic; 4] = [
        Critic::True,
        Critic::Compatible,
        Critic::Incompatible,
        Critic::Sampled,
    ];

    /// The short name used by the command line, the URL and the page.
    pub fn name(self) -> &'static str {
        match self {
            Critic::True => "true",
            Critic::Compatible => "compatible",
            Critic::Incompatible => "incompatible",
            Critic::Sampled => "sampled",
        }
    }

    /// Parse a short name.
    pub fn from_name(name: &str) -> Result<Self> {
        Critic::ALL
            .into_iter()
            .find(|c| c.name() == name)
            .ok_or_else(|| Error::InvalidSetting {
                name: "critic",
                expected: "one of true, compatible, incompatible, sampled",
                got: format!("'{name}'"),
            })
    }

    /// True when the estimate draws random episodes.
    pub fn is_sampled(self) -> bool {
        matches!(self, Critic::Sampled)
    }
}

/// What every estimator may look at: the world, the policy and its exact evaluation.
#[derive(Debug, Clone, Copy)]
pub struct Exact<'a> {
    /// The world.
    pub world: &'a World,
    /// pi_theta.
    pub policy: &'a Policy,
    /// V, Q, A, d of pi_theta.
    pub eval: &'a Evaluation,
}

/// Options of the sampled estimator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleOptions {
    /// K, episodes per estimate.
    pub episodes: usize,
    /// H, the cut: an episode stops after H steps (bias at most gamma^H).
    pub horizon: usize,
    /// Subtract b(s) = V(s) from the returns.
    pub baseline: bool,
}

/// An estimate, with the critic it came from when there is one.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// g_hat, laid out like theta.
    pub g_hat: Vec<f64>,
    /// The fitted critic (compatible and incompatible only).
    pub fit: Option<CriticFit>,
}

/// Produce g_hat with the chosen critic. Only `Sampled` draws from `rng`.
pub fn estimate(
    critic: Critic,
    exact: Exact<'_>,
    opts: SampleOptions,
    rng: &mut impl RngCore,
) -> Estimate {
    match critic {
        Critic::True => Estimate {
            g_hat: true_gradient(exact),
            fit: None,
        },
        Critic::Compatible => {
            let fit = fit_critic(&CompatibleFeatures, exact.world, exact.policy, exact.eval);
            Estimate {
                g_hat: critic_gradient(exact, &fit.f),
                fit: Some(fit),
            }
        }
        Critic::Incompatible => {
            let fit = fit_critic(&AxisFeatures, exact.world, exact.policy, exact.eval);
            Estimate {
                g_hat: critic_gradient(exact, &fit.f),
                fit: Some(fit),
            }
        }
        Critic::Sampled => Estimate {
            g_hat: reinforce(exact, opts, rng),
            fit: None,
        },
    }
}

/// Theorem 1: the exact policy gradient g*(s, a) = d(s) pi(a|s) A(s, a).
pub fn true_gradient(exact: Exact<'_>) -> Vec<f64> {
    policy_gradient(exact.world, exact.policy, exact.eval)
}

/// The policy gradient with a critic's f_w in place of Q (Theorem 2's form):
/// g_hat(s, b) = d(s) pi(b|s) (f_w(s, b) - sum_a pi(a|s) f_w(s, a)).
pub fn critic_gradient(exact: Exact<'_>, f: &[f64]) -> Vec<f64> {
    let Exact {
        world,
        policy,
        eval,
    } = exact;
    let mut g = vec![0.0; world.n_states() * N_ACTIONS];
    for s in (0..world.n_states()).filter(|&s| world.is_live(s)) {
        let pi_s = policy.row(s);
        let mean: f64 = (0..N_ACTIONS).map(|a| pi_s[a] * f[s * N_ACTIONS + a]).sum();
        for b in 0..N_ACTIONS {
            g[s * N_ACTIONS + b] = eval.d[s] * pi_s[b] * (f[s * N_ACTIONS + b] - mean);
        }
    }
    g
}

/// REINFORCE (Williams): over K episodes from the start, cut at H steps,
/// g_hat = (1/K) sum_ep sum_t gamma^t (G_t - b(s_t)) grad_theta log pi(a_t|s_t),
/// where grad log pi(a|s) = e_{s,a} - pi(.|s) and b = V when the baseline is on, else 0.
pub fn reinforce(exact: Exact<'_>, opts: SampleOptions, rng: &mut impl RngCore) -> Vec<f64> {
    let Exact {
        world,
        policy,
        eval,
    } = exact;
    let gamma = world.gamma();
    let mut g = vec![0.0; world.n_states() * N_ACTIONS];
    let mut states = Vec::with_capacity(opts.horizon.min(1024));
    let mut actions = Vec::with_capacity(opts.horizon.min(1024));
    let mut rewards = Vec::with_capacity(opts.horizon.min(1024));
    for _ in 0..opts.episodes {
        states.clear();
        actions.clear();
        rewards.clear();
        let mut s = world.start_index();
        for _ in 0..opts.horizon {
            let a = sample_action(&policy.row(s), rng);
            states.push(s);
            actions.push(a);
            rewards.push(world.reward(s, a));
            s = world.next(s, a);
            if !world.is_live(s) {
                break;
            }
        }
        // Walk backwards: G_t = r_{t+1} + gamma G_{t+1}; gamma^t from the front.
        let mut ret = 0.0;
        let mut discount = libm::pow(gamma, states.len() as f64);
        for t in (0..states.len()).rev() {
            ret = rewards[t] + gamma * ret;
            discount /= gamma;
            let s = states[t];
            let b = if opts.baseline { eval.v[s] } else { 0.0 };
            let scale = discount * (ret - b);
            let pi_s = policy.row(s);
            for (k, &p) in pi_s.iter().enumerate() {
                let score = f64::from(u8::from(k == actions[t])) - p;
                g[s * N_ACTIONS + k] += scale * score;
            }
        }
    }
    let inv_k = 1.0 / opts.episodes.max(1) as f64;
    for x in &mut g {
        *x *= inv_k;
    }
    g
}

/// Draw an action from pi(.|s) by inverting the cumulative distribution; an action of
/// probability 0 is never drawn.
pub fn sample_action(pi_s: &[f64; N_ACTIONS], rng: &mut impl RngCore) -> usize {
    let u = uniform01(rng);
    let mut acc = 0.0;
    let mut last = 0;
    for (a, &p) in pi_s.iter().enumerate() {
        if p > 0.0 {
            acc += p;
            last = a;
            if u < acc {
                return a;
            }
        }
    }
    last
}

/// cos(x, y), or `None` when either vector is zero (the alignment is then undefined).
/// Sums of squares that underflow or overflow are redone on vectors scaled by their largest
/// entry, so tiny gradients still get a cosine.
pub fn cosine(x: &[f64], y: &[f64]) -> Option<f64> {
    let (mut xy, mut xx, mut yy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        xy += a * b;
        xx += a * a;
        yy += b * b;
    }
    if !(well_scaled(xx) && well_scaled(yy)) {
        let (mx, my) = (max_abs(x), max_abs(y));
        if !(mx > 0.0 && my > 0.0 && mx.is_finite() && my.is_finite()) {
            return None;
        }
        (xy, xx, yy) = (0.0, 0.0, 0.0);
        for (a, b) in x.iter().zip(y) {
            let (a, b) = (a / mx, b / my);
            xy += a * b;
            xx += a * a;
            yy += b * b;
        }
    }
    let c = xy / (xx.sqrt() * yy.sqrt());
    c.is_finite().then(|| c.clamp(-1.0, 1.0))
}

/// The Euclidean norm, rescaled when the plain sum of squares would under- or overflow.
pub fn norm(x: &[f64]) -> f64 {
    let ss: f64 = x.iter().map(|v| v * v).sum();
    if well_scaled(ss) {
        return ss.sqrt();
    }
    let m = max_abs(x);
    if m == 0.0 {
        return 0.0;
    }
    if !m.is_finite() {
        return f64::INFINITY;
    }
    m * x.iter().map(|v| (v / m) * (v / m)).sum::<f64>().sqrt()
}

/// A sum of squares far enough from underflow and overflow to be used as it is.
fn well_scaled(ss: f64) -> bool {
    ss.is_finite() && ss > 1e-250
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cosine_and_norm_survive_extreme_scales() {
        for scale in [1e-300, 1e-160, 1.0, 1e150, 1e300] {
            let x = [3.0 * scale, 4.0 * scale];
            let y = [4.0 * scale, 3.0 * scale];
            let c = cosine(&x, &y).unwrap();
            assert!((c - 24.0 / 25.0).abs() < 1e-15, "scale {scale}: {c}");
            let n = norm(&x);
            assert!(
                (n / (5.0 * scale) - 1.0).abs() < 1e-15,
                "scale {scale}: {n}"
            );
        }
        assert_eq!(cosine(&[0.0, 0.0], &[1.0, 2.0]), None);
        assert_eq!(norm(&[0.0; 3]), 0.0);
    }
}
