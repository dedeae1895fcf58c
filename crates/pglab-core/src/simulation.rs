//! A run: theta, the live settings, one exact solve per step, the event log and a bounded
//! history. The simulation never holds a non-finite theta: a step that would produce one is
//! refused and the last good state kept.

use std::collections::VecDeque;

use crate::error::{Error, Result};
use crate::estimators::{cosine, estimate, norm, Critic, Exact};
use crate::exact::{evaluate, optimal_return, policy_gradient, Evaluation};
use crate::history::{History, Point};
use crate::policy::Policy;
use crate::preset::{preset, Preset};
use crate::recipe::{Change, Recipe};
use crate::rng::{generator, Generator};
use crate::settings::{check_alpha, check_episodes, check_horizon, Settings};
use crate::world::{World, N_ACTIONS};

/// Points kept on the return curve, however long the run.
pub const HISTORY_POINTS: usize = 1024;
/// Events kept in the log (older ones are dropped; the count of all is kept).
pub const EVENT_LOG_LEN: usize = 200;
/// "Reaching optimal" means J >= 0.99 J*.
pub const OPTIMAL_FRACTION: f64 = 0.99;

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
    /// J reached 0.99 J* for the first time.
    ReachedOptimal {
        /// J at that step.
        ret: f64,
        /// J*.
        optimal: f64,
    },
    /// A control changed.
    Changed {
        /// Which setting.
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
}

/// One log line: at which step, and what.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// The step count when it happened.
    pub step: u64,
    /// What happened.
    pub kind: EventKind,
}

impl Event {
    /// A sentence for the log.
    pub fn message(&self) -> String {
        match &self.kind {
            EventKind::Loaded { title, seed } => {
                format!("Loaded \u{201c}{title}\u{201d} (seed {seed})")
            }
            EventKind::ReachedOptimal { ret, optimal } => {
                format!("Reached optimal: J = {ret:.4}, at least 99% of J* = {optimal:.4}")
            }
            EventKind::Changed { setting, from, to } => format!("{setting}: {from} \u{2192} {to}"),
            EventKind::Reset => "Reset: theta back to 0 (uniform policy)".to_string(),
            EventKind::NewSample { seed } => format!("New sample: seed {seed}"),
        }
    }
}

/// A policy-gradient run on one world.
#[derive(Debug, Clone)]
pub struct Simulation {
    world: World,
    optimal: f64,
    preset: Option<&'static Preset>,
    settings: Settings,
    theta: Vec<f64>,
    policy: Policy,
    eval: Evaluation,
    grad: Vec<f64>,
    rng: Generator,
    step: u64,
    reached: bool,
    last: Option<StepRecord>,
    history: History,
    events: VecDeque<Event>,
    events_total: u64,
    /// Settings at step 0, and every change since, for [`Simulation::recipe`].
    start: Settings,
    changes: Vec<(u64, Change)>,
}

impl Simulation {
    /// A run on `world` from theta = 0 with `settings`.
    pub fn new(world: World, settings: Settings) -> Result<Self> {
        settings.validate()?;
        let theta = vec![0.0; world.n_states() * N_ACTIONS];
        let policy = Policy::from_theta(&world, &theta)?;
        let eval = evaluate(&world, &policy)?;
        let grad = policy_gradient(&world, &policy, &eval);
        let optimal = optimal_return(&world);
        Ok(Simulation {
            optimal,
            preset: None,
            theta,
            policy,
            eval,
            grad,
            rng: generator(settings.seed),
            settings,
            world,
            step: 0,
            reached: false,
            last: None,
            history: History::new(HISTORY_POINTS),
            events: VecDeque::new(),
            events_total: 0,
            start: settings,
            changes: Vec::new(),
        })
    }

    /// A run of the named preset on the classic world; `seed` overrides the preset's.
    pub fn from_preset(name: &str, seed: Option<u64>) -> Result<Self> {
        let p = preset(name)?;
        let mut settings = p.settings;
        if let Some(seed) = seed {
            settings.seed = seed;
        }
        let mut sim = Simulation::new(World::classic(), settings)?;
        sim.preset = Some(p);
        sim.log(EventKind::Loaded {
            title: p.title,
            seed: settings.seed,
        });
        Ok(sim)
    }

    /// Take one ascent step theta <- theta + alpha g_hat with the current settings.
    ///
    /// On error (a non-finite estimate, theta or solve) nothing changes, not even the generator.
    pub fn step(&mut self) -> Result<StepReport> {
        let s = self.settings;
        let mut rng = self.rng.clone();
        let exact = Exact {
            world: &self.world,
            policy: &self.policy,
            eval: &self.eval,
        };
        let est = estimate(s.critic, exact, s.sample_options(), &mut rng);
        if est.g_hat.iter().any(|x| !x.is_finite()) {
            return Err(Error::NonFinite("the gradient estimate"));
        }
        let theta: Vec<f64> = self
            .theta
            .iter()
            .zip(&est.g_hat)
            .map(|(t, g)| t + s.alpha * g)
            .collect();
        let policy = Policy::from_theta(&self.world, &theta)?;
        let eval = evaluate(&self.world, &policy)?;
        let record = StepRecord {
            step: self.step,
            ret: self.eval.j,
            alignment: cosine(&est.g_hat, &self.grad),
            grad_norm: norm(&self.grad),
            critic: s.critic,
        };
        let grad = policy_gradient(&self.world, &policy, &eval);
        let old_theta = std::mem::replace(&mut self.theta, theta);
        let old_grad = std::mem::replace(&mut self.grad, grad);
        self.policy = policy;
        self.eval = eval;
        self.rng = rng;
        self.step += 1;
        self.last = Some(record);
        self.history.push(Point {
            step: record.step,
            ret: record.ret,
            alignment: record.alignment,
        });
        if !self.reached && self.eval.j >= OPTIMAL_FRACTION * self.optimal {
            self.reached = true;
            self.log(EventKind::ReachedOptimal {
                ret: self.eval.j,
                optimal: self.optimal,
            });
        }
        Ok(StepReport {
            record,
            theta: old_theta,
            grad: old_grad,
            estimate: est.g_hat,
        })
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
    pub fn reset(&mut self) {
        self.theta.iter_mut().for_each(|t| *t = 0.0);
        // theta = 0 is finite and the world is valid, so these cannot fail; keep the old
        // state if they somehow do.
        if let Ok(policy) = Policy::from_theta(&self.world, &self.theta) {
            if let Ok(eval) = evaluate(&self.world, &policy) {
                self.grad = policy_gradient(&self.world, &policy, &eval);
                self.policy = policy;
                self.eval = eval;
            }
        }
        self.rng = generator(self.settings.seed);
        self.step = 0;
        self.reached = false;
        self.last = None;
        self.history.clear();
        self.start = self.settings;
        self.changes.clear();
        self.log(EventKind::Reset);
    }

    /// Reseed the episode stream (theta and the step count stay).
    pub fn new_sample(&mut self, seed: u64) {
        self.settings.seed = seed;
        self.rng = generator(seed);
        self.record(Change::Seed(seed));
        self.log(EventKind::NewSample { seed });
    }

    /// Switch the estimator; takes effect on the next step.
    pub fn set_critic(&mut self, critic: Critic) {
        if critic != self.settings.critic {
            let from = self.settings.critic.name().to_string();
            self.settings.critic = critic;
            self.record(Change::Critic(critic));
            self.changed("critic", from, critic.name().to_string());
        }
    }

    /// Turn the value baseline on or off.
    pub fn set_baseline(&mut self, on: bool) {
        if on != self.settings.baseline {
            self.settings.baseline = on;
            self.record(Change::Baseline(on));
            self.changed("baseline", on_off(!on).into(), on_off(on).into());
        }
    }

    /// Set the step size alpha (finite, in (0, 1e6]).
    pub fn set_alpha(&mut self, alpha: f64) -> Result<()> {
        check_alpha(alpha)?;
        if alpha != self.settings.alpha {
            let from = self.settings.alpha.to_string();
            self.settings.alpha = alpha;
            self.record(Change::Alpha(alpha));
            self.changed("step size", from, alpha.to_string());
        }
        Ok(())
    }

    /// Set K, episodes per sampled estimate (1..=10000).
    pub fn set_episodes(&mut self, k: usize) -> Result<()> {
        check_episodes(k)?;
        if k != self.settings.episodes {
            let from = self.settings.episodes.to_string();
            self.settings.episodes = k;
            self.record(Change::Episodes(k));
            self.changed("episodes", from, k.to_string());
        }
        Ok(())
    }

    /// Set H, the episode cut (1..=10000).
    pub fn set_horizon(&mut self, h: usize) -> Result<()> {
        check_horizon(h)?;
        if h != self.settings.horizon {
            let from = self.settings.horizon.to_string();
            self.settings.horizon = h;
            self.record(Change::Horizon(h));
            self.changed("horizon", from, h.to_string());
        }
        Ok(())
    }

    fn record(&mut self, change: Change) {
        self.changes.push((self.step, change));
    }

    /// What fixes this run's state: replay it with [`Simulation::from_recipe`].
    pub fn recipe(&self) -> Recipe {
        Recipe {
            preset: self.preset.map(|p| p.name),
            start: self.start,
            changes: self.changes.clone(),
            steps: self.step,
        }
    }

    /// Rebuild a run by replaying its recipe on the classic world: the same bits as the
    /// original, generator included. Fails on an invalid recipe or a refused step.
    pub fn from_recipe(recipe: &Recipe) -> Result<Self> {
        recipe.validate()?;
        let mut sim = match recipe.preset {
            Some(name) => {
                let mut sim = Simulation::from_preset(name, Some(recipe.start.seed))?;
                sim.settings = recipe.start;
                sim.start = recipe.start;
                sim
            }
            None => Simulation::new(World::classic(), recipe.start)?,
        };
        let mut pending = recipe.changes.iter().peekable();
        for k in 0..=recipe.steps {
            while let Some(&(_, change)) = pending.next_if(|(at, _)| *at == k) {
                sim.apply(change)?;
            }
            if k < recipe.steps {
                sim.step()?;
            }
        }
        Ok(sim)
    }

    /// Apply one change through its setter (so it is logged and recorded again).
    pub fn apply(&mut self, change: Change) -> Result<()> {
        match change {
            Change::Critic(c) => self.set_critic(c),
            Change::Baseline(b) => self.set_baseline(b),
            Change::Alpha(a) => self.set_alpha(a)?,
            Change::Episodes(k) => self.set_episodes(k)?,
            Change::Horizon(h) => self.set_horizon(h)?,
            Change::Seed(s) => self.new_sample(s),
        }
        Ok(())
    }

    fn changed(&mut self, setting: &'static str, from: String, to: String) {
        self.log(EventKind::Changed { setting, from, to });
    }

    fn log(&mut self, kind: EventKind) {
        if self.events.len() == EVENT_LOG_LEN {
            self.events.pop_front();
        }
        self.events.push_back(Event {
            step: self.step,
            kind,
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
    /// theta, `theta[s * 4 + a]`.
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
    /// True once J has reached 0.99 J*.
    pub fn reached_optimal(&self) -> bool {
        self.reached
    }
    /// The last step's record.
    pub fn last_record(&self) -> Option<&StepRecord> {
        self.last.as_ref()
    }
    /// The bounded return curve of the steps taken.
    pub fn history(&self) -> &History {
        &self.history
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

fn on_off(b: bool) -> &'static str {
    if b {
        "on"
    } else {
        "off"
    }
}
