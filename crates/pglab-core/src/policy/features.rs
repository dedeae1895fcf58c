//! Feature maps phi(s, a) in R^K for linear Gibbs policies pi(a|s) = softmax_a(theta . phi(s, a)).
//!
//! Each map is built once per world as a sparse table: for every live (s, a) the few nonzero
//! entries of phi(s, a). Every feature set here has at most three nonzeros per pair, so
//! theta . phi, the score and the gradient are all short sparse loops.

use crate::error::{Error, Result};
use crate::world::{World, N_ACTIONS};

/// The feature sets of a policy (and, used as they are, of an incompatible critic).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FeatureSet {
    /// One-hot of (s, a): K = 4 n, `theta[s * 4 + a]`. The only set whose compatible critic
    /// spans every advantage function.
    Tabular,
    /// One-hot of a times (one-hot of row ; one-hot of col): K = 4 (rows + cols),
    /// action-major, rows then cols.
    RowCol,
    /// One-hot of a times (1, row / (rows - 1), col / (cols - 1)): K = 12, action-major.
    Coords,
    /// One-hot of a: K = 4. Every state looks the same.
    Aliased,
}

impl FeatureSet {
    /// Every set, in menu order.
    pub const ALL: [FeatureSet; 4] = [
        FeatureSet::Tabular,
        FeatureSet::RowCol,
        FeatureSet::Coords,
        FeatureSet::Aliased,
    ];

    /// The short name (command line, links, page).
    pub const fn name(self) -> &'static str {
        match self {
            FeatureSet::Tabular => "tabular",
            FeatureSet::RowCol => "rowcol",
            FeatureSet::Coords => "coords",
            FeatureSet::Aliased => "aliased",
        }
    }

    /// Its label in the page's menu.
    pub const fn label(self) -> &'static str {
        match self {
            FeatureSet::Tabular => "Tabular",
            FeatureSet::RowCol => "Rows and columns",
            FeatureSet::Coords => "Coordinates",
            FeatureSet::Aliased => "Aliased: every state looks the same",
        }
    }

    /// Parse a short name.
    pub fn from_name(name: &str) -> Result<Self> {
        crate::error::by_name(&FeatureSet::ALL, FeatureSet::name, name, "features")
    }

    /// K on a world of this size.
    pub fn dim(self, rows: usize, cols: usize) -> usize {
        match self {
            FeatureSet::Tabular => rows * cols * N_ACTIONS,
            FeatureSet::RowCol => N_ACTIONS * (rows + cols),
            FeatureSet::Coords => N_ACTIONS * 3,
            FeatureSet::Aliased => N_ACTIONS,
        }
    }

    /// The nonzeros of phi(s, a) on a `rows x cols` grid, as (index, value) pairs.
    fn entries(self, rows: usize, cols: usize, s: usize, a: usize, out: &mut Vec<(u32, f64)>) {
        let (r, c) = (s / cols, s % cols);
        let frac = |i: usize, n: usize| {
            if n > 1 {
                i as f64 / (n - 1) as f64
            } else {
                0.0
            }
        };
        match self {
            FeatureSet::Tabular => out.push(((s * N_ACTIONS + a) as u32, 1.0)),
            FeatureSet::RowCol => {
                let base = a * (rows + cols);
                out.push(((base + r) as u32, 1.0));
                out.push(((base + rows + c) as u32, 1.0));
            }
            FeatureSet::Coords => {
                let base = (a * 3) as u32;
                out.push((base, 1.0));
                // Zero entries are left out: they change nothing and cost a multiply.
                for (k, x) in [(1, frac(r, rows)), (2, frac(c, cols))] {
                    if x != 0.0 {
                        out.push((base + k, x));
                    }
                }
            }
            FeatureSet::Aliased => out.push((a as u32, 1.0)),
        }
    }

    /// When every component belongs to one state: how many per state (state s owns
    /// `[s * m, (s + 1) * m)`). Fits then split into one small system per state.
    pub fn block(self) -> Option<usize> {
        matches!(self, FeatureSet::Tabular).then_some(N_ACTIONS)
    }
}

/// A feature set laid out for one world: phi(s, a) for every live pair, sparse.
#[derive(Debug, Clone, PartialEq)]
pub struct Features {
    set: FeatureSet,
    dim: usize,
    /// Row `s * 4 + a` holds entries `start[k]..start[k + 1]` (empty for non-live cells).
    start: Vec<u32>,
    index: Vec<u32>,
    value: Vec<f64>,
    /// The projector onto the null space every compatible Fisher matrix of this layout shares
    /// (see [`Features::score_null_projector`]); `None` for block sets and large K.
    score_null: Option<Vec<f64>>,
}

/// The largest K whose score null-space projector is kept (K^2 entries, one K^3 factorisation
/// when the world is laid out).
const MAX_PROJECTED_DIM: usize = 256;

impl Features {
    /// Lay `set` out on `world`.
    pub fn new(set: FeatureSet, world: &World) -> Self {
        let (rows, cols) = (world.rows(), world.cols());
        let n = world.n_states();
        let mut start = Vec::with_capacity(n * N_ACTIONS + 1);
        let mut pairs = Vec::with_capacity(n * N_ACTIONS * 2);
        start.push(0);
        for s in 0..n {
            for a in 0..N_ACTIONS {
                if world.is_live(s) {
                    set.entries(rows, cols, s, a, &mut pairs);
                }
                start.push(pairs.len() as u32);
            }
        }
        let (index, value) = pairs.into_iter().unzip();
        let mut f = Features {
            set,
            dim: set.dim(rows, cols),
            start,
            index,
            value,
            score_null: None,
        };
        if set.block().is_none() && f.dim <= MAX_PROJECTED_DIM {
            f.score_null = Some(f.score_null_space(world));
        }
        f
    }

    /// The null space of F = sum_s d(s) sum_a pi(a|s) psi psi^T (and of the same sum with
    /// weights d / 4) for every policy with pi > 0: w with psi(s, a) . w = 0 at every pair
    /// weighted, i.e. phi(s, a) . w the same for all four a at each state the start reaches
    /// (exactly the states with d(s) > 0). It does not depend on pi, so it is found once, as
    /// the null space of sum_s sum_a (phi_a - mean_b phi_b)(phi_a - mean_b phi_b)^T over those
    /// states, and critic fits solve with it (`linalg::completed_psd_solve`).
    fn score_null_space(&self, world: &World) -> Vec<f64> {
        let k = self.dim;
        let mut g = vec![0.0; k * k];
        let mut x = vec![0.0; k];
        for s in reachable(world) {
            let mut mean = vec![0.0; k];
            for a in 0..N_ACTIONS {
                self.add_phi(&mut mean, s, a, 1.0 / N_ACTIONS as f64);
            }
            for a in 0..N_ACTIONS {
                x.copy_from_slice(&mean);
                x.iter_mut().for_each(|v| *v = -*v);
                self.add_phi(&mut x, s, a, 1.0);
                for i in 0..k {
                    if x[i] != 0.0 {
                        for j in 0..=i {
                            g[i * k + j] += x[i] * x[j];
                        }
                    }
                }
            }
        }
        crate::linalg::null_space_projector(g, k)
    }

    /// The projector (row-major K x K) onto the null space shared by every compatible Fisher
    /// matrix of this layout, when it is kept (not for block sets or K above 256).
    pub(crate) fn score_null_projector(&self) -> Option<&[f64]> {
        self.score_null.as_deref()
    }

    /// Which set this is.
    pub fn set(&self) -> FeatureSet {
        self.set
    }

    /// K, the number of parameters.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The nonzeros of phi(s, a): parallel slices of indices and values.
    #[inline]
    pub fn phi(&self, s: usize, a: usize) -> (&[u32], &[f64]) {
        let k = s * N_ACTIONS + a;
        let (lo, hi) = (self.start[k] as usize, self.start[k + 1] as usize);
        (&self.index[lo..hi], &self.value[lo..hi])
    }

    /// theta . phi(s, a).
    #[inline]
    pub fn dot(&self, theta: &[f64], s: usize, a: usize) -> f64 {
        let (idx, val) = self.phi(s, a);
        idx.iter()
            .zip(val)
            .map(|(&i, &v)| theta[i as usize] * v)
            .sum()
    }

    /// out += x phi(s, a).
    #[inline]
    pub(crate) fn add_phi(&self, out: &mut [f64], s: usize, a: usize, x: f64) {
        if self.set == FeatureSet::Tabular {
            out[s * N_ACTIONS + a] += x;
            return;
        }
        let (idx, val) = self.phi(s, a);
        for (&i, &v) in idx.iter().zip(val) {
            out[i as usize] += x * v;
        }
    }

    /// out += x psi(s, a), with the score psi(s, a) = phi(s, a) - sum_b pi(b|s) phi(s, b).
    #[inline]
    pub fn add_score(&self, out: &mut [f64], pi_s: &[f64; N_ACTIONS], s: usize, a: usize, x: f64) {
        if self.set == FeatureSet::Tabular {
            // The tabular fast path: psi(s, a) = e_a - pi(.|s) in state s's block.
            let block = &mut out[s * N_ACTIONS..(s + 1) * N_ACTIONS];
            for (o, p) in block.iter_mut().zip(pi_s) {
                *o -= x * p;
            }
            block[a] += x;
            return;
        }
        self.add_phi(out, s, a, x);
        for (b, &p) in pi_s.iter().enumerate() {
            self.add_phi(out, s, b, -x * p);
        }
    }

    /// What a step along g does to every move, per unit step size: the change
    /// phi(s, a) . g of the logit theta . phi(s, a) of each pair (`out[s * 4 + a]`, zeros off
    /// the live cells). For the table this is g itself, the per-(s, a) component; for shared
    /// features it is the honest per-pair reading of a parameter-space vector (g* and any
    /// estimate alike, REINFORCE's included), where a component belongs to no single pair.
    /// For g* under the table it equals d(s) pi(a|s) A(s, a) (Theorem 1, the score's mean
    /// term vanishing because A averages to 0 under pi). A shift common to a state's four
    /// logits leaves pi(.|s) as it is: only the differences between moves matter.
    pub fn logit_change(&self, g: &[f64]) -> Vec<f64> {
        // g has K entries; a shorter one (never passed here) reads as zeros, not a panic.
        let at = |i: u32| g.get(i as usize).copied().unwrap_or(0.0);
        (0..self.start.len() - 1)
            .map(|k| {
                let (lo, hi) = (self.start[k] as usize, self.start[k + 1] as usize);
                self.index[lo..hi]
                    .iter()
                    .zip(&self.value[lo..hi])
                    .map(|(&i, &v)| at(i) * v)
                    .sum()
            })
            .collect()
    }

    /// theta must have K finite entries.
    pub(crate) fn check_theta(&self, theta: &[f64]) -> Result<()> {
        if theta.len() != self.dim {
            return Err(Error::Shape {
                what: "theta",
                expected: self.dim,
                got: theta.len(),
            });
        }
        if theta.iter().any(|t| !t.is_finite()) {
            return Err(Error::NonFinite("theta"));
        }
        Ok(())
    }
}

/// The live states an episode from the start can visit under a policy with every pi > 0.
fn reachable(world: &World) -> Vec<usize> {
    let mut seen = vec![false; world.n_states()];
    let start = world.start_index();
    let mut stack = vec![start];
    seen[start] = true;
    let mut out = Vec::new();
    while let Some(s) = stack.pop() {
        out.push(s);
        for a in 0..N_ACTIONS {
            let t = world.next(s, a);
            if world.is_live(t) && !seen[t] {
                seen[t] = true;
                stack.push(t);
            }
        }
    }
    out.sort_unstable();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dimensions_on_the_classic_world() {
        let w = World::classic();
        let dims: Vec<usize> = FeatureSet::ALL
            .iter()
            .map(|&f| Features::new(f, &w).dim())
            .collect();
        assert_eq!(dims, [100, 40, 12, 4]);
        let rc = Features::new(FeatureSet::RowCol, &w);
        // Cell (2, 3), action down: base 2 * 10, row 2 and col 5 + 3.
        assert_eq!(rc.phi(13, 2).0, &[22, 28]);
    }
}
