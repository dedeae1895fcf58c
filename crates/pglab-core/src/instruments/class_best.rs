//! The best return a run's policy class can reach: the return curve's second reference line.
//!
//! J* = max_pi V_pi(s_0) is the best over all policies ([`crate::exact::optimal_return`]).
//! A run only ever holds policies of its class, and where that class cannot reach J* a
//! correct run looks like a failure against J* alone. The class is set by the estimator:
//!
//! - every gradient estimator (true, compatible, natural, sampled, ...) moves theta of the
//!   linear Gibbs policies pi_theta(a|s) = exp(theta . phi(s, a)) / sum_b exp(theta . phi(s, b));
//! - the value-based learners (SARSA, Q-learning) hold the epsilon-greedy policies of
//!   Q_w(s, a) = w . phi(s, a): every move epsilon / 4, the greedy move 1 - epsilon more.
//!
//! The class best is sup over the class of J = V_pi(s_0), found as exactly as the class allows
//! (see [`Found`]):
//!
//! - tabular Gibbs: theta can make any deterministic policy as nearly certain as it likes,
//!   so the supremum is J* itself (value iteration), approached as |theta| grows;
//! - aliased Gibbs on the short corridor: one distribution (u, r, d, l) in every cell. Up and
//!   down stay put at cost 1, so they only lengthen the walk; with right share p of the rest,
//!   solving V1 = V2 - 1/p, V2 = -1 + p V1 + (1 - p) V3, V3 = -1 + (1 - p) V2 gives
//!   J(p) = (2p - 4) / (p (1 - p)), largest at p = 2 - sqrt 2, J = -(6 + 4 sqrt 2) = -11.657
//!   (Sutton and Barto, Example 13.1);
//! - any other Gibbs class: natural-gradient ascent, theta <- theta + eta w with w = F^+ g*
//!   (the compatible critic's weights, Theorem 2) and eta by a line search, from several
//!   seeded starts, until |g*| < 1e-8; the best end point is the class best (a local optimum
//!   found from those starts: the method says so);
//! - epsilon-greedy tabular: the best epsilon-soft policy by dynamic programming,
//!   V(s) = max_a (1 - epsilon) Q(s, a) + (epsilon / 4) sum_b Q(s, b), exact, since a table
//!   of action values can make any move greedy in any state;
//! - epsilon-greedy aliased: one greedy move for every cell, so the four are enumerated;
//! - epsilon-greedy rowcol / coords: their greedy maps are not enumerated; the tabular
//!   epsilon-soft best is an upper bound for them, and is labelled as one.
//!
//! Pure and deterministic: the same world and class give the same bits on every target.

use crate::error::{Error, Result};
use crate::estimators::learners::epsilon_greedy_row;
use crate::estimators::Critic;
use crate::exact::critic::{fit_critic, Basis, Weighting};
use crate::exact::{evaluate, optimal_return, policy_gradient, Evaluation};
use crate::policy::features::{FeatureSet, Features};
use crate::policy::Policy;
use crate::rng::normal_theta;
use crate::world::{World, WorldSpec, N_ACTIONS};

/// The policies a run can hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PolicyClass {
    /// Linear Gibbs policies over a feature set (every gradient estimator).
    Gibbs(FeatureSet),
    /// The epsilon-greedy policies of linear action values w . phi (SARSA, Q-learning).
    EpsilonGreedy {
        /// phi of Q_w.
        features: FeatureSet,
        /// Each move gets epsilon / 4; the greedy move 1 - epsilon more.
        epsilon: f64,
    },
}

impl PolicyClass {
    /// The class of a run with this estimator, features and exploration rate (epsilon only
    /// matters to the learners).
    pub fn of_run(critic: Critic, features: FeatureSet, epsilon: f64) -> Self {
        match critic.learner() {
            Some(_) => PolicyClass::EpsilonGreedy { features, epsilon },
            None => PolicyClass::Gibbs(features),
        }
    }
}

/// How a class best was found.
#[derive(Debug, Clone, PartialEq)]
pub enum Found {
    /// Tabular Gibbs policies approach every deterministic policy: the class best is J*,
    /// by value iteration.
    Optimal,
    /// The aliased short corridor's closed form, J = -(6 + 4 sqrt 2) at right share 2 - sqrt 2.
    CorridorClosedForm,
    /// Natural-gradient ascent from `starts` seeded starts (theta = 0 and N(0, 1) draws).
    Ascent {
        /// How many starts were planned.
        starts: usize,
        /// How many were run (fewer when one reached J*).
        tried: usize,
        /// |g*| at the best end point.
        grad_norm: f64,
        /// True when the best end point has |g*| below the tolerance.
        converged: bool,
        /// How many starts ended with |g*| below the tolerance.
        starts_converged: usize,
        /// Ascent steps taken, over all starts.
        steps: usize,
    },
    /// The best epsilon-soft policy of a table, by dynamic programming (exact).
    EpsilonSoftProgram,
    /// Every greedy move tried: aliased action values have one greedy move for all cells.
    GreedyMoves {
        /// How many were tried (4).
        moves: usize,
    },
    /// An upper bound: the best epsilon-soft table, for features whose greedy maps are not
    /// enumerated (they can do no better).
    EpsilonSoftBound,
}

/// The class best of one world and class.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassBest {
    /// sup J over the class (or its bound, for [`Found::EpsilonSoftBound`]).
    pub value: f64,
    /// How it was found.
    pub found: Found,
    /// J* of the world, for comparison.
    pub optimal: f64,
    /// True when the class reaches J* (to 1e-6 of max(1, |J*|)): the curve then draws J* alone.
    pub reaches_optimal: bool,
    /// Where the best value is taken, when it is a point of theta (ascent) or of the greedy
    /// moves (the aliased learners: the greedy move).
    pub argmax: Option<Vec<f64>>,
}

impl ClassBest {
    /// The method in a few words, for the line's label and the command line's
    /// `class_best_method`: e.g. "best for these features, by ascent from 8 starts".
    pub fn method(&self) -> String {
        match &self.found {
            Found::Optimal => {
                "J*: tabular features approach every deterministic policy (value iteration)".into()
            }
            Found::CorridorClosedForm => {
                "best for these features, closed form (right share 2 - sqrt 2 in every cell)".into()
            }
            Found::Ascent {
                starts,
                tried,
                grad_norm,
                converged,
                ..
            } => {
                let how = if self.reaches_optimal {
                    format!("these features reach J*: by ascent, from start {tried} of {starts}")
                } else {
                    format!("best for these features, by ascent from {starts} starts")
                };
                if *converged {
                    how
                } else {
                    format!("{how} (stopped at |g*| = {grad_norm:.1e})")
                }
            }
            Found::EpsilonSoftProgram => {
                "best epsilon-greedy policy of a table, by dynamic programming (one greedy move per cell: a tie, as at w = 0, is not held)".into()
            }
            Found::GreedyMoves { moves } => {
                format!("best epsilon-greedy policy of these features, {moves} greedy moves tried (one greedy move: a tie, as at w = 0, is not held)")
            }
            Found::EpsilonSoftBound => {
                "at most this: the best epsilon-greedy table, by dynamic programming (an upper bound for these features)".into()
            }
        }
    }

    /// The method as one short key: `optimal`, `closed-form`, `ascent`, `dynamic-programming`,
    /// `greedy-moves` or `upper-bound`.
    pub fn method_key(&self) -> &'static str {
        match self.found {
            Found::Optimal => "optimal",
            Found::CorridorClosedForm => "closed-form",
            Found::Ascent { .. } => "ascent",
            Found::EpsilonSoftProgram => "dynamic-programming",
            Found::GreedyMoves { .. } => "greedy-moves",
            Found::EpsilonSoftBound => "upper-bound",
        }
    }
}

/// The settings of the ascent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AscentOptions {
    /// Starts: theta = 0, then N(0, 1) draws seeded 1, 2, ...
    pub starts: usize,
    /// Stop a start when |g*| falls below this.
    pub tolerance: f64,
    /// Most ascent steps per start.
    pub max_steps: usize,
}

impl Default for AscentOptions {
    fn default() -> Self {
        AscentOptions {
            starts: 8,
            tolerance: 1e-8,
            max_steps: 400,
        }
    }
}

/// True when the class best of this world and class needs an ascent (the dear case the page
/// runs off its main thread); every other case is a closed form, a value iteration or a few
/// exact solves.
pub fn needs_ascent(world: &World, class: PolicyClass) -> bool {
    match class {
        PolicyClass::Gibbs(FeatureSet::Tabular) => false,
        PolicyClass::Gibbs(FeatureSet::Aliased) => !is_corridor(world),
        PolicyClass::Gibbs(_) => true,
        PolicyClass::EpsilonGreedy { .. } => false,
    }
}

/// The class best of `class` on `world` (the ascent, where one is needed, with `opts`).
pub fn class_best(world: &World, class: PolicyClass, opts: AscentOptions) -> Result<ClassBest> {
    let optimal = optimal_return(world);
    let (value, found, argmax) = match class {
        PolicyClass::Gibbs(FeatureSet::Tabular) => (optimal, Found::Optimal, None),
        PolicyClass::Gibbs(FeatureSet::Aliased) if is_corridor(world) => {
            (corridor_best(), Found::CorridorClosedForm, None)
        }
        PolicyClass::Gibbs(set) => return gibbs_ascent(world, set, opts),
        PolicyClass::EpsilonGreedy { features, epsilon } => {
            if !(0.0..=1.0).contains(&epsilon) {
                return Err(Error::InvalidSetting {
                    name: "epsilon",
                    expected: "a number from 0 to 1",
                    got: format!("{epsilon}"),
                });
            }
            match features {
                FeatureSet::Tabular => (
                    best_epsilon_soft(world, epsilon)?,
                    Found::EpsilonSoftProgram,
                    None,
                ),
                FeatureSet::Aliased => {
                    let (j, a) = best_greedy_move(world, epsilon)?;
                    (
                        j,
                        Found::GreedyMoves { moves: N_ACTIONS },
                        Some(vec![a as f64]),
                    )
                }
                FeatureSet::RowCol | FeatureSet::Coords => (
                    best_epsilon_soft(world, epsilon)?,
                    Found::EpsilonSoftBound,
                    None,
                ),
            }
        }
    };
    Ok(ClassBest {
        value,
        found,
        optimal,
        reaches_optimal: reaches(value, optimal),
        argmax,
    })
}

/// True for the built-in short corridor (the one world with a closed form here).
fn is_corridor(world: &World) -> bool {
    *world.spec() == WorldSpec::corridor()
}

/// sup J of the aliased Gibbs policies on the short corridor: -(6 + 4 sqrt 2), at right
/// share p = 2 - sqrt 2 and up = down = 0 (see the module's notes).
pub fn corridor_best() -> f64 {
    -(6.0 + 4.0 * std::f64::consts::SQRT_2)
}

/// The corridor's J for a policy that moves right with probability `p` and left with 1 - p
/// (never up or down): (2p - 4) / (p (1 - p)), for p in (0, 1).
pub fn corridor_return(p: f64) -> f64 {
    (2.0 * p - 4.0) / (p * (1.0 - p))
}

/// The end of one start's ascent.
struct Climb {
    theta: Vec<f64>,
    j: f64,
    grad_norm: f64,
    converged: bool,
    steps: usize,
}

/// sup J over the Gibbs policies of `set` on `world`, by natural-gradient ascent from
/// `opts.starts` seeded starts (theta = 0, then N(0, 1) draws seeded 1, 2, ...): the best end
/// point. The ascent stops early once a start reaches J* (no policy can beat it). A start
/// whose policy the exact solve refuses (with gamma = 1, one that almost never ends) is
/// skipped.
///
/// This is a local search: the value is the best of the local optima those starts reach,
/// and the method says how it was found. It is the general method behind [`class_best`]
/// for every Gibbs class without a closed form, and an independent check of those forms.
pub fn gibbs_ascent(world: &World, set: FeatureSet, opts: AscentOptions) -> Result<ClassBest> {
    let optimal = optimal_return(world);
    let features = Features::new(set, world);
    let k = features.dim();
    let mut best: Option<Climb> = None;
    let (mut steps, mut converged, mut tried) = (0, 0, 0);
    for i in 0..opts.starts.max(1) {
        let theta0 = if i == 0 {
            vec![0.0; k]
        } else {
            normal_theta(k, i as u64)
        };
        tried += 1;
        let Ok(climb) = ascend(world, &features, theta0, optimal, opts) else {
            continue;
        };
        steps += climb.steps;
        converged += usize::from(climb.converged);
        let done = climb.converged && reaches(climb.j, optimal);
        if best.as_ref().map_or(true, |b| climb.j > b.j) {
            best = Some(climb);
        }
        if done {
            break;
        }
    }
    let best = best.ok_or(Error::NonFinite("every start of the class best's ascent"))?;
    Ok(ClassBest {
        value: best.j,
        found: Found::Ascent {
            starts: opts.starts.max(1),
            tried,
            grad_norm: best.grad_norm,
            converged: best.converged,
            starts_converged: converged,
            steps,
        },
        optimal,
        reaches_optimal: reaches(best.j, optimal),
        argmax: Some(best.theta),
    })
}

/// J within 1e-6 of max(1, |J*|) below J*: the class reaches J* (a supremum approached as
/// some probabilities go to 0 is met only in the limit, so an ascent stops just short).
fn reaches(j: f64, optimal: f64) -> bool {
    j >= optimal - 1e-6 * optimal.abs().max(1.0)
}

/// The exact J, g* and natural direction at theta.
struct Point {
    theta: Vec<f64>,
    j: f64,
    g: Vec<f64>,
    grad_norm: f64,
}

fn point(
    world: &World,
    features: &Features,
    theta: Vec<f64>,
) -> Result<(Point, Policy, Evaluation)> {
    let policy = Policy::new(world, features, &theta)?;
    let eval = evaluate(world, &policy)?;
    let g = policy_gradient(world, features, &policy, &eval);
    let grad_norm = norm(&g);
    let j = eval.j;
    Ok((
        Point {
            theta,
            j,
            g,
            grad_norm,
        },
        policy,
        eval,
    ))
}

/// Longest expected episode (sum_s d(s) with gamma = 1) whose exact solve is trusted: beyond
/// it I - P_pi is so nearly singular that V loses its digits (the solve can then even report
/// a J above J*).
const MAX_VISITS: f64 = 1e7;

/// A candidate point, when its solve can be trusted: J no higher than J* (no policy beats
/// it; a solve that says so has lost its digits) and episodes not too long.
fn trusted(
    cand: Result<(Point, Policy, Evaluation)>,
    ceiling: f64,
    cap: f64,
) -> Option<(Point, Policy, Evaluation)> {
    let cand = cand.ok()?;
    let visits: f64 = cand.2.d.iter().sum();
    (cand.0.j <= ceiling && visits <= cap && cand.0.grad_norm.is_finite()).then_some(cand)
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// Largest K whose natural direction is solved exactly (the compatible fit's dense K x K
/// system); above it, conjugate gradients with Fisher-vector products.
const DENSE_MAX_DIM: usize = 256;

/// Most conjugate-gradient iterations for the natural direction of a large K.
const CG_ITERATIONS: usize = 50;

/// The natural direction w with F w = g*, F = sum_s d(s) sum_a pi(a|s) psi psi^T.
///
/// For K <= 256 it is the compatible critic's weights (Theorem 2 makes its normal equations
/// exactly F w = g*). Above, K^3 is dear (rowcol on 100 x 100 has K = 800), so conjugate
/// gradients from w = 0, stopped after 50 iterations or at a residual of 1e-6 |g*|: every
/// iterate w_k maximises g* . w - w^T F w / 2 over a Krylov space, so g* . w_k = w_k^T F w_k > 0
/// and a truncated solve is still an ascent direction.
fn natural_direction(
    world: &World,
    features: &Features,
    policy: &Policy,
    eval: &Evaluation,
    g: &[f64],
) -> Vec<f64> {
    if features.dim() <= DENSE_MAX_DIM {
        return fit_critic(
            Basis::Score(features),
            Weighting::OnPolicy,
            world,
            policy,
            eval,
        )
        .w;
    }
    let k = features.dim();
    let fisher = |v: &[f64]| {
        let mut out = vec![0.0; k];
        for &s in world.live_states() {
            if eval.d[s] == 0.0 {
                continue;
            }
            let pi = policy.row(s);
            let u: [f64; N_ACTIONS] = std::array::from_fn(|a| features.dot(v, s, a));
            let mean: f64 = pi.iter().zip(&u).map(|(p, x)| p * x).sum();
            for a in 0..N_ACTIONS {
                // psi(s, a) . v = u_a - sum_b pi_b u_b.
                features.add_score(&mut out, &pi, s, a, eval.d[s] * pi[a] * (u[a] - mean));
            }
        }
        out
    };
    let mut w = vec![0.0; k];
    let mut r = g.to_vec();
    let mut p = r.clone();
    let mut rr = dot(&r, &r);
    let stop = 1e-12 * rr;
    for _ in 0..CG_ITERATIONS {
        let fp = fisher(&p);
        let pfp = dot(&p, &fp);
        if pfp.is_nan() || pfp <= 0.0 {
            break;
        }
        let step = rr / pfp;
        for i in 0..k {
            w[i] += step * p[i];
            r[i] -= step * fp[i];
        }
        let next = dot(&r, &r);
        if next <= stop {
            break;
        }
        let beta = next / rr;
        rr = next;
        for i in 0..k {
            p[i] = r[i] + beta * p[i];
        }
    }
    w
}

/// A line search from one point: what it needs to judge a candidate.
struct Line<'a> {
    world: &'a World,
    features: &'a Features,
    /// J* plus rounding: a solve that reports more has lost its digits.
    ceiling: f64,
    /// The most expected visits a trusted candidate may have.
    cap: f64,
    /// J differences below this are rounding.
    flat: f64,
}

impl Line<'_> {
    /// A trusted point at theta + t dir.
    fn at(&self, from: &Point, dir: &[f64], t: f64) -> Option<(Point, Policy, Evaluation)> {
        let theta: Vec<f64> = from.theta.iter().zip(dir).map(|(x, d)| x + t * d).collect();
        trusted(
            point(self.world, self.features, theta),
            self.ceiling,
            self.cap,
        )
    }

    /// Better than `than`: J higher by at least `min_rise`, or level to rounding with a
    /// smaller |g*|.
    fn better(&self, cand: &Point, than: &Point, min_rise: f64) -> bool {
        let rise = cand.j - than.j;
        (rise > 0.0 && rise >= min_rise)
            || (rise.abs() <= self.flat && cand.grad_norm < than.grad_norm)
    }

    /// Backtracking from 2 eta (Armijo: J rises by at least 1e-4 t g* . dir), then, when the
    /// slope along dir has turned negative at the step found, the secant root of that slope
    /// between 0 and t if it is better still. `None` when no step of 80 halvings rises or
    /// dir is no ascent direction.
    fn search(
        &self,
        from: &Point,
        dir: Vec<f64>,
        eta: f64,
    ) -> Option<((Point, Policy, Evaluation), f64)> {
        let slope = dot(&from.g, &dir);
        if !(slope > 0.0 && slope.is_finite()) {
            return None;
        }
        let mut t = (2.0 * eta).min(1e8);
        let mut found = None;
        for _ in 0..80 {
            if let Some(cand) = self.at(from, &dir, t) {
                if self.better(&cand.0, from, 1e-4 * t * slope) {
                    found = Some(cand);
                    break;
                }
            }
            t *= 0.5;
        }
        let mut cand = found?;
        let curv = dot(&cand.0.g, &dir);
        if curv < 0.0 {
            let ts = t * slope / (slope - curv);
            if let Some(c2) = self.at(from, &dir, ts) {
                if self.better(&c2.0, &cand.0, 0.0) {
                    cand = c2;
                    t = ts;
                }
            }
        }
        Some((cand, t))
    }
}

/// One start's natural-gradient ascent to |g*| < tolerance.
///
/// Direction: w = F^+ g*, the compatible critic's weights (Theorem 2: F w = g*), which is an
/// ascent direction (g* . w = w^T F w > 0 when g* != 0) and steps as far in a direction as it
/// changes the policy, so a supremum at infinity (a move made certain) is approached
/// geometrically, not at the rate of a vanishing gradient. Step: eta doubles after each
/// accepted step and halves until J rises by at least 1e-4 eta g* . w (Armijo); where J is flat
/// to rounding (near an interior optimum) a step is accepted when |g*| falls instead.
fn ascend(
    world: &World,
    features: &Features,
    theta0: Vec<f64>,
    optimal: f64,
    opts: AscentOptions,
) -> Result<Climb> {
    let ceiling = optimal + 1e-9 * optimal.abs().max(1.0);
    let (mut at, mut policy, mut eval) = point(world, features, theta0)?;
    // The last accepted step length along each direction: natural, then plain.
    let mut eta = [1.0_f64; 2];
    let mut steps = 0;
    while at.grad_norm >= opts.tolerance && steps < opts.max_steps {
        let natural = natural_direction(world, features, &policy, &eval, &at.g);
        let line = Line {
            world,
            features,
            ceiling,
            // A start may already be a policy that almost never ends: its neighbours are
            // compared with it, not refused for being like it.
            cap: MAX_VISITS.max(2.0 * eval.d.iter().sum::<f64>()),
            flat: 1e-12 * at.j.abs().max(1.0),
        };
        // The natural direction first; where it fails (F so nearly singular that w is huge
        // and every step of it makes a policy that never ends), g* itself.
        let found = [natural, at.g.clone()]
            .into_iter()
            .enumerate()
            .find_map(|(i, dir)| line.search(&at, dir, eta[i]).map(|(c, t)| (i, c, t)));
        let Some((i, cand, t)) = found else { break };
        eta[i] = t;
        (at, policy, eval) = cand;
        steps += 1;
    }
    Ok(Climb {
        converged: at.grad_norm < opts.tolerance,
        grad_norm: at.grad_norm,
        j: at.j,
        theta: at.theta,
        steps,
    })
}

/// The greedy move of every live cell of the best epsilon-soft policy, by value iteration on
/// V(s) = max_a (1 - epsilon) Q(s, a) + (epsilon / 4) sum_b Q(s, b),
/// Q(s, a) = r(s, a) + gamma V(next(s, a)), to 1e-12 (ties to the first move).
pub fn epsilon_soft_moves(world: &World, epsilon: f64) -> Vec<usize> {
    let n = world.n_states();
    let gamma = world.gamma();
    let mut v = vec![0.0; n];
    let q = |v: &[f64], s: usize| -> [f64; N_ACTIONS] {
        std::array::from_fn(|a| world.reward(s, a) + gamma * v[world.next(s, a)])
    };
    let pick = |qs: &[f64; N_ACTIONS]| {
        let mut best = 0;
        for a in 1..N_ACTIONS {
            if qs[a] > qs[best] {
                best = a;
            }
        }
        best
    };
    let share = epsilon / N_ACTIONS as f64;
    for _ in 0..100_000 {
        let mut delta: f64 = 0.0;
        for &s in world.live_states() {
            let qs = q(&v, s);
            let mean: f64 = qs.iter().sum::<f64>() * share;
            let new = (1.0 - epsilon) * qs[pick(&qs)] + mean;
            delta = delta.max((new - v[s]).abs());
            v[s] = new;
        }
        if delta < 1e-12 {
            break;
        }
    }
    let mut moves = vec![0; n];
    for &s in world.live_states() {
        moves[s] = pick(&q(&v, s));
    }
    moves
}

/// The epsilon-greedy policy with one greedy move per cell.
fn epsilon_policy(world: &World, epsilon: f64, greedy: impl Fn(usize) -> usize) -> Policy {
    Policy::from_rows(world, |s| {
        let mut q = [0.0; N_ACTIONS];
        q[greedy(s)] = 1.0;
        epsilon_greedy_row(&q, epsilon)
    })
}

/// J of the best epsilon-soft policy (exactly solved, as every J in the lab is).
fn best_epsilon_soft(world: &World, epsilon: f64) -> Result<f64> {
    let moves = epsilon_soft_moves(world, epsilon);
    Ok(evaluate(world, &epsilon_policy(world, epsilon, |s| moves[s]))?.j)
}

/// The best of the four aliased greedy moves (a move whose policy never finishes is skipped:
/// with epsilon = 0 and gamma = 1 it has no finite return).
fn best_greedy_move(world: &World, epsilon: f64) -> Result<(f64, usize)> {
    (0..N_ACTIONS)
        .filter_map(|a| {
            evaluate(world, &epsilon_policy(world, epsilon, |_| a))
                .ok()
                .map(|e| (e.j, a))
        })
        .fold(None, |best: Option<(f64, usize)>, (j, a)| match best {
            Some((b, _)) if b >= j => best,
            _ => Some((j, a)),
        })
        .ok_or(Error::NonFinite("every greedy move's return"))
}
