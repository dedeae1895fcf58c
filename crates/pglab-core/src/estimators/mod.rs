//! The estimators of the "critic" control. Each returns an estimate g_hat of the policy
//! gradient g*; the simulation then steps theta <- theta + alpha_k g_hat.
//!
//! What an estimator may see is in its type: the exact ones take an [`Oracle`] (V, Q, A, d,
//! g*), the sampling one only a [`Sampler`] (the world to simulate, the policy, a baseline).
//! Adding an estimator means adding a [`Critic`] variant and one pure function here.

pub mod learners;

use rand_core::RngCore;

use crate::error::Result;
use crate::exact::critic::{fit_critic, fit_from_samples, Basis, CriticFit, Weighting};
use crate::exact::Evaluation;
use crate::policy::features::Features;
/// The draw of a move from pi(.|s), where it is defined ([`crate::policy`]).
pub use crate::policy::sample_action;
use crate::policy::Policy;
use crate::world::{World, N_ACTIONS};

/// Which estimator produces the step (the page's "Gradient estimate" menu).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Critic {
    /// The exact gradient of Theorem 1.
    True,
    /// A critic fit on the score features psi with weights d pi (Theorem 2: the same step).
    Compatible,
    /// A critic fit on features that are not the score: biased in general.
    Incompatible,
    /// The compatible features fit with weights d(s) / 4: the weighting is part of Theorem 2.
    Unweighted,
    /// The step along the compatible critic's w = F^+ g*: the natural gradient.
    Natural,
    /// REINFORCE from sampled episodes, with or without the exact value as baseline.
    Sampled,
    /// Actor-critic: a compatible critic regressed on sampled returns, then the policy
    /// gradient with its values over every action of the visited states.
    SampledCompatible,
    /// Actor-critic along the sampled compatible critic's weights w (a natural gradient).
    SampledNatural,
    /// Not a gradient estimator: epsilon-greedy SARSA on linear action values w . phi, the
    /// value-based learner the paper sets against the policy gradient (see [`crate::estimators::learners`]).
    Sarsa,
    /// Not a gradient estimator: epsilon-greedy Q-learning on linear action values.
    QLearning,
}

impl Critic {
    /// Every critic, in menu order.
    pub const ALL: [Critic; 10] = [
        Critic::True,
        Critic::Compatible,
        Critic::Incompatible,
        Critic::Unweighted,
        Critic::Natural,
        Critic::Sampled,
        Critic::SampledCompatible,
        Critic::SampledNatural,
        Critic::Sarsa,
        Critic::QLearning,
    ];

    /// The short name used by the command line, the URL and the page.
    pub const fn name(self) -> &'static str {
        match self {
            Critic::True => "true",
            Critic::Compatible => "compatible",
            Critic::Incompatible => "incompatible",
            Critic::Unweighted => "unweighted",
            Critic::Natural => "natural",
            Critic::Sampled => "sampled",
            Critic::SampledCompatible => "sampled-compatible",
            Critic::SampledNatural => "sampled-natural",
            Critic::Sarsa => "sarsa",
            Critic::QLearning => "q-learning",
        }
    }

    /// Its label in the page's menu.
    pub const fn label(self) -> &'static str {
        match self {
            Critic::True => "True gradient (exact Q)",
            Critic::Compatible => "Compatible critic",
            Critic::Incompatible => "Incompatible critic",
            Critic::Unweighted => "Compatible features, unweighted fit",
            Critic::Natural => "Natural gradient",
            Critic::Sampled => "Sampled returns (REINFORCE)",
            Critic::SampledCompatible => "Actor-critic: compatible critic from samples",
            Critic::SampledNatural => "Actor-critic: natural gradient from samples",
            Critic::Sarsa => "Learner: SARSA (value-based, \u{3b5}-greedy)",
            Critic::QLearning => "Learner: Q-learning (value-based, \u{3b5}-greedy)",
        }
    }

    /// What this estimator is and what a run of it shows, in two sentences: the page's story
    /// when a run's estimator is not its preset's.
    pub fn describe(self) -> &'static str {
        match self {
            Critic::True => "The exact gradient of Theorem 1, g* = \u{3a3}_s d(s) \u{3a3}_a \u{3c0}(a|s) A(s, a) \u{3c8}(s, a), from the exact Q. Its alignment is 1.00 and the return climbs.",
            Critic::Compatible => "A critic fit on the score features \u{3c8}, weighted by d \u{3c0} (Theorem 2). Its step is the exact gradient's to rounding, however wrong the critic is.",
            Critic::Incompatible => "The same fit on features that are not the score. The step is biased, and the run stalls at the best policy the critic's features can tell apart.",
            Critic::Unweighted => "The compatible features fit with weights d(s) / 4 instead of d(s) \u{3c0}(a|s). The step is biased: the weighting is part of Theorem 2.",
            Critic::Natural => "The compatible critic's weights w = F\u{207a} g* taken as the step: the natural gradient. It climbs, though its alignment with g* is below 1.",
            Critic::Sampled => "REINFORCE: K sampled episodes per step, with or without the value baseline. Unbiased but noisy; the baseline removes most of the noise where the values are far from zero (little at the start, where they are near zero), and some steps go downhill.",
            Critic::SampledCompatible => "An actor-critic: a compatible critic regressed on K sampled episodes' returns, then the policy gradient with its values over every action of the visited states. Noisy like REINFORCE, with the critic's error beside it.",
            Critic::SampledNatural => "An actor-critic whose step is the sampled compatible critic's weights w: a natural gradient from samples alone, noisy, its alignment with g* below 1.",
            Critic::Sarsa => "A value-based learner, not a policy gradient: SARSA updates action values w \u{b7} \u{3c6}(s, a) from one \u{3b5}-greedy episode per step and acts greedily in them. Its policy is nearly deterministic, so where the best policy is stochastic it cannot reach it, and a small change of w flips an action.",
            Critic::QLearning => "A value-based learner, not a policy gradient: Q-learning bootstraps on max_b w \u{b7} \u{3c6}(s', b) from one \u{3b5}-greedy episode per step. Like SARSA it can only aim at a deterministic policy.",
        }
    }

    /// Parse a short name.
    pub fn from_name(name: &str) -> Result<Self> {
        crate::error::by_name(&Critic::ALL, Critic::name, name, "critic")
    }

    /// True when the estimate draws random episodes.
    pub const fn is_sampled(self) -> bool {
        matches!(
            self,
            Critic::Sampled | Critic::SampledCompatible | Critic::SampledNatural
        )
    }

    /// The value-based learner this is, if it is one (its "step" is one episode of TD
    /// updates of the action values, not theta + alpha g_hat).
    pub fn learner(self) -> Option<crate::estimators::learners::Learner> {
        match self {
            Critic::Sarsa => Some(crate::estimators::learners::Learner::Sarsa),
            Critic::QLearning => Some(crate::estimators::learners::Learner::QLearning),
            _ => None,
        }
    }

    /// True for the value-based learners (see [`Critic::learner`]).
    pub(crate) const fn is_learner(self) -> bool {
        matches!(self, Critic::Sarsa | Critic::QLearning)
    }

    /// True for the sampled estimators that fit a critic (an actor-critic).
    pub(crate) fn fits_from_samples(self) -> bool {
        matches!(self, Critic::SampledCompatible | Critic::SampledNatural)
    }
}

/// What the exact estimators may look at: the world, the features, the policy, its exact
/// evaluation and the exact gradient g* (already solved for the step).
#[derive(Debug, Clone, Copy)]
pub struct Oracle<'a> {
    /// The world.
    pub world: &'a World,
    /// The policy's features phi.
    pub features: &'a Features,
    /// pi_theta.
    pub policy: &'a Policy,
    /// V, Q, A, d of pi_theta.
    pub eval: &'a Evaluation,
    /// g*(theta), Theorem 1.
    pub grad: &'a [f64],
}

/// What a sampling estimator may look at: the world to run episodes in, the policy to draw
/// actions from, its features for the score, and a baseline b(s). No Q, no d, no g*.
#[derive(Debug, Clone, Copy)]
pub struct Sampler<'a> {
    /// The world (transitions and rewards, to simulate).
    pub world: &'a World,
    /// The policy's features phi.
    pub features: &'a Features,
    /// pi_theta.
    pub policy: &'a Policy,
    /// b(s) per cell, or `None` for b = 0.
    pub baseline: Option<&'a [f64]>,
}

/// Options of the sampled estimator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleOptions {
    /// K, episodes per estimate.
    pub episodes: usize,
    /// H, the cut: an episode stops after H steps (a bias of order H gamma^H |psi| max|G|:
    /// each of the H terms loses at most gamma^H of its return).
    pub horizon: usize,
    /// Subtract b(s) = V(s) from the returns.
    pub baseline: bool,
    /// Weigh step t by gamma^t (off: the paper's REINFORCE line, biased for g*).
    pub discount_score: bool,
}

/// An estimate, with the critic it came from when there is one.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// g_hat, in R^K like theta.
    pub g_hat: Vec<f64>,
    /// The fitted critic (every estimator except `true` and `sampled`).
    pub fit: Option<CriticFit>,
}

/// Produce g_hat with the chosen critic; `incompatible` is the basis of the incompatible
/// critic. Only `Sampled` draws from `rng`, and it sees the world only through a [`Sampler`].
pub fn estimate(
    critic: Critic,
    oracle: Oracle<'_>,
    incompatible: Basis<'_>,
    opts: SampleOptions,
    rng: &mut impl RngCore,
) -> Estimate {
    let fitted = |basis, weighting| {
        let fit = fit_critic(basis, weighting, oracle.world, oracle.policy, oracle.eval);
        Estimate {
            g_hat: critic_gradient(oracle, &fit.f),
            fit: Some(fit),
        }
    };
    let score = Basis::Score(oracle.features);
    match critic {
        Critic::True => Estimate {
            g_hat: true_gradient(oracle),
            fit: None,
        },
        Critic::Compatible => fitted(score, Weighting::OnPolicy),
        Critic::Incompatible => fitted(incompatible, Weighting::OnPolicy),
        Critic::Unweighted => fitted(score, Weighting::Uniform),
        Critic::Natural => {
            let fit = fit_critic(
                score,
                Weighting::OnPolicy,
                oracle.world,
                oracle.policy,
                oracle.eval,
            );
            Estimate {
                g_hat: natural_gradient(&fit),
                fit: Some(fit),
            }
        }
        Critic::Sampled | Critic::SampledCompatible | Critic::SampledNatural => {
            let sampler = Sampler {
                world: oracle.world,
                features: oracle.features,
                policy: oracle.policy,
                baseline: (critic == Critic::Sampled && opts.baseline)
                    .then_some(oracle.eval.v.as_slice()),
            };
            let mut acc = Reinforce::for_critic(critic, sampler, opts);
            acc.run(sampler, u64::MAX, rng);
            acc.estimate(sampler)
        }
        // A value-based learner estimates no gradient (its step is a TD episode, taken by the
        // simulation); asked anyway, it proposes no move.
        Critic::Sarsa | Critic::QLearning => Estimate {
            g_hat: vec![0.0; oracle.features.dim()],
            fit: None,
        },
    }
}

/// Theorem 1: the exact policy gradient g* = sum_s d(s) sum_a pi(a|s) A(s, a) psi(s, a).
pub(crate) fn true_gradient(oracle: Oracle<'_>) -> Vec<f64> {
    oracle.grad.to_vec()
}

/// Theorem 2's form: the policy gradient with a critic's centred values f in place of A,
/// g_hat = sum_s d(s) sum_a pi(a|s) f(s, a) psi(s, a).
pub(crate) fn critic_gradient(oracle: Oracle<'_>, f: &[f64]) -> Vec<f64> {
    let Oracle {
        world,
        features,
        policy,
        eval,
        ..
    } = oracle;
    visited_gradient(world, features, policy, &eval.d, f)
}

/// sum_s d(s) sum_a pi(a|s) f(s, a) psi(s, a) for any visitation d (exact, or counted from
/// samples) and centred critic values f.
fn visited_gradient(
    world: &World,
    features: &Features,
    policy: &Policy,
    d: &[f64],
    f: &[f64],
) -> Vec<f64> {
    // As in `exact::policy_gradient`: phi in place of psi, since f is centred under pi.
    let mut g = vec![0.0; features.dim()];
    for &s in world.live_states() {
        for a in 0..N_ACTIONS {
            let x = d[s] * policy.prob(s, a) * f[s * N_ACTIONS + a];
            features.add_phi(&mut g, s, a, x);
        }
    }
    g
}

/// The natural gradient: the compatible critic's weights themselves, w = F^+ g*, where
/// F = sum_s d(s) sum_a pi psi psi^T is the (discounted) Fisher information of the policy.
pub(crate) fn natural_gradient(compatible: &CriticFit) -> Vec<f64> {
    compatible.w.clone()
}

/// REINFORCE (Williams): over K episodes from the start, cut at H steps,
/// g_hat = (1/K) sum_ep sum_t gamma^t (G_t - b(s_t)) psi(s_t, a_t).
///
/// gamma^t is accumulated forward along the episode (never as gamma^H / gamma^(H - t), which
/// underflows to 0 for long episodes and would zero the whole estimate).
///
/// All K episodes at once: `Reinforce` run to the end, the same operations in the same order.
pub fn reinforce(sampler: Sampler<'_>, opts: SampleOptions, rng: &mut impl RngCore) -> Vec<f64> {
    let mut acc = Reinforce::new(sampler, opts);
    acc.run(sampler, u64::MAX, rng);
    acc.finish()
}

/// REINFORCE a few episodes at a time: the sum over episodes of
/// sum_t gamma^t (G_t - b(s_t)) psi(s_t, a_t), accumulated in episode order, and the 1/K
/// of [`reinforce`] applied by [`Reinforce::finish`].
///
/// Why: at K = 10 000 episodes of up to H = 10 000 steps one estimate simulates up to 10^8
/// transitions (seconds), and a page that must draw every ~16 ms can then take it in slices
/// between frames. The slices draw from one generator in episode order, so the estimate is
/// the same, bit for bit, however it is sliced. The sampler (world, policy, baseline) must be
/// the same at every call; the caller starts over when it changes.
#[derive(Debug, Clone)]
pub(crate) struct Reinforce {
    opts: SampleOptions,
    /// For an actor-critic: per pair (s * 4 + a), sum over visits of gamma^t and of
    /// gamma^t G_t, instead of the score sum `g`.
    pairs: Option<PairSums>,
    critic: Critic,
    /// The cells of the first episodes, for drawing (never read by the estimate).
    episodes_seen: Episodes,
    /// sum over the episodes so far of sum_t gamma^t (G_t - b(s_t)) psi(s_t, a_t).
    g: Vec<f64>,
    episodes_done: usize,
    transitions: u64,
    // One episode's trajectory, reused (an episode is never split across slices).
    states: Vec<usize>,
    actions: Vec<usize>,
    rewards: Vec<f64>,
    discounts: Vec<f64>,
}

/// What an actor-critic keeps of its episodes: per pair the discounted visit count
/// c(s, a) = sum gamma^t [s_t = s, a_t = a] and the discounted return sum y(s, a).
#[derive(Debug, Clone)]
struct PairSums {
    c: Vec<f64>,
    y: Vec<f64>,
}

impl Reinforce {
    /// An estimate under way with no episode sampled yet, for the policy of `sampler`.
    pub fn new(sampler: Sampler<'_>, opts: SampleOptions) -> Self {
        Reinforce::for_critic(Critic::Sampled, sampler, opts)
    }

    /// The same for any sampled `critic` (REINFORCE, or an actor-critic).
    pub(crate) fn for_critic(critic: Critic, sampler: Sampler<'_>, opts: SampleOptions) -> Self {
        let cap = opts.horizon.min(1024);
        let pairs = critic.fits_from_samples().then(|| {
            let n = sampler.world.n_states() * N_ACTIONS;
            PairSums {
                c: vec![0.0; n],
                y: vec![0.0; n],
            }
        });
        Reinforce {
            opts,
            pairs,
            critic,
            g: vec![0.0; sampler.features.dim()],
            episodes_done: 0,
            transitions: 0,
            episodes_seen: Episodes::default(),
            states: Vec::with_capacity(cap),
            actions: Vec::with_capacity(cap),
            rewards: Vec::with_capacity(cap),
            discounts: Vec::with_capacity(cap),
        }
    }

    /// Sample whole episodes until this call has simulated at least `max_transitions`
    /// transitions (at least one episode, so every call makes progress) or all K are done;
    /// returns true when all K are done.
    pub fn run(
        &mut self,
        sampler: Sampler<'_>,
        max_transitions: u64,
        rng: &mut impl RngCore,
    ) -> bool {
        let Sampler {
            world,
            features,
            policy,
            baseline,
        } = sampler;
        let gamma = world.gamma();
        let first = self.transitions;
        while self.episodes_done < self.opts.episodes {
            if self.transitions - first >= max_transitions.max(1) {
                return false;
            }
            self.states.clear();
            self.actions.clear();
            self.rewards.clear();
            self.discounts.clear();
            let mut s = world.start_index();
            let mut discount = 1.0;
            for _ in 0..self.opts.horizon {
                let a = sample_action(&policy.row(s), rng);
                self.states.push(s);
                self.actions.push(a);
                self.rewards.push(world.reward(s, a));
                self.discounts.push(discount);
                discount *= gamma;
                s = world.next(s, a);
                if !world.is_live(s) {
                    break;
                }
            }
            // Walk backwards: G_t = r_{t+1} + gamma G_{t+1}.
            let mut ret = 0.0;
            for t in (0..self.states.len()).rev() {
                ret = self.rewards[t] + gamma * ret;
                let s = self.states[t];
                if let Some(p) = &mut self.pairs {
                    let k = s * N_ACTIONS + self.actions[t];
                    p.c[k] += self.discounts[t];
                    p.y[k] += self.discounts[t] * ret;
                    continue;
                }
                let b = baseline.map_or(0.0, |v| v[s]);
                let scale = if self.opts.discount_score {
                    self.discounts[t] * (ret - b)
                } else {
                    ret - b
                };
                features.add_score(&mut self.g, &policy.row(s), s, self.actions[t], scale);
            }
            // Kept for the page to draw; a copy of cells already visited, so the generator
            // and the sum above are untouched (runs stay bit-identical).
            self.episodes_seen.record(&self.states, s);
            self.transitions += self.states.len() as u64;
            self.episodes_done += 1;
        }
        true
    }

    /// Episodes sampled so far.
    pub(crate) fn episodes_done(&self) -> usize {
        self.episodes_done
    }

    /// K, the episodes the estimate takes.
    pub fn episodes(&self) -> usize {
        self.opts.episodes
    }

    /// Transitions simulated so far.
    pub fn transitions(&self) -> u64 {
        self.transitions
    }

    /// The estimate once [`Reinforce::run`] said done: REINFORCE's g_hat, or the
    /// actor-critic's step with its fitted critic (whose error, which needs the exact A, the
    /// caller may fill in).
    pub fn estimate(self, sampler: Sampler<'_>) -> Estimate {
        let Some(p) = &self.pairs else {
            return Estimate {
                g_hat: self.finish(),
                fit: None,
            };
        };
        actor_critic(sampler, self.critic, &p.c, &p.y, self.opts.episodes)
    }

    /// Take the cells of the first episodes sampled so far (see [`Episodes`]), leaving none.
    pub(crate) fn take_episodes(&mut self) -> Episodes {
        std::mem::take(&mut self.episodes_seen)
    }

    /// g_hat = (1/K) times the sum so far (the estimate once [`Reinforce::run`] said done).
    pub fn finish(self) -> Vec<f64> {
        let mut g = self.g;
        let inv_k = 1.0 / self.opts.episodes.max(1) as f64;
        for x in &mut g {
            *x *= inv_k;
        }
        g
    }
}

/// An actor-critic step from K episodes' pair sums: the compatible critic
/// w = argmin sum_samples gamma^t (G_t - w . psi(s_t, a_t))^2 (minimum norm), i.e. the fit of
/// Theorem 2 with d(s) pi(a|s) estimated by c(s, a) / K and Q(s, a) by y(s, a) / c(s, a); then
/// g_hat = sum_s d_hat(s) sum_a pi(a|s) f_w(s, a) psi(s, a) over every action of the visited
/// states (`sampled-compatible`), or g_hat = w (`sampled-natural`). As K grows both tend to
/// the exact compatible critic's step, g* and F^+ g*. Only samples, pi and phi enter.
fn actor_critic(sampler: Sampler<'_>, critic: Critic, c: &[f64], y: &[f64], k: usize) -> Estimate {
    let Sampler {
        world,
        features,
        policy,
        ..
    } = sampler;
    let inv_k = 1.0 / k.max(1) as f64;
    let weight = |s: usize, a: usize| c[s * N_ACTIONS + a] * inv_k;
    let target = |s: usize, a: usize| {
        let i = s * N_ACTIONS + a;
        if c[i] > 0.0 {
            y[i] / c[i]
        } else {
            0.0
        }
    };
    let fit = fit_from_samples(Basis::Score(features), world, policy, weight, target);
    let g_hat = if critic == Critic::SampledNatural {
        fit.w.clone()
    } else {
        let n = world.n_states();
        let d_hat: Vec<f64> = (0..n)
            .map(|s| (0..N_ACTIONS).map(|a| weight(s, a)).sum())
            .collect();
        visited_gradient(world, features, policy, &d_hat, &fit.f)
    };
    Estimate {
        g_hat,
        fit: Some(fit),
    }
}

/// Episodes kept of one estimate, for drawing: at most this many.
pub const MAX_KEPT_EPISODES: usize = 32;
/// Cells kept of one episode, from its start (the rest of a long episode is left out).
pub const MAX_KEPT_CELLS: usize = 200;

/// The cells the first [`MAX_KEPT_EPISODES`] episodes of a REINFORCE estimate visited, in
/// order, each cut to its first [`MAX_KEPT_CELLS`] cells: the states s_0, s_1, ... where an
/// action was drawn, then the cell the episode ended in (a terminal, or where the cut at H
/// left it). Bounded (at most 6 400 cells however large K and H are), so a snapshot stays
/// small; and recorded from the trajectory already simulated, never from the generator.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Episodes {
    cells: Vec<u32>,
    /// Episode i is `cells[ends[i - 1]..ends[i]]` (from 0 for the first).
    ends: Vec<u32>,
}

impl Episodes {
    /// Keep one more episode (`states` where it acted, `last` where it ended), if there is room.
    fn record(&mut self, states: &[usize], last: usize) {
        if self.ends.len() >= MAX_KEPT_EPISODES {
            return;
        }
        let acted = states.len().min(MAX_KEPT_CELLS);
        self.cells.extend(states[..acted].iter().map(|&s| s as u32));
        if acted < MAX_KEPT_CELLS {
            self.cells.push(last as u32);
        }
        self.ends.push(self.cells.len() as u32);
    }

    /// How many episodes are kept.
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// True when none is kept (an exact estimator, or no step yet).
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }

    /// The kept episodes, each as its cell indices in visiting order.
    pub fn iter(&self) -> impl Iterator<Item = &[u32]> {
        let starts = std::iter::once(0).chain(self.ends.iter().copied());
        starts
            .zip(self.ends.iter().copied())
            .map(|(a, b)| &self.cells[a as usize..b as usize])
    }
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
