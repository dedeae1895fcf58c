//! Linear critics f_w(s, a) = w . phi(s, a), fit by the on-policy weighted least squares of
//! Theorem 2: w = argmin sum_s d(s) sum_a pi(a|s) (Q(s, a) - w . phi(s, a))^2.
//!
//! The feature maps here are *state-local*: phi(s, a) is nonzero only in a block of K weights
//! owned by state s. The fit then separates into one K x K normal system per state, each
//! solved for its minimum-norm solution (the systems are rank-deficient).

use crate::exact::Evaluation;
use crate::linalg::min_norm_psd_solve;
use crate::policy::Policy;
use crate::world::{World, N_ACTIONS};

/// A state-local feature map with K weights per state.
pub trait StateFeatures<const K: usize> {
    /// phi(s, a) restricted to state s's block, given pi(.|s).
    fn features(&self, pi_s: &[f64; N_ACTIONS], a: usize) -> [f64; K];
}

/// The compatible features of Theorem 2: psi(s, a) = grad_theta log pi(a|s), which for the
/// tabular softmax is e_a - pi(.|s) in state s's block.
#[derive(Debug, Clone, Copy, Default)]
pub struct CompatibleFeatures;

impl StateFeatures<N_ACTIONS> for CompatibleFeatures {
    fn features(&self, pi_s: &[f64; N_ACTIONS], a: usize) -> [f64; N_ACTIONS] {
        let mut psi = [0.0; N_ACTIONS];
        for (b, x) in psi.iter_mut().enumerate() {
            *x = f64::from(u8::from(a == b)) - pi_s[b];
        }
        psi
    }
}

/// Features that lump the two axes: one indicator shared by {up, down}, one by {right, left}.
/// They cannot tell up from down, so the critic they fit is not compatible and biases the step.
#[derive(Debug, Clone, Copy, Default)]
pub struct AxisFeatures;

impl StateFeatures<2> for AxisFeatures {
    fn features(&self, _pi_s: &[f64; N_ACTIONS], a: usize) -> [f64; 2] {
        // Up = 0 and Down = 2 are vertical; Right = 1 and Left = 3 horizontal.
        if a % 2 == 0 {
            [1.0, 0.0]
        } else {
            [0.0, 1.0]
        }
    }
}

/// A fitted critic: its weights (`w[s * K + k]`) and its values f_w(s, a) (`f[s * 4 + a]`).
#[derive(Debug, Clone, PartialEq)]
pub struct CriticFit {
    /// Minimum-norm least-squares weights, K per cell (zeros for non-live cells).
    pub w: Vec<f64>,
    /// f_w(s, a) = w . phi(s, a).
    pub f: Vec<f64>,
}

/// Fit f_w to Q by least squares weighted by d(s) pi(a|s).
///
/// Per state: G = d(s) sum_a pi(a|s) phi phi^T, b = d(s) sum_a pi(a|s) phi Q(s, a), w = G^+ b.
/// A state with d(s) = 0 carries no weight, and its minimum-norm weights are 0.
pub fn fit_critic<const K: usize, F: StateFeatures<K>>(
    features: &F,
    world: &World,
    policy: &Policy,
    eval: &Evaluation,
) -> CriticFit {
    let n = world.n_states();
    let mut w = vec![0.0; n * K];
    let mut f = vec![0.0; n * N_ACTIONS];
    for s in (0..n).filter(|&s| world.is_live(s)) {
        let pi_s = policy.row(s);
        let phis: [[f64; K]; N_ACTIONS] = std::array::from_fn(|a| features.features(&pi_s, a));
        let mut g = [[0.0; K]; K];
        let mut b = [0.0; K];
        for (a, phi) in phis.iter().enumerate() {
            let weight = eval.d[s] * pi_s[a];
            let q = eval.q[s * N_ACTIONS + a];
            for i in 0..K {
                b[i] += weight * phi[i] * q;
                for j in 0..K {
                    g[i][j] += weight * phi[i] * phi[j];
                }
            }
        }
        let ws = min_norm_psd_solve(&g, &b);
        w[s * K..(s + 1) * K].copy_from_slice(&ws);
        for (a, phi) in phis.iter().enumerate() {
            f[s * N_ACTIONS + a] = phi.iter().zip(&ws).map(|(p, x)| p * x).sum();
        }
    }
    CriticFit { w, f }
}
