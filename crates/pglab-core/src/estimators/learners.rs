//! Value-based learners, the paper's motivation: epsilon-greedy SARSA and Q-learning with
//! linear action values Q_w(s, a) = w . phi(s, a) over the same features as the policies.
//!
//! Their policy is epsilon-greedy in Q_w: it can only be (nearly) deterministic, so where the
//! best policy of a feature class is stochastic (the corridor with aliased features) they
//! cannot reach it, and a small change of w flips the greedy action (chattering). The lab
//! solves each such policy exactly for its J, as it does for the gradient's.

use rand_core::RngCore;

use crate::error::{Error, Result};
use crate::policy::features::Features;
use crate::policy::sample_action;
use crate::policy::Policy;
use crate::world::{World, N_ACTIONS};

/// Which update a learner makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Learner {
    /// On-policy TD: target r + gamma Q_w(s', a') with a' the action it takes next.
    Sarsa,
    /// Off-policy TD: target r + gamma max_b Q_w(s', b).
    QLearning,
}

impl Learner {
    /// Every learner, in menu order.
    pub const ALL: [Learner; 2] = [Learner::Sarsa, Learner::QLearning];

    /// The short name (command line).
    pub fn name(self) -> &'static str {
        match self {
            Learner::Sarsa => "sarsa",
            Learner::QLearning => "q-learning",
        }
    }

    /// Parse a short name.
    pub fn from_name(name: &str) -> Result<Self> {
        crate::error::by_name(&Learner::ALL, Learner::name, name, "learner")
    }
}

/// A learner's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LearnerOptions {
    /// The TD step size.
    pub alpha: f64,
    /// The exploration rate: each action gets epsilon / 4, the greedy ones share the rest.
    pub epsilon: f64,
    /// H, the episode cut.
    pub horizon: usize,
}

/// Q_w(s, a) for the four actions of s.
pub(crate) fn action_values(features: &Features, w: &[f64], s: usize) -> [f64; N_ACTIONS] {
    std::array::from_fn(|a| features.dot(w, s, a))
}

/// The epsilon-greedy row of one state: epsilon / 4 on every action, 1 - epsilon shared
/// equally by the actions of the largest Q_w (ties are exact: at w = 0 all four tie).
pub fn epsilon_greedy_row(q: &[f64; N_ACTIONS], epsilon: f64) -> [f64; N_ACTIONS] {
    let best = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let ties = q.iter().filter(|&&x| x == best).count().max(1) as f64;
    std::array::from_fn(|a| {
        let greedy = if q[a] == best {
            (1.0 - epsilon) / ties
        } else {
            0.0
        };
        epsilon / N_ACTIONS as f64 + greedy
    })
}

/// The epsilon-greedy policy of Q_w in every live state.
pub fn epsilon_greedy(world: &World, features: &Features, w: &[f64], epsilon: f64) -> Policy {
    Policy::from_rows(world, |s| {
        epsilon_greedy_row(&action_values(features, w, s), epsilon)
    })
}

/// One episode from the start, updating w after every transition:
/// w <- w + alpha (target - Q_w(s, a)) phi(s, a), the target r (at a terminal), or
/// r + gamma Q_w(s', a') (SARSA) or r + gamma max_b Q_w(s', b) (Q-learning). Actions are drawn
/// epsilon-greedily in the current w. Returns the transitions taken; refuses (leaving w as it
/// was) a step that would make w non-finite.
pub fn learn_episode<R: RngCore>(
    learner: Learner,
    world: &World,
    features: &Features,
    w: &mut [f64],
    opts: LearnerOptions,
    rng: &mut R,
) -> Result<usize> {
    let gamma = world.gamma();
    let before = w.to_vec();
    let act = |w: &[f64], s: usize, rng: &mut R| {
        let row = epsilon_greedy_row(&action_values(features, w, s), opts.epsilon);
        sample_action(&row, rng)
    };
    let mut s = world.start_index();
    let mut a = act(w, s, rng);
    let mut t = 0;
    while t < opts.horizon {
        t += 1;
        let r = world.reward(s, a);
        let next = world.next(s, a);
        let q_sa = features.dot(w, s, a);
        let (target, next_a) = if world.is_live(next) {
            let a2 = act(w, next, rng);
            let bootstrap = match learner {
                Learner::Sarsa => features.dot(w, next, a2),
                Learner::QLearning => action_values(features, w, next)
                    .into_iter()
                    .fold(f64::NEG_INFINITY, f64::max),
            };
            (r + gamma * bootstrap, Some(a2))
        } else {
            (r, None)
        };
        features.add_phi(w, s, a, opts.alpha * (target - q_sa));
        if w.iter().any(|x| !x.is_finite()) {
            w.copy_from_slice(&before);
            return Err(Error::NonFinite("the learner's action values"));
        }
        match next_a {
            Some(a2) => (s, a) = (next, a2),
            None => break,
        }
    }
    Ok(t)
}
