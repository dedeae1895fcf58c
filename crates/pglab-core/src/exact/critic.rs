//! Linear critics f_w(s, a) = w . x(s, a), fit by weighted least squares (Theorem 2):
//! w = argmin sum_s d(s) sum_a pi(a|s) (Q(s, a) - w . x(s, a))^2, the minimum-norm solution.
//!
//! The fit is written once over any basis x: the score psi (compatible), a policy feature
//! set used as it is, or the axis-lumped features. When every component of x belongs to one
//! state (tabular, axes) the normal equations are block diagonal and split into one small
//! system per state; otherwise one K x K system is solved.

use crate::error::Result;
use crate::exact::Evaluation;
use crate::linalg::{completed_psd_solve, min_norm_psd_solve, min_norm_psd_solve_dyn};
use crate::policy::features::{FeatureSet, Features};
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
    pub const fn name(self) -> &'static str {
        match self {
            CriticBasis::Axes => "axes",
            CriticBasis::Set(f) => f.name(),
        }
    }

    /// Its label in the page's menu.
    pub const fn label(self) -> &'static str {
        match self {
            CriticBasis::Axes => "Axes (up = down, left = right)",
            CriticBasis::Set(FeatureSet::Tabular) => "Tabular, not centred",
            CriticBasis::Set(FeatureSet::RowCol) => "Rows and columns, not centred",
            CriticBasis::Set(FeatureSet::Coords) => "Coordinates, not centred",
            CriticBasis::Set(FeatureSet::Aliased) => "Aliased, not centred",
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

impl Basis<'_> {
    /// The components x(s, a) is built from, for showing which moves of a state share one:
    /// the nonzeros of phi(s, a) for [`Basis::Phi`] and [`Basis::Score`] (the score then
    /// centres them under pi, so f_w(s, a) = w . psi(s, a) reads the same weights), and the
    /// axis indicator for [`Basis::Axes`] (up and down share one, right and left another).
    /// Empty off the live cells.
    pub fn components(&self, world: &World, s: usize, a: usize) -> Vec<usize> {
        if !world.is_live(s) || a >= N_ACTIONS {
            return Vec::new();
        }
        match self {
            Basis::Score(f) | Basis::Phi(f) => f.phi(s, a).0.iter().map(|&i| i as usize).collect(),
            // As in `local`: up = 0 and down = 2 on 2s, right = 1 and left = 3 on 2s + 1.
            Basis::Axes => vec![2 * s + a % 2],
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
    let tabular_score = matches!(basis, Basis::Score(f) if f.set() == FeatureSet::Tabular);
    let w = if tabular_score && weighting == Weighting::OnPolicy {
        tabular_compatible_weights(basis, world, policy, eval)
    } else {
        fit_weights(basis, weighting, world, policy, eval)
    };
    let f = centred_values(basis, &w, world, policy);
    let error = relative_error(world, policy, eval, &f);
    CriticFit { w, f, error }
}

/// A fit with weights and targets that come from samples (an actor-critic): per pair the
/// weight c(s, a) >= 0 and the target y(s, a). The error is left `None`: it needs the exact
/// A, which a sample-based critic does not see ([`relative_error`] can fill it in).
pub(crate) fn fit_from_samples(
    basis: Basis<'_>,
    world: &World,
    policy: &Policy,
    weight: impl Fn(usize, usize) -> f64,
    target: impl Fn(usize, usize) -> f64,
) -> CriticFit {
    let w = fit_weights_by(basis, world, policy, weight, target);
    let f = centred_values(basis, &w, world, policy);
    CriticFit { w, f, error: None }
}

/// The minimum-norm weights w of the fit, by the normal equations over `basis`.
fn fit_weights(
    basis: Basis<'_>,
    weighting: Weighting,
    world: &World,
    policy: &Policy,
    eval: &Evaluation,
) -> Vec<f64> {
    let weight = |s: usize, a: usize| match weighting {
        Weighting::OnPolicy => eval.d[s] * policy.prob(s, a),
        Weighting::Uniform => eval.d[s] / N_ACTIONS as f64,
    };
    let target = |s: usize, a: usize| eval.q[s * N_ACTIONS + a];
    fit_weights_by(basis, world, policy, weight, target)
}

/// The minimum-norm w of sum_(s, a) weight(s, a) (target(s, a) - w . x(s, a))^2.
fn fit_weights_by(
    basis: Basis<'_>,
    world: &World,
    policy: &Policy,
    weight: impl Fn(usize, usize) -> f64,
    target: impl Fn(usize, usize) -> f64,
) -> Vec<f64> {
    let dim = basis.dim(world);
    // Each state's regressors are rebuilt where they are needed (cheaper than keeping them).
    let local = |s: usize| basis.local(s, &policy.row(s));
    match basis.block() {
        Some(m) => {
            // Block diagonal: each state's m x m system on its own components.
            let mut w = vec![0.0; dim];
            for &s in world.live_states() {
                let l = local(s);
                match m {
                    2 => scatter(&l, &block_fit::<2>(&l, s, &weight, &target), &mut w),
                    _ => scatter(&l, &block_fit::<4>(&l, s, &weight, &target), &mut w),
                }
            }
            w
        }
        None => {
            // G = sum_s G_s, b = sum_s b_s: each state's block is summed densely over its few
            // components, then added into the lower triangle of G (all the solve reads).
            let mut gram = vec![0.0; dim * dim];
            let mut rhs = vec![0.0; dim];
            for &s in world.live_states() {
                let l = local(s);
                let m = l.m;
                let mut gs = [[0.0; MAX_SUPPORT]; MAX_SUPPORT];
                let mut bs = [0.0; MAX_SUPPORT];
                for (a, x) in l.x.iter().enumerate() {
                    let c = weight(s, a);
                    if c == 0.0 {
                        continue;
                    }
                    let q = target(s, a);
                    for i in 0..m {
                        let cx = c * x[i];
                        bs[i] += cx * q;
                        for (g, &xj) in gs[i][..=i].iter_mut().zip(&x[..=i]) {
                            *g += cx * xj;
                        }
                    }
                }
                for i in 0..m {
                    let gi = l.support[i];
                    rhs[gi] += bs[i];
                    for (j, &g) in gs[i][..=i].iter().enumerate() {
                        let gj = l.support[j];
                        let (r, c) = if gi >= gj { (gi, gj) } else { (gj, gi) };
                        gram[r * dim + c] += g;
                    }
                }
            }
            let projector = match basis {
                Basis::Score(f) => f.score_null_projector(),
                _ => None,
            };
            projector
                .and_then(|p| completed_psd_solve(&gram, &rhs, p))
                .unwrap_or_else(|| min_norm_psd_solve_dyn(gram, &rhs))
        }
    }
}

/// The compatible fit of a tabular policy in closed form, state by state.
///
/// With x(s, a) = e_a - pi(.|s) and weights d pi, the normal equations of state s are
/// d (diag pi - pi pi^T) w_s = d pi o A_s; when d(s) > 0 and every pi(a|s) > 0 their solutions
/// are A_s + c 1 (A_s = Q_s - pi . Q_s), and the minimum-norm one is w_s = A_s - mean_a A(s, a): the fit is A itself,
/// the special case in which Theorem 2 is an identity. Any other state takes the general
/// 4 x 4 solve.
fn tabular_compatible_weights(
    basis: Basis<'_>,
    world: &World,
    policy: &Policy,
    eval: &Evaluation,
) -> Vec<f64> {
    let n = world.n_states();
    let mut w = vec![0.0; n * N_ACTIONS];
    for &s in world.live_states() {
        let pi = policy.row(s);
        let ws = &mut w[s * N_ACTIONS..(s + 1) * N_ACTIONS];
        if eval.d[s] > 0.0 && pi.iter().all(|&p| p > 0.0) {
            // A_s from the target Q_s (the fit reads Q, as every other fit does).
            let q = &eval.q[s * N_ACTIONS..(s + 1) * N_ACTIONS];
            let v: f64 = pi.iter().zip(q).map(|(p, q)| p * q).sum();
            let mean = q.iter().map(|q| q - v).sum::<f64>() / N_ACTIONS as f64;
            for (x, q) in ws.iter_mut().zip(q) {
                *x = (q - v) - mean;
            }
        } else {
            let weight = |s: usize, a: usize| eval.d[s] * policy.prob(s, a);
            let target = |s: usize, a: usize| eval.q[s * N_ACTIONS + a];
            let l = basis.local(s, &pi);
            ws.copy_from_slice(&block_fit::<4>(&l, s, &weight, &target));
        }
    }
    w
}

/// The critic's centred values from its weights.
///
/// f_w(s, a) = w . x(s, a) centred under pi: for the score and for phi alike that is
/// w . phi(s, a) - sum_b pi(b|s) w . phi(s, b), read straight from the sparse features.
fn centred_values(basis: Basis<'_>, w: &[f64], world: &World, policy: &Policy) -> Vec<f64> {
    let mut f = vec![0.0; world.n_states() * N_ACTIONS];
    for &s in world.live_states() {
        let row = &mut f[s * N_ACTIONS..(s + 1) * N_ACTIONS];
        for (a, x) in row.iter_mut().enumerate() {
            *x = match basis {
                Basis::Score(phi) | Basis::Phi(phi) => phi.dot(w, s, a),
                // Up = 0 and Down = 2 share 2s; Right = 1 and Left = 3 share 2s + 1.
                Basis::Axes => w[2 * s + a % 2],
            };
        }
    }
    centre(world, policy, &mut f);
    f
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
    weight: &impl Fn(usize, usize) -> f64,
    target: &impl Fn(usize, usize) -> f64,
) -> [f64; M] {
    debug_assert_eq!(l.m, M, "a state-local basis touches exactly its own block");
    let mut g = [[0.0; M]; M];
    let mut b = [0.0; M];
    for (a, x) in l.x.iter().enumerate() {
        let c = weight(s, a);
        let q = target(s, a);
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

/// The critic's error: |f_w - A| / max(|A|, |f_w|), norms in the on-policy weighting
/// |x|^2 = sum_s d(s) sum_a pi(a|s) x(s, a)^2; `None` when both norms are 0.
///
/// Relative to the larger of the two, so it is bounded: 0 is exact, 1 (100%) is as far as
/// guessing f = 0 (or as A = 0 from a critic that is not 0), and it never passes 2 (f = -A),
/// by the triangle inequality |f - A| <= |f| + |A|. For every compatible critic fitted to the
/// exact Q in this weighting f_w is the orthogonal projection of A (psi is centred, so V drops
/// out: Theorem 2's fit), |f_w| <= |A|, and this is the usual relative error |f_w - A| / |A|.
/// It differs where f_w is not that projection: the unweighted fit, and the critics fitted to
/// sampled returns, whose f_w on a move almost never taken is of the order of V / pi(a|s) while
/// A there tends to 0 as the policy settles (|f_w - A| / |A| then grows without bound).
pub(crate) fn relative_error(
    world: &World,
    policy: &Policy,
    eval: &Evaluation,
    f: &[f64],
) -> Option<f64> {
    let (mut num, mut aa, mut ff) = (0.0, 0.0, 0.0);
    for &s in world.live_states() {
        for a in 0..N_ACTIONS {
            let k = s * N_ACTIONS + a;
            let c = eval.d[s] * policy.prob(s, a);
            num += c * (f[k] - eval.adv[k]) * (f[k] - eval.adv[k]);
            aa += c * eval.adv[k] * eval.adv[k];
            ff += c * f[k] * f[k];
        }
    }
    let den = aa.max(ff);
    // The ratio of the square roots, clamped to the triangle inequality's 2 against rounding.
    let e = (num.sqrt() / den.sqrt()).min(2.0);
    (den > 0.0 && e.is_finite()).then_some(e)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::evaluate;
    use crate::rng::normal_theta;

    /// The closed form of the tabular compatible fit against the general 4 x 4 solve of the
    /// same normal equations, also with Q perturbed (so it reads Q, not a copy of A).
    #[test]
    fn tabular_closed_form_is_the_general_fit() {
        for (world, seed) in [
            (World::classic(), 3),
            (World::corridor(), 4),
            (World::classic(), 5),
        ] {
            let f = Features::new(FeatureSet::Tabular, &world);
            let theta: Vec<f64> = normal_theta(f.dim(), seed)
                .iter()
                .map(|x| 1.5 * x)
                .collect();
            let policy = Policy::new(&world, &f, &theta).unwrap();
            let mut eval = evaluate(&world, &policy).unwrap();
            for bump in [0.0, 0.7] {
                eval.q[world.start_index() * N_ACTIONS + 1] += bump;
                let basis = Basis::Score(&f);
                let fast = tabular_compatible_weights(basis, &world, &policy, &eval);
                let general = fit_weights(basis, Weighting::OnPolicy, &world, &policy, &eval);
                let scale = general.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                for (a, b) in fast.iter().zip(&general) {
                    assert!((a - b).abs() <= 1e-9 * scale, "{a} vs {b}");
                }
            }
        }
    }

    /// The completed solve (the cached null space of the score) against the pivoted
    /// minimum-norm solve of the same normal equations, for every non-block set, both
    /// weightings, at random theta; and the completed path is the one taken.
    #[test]
    fn completed_fit_is_the_pivoted_fit() {
        for set in [FeatureSet::RowCol, FeatureSet::Coords, FeatureSet::Aliased] {
            for (world, seed) in [(World::classic(), 8), (World::corridor(), 9)] {
                let f = Features::new(set, &world);
                let theta: Vec<f64> = normal_theta(f.dim(), seed)
                    .iter()
                    .map(|x| 0.8 * x)
                    .collect();
                let policy = Policy::new(&world, &f, &theta).unwrap();
                let eval = evaluate(&world, &policy).unwrap();
                let p = f.score_null_projector().expect("kept for K <= 256");
                for weighting in [Weighting::OnPolicy, Weighting::Uniform] {
                    let fit = fit_weights(Basis::Score(&f), weighting, &world, &policy, &eval);
                    // The same normal equations, solved by the pivoted path.
                    let (g, b) = normal_equations(&f, weighting, &world, &policy, &eval);
                    assert!(
                        completed_psd_solve(&g, &b, p).is_some(),
                        "{set:?}: completed"
                    );
                    let slow = min_norm_psd_solve_dyn(g, &b);
                    let scale = slow.iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
                    for (a, c) in fit.iter().zip(&slow) {
                        assert!(
                            (a - c).abs() <= 1e-9 * scale,
                            "{set:?} {weighting:?}: {a} vs {c}"
                        );
                    }
                }
            }
        }
    }

    /// G and b written out directly from psi (independent of the per-state blocks).
    fn normal_equations(
        f: &Features,
        weighting: Weighting,
        world: &World,
        policy: &Policy,
        eval: &Evaluation,
    ) -> (Vec<f64>, Vec<f64>) {
        let k = f.dim();
        let (mut g, mut b) = (vec![0.0; k * k], vec![0.0; k]);
        for &s in world.live_states() {
            let pi = policy.row(s);
            for a in 0..N_ACTIONS {
                let mut psi = vec![0.0; k];
                f.add_score(&mut psi, &pi, s, a, 1.0);
                let c = match weighting {
                    Weighting::OnPolicy => eval.d[s] * pi[a],
                    Weighting::Uniform => eval.d[s] / 4.0,
                };
                for i in 0..k {
                    b[i] += c * psi[i] * eval.q[s * N_ACTIONS + a];
                    for j in 0..k {
                        g[i * k + j] += c * psi[i] * psi[j];
                    }
                }
            }
        }
        (g, b)
    }
}
