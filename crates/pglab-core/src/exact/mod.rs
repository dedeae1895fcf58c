//! The exact quantities of a policy, solved rather than sampled.
//!
//! - V: (I - gamma P_pi) V = r_pi over the live states;
//! - Q(s, a) = r(s, a) + gamma V(next(s, a)), A = Q - V;
//! - d: (I - gamma P_pi)^T d = e_start, so d(s) = sum_t gamma^t Pr(s_t = s) (not normalised);
//! - J(theta) = V(start); Theorem 1: g* = sum_s d(s) sum_a pi(a|s) A(s, a) psi(s, a).

pub mod critic;
pub mod sparse;

use crate::error::{Error, Result};
use crate::linalg::BandLu;
use crate::policy::features::Features;
use crate::policy::Policy;
use crate::world::{World, N_ACTIONS};

/// Everything the exact solve knows about one policy. Vectors are indexed by cell
/// (`v[s]`, `d[s]`) or by cell and action (`q[s * 4 + a]`); non-live cells hold zeros.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// V_pi(s).
    pub v: Vec<f64>,
    /// Q_pi(s, a).
    pub q: Vec<f64>,
    /// A_pi(s, a) = Q - V.
    pub adv: Vec<f64>,
    /// Discounted visitation from the start, d(s).
    pub d: Vec<f64>,
    /// J(theta) = V_pi(start).
    pub j: f64,
}

/// Which linear solver [`evaluate`] uses for I - gamma P_pi. Both give V and d to rounding;
/// the choice is only about speed, and [`Method::for_world`] makes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The banded LU of `linalg::BandLu` over every cell: O(n cols^2), best on
    /// small or narrow worlds.
    Banded,
    /// The sparse multifrontal LU of [`crate::exact::sparse`] over the live cells, in a
    /// nested-dissection order: O(n^1.5), best on large worlds.
    Sparse,
}

/// The banded solve's work, n * bandwidth^2, above which the sparse solve is faster. Measured
/// with `cargo run --release -p pglab-core --example bench_solve -- --crossover`: on open
/// fields the two cost the same between 14 x 14 and 18 x 18 (band work 4 10^4 to 10^5), and
/// at 20 x 20 (1.6 10^5) the sparse solve takes about 0.6 of the band's time (walls only
/// make the sparse solve cheaper). The classic world (625) and the corridor (36) stay on
/// the band, bit for bit what they always gave.
const BANDED_MAX_WORK: usize = 100_000;

impl Method {
    /// The faster solver for this world.
    pub fn for_world(world: &World) -> Method {
        let n = world.n_states();
        let bw = world.cols().min(n - 1);
        if n * bw * bw <= BANDED_MAX_WORK {
            Method::Banded
        } else {
            Method::Sparse
        }
    }
}

/// Solve V, Q, A and d for `policy`: one LU of I - gamma P_pi, then V from
/// (I - gamma P_pi) V = r_pi and d from (I - gamma P_pi)^T d = e_start with the same factors.
///
/// The solver is the faster one for the world's size ([`Method::for_world`]).
pub fn evaluate(world: &World, policy: &Policy) -> Result<Evaluation> {
    evaluate_with(world, policy, Method::for_world(world))
}

/// [`evaluate`] with a chosen solver (for tests and benchmarks that compare the two).
pub fn evaluate_with(world: &World, policy: &Policy, method: Method) -> Result<Evaluation> {
    let n = world.n_states();
    let (v, d) = match method {
        Method::Banded => banded(world, policy)?,
        Method::Sparse => {
            let mut r = vec![0.0; n];
            reward_pi(world, policy, &mut r);
            let mut e = vec![0.0; n];
            e[world.start_index()] = 1.0;
            let (mut v, mut d) = (vec![0.0; n], vec![0.0; n]);
            crate::exact::sparse::cache(world).solve(world, policy, &r, &e, &mut v, &mut d)?;
            (v, d)
        }
    };
    finish(world, v, d)
}

/// r_pi(s) = sum_a pi(a|s) r(s, a) at the live cells (in action order, as the band sums it).
fn reward_pi(world: &World, policy: &Policy, r: &mut [f64]) {
    for &s in world.live_states() {
        for a in 0..N_ACTIONS {
            r[s] += policy.prob(s, a) * world.reward(s, a);
        }
    }
}

/// V and d by one banded LU of I - gamma P_pi.
///
/// The system is set up over every cell: a non-live cell (goal, trap, wall) gets the row and
/// column of the identity with a zero right-hand side, which pins V = 0 and d = 0 there
/// without a separate index of live states. Moves change the index by 1 or `cols`, so the
/// half-bandwidth is `cols`.
fn banded(world: &World, policy: &Policy) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = world.n_states();
    let gamma = world.gamma();
    let mut lu = BandLu::zeros(n, world.cols().min(n - 1));
    let mut v = vec![0.0; n];
    for s in 0..n {
        lu.add(s, s, 1.0);
    }
    for &s in world.live_states() {
        for a in 0..N_ACTIONS {
            let p = policy.prob(s, a);
            v[s] += p * world.reward(s, a);
            let t = world.next(s, a);
            if world.is_live(t) {
                lu.add(s, t, -gamma * p);
            }
        }
    }
    lu.factor()?;
    lu.solve(&mut v);
    let mut d = vec![0.0; n];
    d[world.start_index()] = 1.0;
    lu.solve_transposed(&mut d);
    Ok((v, d))
}

/// Q, A and J from V and d, refusing anything not finite.
fn finish(world: &World, v: Vec<f64>, d: Vec<f64>) -> Result<Evaluation> {
    let n = world.n_states();
    let gamma = world.gamma();
    let mut q = vec![0.0; n * N_ACTIONS];
    let mut adv = vec![0.0; n * N_ACTIONS];
    for &s in world.live_states() {
        for a in 0..N_ACTIONS {
            let k = s * N_ACTIONS + a;
            q[k] = world.reward(s, a) + gamma * v[world.next(s, a)];
            adv[k] = q[k] - v[s];
        }
    }
    let j = v[world.start_index()];
    if !j.is_finite() || v.iter().chain(&d).any(|x| !x.is_finite()) {
        return Err(Error::NonFinite("the exact solve"));
    }
    Ok(Evaluation { v, q, adv, d, j })
}

/// Theorem 1: g* = sum_s d(s) sum_a pi(a|s) A(s, a) psi(s, a), with the score psi.
///
/// Written with phi in place of psi = phi - sum_b pi(b|s) phi(s, b): the two agree because
/// sum_a pi(a|s) A(s, a) = 0 in every state, and phi is cheaper. For `tabular` features this is
/// d(s) pi(a|s) A(s, a) componentwise.
pub fn policy_gradient(
    world: &World,
    features: &Features,
    policy: &Policy,
    eval: &Evaluation,
) -> Vec<f64> {
    let mut g = vec![0.0; features.dim()];
    for &s in world.live_states() {
        for a in 0..N_ACTIONS {
            let x = eval.d[s] * policy.prob(s, a) * eval.adv[s * N_ACTIONS + a];
            features.add_phi(&mut g, s, a, x);
        }
    }
    g
}

/// J* = max_pi V_pi(start), by value iteration until successive sweeps differ by < 1e-12.
pub fn optimal_return(world: &World) -> f64 {
    optimal_values(world)[world.start_index()]
}

/// V* for every cell by value iteration (Bellman optimality) to 1e-12.
///
/// With gamma = 1 this is a shortest-path problem: the world guarantees every live cell can
/// reach a terminal and a step reward of at most 0, so the sweeps still converge from V = 0.
pub(crate) fn optimal_values(world: &World) -> Vec<f64> {
    let n = world.n_states();
    let gamma = world.gamma();
    let mut v = vec![0.0; n];
    // With gamma < 1 the contraction bounds the sweeps; with gamma = 1 the longest path does.
    for _ in 0..100_000 {
        let mut delta: f64 = 0.0;
        for s in (0..n).filter(|&s| world.is_live(s)) {
            let best = (0..N_ACTIONS)
                .map(|a| world.reward(s, a) + gamma * v[world.next(s, a)])
                .fold(f64::NEG_INFINITY, f64::max);
            delta = delta.max((best - v[s]).abs());
            v[s] = best;
        }
        if delta < 1e-12 {
            break;
        }
    }
    v
}
