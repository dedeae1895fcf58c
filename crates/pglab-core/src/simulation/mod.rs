//! A run: theta, the live settings, one exact solve per step, the event log and a bounded
//! history. The simulation never holds a non-finite theta: a step that would produce one is
//! refused and the last good state kept.

pub mod compare;
pub mod recipe;

use std::collections::VecDeque;

use crate::error::{Error, Result};
use crate::estimators::learners::{epsilon_greedy, learn_episode, LearnerOptions};
use crate::estimators::{
    cosine, estimate, norm, Critic, Episodes, Estimate, Oracle, Reinforce, Sampler,
};
use crate::exact::critic::{fit_critic, relative_error, Basis, CriticBasis, CriticFit, Weighting};
use crate::exact::{evaluate, optimal_return, policy_gradient, Evaluation};
use crate::history::{History, Point};
use crate::policy::features::{FeatureSet, Features};
use crate::policy::Policy;
use crate::rng::{generator, Generator};
use crate::settings::preset::{preset, Preset};
use crate::settings::{value_text, Change, Settings};
use crate::simulation::recipe::{Edit, Recipe};
use crate::world::World;

mod timeline;
pub use timeline::CHECKPOINT_EVERY;
use timeline::{Branch, Checkpoint};

/// Points kept on the return curve, however long the run.
pub const HISTORY_POINTS: usize = 1024;
/// Events kept in the log (older ones are dropped; the count of all is kept).
pub const EVENT_LOG_LEN: usize = 200;
/// "Reaching optimal" means J >= J* - 0.01 |J*| (0.99 J* when J* > 0).
pub(crate) const OPTIMAL_FRACTION: f64 = 0.99;

/// True when `j` is within 1% of |J*| below J*.
pub(crate) fn near_optimal(j: f64, optimal: f64) -> bool {
    j >= optimal - (1.0 - OPTIMAL_FRACTION) * optimal.abs()
}

/// What one step recorded (SPEC 5), for the state theta_k the step started from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    /// k.
    pub step: u64,
    /// J(theta_k).
    pub ret: f64,
    /// cos(g_hat_k, g*_k), `None` when undefined (a zero vector).
    pub alignment: Option<f64>,
    /// |g*_k|.
    pub grad_norm: f64,
    /// The estimator used.
    pub critic: Critic,
    /// The critic's relative error as an advantage function, when the estimator fits one.
    pub critic_error: Option<f64>,
    /// alpha_k, the step size used.
    pub step_size: f64,
}

/// A step's record together with the vectors it used (for traces).
#[derive(Debug, Clone, PartialEq)]
pub struct StepReport {
    /// The record.
    pub record: StepRecord,
    /// theta_k.
    pub theta: Vec<f64>,
    /// g*(theta_k).
    pub grad: Vec<f64>,
    /// g_hat_k.
    pub estimate: Vec<f64>,
    /// pi_theta_k, `pi[s * 4 + a]`.
    pub policy: Vec<f64>,
}

/// The last step as it was taken, for drawing it: see [`Simulation::last_step`].
#[derive(Debug, Clone, Copy)]
pub struct LastStep<'a> {
    /// Its record (step k, the estimator used, ...).
    pub record: &'a StepRecord,
    /// g*(theta_k), the exact gradient where the step began.
    pub grad: &'a [f64],
    /// g_hat_k, the estimate the step took.
    pub estimate: &'a [f64],
    /// For sampled returns, the cells of its first episodes (empty for exact estimators).
    pub episodes: &'a Episodes,
}

/// What happened, for the event log.
#[derive(Debug, Clone, PartialEq)]
pub enum EventKind {
    /// A preset was loaded.
    Loaded {
        /// Its title.
        title: &'static str,
        /// Its seed (or the override).
        seed: u64,
    },
    /// J came within 1% of J* for the first time.
    ReachedOptimal {
        /// J at that step.
        ret: f64,
        /// J*.
        optimal: f64,
    },
    /// A control changed.
    Changed {
        /// Which setting (its label).
        setting: &'static str,
        /// Old value, rendered.
        from: String,
        /// New value, rendered.
        to: String,
    },
    /// theta back to 0.
    Reset,
    /// A new seed for the episode stream.
    NewSample {
        /// The seed.
        seed: u64,
    },
    /// "Continue from here": the run went back to an earlier clock and the rest was dropped.
    Branched {
        /// The clock it went back to.
        at: u64,
        /// Steps dropped.
        steps: u64,
        /// Recorded changes dropped (those timed after `at`).
        changes: usize,
    },
    /// "Undo" of a "Continue from here": the dropped steps and changes are back.
    Rejoined {
        /// The clock the run had gone back to.
        at: u64,
        /// Steps restored (the run's clock is back at its end before Continue).
        steps: u64,
        /// Recorded changes restored.
        changes: usize,
    },
    /// "Undo": the last recorded change was removed and the run replayed without it.
    Undone {
        /// The clock the change was at.
        at: u64,
        /// What it was: a setting's label, or "the reset".
        what: &'static str,
    },
}

/// One log line: at which step, and what.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// The step count when it happened.
    pub step: u64,
    /// What happened.
    pub kind: EventKind,
    /// True when this event replaces the one logged just before it: the same setting changed
    /// again at the same step (one slider drag or key-repeat is one line, as it is one change
    /// of the recipe). Its `from` is the first event's.
    pub merges: bool,
}

impl Event {
    /// A sentence for the log.
    pub fn message(&self) -> String {
        match &self.kind {
            EventKind::Loaded { title, seed } => {
                format!("Loaded \u{201c}{title}\u{201d} (seed {seed})")
            }
            EventKind::ReachedOptimal { ret, optimal } => {
                format!("Reached optimal: J = {ret:.4}, within 1% of J* = {optimal:.4}")
            }
            EventKind::Changed { setting, from, to } => format!("{setting}: {from} \u{2192} {to}"),
            EventKind::Reset => "Reset: theta back to 0 (uniform policy)".to_string(),
            EventKind::NewSample { seed } => format!("New sample: seed {seed}"),
            EventKind::Branched { at, steps, changes } => format!(
                "Continued from step {at}: the {} and {} were dropped",
                later(*steps, "step"),
                later(*changes as u64, "change")
            ),
            EventKind::Rejoined { at, steps, changes } => format!(
                "Undo: Continue from step {at} reverted: the {} and {} are back",
                later(*steps, "step"),
                later(*changes as u64, "change")
            ),
            EventKind::Undone { at, what } => format!("Undo: {what} (at step {at}) reverted"),
        }
    }
}

/// "1 later step", "50 later steps", "0 later changes".
fn later(n: u64, what: &str) -> String {
    match n {
        1 => format!("1 later {what}"),
        _ => format!("{n} later {what}s"),
    }
}

/// Where a step taken in slices ([`Simulation::step_partial`]) stands after one slice.
#[derive(Debug, Clone, PartialEq)]
pub enum Progress {
    /// The step is under way: `episodes` of its `of` episodes sampled; `transitions` is what
    /// this slice simulated (for pacing). theta, the generator and the log are as before it.
    Working {
        /// Episodes sampled so far.
        episodes: usize,
        /// K.
        of: usize,
        /// Transitions this slice simulated.
        transitions: u64,
    },
    /// The step was taken; `transitions` is what the last slice simulated (0 for an exact
    /// estimator, which has none).
    Done {
        /// The step's report, as [`Simulation::step`] returns it.
        report: Box<StepReport>,
        /// Transitions this slice simulated.
        transitions: u64,
    },
}

/// What [`Simulation::step_within`] or [`Simulation::replay_within`] did: whole steps taken,
/// the transitions simulated in all, and the step left under way, if the budget ended inside
/// one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Within {
    /// Steps completed.
    pub taken: u64,
    /// Transitions simulated by the whole call.
    pub transitions: u64,
    /// The step under way when the budget ran out: `(episodes sampled, K)`.
    pub pending: Option<(usize, usize)>,
}

impl Within {
    /// Count one slice's progress; true when its step was completed.
    fn add(&mut self, progress: &Progress) -> bool {
        match *progress {
            Progress::Done { transitions, .. } => {
                self.taken += 1;
                self.transitions += transitions;
                self.pending = None;
                true
            }
            Progress::Working {
                episodes,
                of,
                transitions,
            } => {
                self.transitions += transitions;
                self.pending = Some((episodes, of));
                false
            }
        }
    }
}

/// Up to `n` steps within about `max_transitions` transitions in all, `slice(budget)` taking
/// one slice with what is left of the budget (at least 1): `None` when there is no step left,
/// else the slice's progress. Stops after `n` steps, at the end of the budget, inside a step
/// the budget ended in, or at a refused slice (with the steps completed before it).
fn within_budget(
    n: u64,
    max_transitions: u64,
    mut slice: impl FnMut(u64) -> Result<Option<Progress>>,
) -> std::result::Result<Within, StoppedAfter> {
    let mut within = Within::default();
    while within.taken < n {
        let budget = max_transitions.saturating_sub(within.transitions).max(1);
        let progress = slice(budget).map_err(|error| StoppedAfter {
            taken: within.taken,
            error,
        })?;
        let Some(progress) = progress else {
            break;
        };
        if !within.add(&progress) || within.transitions >= max_transitions {
            break;
        }
    }
    Ok(within)
}

/// A step refused inside [`Simulation::step_within`] or [`Simulation::replay_within`]: the
/// steps completed before it (which stay) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct StoppedAfter {
    /// Steps completed before the refused one.
    pub taken: u64,
    /// Why the step was refused.
    pub error: Error,
}

/// A sampled step under way: its own copy of the generator and the REINFORCE sum so far.
/// The run's generator and theta move only when it is done (and not if it is refused).
#[derive(Debug, Clone)]
struct Pending {
    rng: Generator,
    acc: Reinforce,
}

/// A recipe being replayed: the edits still to apply and the step count to reach.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    changes: Vec<(u64, Edit)>,
    next: usize,
    steps: u64,
    /// Log nothing while replaying (a run rebuilt by the timeline keeps the log it had).
    quiet: bool,
}

impl Replay {
    /// Steps left when the run's clock is at `clock`.
    pub fn remaining(&self, clock: u64) -> u64 {
        self.steps.saturating_sub(clock)
    }
    /// The step count the replay reaches.
    pub fn steps(&self) -> u64 {
        self.steps
    }
}

/// A policy-gradient run on one world.
#[derive(Debug, Clone)]
pub struct Simulation {
    world: World,
    features: Features,
    /// The features of the incompatible critic when they are a feature set.
    critic_phi: Option<Features>,
    optimal: f64,
    preset: Option<&'static Preset>,
    settings: Settings,
    theta: Vec<f64>,
    policy: Policy,
    eval: Evaluation,
    grad: Vec<f64>,
    rng: Generator,
    /// Steps since the start or the last reset (k of the step-size schedule).
    step: u64,
    /// Steps since the start, across resets (the clock of the recipe).
    clock: u64,
    reached: bool,
    last: Option<StepRecord>,
    /// g*, g_hat and the kept episodes of the last step (meaningful while `last` is set;
    /// reused buffers, so a step allocates nothing for them).
    last_grad: Vec<f64>,
    last_estimate: Vec<f64>,
    last_episodes: Episodes,
    history: History,
    events: VecDeque<Event>,
    events_total: u64,
    /// Settings at the start, and every edit since, for [`Simulation::recipe`].
    start: Settings,
    changes: Vec<(u64, Edit)>,
    /// A sampled step begun by [`Simulation::step_partial`] and not yet done.
    pending: Option<Pending>,
    /// The timeline's checkpoints, in clock order, every `checkpoint_every` clock ticks.
    checkpoints: Vec<Checkpoint>,
    checkpoint_every: u64,
    /// The starting settings before each edit folded into them (for undo before a step).
    start_undo: Vec<Settings>,
    /// The "Continue from here"s Undo can take back, oldest first (what each dropped).
    branches: Vec<Branch>,
    /// True while a quiet replay runs: nothing is logged.
    muted: bool,
    /// The curves of the latest segments before the last resets (the clock each began at,
    /// and its curve as the reset found it), so "Continue from here" to a step before a
    /// reset takes the curve from here and the run from a checkpoint, instead of replaying
    /// from the start (see `timeline.rs`). At most [`MAX_SEGMENTS`].
    segments: Vec<(u64, History)>,
    /// Steps this handle has taken in replays (a jump's or a branch's cost, for tests).
    replayed: u64,
}

/// Earlier segments whose curves a run keeps (one [`History`] each, a few tens of KB).
pub const MAX_SEGMENTS: usize = 8;

impl Simulation {
    /// A run on `world` with policy features `features`, from theta = 0 with `settings`.
    pub fn new(world: World, features: FeatureSet, settings: Settings) -> Result<Self> {
        settings.validate()?;
        let features = Features::new(features, &world);
        let theta = vec![0.0; features.dim()];
        let policy = policy_of(&world, &features, &settings, &theta)?;
        let eval = evaluate(&world, &policy)?;
        let grad = gradient_of(&world, &features, &settings, &policy, &eval);
        let optimal = optimal_return(&world);
        let critic_phi = critic_phi(settings.critic_features, &world);
        Ok(Simulation {
            optimal,
            preset: None,
            theta,
            policy,
            eval,
            grad,
            rng: generator(settings.seed),
            settings,
            features,
            critic_phi,
            world,
            step: 0,
            clock: 0,
            reached: false,
            last: None,
            last_grad: Vec::new(),
            last_estimate: Vec::new(),
            last_episodes: Episodes::default(),
            history: History::new(HISTORY_POINTS),
            events: VecDeque::new(),
            events_total: 0,
            start: settings,
            changes: Vec::new(),
            pending: None,
            checkpoints: Vec::new(),
            checkpoint_every: CHECKPOINT_EVERY,
            start_undo: Vec::new(),
            branches: Vec::new(),
            muted: false,
            segments: Vec::new(),
            replayed: 0,
        })
    }

    /// A run of the named preset; `seed` overrides the preset's.
    pub fn from_preset(name: &str, seed: Option<u64>) -> Result<Self> {
        let p = preset(name)?;
        let mut recipe = Recipe::fresh(Some(p));
        if let Some(seed) = seed {
            recipe.start.apply(Change::Seed(seed));
        }
        Simulation::from_recipe(&recipe)
    }

    /// Take one ascent step theta <- theta + alpha_k g_hat with the current settings (or
    /// finish the one [`Simulation::step_partial`] began: the same step).
    ///
    /// On error (a non-finite estimate, theta or solve) nothing changes, not even the generator.
    pub fn step(&mut self) -> Result<StepReport> {
        // One slice without a transition limit always finishes (K episodes are finite).
        loop {
            if let Progress::Done { report, .. } = self.step_partial(u64::MAX)? {
                return Ok(*report);
            }
        }
    }

    /// Take up to `n` steps within about `max_transitions` simulated transitions in all: whole
    /// steps while the budget lasts (each slice [`Simulation::step_partial`] with what is
    /// left), and a step the budget ends inside stays under way, to be carried on by a later
    /// call. Exact estimators simulate nothing, so only `n` bounds them.
    ///
    /// Why: a page takes cheap steps many to a call, and a step may grow dear without warning
    /// (a sampled estimate whose episodes lengthen as the policy changes); a budget in
    /// transitions stops the call inside such a step instead of after it. The steps are the
    /// same, bit for bit, as [`Simulation::step`]'s. On error the steps before the refused one
    /// stay (and are counted), and nothing of the refused step does.
    pub fn step_within(
        &mut self,
        n: u64,
        max_transitions: u64,
    ) -> std::result::Result<Within, StoppedAfter> {
        within_budget(n, max_transitions, |budget| {
            self.step_partial(budget).map(Some)
        })
    }

    /// Work on one step for at most about `max_transitions` simulated transitions: a sampled
    /// estimate runs whole episodes until this call has simulated at least that many (at
    /// least one episode), then returns [`Progress::Working`]; the call that samples the last
    /// episode takes the step. Exact estimators take the step in one call.
    ///
    /// Why: a page keeps each frame short by slicing a long step. The slices draw from a
    /// copy of the generator in episode order, so the step is the same, bit for bit, as
    /// [`Simulation::step`], however it is sliced. Until it is done the run is as before it
    /// (theta, generator, log, recipe), and any edit (a setting, a reset, a new sample, a
    /// replay) discards it first. On error nothing changes and the step under way is dropped.
    pub fn step_partial(&mut self, max_transitions: u64) -> Result<Progress> {
        let s = self.settings;
        if let Some(learner) = s.critic.learner() {
            // One episode of TD updates (at most H transitions): cheap enough to take whole.
            self.pending = None;
            let mut rng = self.rng.clone();
            let mut w = self.theta.clone();
            let alpha = s.step_size(self.step);
            let opts = LearnerOptions {
                alpha,
                epsilon: s.epsilon,
                horizon: s.horizon,
            };
            let transitions =
                learn_episode(learner, &self.world, &self.features, &mut w, opts, &mut rng)?;
            let update = w.iter().zip(&self.theta).map(|(a, b)| a - b).collect();
            let report = self.commit(w, update, None, alpha, rng, Episodes::default())?;
            return Ok(Progress::Done {
                report: Box::new(report),
                transitions: transitions as u64,
            });
        }
        if !s.critic.is_sampled() {
            self.pending = None;
            let mut rng = self.rng.clone();
            let est = estimate(
                s.critic,
                self.oracle(),
                self.basis(),
                s.sample_options(),
                &mut rng,
            );
            let report = self.take_step(est, rng, Episodes::default())?;
            return Ok(Progress::Done {
                report: Box::new(report),
                transitions: 0,
            });
        }
        let pending = self.pending.take();
        let sampler = self.sampler();
        let mut pending = match pending {
            Some(p) => p,
            None => Pending {
                rng: self.rng.clone(),
                acc: Reinforce::for_critic(s.critic, sampler, s.sample_options()),
            },
        };
        let before = pending.acc.transitions();
        let done = pending.acc.run(sampler, max_transitions, &mut pending.rng);
        let transitions = pending.acc.transitions() - before;
        if !done {
            let progress = Progress::Working {
                episodes: pending.acc.episodes_done(),
                of: pending.acc.episodes(),
                transitions,
            };
            self.pending = Some(pending);
            return Ok(progress);
        }
        let episodes = pending.acc.take_episodes();
        let mut est = pending.acc.estimate(sampler);
        // The readout (not the estimator) compares a sampled critic with the exact A.
        if let Some(fit) = &mut est.fit {
            fit.error = relative_error(&self.world, &self.policy, &self.eval, &fit.f);
        }
        let report = self.take_step(est, pending.rng, episodes)?;
        Ok(Progress::Done {
            report: Box::new(report),
            transitions,
        })
    }

    /// The sampled step under way, as (episodes sampled, K), or `None`.
    pub fn pending_step(&self) -> Option<(usize, usize)> {
        self.pending
            .as_ref()
            .map(|p| (p.acc.episodes_done(), p.acc.episodes()))
    }

    /// Drop the sampled step under way, if any (the run is exactly as before it began);
    /// returns whether there was one.
    pub fn cancel_step(&mut self) -> bool {
        self.pending.take().is_some()
    }

    /// Solve the policy theta stands for under the current settings again (after a change
    /// of how theta is read); on error nothing changes.
    fn resolve(&mut self) -> Result<()> {
        let policy = policy_of(&self.world, &self.features, &self.settings, &self.theta)?;
        let eval = evaluate(&self.world, &policy)?;
        self.grad = gradient_of(&self.world, &self.features, &self.settings, &policy, &eval);
        self.policy = policy;
        self.eval = eval;
        Ok(())
    }

    /// What the sampling estimator sees now (the value baseline when it is on).
    fn sampler(&self) -> Sampler<'_> {
        Sampler {
            world: &self.world,
            features: &self.features,
            policy: &self.policy,
            // Only REINFORCE may subtract the exact V; an actor-critic sees samples alone.
            baseline: (self.settings.critic == Critic::Sampled && self.settings.baseline)
                .then_some(self.eval.v.as_slice()),
        }
    }

    /// theta <- theta + alpha_k g_hat with the estimate `est`, drawn with `rng` (which
    /// becomes the run's generator) from `episodes` (kept for drawing). On error nothing
    /// changes.
    fn take_step(
        &mut self,
        est: Estimate,
        rng: Generator,
        episodes: Episodes,
    ) -> Result<StepReport> {
        if est.g_hat.iter().any(|x| !x.is_finite()) {
            return Err(Error::NonFinite("the gradient estimate"));
        }
        let alpha = self.settings.step_size(self.step);
        let theta: Vec<f64> = self
            .theta
            .iter()
            .zip(&est.g_hat)
            .map(|(t, g)| t + alpha * g)
            .collect();
        let critic_error = est.fit.as_ref().and_then(|f| f.error);
        self.commit(theta, est.g_hat, critic_error, alpha, rng, episodes)
    }

    /// Move to `theta` (a step of size `alpha` whose direction was `g_hat`), solving its
    /// policy exactly, and record the step; `rng` becomes the run's generator. On error
    /// nothing changes.
    fn commit(
        &mut self,
        theta: Vec<f64>,
        g_hat: Vec<f64>,
        critic_error: Option<f64>,
        alpha: f64,
        rng: Generator,
        episodes: Episodes,
    ) -> Result<StepReport> {
        let s = self.settings;
        let policy = policy_of(&self.world, &self.features, &s, &theta)?;
        let eval = evaluate(&self.world, &policy)?;
        let record = StepRecord {
            step: self.step,
            ret: self.eval.j,
            alignment: cosine(&g_hat, &self.grad),
            grad_norm: norm(&self.grad),
            critic: s.critic,
            critic_error,
            step_size: alpha,
        };
        let grad = gradient_of(&self.world, &self.features, &s, &policy, &eval);
        let old_theta = std::mem::replace(&mut self.theta, theta);
        let old_grad = std::mem::replace(&mut self.grad, grad);
        let old_policy = std::mem::replace(&mut self.policy, policy);
        self.last_grad.clone_from(&old_grad);
        self.last_estimate.clone_from(&g_hat);
        self.last_episodes = episodes;
        self.eval = eval;
        self.rng = rng;
        self.step += 1;
        self.clock += 1;
        self.last = Some(record);
        self.history.push(Point {
            step: record.step,
            ret: record.ret,
            alignment: record.alignment,
        });
        if !self.reached && near_optimal(self.eval.j, self.optimal) {
            self.reached = true;
            self.log(EventKind::ReachedOptimal {
                ret: self.eval.j,
                optimal: self.optimal,
            });
        }
        self.checkpoint();
        Ok(StepReport {
            record,
            theta: old_theta,
            grad: old_grad,
            estimate: g_hat,
            policy: old_policy.probs().to_vec(),
        })
    }

    /// What the exact estimators see now.
    fn oracle(&self) -> Oracle<'_> {
        Oracle {
            world: &self.world,
            features: &self.features,
            policy: &self.policy,
            eval: &self.eval,
            grad: &self.grad,
        }
    }

    /// The basis the current estimator's critic is fit on (the score of the policy's
    /// features for compatible, unweighted and natural; the incompatible critic's own), or
    /// `None` for estimators without a critic.
    pub fn critic_basis(&self) -> Option<Basis<'_>> {
        match self.settings.critic {
            Critic::True | Critic::Sampled | Critic::Sarsa | Critic::QLearning => None,
            Critic::Compatible
            | Critic::Natural
            | Critic::Unweighted
            | Critic::SampledCompatible
            | Critic::SampledNatural => Some(Basis::Score(&self.features)),
            Critic::Incompatible => Some(self.basis()),
        }
    }

    /// The incompatible critic's basis now.
    fn basis(&self) -> Basis<'_> {
        match &self.critic_phi {
            Some(f) => Basis::Phi(f),
            None => Basis::Axes,
        }
    }

    /// The critic the current estimator would fit at the current theta (the one the next
    /// step uses), or `None` for estimators without one.
    pub fn critic_fit(&self) -> Option<CriticFit> {
        let o = self.oracle();
        let (basis, weighting) = match self.settings.critic {
            // A sample-based critic exists only after its episodes: none to show beforehand.
            Critic::True
            | Critic::Sampled
            | Critic::SampledCompatible
            | Critic::SampledNatural
            | Critic::Sarsa
            | Critic::QLearning => return None,
            Critic::Compatible | Critic::Natural => (Basis::Score(o.features), Weighting::OnPolicy),
            Critic::Incompatible => (self.basis(), Weighting::OnPolicy),
            Critic::Unweighted => (Basis::Score(o.features), Weighting::Uniform),
        };
        Some(fit_critic(basis, weighting, o.world, o.policy, o.eval))
    }

    /// Take up to `n` steps; stops at the first refused step and returns its error
    /// (the steps before it are kept).
    pub fn run(&mut self, n: u64) -> Result<()> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// theta back to 0, the step count to 0, the generator back to the start of its seed.
    /// The run's description keeps everything before it (a link replays through the reset).
    pub fn reset(&mut self) {
        // The clock the ending segment began at (its curve is kept for the timeline).
        let begun = self.clock - self.step;
        self.pending = None;
        // theta = 0 is finite and the world is valid, so this cannot fail; the old state
        // stays if it somehow does.
        let _ = self.set_theta(vec![0.0; self.features.dim()]);
        self.rng = generator(self.settings.seed);
        self.step = 0;
        self.reached = false;
        self.last = None;
        let old = std::mem::replace(&mut self.history, History::new(HISTORY_POINTS));
        self.segments.push((begun, old));
        if self.segments.len() > MAX_SEGMENTS {
            self.segments.remove(0);
        }
        self.record(Edit::Reset);
        self.log(EventKind::Reset);
    }

    /// theta and what follows from it (pi, the exact solve, g*); on error nothing changes.
    fn set_theta(&mut self, theta: Vec<f64>) -> Result<()> {
        let policy = policy_of(&self.world, &self.features, &self.settings, &theta)?;
        let eval = evaluate(&self.world, &policy)?;
        self.grad = gradient_of(&self.world, &self.features, &self.settings, &policy, &eval);
        self.policy = policy;
        self.eval = eval;
        self.theta = theta;
        Ok(())
    }

    /// Reseed the episode stream (theta and the step count stay).
    pub fn new_sample(&mut self, seed: u64) -> Result<()> {
        Change::new(
            crate::settings::Knob::Seed,
            crate::settings::Value::Number(seed as f64),
        )?;
        self.pending = None;
        self.settings.seed = seed;
        self.rng = generator(seed);
        self.record(Edit::Set(Change::Seed(seed)));
        self.log(EventKind::NewSample { seed });
        Ok(())
    }

    /// Turn one knob; takes effect on the next step. The value is checked against the knob
    /// table; an unchanged value records nothing. A seed always restarts the episode stream.
    /// A valid change drops the sampled step under way, if any.
    pub fn set(&mut self, change: Change) -> Result<()> {
        let knob = change.knob();
        let change = Change::new(knob, change.value())?;
        // A step under way was sampled with the old settings: it is dropped, even when the
        // value turns out unchanged (the run is then exactly as if it never began).
        self.pending = None;
        if let Change::Seed(seed) = change {
            return self.new_sample(seed);
        }
        let from = self.settings.get(knob);
        let before = self.settings;
        if !self.settings.apply(change) {
            return Ok(());
        }
        // A learner reads theta as action values and acts epsilon-greedily in them; a
        // gradient run reads it as the softmax's logits: re-solve when the reading changes.
        let reads = |s: &Settings| s.critic.learner().map(|_| s.epsilon.to_bits());
        if reads(&before) != reads(&self.settings) {
            if let Err(e) = self.resolve() {
                self.settings = before;
                return Err(e);
            }
        }
        if let Change::CriticFeatures(b) = change {
            self.critic_phi = critic_phi(b, &self.world);
        }
        self.record(Edit::Set(change));
        self.changed(knob.spec().label, value_text(from), change.text());
        Ok(())
    }

    /// Record an edit for the recipe. Before the first step an edit is folded into the
    /// starting settings; two edits of one knob at the same step (a slider drag) become one.
    ///
    /// An edit never merges into one made before the last "Continue from here" (it is
    /// recorded beside it), so Undo takes back what came after the Continue first, whole,
    /// and then the Continue itself.
    fn record(&mut self, edit: Edit) {
        let (kept, kept_start) = self
            .branches
            .last()
            .map_or((0, 0), |b| (b.kept(), b.kept_start()));
        if self.clock == 0 {
            if let Edit::Set(c) = edit {
                let before = self.start;
                // A second change of one knob before the first step is one change, as in the
                // recipe: undo goes back past both.
                let since = self.start_undo.len() > kept_start;
                let merges = since
                    && self.start_undo.last().is_some_and(|prev| {
                        let mut p = *prev;
                        p.apply(c);
                        p == {
                            let mut now = before;
                            now.apply(c);
                            now
                        }
                    });
                if self.start.apply(c) && !merges {
                    self.start_undo.push(before);
                }
            }
            return;
        }
        let same_step = self.changes[kept.min(self.changes.len())..]
            .iter()
            .rev()
            .take_while(|(at, e)| *at == self.clock && *e != Edit::Reset);
        let mut replace = None;
        for (i, (_, e)) in same_step.enumerate() {
            if let (Edit::Set(old), Edit::Set(new)) = (e, edit) {
                if old.knob() == new.knob() {
                    replace = Some(self.changes.len() - 1 - i);
                    break;
                }
            }
        }
        // Two resets in a row at one step are one reset.
        if edit == Edit::Reset && self.changes.last() == Some(&(self.clock, Edit::Reset)) {
            return;
        }
        match replace {
            Some(i) => self.changes[i].1 = edit,
            None => self.changes.push((self.clock, edit)),
        }
    }

    /// What fixes this run's state: replay it with [`Simulation::from_recipe`].
    pub fn recipe(&self) -> Recipe {
        Recipe {
            preset: self.preset.map(|p| p.name),
            world: self.world.spec().clone(),
            features: self.features.set(),
            start: self.start,
            changes: self.changes.clone(),
            steps: self.clock,
        }
    }

    /// Rebuild a run by replaying its recipe: the same bits as the original, generator
    /// included. Fails on an invalid recipe or a refused step.
    pub fn from_recipe(recipe: &Recipe) -> Result<Self> {
        let (mut sim, mut replay) = Simulation::start_replay(recipe)?;
        sim.replay(&mut replay, u64::MAX)?;
        Ok(sim)
    }

    /// Begin replaying a recipe a few steps at a time (so a page can stay responsive): the
    /// run at its start, and the replay to pass to [`Simulation::replay`].
    pub fn start_replay(recipe: &Recipe) -> Result<(Self, Replay)> {
        recipe.validate()?;
        let world = World::new(recipe.world.clone())?;
        let mut sim = Simulation::new(world, recipe.features, recipe.start)?;
        if let Some(name) = recipe.preset {
            let p = preset(name)?;
            sim.preset = Some(p);
            sim.log(EventKind::Loaded {
                title: p.title,
                seed: recipe.start.seed,
            });
        }
        let mut replay = Replay {
            changes: recipe.changes.clone(),
            next: 0,
            steps: recipe.steps,
            quiet: false,
        };
        sim.apply_due(&mut replay)?;
        Ok((sim, replay))
    }

    /// Take up to `max_steps` more steps of a replay, applying each edit at its step;
    /// returns how many steps remain (0 when the replay is done).
    pub fn replay(&mut self, replay: &mut Replay, max_steps: u64) -> Result<u64> {
        self.pending = None;
        self.muted = replay.quiet;
        let mut taken = 0;
        let mut run = || {
            while self.clock < replay.steps && taken < max_steps {
                self.step()?;
                taken += 1;
                self.replayed += 1;
                self.apply_due(replay)?;
            }
            Ok(())
        };
        let done = run();
        self.muted = false;
        done.map(|()| replay.remaining(self.clock))
    }

    /// Take up to `n` more steps of a replay within about `max_transitions` simulated
    /// transitions in all, as [`Simulation::step_within`] takes a run's: each edit at its step,
    /// whole steps while the budget lasts, the step the budget ends inside left under way. The
    /// state after the replay equals [`Simulation::replay`]'s, bit for bit, however it is cut.
    pub fn replay_within(
        &mut self,
        replay: &mut Replay,
        n: u64,
        max_transitions: u64,
    ) -> std::result::Result<Within, StoppedAfter> {
        self.muted = replay.quiet;
        let done = within_budget(n, max_transitions, |budget| {
            let progress = self.replay_slice(replay, budget)?;
            if let Some(Progress::Done { .. }) = progress {
                self.replayed += 1;
            }
            Ok(progress)
        });
        self.muted = false;
        done
    }

    /// Work on a replay for about `max_transitions` simulated transitions, at most one step
    /// a call: the edits due at the current clock first (as [`Simulation::replay`] applies
    /// them), then the replay's next step is begun or carried on with
    /// [`Simulation::step_partial`], and when it is done the edits timed after it. Returns
    /// `None` when the replay has no step left (nothing is done), else the step's
    /// [`Progress`]. The state after the last step equals [`Simulation::replay`]'s, bit for
    /// bit, however it is sliced.
    ///
    /// Why: a replay of steps that each cost seconds (K = 1000 episodes of H = 10 000) would
    /// block a page for a whole step per frame; in slices it can draw between them. Edits
    /// never fall inside a step under way, since the clock moves only when a step is done.
    /// On error nothing of the refused step stays (the steps before it do).
    pub fn replay_partial(
        &mut self,
        replay: &mut Replay,
        max_transitions: u64,
    ) -> Result<Option<Progress>> {
        self.muted = replay.quiet;
        let done = self.replay_slice(replay, max_transitions);
        self.muted = false;
        done
    }

    fn replay_slice(
        &mut self,
        replay: &mut Replay,
        max_transitions: u64,
    ) -> Result<Option<Progress>> {
        // Edits due now were applied when the clock got here; this is for a replay handed
        // in fresh. An edit drops a step under way, which then begins anew after it.
        self.apply_due(replay)?;
        if self.clock >= replay.steps {
            return Ok(None);
        }
        let progress = self.step_partial(max_transitions)?;
        if let Progress::Done { .. } = progress {
            self.apply_due(replay)?;
        }
        Ok(Some(progress))
    }

    /// Steps this handle has taken in replays since it was made: after
    /// [`Simulation::branch`], the steps the branch replayed.
    pub fn replayed(&self) -> u64 {
        self.replayed
    }

    /// Apply the replay's edits timed at the current clock.
    fn apply_due(&mut self, replay: &mut Replay) -> Result<()> {
        while let Some(&(at, edit)) = replay.changes.get(replay.next) {
            if at != self.clock {
                break;
            }
            self.apply(edit)?;
            replay.next += 1;
        }
        Ok(())
    }

    /// Apply one edit through its setter (so it is logged and recorded again).
    pub fn apply(&mut self, edit: Edit) -> Result<()> {
        match edit {
            Edit::Set(c) => self.set(c),
            Edit::Reset => {
                self.reset();
                Ok(())
            }
        }
    }

    /// Log a change of `setting`; a second change of it at the same step, with nothing logged
    /// between, replaces the first (keeping its `from`) as a new event marked `merges`, so a
    /// reader of new events sees it and knows to replace its last line.
    fn changed(&mut self, setting: &'static str, from: String, to: String) {
        if self.muted {
            return;
        }
        let step = self.step;
        let first_from = match self.events.back() {
            Some(Event {
                step: at,
                kind:
                    EventKind::Changed {
                        setting: s, from, ..
                    },
                ..
            }) if *at == step && *s == setting => Some(from.clone()),
            _ => None,
        };
        let merges = first_from.is_some();
        if merges {
            self.events.pop_back();
        }
        let from = first_from.unwrap_or(from);
        self.log(EventKind::Changed { setting, from, to });
        if let Some(e) = self.events.back_mut() {
            e.merges = merges;
        }
    }

    fn log(&mut self, kind: EventKind) {
        if self.muted {
            return;
        }
        if self.events.len() == EVENT_LOG_LEN {
            self.events.pop_front();
        }
        self.events.push_back(Event {
            step: self.step,
            kind,
            merges: false,
        });
        self.events_total += 1;
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }
    /// The preset this run was loaded from, if any.
    pub fn preset(&self) -> Option<&'static Preset> {
        self.preset
    }
    /// The current settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }
    /// The policy's features.
    pub fn features(&self) -> &Features {
        &self.features
    }
    /// theta in R^K (`theta[s * 4 + a]` for tabular features).
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }
    /// pi_theta.
    pub fn policy(&self) -> &Policy {
        &self.policy
    }
    /// The exact evaluation of the current policy.
    pub fn evaluation(&self) -> &Evaluation {
        &self.eval
    }
    /// g*(theta) at the current theta.
    pub fn gradient(&self) -> &[f64] {
        &self.grad
    }
    /// J(theta) now.
    pub fn ret(&self) -> f64 {
        self.eval.j
    }
    /// J* of the world.
    pub fn optimal_return(&self) -> f64 {
        self.optimal
    }
    /// Steps taken since the start or the last reset.
    pub fn step_count(&self) -> u64 {
        self.step
    }
    /// Steps since the start, across resets.
    pub fn clock(&self) -> u64 {
        self.clock
    }
    /// True once J has come within 1% of J*.
    pub fn reached_optimal(&self) -> bool {
        self.reached
    }
    /// The last step's record.
    pub fn last_record(&self) -> Option<&StepRecord> {
        self.last.as_ref()
    }
    /// The last step as it was taken (from theta_k to the current theta): its record, g*
    /// and g_hat at theta_k, and the episodes it sampled; `None` before the first step and
    /// after a reset. The page draws it ("Show the step"); `pglab run --trace` prints the
    /// same vectors as the line of step k.
    pub fn last_step(&self) -> Option<LastStep<'_>> {
        self.last.as_ref().map(|record| LastStep {
            record,
            grad: &self.last_grad,
            estimate: &self.last_estimate,
            episodes: &self.last_episodes,
        })
    }
    /// The bounded return curve of the steps taken.
    pub fn history(&self) -> &History {
        &self.history
    }
    /// The curves of the segments before the last resets that the run keeps (at most
    /// [`MAX_SEGMENTS`], oldest first), each with the clock it began at: the return curve
    /// draws them on the run's clock, left of the current one.
    pub fn earlier_curves(&self) -> impl Iterator<Item = (u64, &History)> {
        self.segments.iter().map(|(begun, h)| (*begun, h))
    }
    /// The clock the current segment began at (0, or the last reset's).
    pub fn segment_start(&self) -> u64 {
        self.clock - self.step
    }
    /// The edits of the recipe on the curves drawn (the kept earlier segments' and the
    /// current one's), each at the clock it came before (a reset at the clock its segment
    /// begins).
    pub fn run_marks(&self) -> impl Iterator<Item = (u64, Edit)> + '_ {
        let from = self
            .segments
            .first()
            .map_or(self.segment_start(), |(begun, _)| *begun);
        self.changes
            .iter()
            .filter(move |(at, _)| *at >= from)
            .copied()
    }
    /// The edits of the recipe since the last reset (or the start), each with the step of the
    /// current curve it came before: where the return curve marks a control change. The
    /// reset that began the curve is at step 0; edits made before the first step are part of
    /// the starting settings and have no mark.
    pub fn marks(&self) -> impl Iterator<Item = (u64, Edit)> + '_ {
        let begun = self.clock - self.step;
        self.changes
            .iter()
            .filter(move |(at, _)| *at >= begun)
            .map(move |&(at, e)| (at - begun, e))
    }
    /// The kept events, oldest first.
    pub fn events(&self) -> impl Iterator<Item = &Event> {
        self.events.iter()
    }
    /// How many events have been logged in all (the log keeps the last 200).
    pub fn events_total(&self) -> u64 {
        self.events_total
    }
}

/// The features an incompatible critic on `basis` needs built (none for the axes).
/// The policy theta stands for: softmax(theta . phi) for the gradient's estimators, the
/// epsilon-greedy policy of the action values theta . phi for a value-based learner.
fn policy_of(
    world: &World,
    features: &Features,
    settings: &Settings,
    theta: &[f64],
) -> Result<Policy> {
    match settings.critic.learner() {
        Some(_) => Ok(epsilon_greedy(world, features, theta, settings.epsilon)),
        None => Policy::new(world, features, theta),
    }
}

/// g*(theta) (Theorem 1) for a softmax policy; for a learner's epsilon-greedy policy, which
/// is no differentiable function of theta, zero (so no step of it has an alignment).
fn gradient_of(
    world: &World,
    features: &Features,
    settings: &Settings,
    policy: &Policy,
    eval: &Evaluation,
) -> Vec<f64> {
    match settings.critic.learner() {
        Some(_) => vec![0.0; features.dim()],
        None => policy_gradient(world, features, policy, eval),
    }
}

fn critic_phi(basis: CriticBasis, world: &World) -> Option<Features> {
    match basis {
        CriticBasis::Axes => None,
        CriticBasis::Set(f) => Some(Features::new(f, world)),
    }
}
