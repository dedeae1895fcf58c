//! Linear critics f_w(s, a) = w . x(s, a), fit by weighted least squares (Theorem 2):
//! w = argmin sum_s d(s) sum_a pi(a|s) (Q(s, a) - w . x(s, a))^2, the minimum-norm solution.
//!
//! The fit is written once over any basis x: the score psi (compatible), a policy feature
//! set used as it is, or the axis-lumped features. When every component of x belongs to one
//! state (tabular, axes) the normal equations are block diagonal and split into one small
//! system per state; otherwise one K x K system is solved.

use crate::error::Result;
use crate::exact::Evaluation;
use crate::features::{FeatureSet, Features};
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
        crate::error::by_name(
            &CriticBasis::ALL,
            CriticBasis::name,
            name,
            "critic features",
        )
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

/// Most components one state's regressors touch (coords: 4 actions x 3).
const MAX_SUPPORT: usize = 12;

/// One state's regressors, dense over the few components they touch: `x[a][i]` is the
/// component `support[i]` of x(s, a).
struct Local {
    support: [usize; MAX_SUPPORT],
    m: usize,
    x: [[f64; MAX_SUPPORT]; N_ACTIONS],
}

impl Local {
    fn slot(&mut self, index: usize) -> usize {
        match self.support[..self.m].iter().position(|&i| i == index) {
            Some(p) => p,
            None => {
                self.support[self.m] = index;
                self.m += 1;
                self.m - 1
            }
        }
    }

    /// f(s, a) = w . x(s, a) for the four actions, with `w` in global coordinates.
    fn values(&self, w: &[f64]) -> [f64; N_ACTIONS] {
        std::array::from_fn(|a| (0..self.m).map(|i| self.x[a][i] * w[self.support[i]]).sum())
    }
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

    /// x(s, a) for the four actions of state s, dense over their support.
    fn local(&self, s: usize, pi_s: &[f64; N_ACTIONS]) -> Local {
        let mut l = Local {
            support: [0; MAX_SUPPORT],
            m: 0,
            x: [[0.0; MAX_SUPPORT]; N_ACTIONS],
        };
        match self {
            // The tabular fast path: state s owns components 4s..4s+4, and x(s, a) is e_a
            // (phi) or e_a - pi(.|s) (the score).
            Basis::Score(f) | Basis::Phi(f) if f.set() == FeatureSet::Tabular => {
                l.m = N_ACTIONS;
                for a in 0..N_ACTIONS {
                    l.support[a] = s * N_ACTIONS + a;
                    l.x[a][a] = 1.0;
                    if let Basis::Score(_) = self {
                        for (x, p) in l.x[a][..N_ACTIONS].iter_mut().zip(pi_s) {
                            *x -= p;
                        }
                    }
                }
            }
            Basis::Score(f) | Basis::Phi(f) => {
                for a in 0..N_ACTIONS {
                    let (idx, val) = f.phi(s, a);
                    for (&i, &v) in idx.iter().zip(val) {
                        let p = l.slot(i as usize);
                        l.x[a][p] += v;
                    }
                }
                if let Basis::Score(_) = self {
                    // psi(s, a) = phi(s, a) - sum_b pi(b|s) phi(s, b).
                    let m = l.m;
                    let mut mean = [0.0; MAX_SUPPORT];
                    for (i, x) in mean[..m].iter_mut().enumerate() {
                        *x = (0..N_ACTIONS).map(|b| pi_s[b] * l.x[b][i]).sum();
                    }
                    for row in &mut l.x {
                        for (x, mu) in row[..m].iter_mut().zip(&mean[..m]) {
                            *x -= mu;
                        }
                    }
                }
            }
            Basis::Axes => {
                // Up = 0 and Down = 2 are vertical; Right = 1 and Left = 3 horizontal.
                l.support[..2].copy_from_slice(&[2 * s, 2 * s + 1]);
                l.m = 2;
                for a in 0..N_ACTIONS {
                    l.x[a][a % 2] = 1.0;
                }
            }
        }
        l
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
    let mut w = vec![0.0; dim];
    // Each state's regressors are rebuilt where they are needed (cheaper than keeping them).
    let local = |s: usize| basis.local(s, &policy.row(s));
    match basis.block() {
        Some(m) => {
            // Block diagonal: each state's m x m system on its own components.
            for &s in world.live_states() {
                let l = local(s);
                match m {
                    2 => scatter(&l, &block_fit::<2>(&l, s, weight, eval), &mut w),
                    _ => scatter(&l, &block_fit::<4>(&l, s, weight, eval), &mut w),
                }
                raw[s * N_ACTIONS..(s + 1) * N_ACTIONS].copy_from_slice(&l.values(&w));
            }
        }
        None => {
            let mut gram = vec![0.0; dim * dim];
            let mut rhs = vec![0.0; dim];
            for &s in world.live_states() {
                let l = local(s);
                for a in 0..N_ACTIONS {
                    let c = weight(s, a);
                    if c == 0.0 {
                        continue;
                    }
                    let q = eval.q[s * N_ACTIONS + a];
                    let x = &l.x[a][..l.m];
                    for (i, &xi) in x.iter().enumerate() {
                        let gi = l.support[i];
                        rhs[gi] += c * xi * q;
                        let cx = c * xi;
                        let row = &mut gram[gi * dim..(gi + 1) * dim];
                        for (j, &xj) in x.iter().enumerate() {
                            row[l.support[j]] += cx * xj;
                        }
                    }
                }
            }
            w = min_norm_psd_solve_dyn(gram, &rhs);
            for &s in world.live_states() {
                raw[s * N_ACTIONS..(s + 1) * N_ACTIONS].copy_from_slice(&local(s).values(&w));
            }
        }
    }
    let mut f = raw;
    centre(world, policy, &mut f);
    let error = relative_error(world, policy, eval, &f);
    CriticFit { w, f, error }
}

/// Put one state's weights at their global components.
fn scatter<const M: usize>(l: &Local, ws: &[f64; M], w: &mut [f64]) {
    for (i, x) in ws.iter().enumerate() {
        w[l.support[i]] = *x;
    }
}

/// One state's normal equations G w = b, G = sum_a c(s, a) x x^T, b = sum_a c(s, a) x Q(s, a),
/// over the state's M components (in the order of its support).
fn block_fit<const M: usize>(
    l: &Local,
    s: usize,
    weight: impl Fn(usize, usize) -> f64,
    eval: &Evaluation,
) -> [f64; M] {
    debug_assert_eq!(l.m, M, "a state-local basis touches exactly its own block");
    let mut g = [[0.0; M]; M];
    let mut b = [0.0; M];
    for (a, x) in l.x.iter().enumerate() {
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

/// f(s, a) <- f(s, a) - sum_b pi(b|s) f(s, b) in every live state.
fn centre(world: &World, policy: &Policy, f: &mut [f64]) {
    for &s in world.live_states() {
        let pi = policy.row(s);
        let row = &mut f[s * N_ACTIONS..(s + 1) * N_ACTIONS];
        let mean: f64 = row.iter().zip(&pi).map(|(x, p)| p * x).sum();
        for x in row.iter_mut() {
            *x -= mean;
        }
    }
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
