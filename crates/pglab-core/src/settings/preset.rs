//! The presets: each a story with a world, a feature set and settings with a fixed seed, so
//! it replays identically.

use crate::error::{Error, Result};
use crate::estimators::Critic;
use crate::policy::features::FeatureSet;
use crate::settings::{Schedule, Settings};

/// A named starting point for a run from theta = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preset {
    /// The key used by the command line and the URL, e.g. `true-gradient`.
    pub name: &'static str,
    /// The title people see, e.g. "Follow the true gradient".
    pub title: &'static str,
    /// What to watch for, one sentence.
    pub story: &'static str,
    /// The built-in world it runs on.
    pub world: &'static str,
    /// The policy's features.
    pub features: FeatureSet,
    /// The settings the preset starts with (including its fixed seed).
    pub settings: Settings,
}

/// Preset keys in menu order.
pub const PRESET_NAMES: [&str; 12] = [
    "true-gradient",
    "compatible-critic",
    "incompatible-critic",
    "reinforce",
    "few-features",
    "natural-gradient",
    "stochastic-optimum",
    "shrinking-steps",
    "unweighted-critic",
    "actor-critic",
    "actor-critic-natural",
    "value-methods",
];

/// A preset's settings: its estimator, step size, K and seed, every other knob at its default.
const fn settings(critic: Critic, alpha: f64, episodes: usize, seed: u64) -> Settings {
    Settings {
        critic,
        alpha,
        episodes,
        seed,
        ..Settings::DEFAULT
    }
}

const fn shrinking(mut s: Settings, tau: f64) -> Settings {
    s.schedule = Schedule::Shrinking;
    s.tau = tau;
    s
}

const fn classic(
    name: &'static str,
    title: &'static str,
    story: &'static str,
    features: FeatureSet,
    settings: Settings,
) -> Preset {
    Preset {
        name,
        title,
        story,
        world: "classic",
        features,
        settings,
    }
}

/// All presets, in menu order.
pub static PRESETS: [Preset; 12] = [
    classic(
        "true-gradient",
        "Follow the true gradient",
        "The exact gradient of Theorem 1: the arrows sharpen, the return climbs to optimal, alignment holds at 1.00.",
        FeatureSet::Tabular,
        settings(Critic::True, ALPHA, 1, 1),
    ),
    classic(
        "compatible-critic",
        "Swap in a compatible critic",
        "A critic fit on the policy's own score features: by Theorem 2 it moves exactly like the true gradient. With a table of parameters the critic is exact too; try fewer features.",
        FeatureSet::Tabular,
        settings(Critic::Compatible, ALPHA, 1, 1),
    ),
    classic(
        "incompatible-critic",
        "An incompatible critic biases it",
        "A critic that lumps up with down and left with right: the alignment drops below 1 and the return stalls at the best policy that keeps up = down and left = right.",
        FeatureSet::Tabular,
        settings(Critic::Incompatible, ALPHA, 1, 1),
    ),
    classic(
        "reinforce",
        "Sampled returns (REINFORCE)",
        "Sampled episodes instead of a critic: unbiased but noisy; turn the value baseline off and the noise grows.",
        FeatureSet::Tabular,
        settings(Critic::Sampled, 5.0, 4, 7),
    ),
    classic(
        "few-features",
        "Few features, exact gradient",
        "Forty parameters (one per row and column and move): the compatible critic is far from A, as the critic error shows, yet its step is the exact gradient: Theorem 2 where it is not an identity.",
        FeatureSet::RowCol,
        settings(Critic::Compatible, FEW_ALPHA, 1, 1),
    ),
    classic(
        "natural-gradient",
        "Natural gradient",
        "The compatible critic's own weights w as the step (the exact gradient with the Fisher information F undone, w = F\u{207a} g*): the natural gradient, which rescales every direction by how much it changes the policy.",
        FeatureSet::RowCol,
        settings(Critic::Natural, NATURAL_ALPHA, 1, 1),
    ),
    Preset {
        name: "stochastic-optimum",
        title: "The best policy is stochastic",
        story: "A corridor whose second cell reverses the moves, and features that cannot tell the cells apart: any deterministic policy never finishes, and the gradient finds the best mix of right and left.",
        world: "corridor",
        features: FeatureSet::Aliased,
        settings: settings(Critic::True, CORRIDOR_ALPHA, 1, 1),
    },
    classic(
        "shrinking-steps",
        "Step sizes that shrink (Theorem 3)",
        "Step sizes alpha / (1 + k / tau): they go to zero but add up to infinity, the condition under which Theorem 3 promises that the gradient goes to zero (a stationary point, not always an optimum). The first step, at alpha 40, leaves the trap behind and lands on a plateau where J is about 0 and the gradient tiny: J looks flat for some 400 steps while the steps shrink (the curve's hover reads alpha_k), then climbs to 0.47 by step 500.",
        FeatureSet::RowCol,
        shrinking(settings(Critic::Compatible, SHRINK_ALPHA, 1, 1), SHRINK_TAU),
    ),
    classic(
        "unweighted-critic",
        "Compatible features, wrong weights",
        "The compatible features fit with every move weighted equally instead of by d(s) pi(a|s): the step is no longer the gradient, so the on-policy weighting is part of Theorem 2.",
        FeatureSet::RowCol,
        settings(Critic::Unweighted, FEW_ALPHA, 1, 1),
    ),
    classic(
        "actor-critic",
        "Actor-critic from samples",
        "No exact Q, V or d: each step regresses K episodes' returns on the score features (a compatible critic learned from samples) and steps with its values over every move of the visited cells. Its alignment is below 1 and rises with K; with very few episodes it can lock into a policy that never finishes.",
        FeatureSet::Tabular,
        settings(Critic::SampledCompatible, ACTOR_CRITIC_ALPHA, 16, 3),
    ),
    classic(
        "actor-critic-natural",
        "Natural actor-critic from samples",
        "The critic learned from K episodes, and its weights w themselves as the step: a natural gradient estimated from samples alone.",
        FeatureSet::Tabular,
        settings(Critic::SampledNatural, SAMPLED_NATURAL_ALPHA, 8, 3),
    ),
    Preset {
        name: "value-methods",
        title: "Value methods chase a deterministic policy",
        story: "SARSA on the aliased corridor, acting epsilon-greedily in action values over the same features: it can only aim at a deterministic policy, so J stays far below the best mix the gradient finds, and its greedy move flips back and forth as the values drift. \u{201c}SARSA beside the gradient\u{201d} under Side by side steps the two together.",
        world: "corridor",
        features: FeatureSet::Aliased,
        settings: settings(Critic::Sarsa, LEARNER_ALPHA, 1, 1),
    },
];

/// The classic presets' step size (`true-gradient` reaches 0.99 J* in the SPEC's window).
const ALPHA: f64 = 20.0;
const FEW_ALPHA: f64 = 20.0;
const NATURAL_ALPHA: f64 = 1.0;
const SAMPLED_NATURAL_ALPHA: f64 = 0.5;
/// With K = 16 episodes and this step size all of seeds 1-8 reach J* within 400 steps (at
/// alpha = 20 and K = 4 most lock into a loop that never finishes: the critic's error then).
const ACTOR_CRITIC_ALPHA: f64 = 5.0;
const CORRIDOR_ALPHA: f64 = 0.1;
/// SARSA's TD step size on the corridor: at epsilon = 0.1 its greedy move flips about once
/// every 20 episodes for thousands of episodes (155 flips in 3000 with seed 1).
const LEARNER_ALPHA: f64 = 0.1;
const SHRINK_ALPHA: f64 = 40.0;
const SHRINK_TAU: f64 = 100.0;

/// Look a preset up by its key.
pub fn preset(name: &str) -> Result<&'static Preset> {
    PRESETS
        .iter()
        .find(|p| p.name == name)
        .ok_or_else(|| Error::UnknownPreset {
            name: name.to_string(),
            known: &PRESET_NAMES,
        })
}
