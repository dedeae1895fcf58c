//! The tabular softmax (Gibbs) policy: pi(a|s) = exp(`theta[s,a]`) / sum_b exp(`theta[s,b]`).
//!
//! theta is one flat vector, `theta[s * 4 + a]`, for every cell (entries of non-live cells are
//! carried but never used), so it has the shape of the gradient and of every estimate.

use crate::error::{Error, Result};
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
    /// pi = softmax(theta) row by row. theta must have `4 * n_states` finite entries.
    pub fn from_theta(world: &World, theta: &[f64]) -> Result<Self> {
        check_theta(world, theta)?;
        let mut probs = vec![0.25; theta.len()];
        for s in (0..world.n_states()).filter(|&s| world.is_live(s)) {
            let row = row_of(theta, s);
            probs[s * N_ACTIONS..(s + 1) * N_ACTIONS].copy_from_slice(&softmax_row(&row));
        }
        Ok(Policy { probs })
    }

    /// pi(.|s) as an array.
    pub fn row(&self, s: usize) -> [f64; N_ACTIONS] {
        row_of(&self.probs, s)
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

/// Row `s` of a flat `[s * 4 + a]` vector.
pub(crate) fn row_of(v: &[f64], s: usize) -> [f64; N_ACTIONS] {
    let mut r = [0.0; N_ACTIONS];
    r.copy_from_slice(&v[s * N_ACTIONS..(s + 1) * N_ACTIONS]);
    r
}

/// theta must match the world's shape and be finite everywhere.
pub fn check_theta(world: &World, theta: &[f64]) -> Result<()> {
    let expected = world.n_states() * N_ACTIONS;
    if theta.len() != expected {
        return Err(Error::Shape {
            what: "theta",
            expected,
            got: theta.len(),
        });
    }
    if theta.iter().any(|t| !t.is_finite()) {
        return Err(Error::NonFinite("theta"));
    }
    Ok(())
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
