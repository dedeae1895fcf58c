//! The linear Gibbs (softmax) policy: pi(a|s) = exp(theta . phi(s, a)) / sum_b exp(theta . phi(s, b)).
//!
//! theta lives in R^K, K set by the features ([`crate::policy::features`]); with `tabular` features
//! it is the table `theta[s * 4 + a]`, one entry per cell and action.

pub mod features;

use rand_core::RngCore;

use crate::error::Result;
use crate::policy::features::Features;
use crate::rng::uniform01;
use crate::world::{World, N_ACTIONS};

/// Softmax of one row, computed stably by subtracting the row max first.
///
/// `exp` comes from `libm`, so the same theta gives the same bits natively and in wasm.
pub fn softmax_row(theta_s: &[f64; N_ACTIONS]) -> [f64; N_ACTIONS] {
    let max = theta_s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut p = [0.0; N_ACTIONS];
    let mut z = 0.0;
    for (pa, &t) in p.iter_mut().zip(theta_s) {
        *pa = libm::exp(t - max);
        z += *pa;
    }
    for pa in &mut p {
        *pa /= z;
    }
    p
}

/// The action probabilities of every cell, `pi[s * 4 + a]` (uniform rows for non-live cells,
/// which are never used).
#[derive(Debug, Clone, PartialEq)]
pub struct Policy {
    probs: Vec<f64>,
}

impl Policy {
    /// pi(a|s) = softmax_a(theta . phi(s, a)) in every live state. theta must have K finite entries.
    pub fn new(world: &World, features: &Features, theta: &[f64]) -> Result<Self> {
        features.check_theta(theta)?;
        let mut probs = vec![0.25; world.n_states() * N_ACTIONS];
        let tabular = features.set() == crate::policy::features::FeatureSet::Tabular;
        for &s in world.live_states() {
            let logits: [f64; N_ACTIONS] = if tabular {
                // The tabular fast path: the logits are theta's own row.
                std::array::from_fn(|a| theta[s * N_ACTIONS + a])
            } else {
                std::array::from_fn(|a| features.dot(theta, s, a))
            };
            probs[s * N_ACTIONS..(s + 1) * N_ACTIONS].copy_from_slice(&softmax_row(&logits));
        }
        Ok(Policy { probs })
    }

    /// A policy given row by row (`row(s)` for every live state; rows must sum to 1): e.g.
    /// the epsilon-greedy policy of a value-based learner.
    pub fn from_rows(world: &World, row: impl Fn(usize) -> [f64; N_ACTIONS]) -> Self {
        let mut probs = vec![0.25; world.n_states() * N_ACTIONS];
        for &s in world.live_states() {
            probs[s * N_ACTIONS..(s + 1) * N_ACTIONS].copy_from_slice(&row(s));
        }
        Policy { probs }
    }

    /// pi(.|s) as an array.
    pub fn row(&self, s: usize) -> [f64; N_ACTIONS] {
        let mut r = [0.0; N_ACTIONS];
        r.copy_from_slice(&self.probs[s * N_ACTIONS..(s + 1) * N_ACTIONS]);
        r
    }

    /// pi(a|s).
    pub fn prob(&self, s: usize, a: usize) -> f64 {
        self.probs[s * N_ACTIONS + a]
    }

    /// All probabilities, flat.
    pub fn probs(&self) -> &[f64] {
        &self.probs
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn softmax_is_stable_at_extremes() {
        let p = softmax_row(&[1e6, -1e6, 0.0, 1e6]);
        assert_eq!(p, [0.5, 0.0, 0.0, 0.5]);
        let p = softmax_row(&[0.0; 4]);
        assert_eq!(p, [0.25; 4]);
    }

    #[test]
    fn softmax_matches_closed_form() {
        let t = [0.3, -1.2, 2.0, 0.0];
        let z: f64 = t.iter().map(|x: &f64| x.exp()).sum();
        for (p, x) in softmax_row(&t).iter().zip(t) {
            assert!((p - x.exp() / z).abs() < 1e-15);
        }
    }
}
