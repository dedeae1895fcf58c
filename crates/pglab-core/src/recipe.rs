//! What fixes a run's state: its starting settings, every control change with the step it
//! came at, and the step count. Replaying a recipe rebuilds the state bit for bit, which is
//! what permalinks (and, later, a timeline to scrub) stand on.

use crate::error::{Error, Result};
use crate::estimators::Critic;
use crate::settings::Settings;

/// One control change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Change {
    /// The estimator.
    Critic(Critic),
    /// The value baseline on or off.
    Baseline(bool),
    /// The step size alpha.
    Alpha(f64),
    /// K, episodes per sampled estimate.
    Episodes(usize),
    /// H, the episode cut.
    Horizon(usize),
    /// A new seed for the episode stream ("New sample").
    Seed(u64),
}

/// A replayable description of a run on the classic world.
#[derive(Debug, Clone, PartialEq)]
pub struct Recipe {
    /// The preset the run was loaded from, if any (it names the story; settings come from `start`).
    pub preset: Option<&'static str>,
    /// The settings at step 0 (at the start or the last reset).
    pub start: Settings,
    /// Changes in the order made, each with the step count at which it was made.
    pub changes: Vec<(u64, Change)>,
    /// Steps taken.
    pub steps: u64,
}

/// Longest replay accepted: a permalink must never freeze the page.
pub const MAX_REPLAY_STEPS: u64 = 1_000_000;

impl Recipe {
    /// Check the order of the changes and the bounds of the step count.
    pub fn validate(&self) -> Result<()> {
        self.start.validate()?;
        if self.steps > MAX_REPLAY_STEPS {
            return Err(Error::InvalidSetting {
                name: "steps",
                expected: "a whole number from 0 to 1000000",
                got: self.steps.to_string(),
            });
        }
        let mut last = 0;
        for &(step, _) in &self.changes {
            if step < last || step > self.steps {
                return Err(Error::InvalidSetting {
                    name: "changes",
                    expected: "steps in increasing order, none after the step count",
                    got: step.to_string(),
                });
            }
            last = step;
        }
        Ok(())
    }
}
