//! The knobs a person can turn while a run goes on, each validated with a message that says
//! what it accepts.

use crate::error::{Error, Result};
use crate::estimators::{Critic, SampleOptions};

/// Largest step size accepted (larger steps only overflow theta).
pub const MAX_ALPHA: f64 = 1e6;
/// Most episodes per sampled estimate.
pub const MAX_EPISODES: usize = 10_000;
/// Longest episode cut.
pub const MAX_HORIZON: usize = 10_000;
/// The default episode cut H: gamma^200 = 7e-10 for gamma = 0.9, far below sampling noise.
pub const DEFAULT_HORIZON: usize = 200;

/// The current settings of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Which estimator makes the step.
    pub critic: Critic,
    /// Subtract V(s) in REINFORCE.
    pub baseline: bool,
    /// Step size alpha.
    pub alpha: f64,
    /// K, episodes per sampled estimate.
    pub episodes: usize,
    /// H, the episode cut.
    pub horizon: usize,
    /// The seed of the episode generator.
    pub seed: u64,
}

impl Settings {
    /// Check every field.
    pub fn validate(&self) -> Result<()> {
        check_alpha(self.alpha)?;
        check_episodes(self.episodes)?;
        check_horizon(self.horizon)
    }

    /// The sampled estimator's options.
    pub fn sample_options(&self) -> SampleOptions {
        SampleOptions {
            episodes: self.episodes,
            horizon: self.horizon,
            baseline: self.baseline,
        }
    }
}

/// alpha must be finite and in (0, 1e6].
pub fn check_alpha(alpha: f64) -> Result<()> {
    if alpha.is_finite() && alpha > 0.0 && alpha <= MAX_ALPHA {
        Ok(())
    } else {
        Err(Error::InvalidSetting {
            name: "alpha",
            expected: "a number greater than 0 and at most 1000000",
            got: alpha.to_string(),
        })
    }
}

/// K must be in 1..=10000.
pub fn check_episodes(k: usize) -> Result<()> {
    if (1..=MAX_EPISODES).contains(&k) {
        Ok(())
    } else {
        Err(Error::InvalidSetting {
            name: "episodes",
            expected: "a whole number from 1 to 10000",
            got: k.to_string(),
        })
    }
}

/// H must be in 1..=10000.
pub fn check_horizon(h: usize) -> Result<()> {
    if (1..=MAX_HORIZON).contains(&h) {
        Ok(())
    } else {
        Err(Error::InvalidSetting {
            name: "horizon",
            expected: "a whole number from 1 to 10000",
            got: h.to_string(),
        })
    }
}
