//! Linear critics f_w(s, a) = w . x(s, a), fit by weighted least squares (Theorem 2):
//! w = argmin sum_s d(s) sum_a pi(a|s) (Q(s, a) - w . x(s, a))^2, the minimum-norm solution.
//!
//! The fit is written once over any basis x: the score psi (compatible), a policy feature
//! set used as it is, or the axis-lumped features. When every component of x belongs to one
//! state (tabular, axes) the normal equations are block diagonal and split into one small
//! system per state; otherwise one K x K system is solved.

use crate::error::{Error, Result};
use crate::exact::Evaluation;
use crate::features::{FeatureSet, Features};
use crate::json;
use crate::linalg::{min_norm_psd_solve, min_norm_psd_solve_dyn};
use crate::policy::Policy;
use crate::world::{World, N_ACTIONS};

/// The features an incompatible critic is fit on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CriticBasis {
    /// Per state one indicator shared by {up, down} and one by {right, left}: it cannot tell
    /// up from down.
    Axes,
    /// A policy feature set used as it is (uncentred phi, not the score).
    Set(FeatureSet),
}

impl CriticBasis {
    /// Every basis, in menu order.
    pub const ALL: [CriticBasis; 5] = [
        CriticBasis::Axes,
        CriticBasis::Set(FeatureSet::Tabular),
        CriticBasis::Set(FeatureSet::RowCol),
        CriticBasis::Set(FeatureSet::Coords),
        CriticBasis::Set(FeatureSet::Aliased),
    ];

    /// The short name (`axes` or a feature set's name).
    pub fn name(self) -> &'static str {
        match self {
            CriticBasis::Axes => "axes",
            CriticBasis::Set(f) => f.name(),
        }
    }

    /// Parse a short name.
    pub fn from_name(name: &str) -> Result<Self> {
        CriticBasis::ALL
            .into_iter()
            .find(|c| c.name() == name)
            .ok_or_else(|| Error::InvalidSetting {
                name: "critic features",
                expected: "one of axes, tabular, rowcol, coords, aliased",
                got: format!("'{}'", json::clip(name)),
            })
    }
}

/// How the squared errors are weighted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Weighting {
    /// d(s) pi(a|s): the on-policy weighting of Theorem 2.
    OnPolicy,
    /// d(s) / 4: uniform over actions (not what Theorem 2 asks for).
    Uniform,
}

/// The regressors x(s, a) of one fit.
#[derive(Debug, Clone, Copy)]
pub enum Basis<'a> {
    /// The score psi(s, a) = phi(s, a) - sum_b pi(b|s) phi(s, b): compatible features.
    Score(&'a Features),
    /// phi(s, a) of some feature set, uncentred.
    Phi(&'a Features),
    /// The axis-lumped indicators, two per state.
    Axes,
}

impl Basis<'_> {
    fn dim(&self, world: &World) -> usize {
        match self {
            Basis::Score(f) | Basis::Phi(f) => f.dim(),
            Basis::Axes => 2 * world.n_states(),
        }
    }

    /// Components per state when the basis is state-local.
    fn block(&self) -> Option<usize> {
        match self {
            Basis::Score(f) | Basis::Phi(f) => f.set().block(),
            Basis::Axes => Some(2),
        }
    }

    /// The nonzeros of x(s, a), possibly with repeated indices (they add up).
    fn entries(&self, s: usize, a: usize, pi_s: &[f64; N_ACTIONS], out: &mut Vec<(usize, f64)>) {
        out.clear();
        let push_phi = |f: &Features, b: usize, scale: f64, out: &mut Vec<(usize, f64)>| {
            let (idx, val) = f.phi(s, b);
            out.extend(idx.iter().zip(val).map(|(&i, &v)| (i as usize, scale * v)));
        };
        match self {
            Basis::Score(f) => {
                push_phi(f, a, 1.0, out);
                for (b, &p) in pi_s.iter().enumerate() {
                    push_phi(f, b, -p, out);
                }
            }
            Basis::Phi(f) => push_phi(f, a, 1.0, out),
            // Up = 0 and Down = 2 are vertical; Right = 1 and Left = 3 horizontal.
            Basis::Axes => out.push((2 * s + a % 2, 1.0)),
        }
    }
}

/// A fitted critic.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticFit {
    /// Minimum-norm least-squares weights w.
    pub w: Vec<f64>,
    /// The critic's values centred per state, f_w(s, a) - sum_b pi(b|s) f_w(s, b)
    /// (`f[s * 4 + a]`; zeros off the live cells). This is what stands in for A.
    pub f: Vec<f64>,
    /// sqrt(sum d pi (f - A)^2 / sum d pi A^2): how wrong the critic is as an advantage
    /// function, `None` when A is zero everywhere it is weighted.
    pub error: Option<f64>,
}

/// Fit f_w to Q over `basis` with the given weighting.
///
/// Per pair the weight is d(s) pi(a|s) (or d(s) / 4), the target Q(s, a). A state with
/// d(s) = 0 carries no weight; minimum-norm weights are 0 in every direction no pair sees.
pub fn fit_critic(
    basis: Basis<'_>,
    weighting: Weighting,
    world: &World,
    policy: &Policy,
    eval: &Evaluation,
) -> CriticFit {
    let dim = basis.dim(world);
    let weight = |s: usize, a: usize| match weighting {
        Weighting::OnPolicy => eval.d[s] * policy.prob(s, a),
        Weighting::Uniform => eval.d[s] / N_ACTIONS as f64,
    };
    let n = world.n_states();
    let mut raw = vec![0.0; n * N_ACTIONS];
    let mut entries = Vec::with_capacity(16);
    let w = match basis.block() {
        Some(m) => {
            let mut w = vec![0.0; dim];
            for &s in world.live_states() {
                let pi_s = policy.row(s);
                // The regressors in state s's own block, dense.
                let mut xs = [[0.0; N_ACTIONS]; N_ACTIONS];
                for (a, x) in xs.iter_mut().enumerate() {
                    basis.entries(s, a, &pi_s, &mut entries);
                    for &(i, v) in &entries {
                        x[i - s * m] += v;
                    }
                }
                let ws = &mut w[s * m..(s + 1) * m];
                debug_assert!(m == 2 || m == 4, "state-local bases have 2 or 4 per state");
                match m {
                    2 => ws.copy_from_slice(&block_fit::<2>(&xs, s, weight, eval)),
                    _ => ws.copy_from_slice(&block_fit::<4>(&xs, s, weight, eval)),
                }
                for (a, x) in xs.iter().enumerate() {
                    raw[s * N_ACTIONS + a] = x[..m].iter().zip(ws.iter()).map(|(p, c)| p * c).sum();
                }
            }
            w
        }
        None => {
            let mut gram = vec![0.0; dim * dim];
            let mut rhs = vec![0.0; dim];
            for &s in world.live_states() {
                let pi_s = policy.row(s);
                for a in 0..N_ACTIONS {
                    let c = weight(s, a);
                    if c == 0.0 {
                        continue;
                    }
                    basis.entries(s, a, &pi_s, &mut entries);
                    let q = eval.q[s * N_ACTIONS + a];
                    for &(i, vi) in &entries {
                        rhs[i] += c * vi * q;
                        let cv = c * vi;
                        let row = &mut gram[i * dim..(i + 1) * dim];
                        for &(j, vj) in &entries {
                            row[j] += cv * vj;
                        }
                    }
                }
            }
            let w = min_norm_psd_solve_dyn(&gram, &rhs);
            for &s in world.live_states() {
                let pi_s = policy.row(s);
                for a in 0..N_ACTIONS {
                    basis.entries(s, a, &pi_s, &mut entries);
                    raw[s * N_ACTIONS + a] = entries.iter().map(|&(i, v)| v * w[i]).sum();
                }
            }
            w
        }
    };
    let f = centre(world, policy, &raw);
    let error = relative_error(world, policy, eval, &f);
    CriticFit { w, f, error }
}

/// One state's normal equations G w = b, G = sum_a c(s, a) x x^T, b = sum_a c(s, a) x Q(s, a).
fn block_fit<const M: usize>(
    xs: &[[f64; N_ACTIONS]; N_ACTIONS],
    s: usize,
    weight: impl Fn(usize, usize) -> f64,
    eval: &Evaluation,
) -> [f64; M] {
    let mut g = [[0.0; M]; M];
    let mut b = [0.0; M];
    for (a, x) in xs.iter().enumerate() {
        let c = weight(s, a);
        let q = eval.q[s * N_ACTIONS + a];
        for i in 0..M {
            b[i] += c * x[i] * q;
            for j in 0..M {
                g[i][j] += c * x[i] * x[j];
            }
        }
    }
    min_norm_psd_solve(&g, &b)
}

/// f(s, a) - sum_b pi(b|s) f(s, b) in every live state.
fn centre(world: &World, policy: &Policy, raw: &[f64]) -> Vec<f64> {
    let mut f = vec![0.0; raw.len()];
    for &s in world.live_states() {
        let row = &raw[s * N_ACTIONS..(s + 1) * N_ACTIONS];
        let mean: f64 = (0..N_ACTIONS).map(|a| policy.prob(s, a) * row[a]).sum();
        for a in 0..N_ACTIONS {
            f[s * N_ACTIONS + a] = row[a] - mean;
        }
    }
    f
}

/// sqrt(sum d pi (f - A)^2 / sum d pi A^2), `None` when the denominator is 0.
pub fn relative_error(world: &World, policy: &Policy, eval: &Evaluation, f: &[f64]) -> Option<f64> {
    let (mut num, mut den) = (0.0, 0.0);
    for &s in world.live_states() {
        for a in 0..N_ACTIONS {
            let k = s * N_ACTIONS + a;
            let c = eval.d[s] * policy.prob(s, a);
            num += c * (f[k] - eval.adv[k]) * (f[k] - eval.adv[k]);
            den += c * eval.adv[k] * eval.adv[k];
        }
    }
    let e = (num / den).sqrt();
    (den > 0.0 && e.is_finite()).then_some(e)
}
