//! The presets of SPEC 6: each a story with a fixed seed, so it replays identically.

use crate::error::{Error, Result};
use crate::estimators::Critic;
use crate::settings::{Settings, DEFAULT_HORIZON};

/// A named starting point for a run on the classic world from theta = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preset {
    /// The key used by the command line and the URL, e.g. `true-gradient`.
    pub name: &'static str,
    /// The title people see, e.g. "Follow the true gradient".
    pub title: &'static str,
    /// What to watch for, one sentence.
    pub story: &'static str,
    /// The settings the preset starts with (including its fixed seed).
    pub settings: Settings,
}

/// Preset keys in menu order.
pub const PRESET_NAMES: [&str; 4] = [
    "true-gradient",
    "compatible-critic",
    "incompatible-critic",
    "reinforce",
];

const fn settings(
    critic: Critic,
    baseline: bool,
    alpha: f64,
    episodes: usize,
    seed: u64,
) -> Settings {
    Settings {
        critic,
        baseline,
        alpha,
        episodes,
        horizon: DEFAULT_HORIZON,
        seed,
    }
}

/// All presets, in menu order.
pub const PRESETS: [Preset; 4] = [
    Preset {
        name: "true-gradient",
        title: "Follow the true gradient",
        story: "The exact gradient of Theorem 1: the arrows sharpen, the return climbs to optimal, alignment holds at 1.00.",
        settings: settings(Critic::True, true, ALPHA, 1, 1),
    },
    Preset {
        name: "compatible-critic",
        title: "Swap in a compatible critic",
        story: "A critic fit on the policy's own score features: by Theorem 2 it moves exactly like the true gradient.",
        settings: settings(Critic::Compatible, true, ALPHA, 1, 1),
    },
    Preset {
        name: "incompatible-critic",
        title: "An incompatible critic biases it",
        story: "A critic that lumps up with down and left with right: the alignment drops below 1 and the return stalls far below optimal.",
        settings: settings(Critic::Incompatible, true, ALPHA, 1, 1),
    },
    Preset {
        name: "reinforce",
        title: "Sampled returns (REINFORCE)",
        story: "Sampled episodes instead of a critic: unbiased but noisy; turn the value baseline off and the noise grows.",
        settings: settings(Critic::Sampled, true, REINFORCE_ALPHA, REINFORCE_EPISODES, 7),
    },
];

/// The presets' shared step size (tuned: `true-gradient` reaches 0.99 J* in the SPEC's window).
const ALPHA: f64 = 20.0;
/// REINFORCE's step size and episodes per step (tuned to pass 0.5 J* within 1000 steps).
const REINFORCE_ALPHA: f64 = 5.0;
const REINFORCE_EPISODES: usize = 4;

/// Look a preset up by its key.
pub fn preset(name: &str) -> Result<&'static Preset> {
    PRESETS
        .iter()
        .find(|p| p.name == name)
        .ok_or_else(|| Error::UnknownPreset(name.to_string()))
}
