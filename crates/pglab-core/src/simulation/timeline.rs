//! The timeline of a run: checkpoints, going back to any step ([`Simulation::at`]),
//! "Continue from here" ([`Simulation::branch`]) and "Undo" ([`Simulation::undo`]).
//!
//! A checkpoint is what a step cannot be recomputed from cheaply: theta, the generator, the
//! counters, the settings and the curve's counts, taken after every `checkpoint_every`-th
//! step and before the edits timed at that clock. The rest (policy, V, Q, A, d, g*) is one
//! exact solve from theta, and the same solve, so a restored run goes on bit for bit. Going
//! to step k restores the last checkpoint before k and replays the recipe from there: at
//! most `checkpoint_every` steps, not k. The return curve is not copied per checkpoint:
//! the live run's curve is cut back instead (see [`History::truncate`]), or, for a step
//! before a reset, the curve that reset ended (the run keeps the latest few), so "Continue
//! from here" to it restores a checkpoint too instead of replaying from the start.
//!
//! "Continue from here" is itself a change Undo takes back: the run keeps what it dropped
//! (a [`Branch`]: the changes timed after the step, and the step count before), and once
//! everything recorded after the Continue is undone, Undo replays the run back to its end
//! before the Continue with those changes in place, bit for bit the run and the link it had.

use super::*;

/// Clock ticks between checkpoints (doubled while the checkpoints would exceed
/// `CHECKPOINT_FLOATS`): a jump replays at most this many steps.
pub const CHECKPOINT_EVERY: u64 = 16;
/// Most parameters all checkpoints of a run hold together (16 MB of theta): on a world
/// with many parameters the checkpoints thin out instead of filling the memory.
pub(crate) const CHECKPOINT_FLOATS: usize = 1 << 21;

/// The state after a step that the next steps depend on, beside the world and features.
#[derive(Debug, Clone)]
pub(super) struct Checkpoint {
    clock: u64,
    step: u64,
    theta: Vec<f64>,
    rng: Generator,
    settings: Settings,
    reached: bool,
    /// The curve's count of downhill steps and its latest point (the kept points are the
    /// live curve's, cut back: [`History::truncate`]).
    downhill: u64,
    latest: Option<Point>,
}

/// What one "Continue from here" dropped, for Undo: the pre-Continue run is this run's
/// recipe with `changes` appended, replayed to clock `steps`.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Branch {
    /// The clock the run went back to.
    at: u64,
    /// The run's clock before the Continue.
    steps: u64,
    /// The changes timed after `at`, in clock order (those before stay in the run).
    changes: Vec<(u64, Edit)>,
    /// The run's count of recorded changes and of starting-setting edits just after the
    /// Continue: what was recorded since is above them, and is undone first.
    kept: usize,
    kept_start: usize,
}

impl Branch {
    /// Recorded changes the run had just after the Continue.
    pub(super) fn kept(&self) -> usize {
        self.kept
    }
    /// Starting-setting edits the run had just after the Continue.
    pub(super) fn kept_start(&self) -> usize {
        self.kept_start
    }
}

impl Simulation {
    /// Record a checkpoint if the clock is on the checkpoint grid (called after each step,
    /// before the edits timed at the new clock are applied).
    pub(super) fn checkpoint(&mut self) {
        if self.clock % self.checkpoint_every != 0 {
            return;
        }
        self.checkpoints.push(Checkpoint {
            clock: self.clock,
            step: self.step,
            theta: self.theta.clone(),
            rng: self.rng.clone(),
            settings: self.settings,
            reached: self.reached,
            downhill: self.history.downhill(),
            latest: self.history.latest(),
        });
        let per = self.theta.len().max(1);
        while self.checkpoints.len() * per > CHECKPOINT_FLOATS && self.checkpoints.len() > 1 {
            self.checkpoint_every *= 2;
            let every = self.checkpoint_every;
            self.checkpoints.retain(|c| c.clock % every == 0);
        }
    }

    /// Clock ticks between checkpoints now.
    pub fn checkpoint_every(&self) -> u64 {
        self.checkpoint_every
    }

    /// The run as it stood at clock `k` (0 to [`Simulation::clock`]): theta, the settings,
    /// the last step and the readouts of that step, bit for bit those of a fresh replay of
    /// the recipe's first `k` steps (edits timed at `k` applied). Its curve has the counts
    /// but not the points (the caller draws the live run's); its log is empty. `self` is
    /// untouched.
    pub fn at(&self, k: u64) -> Result<Simulation> {
        self.check_clock(k)?;
        let upto = self.changes.iter().filter(|(at, _)| *at <= k);
        let (mut sim, mut replay) = self.rebuild(upto.copied().collect(), k, k, false)?;
        sim.replay(&mut replay, u64::MAX)?;
        Ok(sim)
    }

    /// "Continue from here": go back to clock `k` and drop everything after it, the steps,
    /// the curve beyond it and the changes timed after it (those at `k` stay: they are part
    /// of the state at `k`). The log keeps its lines and says what was dropped. Returns
    /// false (and does nothing) when `k` is the current clock. Undo takes it back
    /// ([`Simulation::undo`]).
    pub fn branch(&mut self, k: u64) -> Result<bool> {
        self.check_clock(k)?;
        if k == self.clock {
            return Ok(false);
        }
        let split = self.changes.partition_point(|(at, _)| *at <= k);
        let (kept, later) = self.changes.split_at(split);
        let dropped = later.len();
        let (mut next, mut replay) = self.rebuild(kept.to_vec(), k, k, true)?;
        next.replay(&mut replay, u64::MAX)?;
        let (step, steps) = (next.step, self.clock - k);
        next.branches.push(Branch {
            at: k,
            steps: self.clock,
            changes: later.to_vec(),
            kept: next.changes.len(),
            kept_start: next.start_undo.len(),
        });
        next.continue_log(self);
        next.log_at(
            step,
            EventKind::Branched {
                at: k,
                steps,
                changes: dropped,
            },
        );
        *self = next;
        Ok(true)
    }

    /// True when there is a change to undo.
    pub fn can_undo(&self) -> bool {
        !self.changes.is_empty() || !self.start_undo.is_empty() || !self.branches.is_empty()
    }

    /// "Undo": remove the last recorded change (a setting, a reset, a new sample) and replay
    /// the run without it to the same clock; before the first step, put back the starting
    /// setting the last edit changed. When the last change was a "Continue from here", put
    /// back what it dropped: the run is replayed with the dropped changes to its clock
    /// before the Continue (or to the current clock, if steps taken since went further),
    /// so right after a Continue the run and its recipe are again those it had before it.
    /// Returns false when there is nothing to undo.
    pub fn undo(&mut self) -> Result<bool> {
        let Some(mut replay) = self.undo_begin()? else {
            return Ok(false);
        };
        self.replay(&mut replay, u64::MAX)?;
        Ok(true)
    }

    /// [`Simulation::undo`] in two halves, so a page can replay a long rest in chunks: the
    /// run goes back to the checkpoint before the change (to the start, when the change was
    /// a starting setting: every checkpoint depends on it) with the log line written, and
    /// the returned replay (pass it to [`Simulation::replay`] or
    /// [`Simulation::replay_partial`]; it logs nothing) takes it to the same clock as before.
    /// `None` when there is nothing to undo.
    pub fn undo_begin(&mut self) -> Result<Option<Replay>> {
        let (clock, step) = (self.clock, self.step);
        // What was recorded since the last Continue comes off first, then the Continue.
        let branch = self.branches.last();
        let (kept, kept_start) = branch.map_or((0, 0), |b| (b.kept, b.kept_start));
        let last_change = self.changes.last().filter(|_| self.changes.len() > kept);
        let last_start = self
            .start_undo
            .last()
            .filter(|_| self.start_undo.len() > kept_start);
        let (mut next, replay, event) = if let Some(&(at, edit)) = last_change {
            let mut changes = self.changes.clone();
            changes.pop();
            let (next, replay) = self.rebuild(changes, clock, at, true)?;
            let what = match edit {
                Edit::Set(c) => c.knob().spec().label,
                Edit::Reset => "the reset",
            };
            (next, replay, EventKind::Undone { at, what })
        } else if let Some(&before) = last_start {
            let what = crate::settings::LIVE_KNOBS
                .iter()
                .find(|&&k| before.get(k) != self.start.get(k))
                .map_or("a starting setting", |k| k.spec().label);
            let mut recipe = self.recipe();
            recipe.start = before;
            let (mut next, mut replay) = Simulation::start_replay(&recipe)?;
            replay.quiet = true;
            next.start_undo = self.start_undo[..self.start_undo.len() - 1].to_vec();
            next.branches.clone_from(&self.branches);
            (next, replay, EventKind::Undone { at: 0, what })
        } else if let Some(b) = branch {
            // The run is the Continue's own (nothing recorded since): its recipe is a prefix
            // of the one before, which agrees with it up to the first dropped change.
            let mut changes = self.changes.clone();
            changes.extend_from_slice(&b.changes);
            let valid = b.changes.first().map_or(clock, |&(at, _)| at);
            let event = EventKind::Rejoined {
                at: b.at,
                steps: b.steps - b.at,
                changes: b.changes.len(),
            };
            let (mut next, replay) = self.rebuild(changes, b.steps.max(clock), valid, true)?;
            next.branches.pop();
            (next, replay, event)
        } else {
            return Ok(None);
        };
        next.continue_log(self);
        next.log_at(step, event);
        *self = next;
        Ok(Some(replay))
    }

    fn check_clock(&self, k: u64) -> Result<()> {
        if k > self.clock {
            return Err(Error::InvalidSetting {
                name: "step",
                expected: "a step from 0 to the run's step count",
                got: k.to_string(),
            });
        }
        Ok(())
    }

    /// Take over `old`'s log, which it no longer needs (the lines replayed into this run
    /// are not news).
    fn continue_log(&mut self, old: &mut Simulation) {
        self.events = std::mem::take(&mut old.events);
        self.events_total = old.events_total;
    }

    /// Log `kind` as of step `step` (the step the user saw, not the checkpoint's).
    fn log_at(&mut self, step: u64, kind: EventKind) {
        self.log(kind);
        if let Some(e) = self.events.back_mut() {
            e.step = step;
        }
    }

    /// This run's recipe with `changes`, to be replayed (quietly) to clock `steps`: the run
    /// at the last checkpoint at or before `valid` (the changes agree with this run's up to
    /// there) and before `steps` (so the last step is replayed and can be drawn), and the
    /// replay of the rest. With `curve`, the return curve is this run's cut back; when a
    /// reset after the target took it away, and none before it comes back in the replay,
    /// the run starts from the beginning instead.
    fn rebuild(
        &self,
        changes: Vec<(u64, Edit)>,
        steps: u64,
        valid: u64,
        curve: bool,
    ) -> Result<(Simulation, Replay)> {
        let recipe = Recipe {
            changes,
            steps,
            ..self.recipe()
        };
        let cp = self
            .checkpoints
            .iter()
            .rev()
            .find(|c| c.clock <= valid && c.clock < steps);
        let restored = match cp {
            Some(cp) => self.restore(cp, &recipe, curve)?,
            None => None,
        };
        let (mut sim, mut replay) = match restored {
            Some(r) => r,
            None => Simulation::start_replay(&recipe)?,
        };
        replay.quiet = true;
        sim.start_undo.clone_from(&self.start_undo);
        sim.branches.clone_from(&self.branches);
        Ok((sim, replay))
    }

    /// The run at the checkpoint `cp` with `recipe`'s edits timed there applied, and the
    /// replay of the rest; `None` when only a replay from the start has the target's curve
    /// (with `curve`: the live curve is another segment's and no reset comes in the replay).
    fn restore(
        &self,
        cp: &Checkpoint,
        recipe: &Recipe,
        curve: bool,
    ) -> Result<Option<(Simulation, Replay)>> {
        // Changes are in clock order: those before the checkpoint are recorded already.
        let split = recipe.changes.partition_point(|(at, _)| *at < cp.clock);
        let after = &recipe.changes[split..];
        // The live curve began at `begun`; the checkpoint's segment at its own, whose curve
        // the run keeps when a reset ended it (one of the latest MAX_SEGMENTS).
        let begun = cp.clock - cp.step;
        let same_curve = begun == self.clock - self.step;
        let kept_curve = match same_curve {
            true => Some(&self.history),
            false => self
                .segments
                .iter()
                .find(|(b, _)| *b == begun)
                .map(|(_, h)| h),
        };
        if curve && kept_curve.is_none() && !after.iter().any(|(_, e)| *e == Edit::Reset) {
            return Ok(None);
        }
        let mut history = match (curve, kept_curve) {
            (true, Some(h)) => h.clone(),
            _ => History::new(HISTORY_POINTS),
        };
        history.truncate(cp.step, cp.downhill, cp.latest);
        let mut sim = Simulation::new(self.world.clone(), self.features.set(), cp.settings)?;
        sim.set_theta(cp.theta.clone())?;
        sim.preset = self.preset;
        sim.rng = cp.rng.clone();
        sim.step = cp.step;
        sim.clock = cp.clock;
        sim.reached = cp.reached;
        sim.history = history;
        sim.start = self.start;
        sim.changes = recipe.changes[..split].to_vec();
        if curve {
            let kept = self.checkpoints.iter().filter(|c| c.clock <= cp.clock);
            sim.checkpoints = kept.cloned().collect();
            // The segments before the checkpoint's own; a reset in the replay adds the rest.
            let before = self.segments.iter().filter(|(b, _)| *b < begun);
            sim.segments = before.cloned().collect();
        }
        sim.checkpoint_every = self.checkpoint_every;
        let mut replay = Replay {
            changes: after.to_vec(),
            next: 0,
            steps: recipe.steps,
            quiet: true,
        };
        sim.muted = true;
        let due = sim.apply_due(&mut replay);
        sim.muted = false;
        due?;
        Ok(Some((sim, replay)))
    }
}
