//! The knobs a person can turn while a run goes on, declared once.
//!
//! [`KNOBS`] names every knob with its link key, label, help and accepted values; the page
//! builds its controls from it, the command line and the link codec check values with it, and
//! an error message quotes it. A [`Change`] is one knob set to one value.

use crate::critic::CriticBasis;
use crate::error::{Error, Result};
use crate::estimators::{Critic, SampleOptions};
use crate::json;

/// Smallest step size accepted: the step-size slider's left end, so every value a link or a
/// file may carry is one the slider can show (below it a run barely moves in 100,000 steps).
pub const MIN_ALPHA: f64 = 0.1;
/// Largest step size accepted, the slider's right end (larger steps only overflow theta or
/// make a policy that never ends).
pub const MAX_ALPHA: f64 = 1000.0;
/// Most episodes per sampled estimate.
pub const MAX_EPISODES: usize = 10_000;
/// Longest episode cut.
pub const MAX_HORIZON: usize = 10_000;
/// The default episode cut H: gamma^200 = 7e-10 for gamma = 0.9, far below sampling noise.
pub const DEFAULT_HORIZON: usize = 200;
/// The learners' default exploration rate.
pub const DEFAULT_EPSILON: f64 = 0.1;
/// Largest seed: every whole number below 2^53 is exact in a JavaScript number.
pub const MAX_SEED: u64 = (1 << 53) - 1;

/// How the step size evolves (Theorem 3 asks for alpha_k -> 0 with sum alpha_k = infinity).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Schedule {
    /// alpha_k = alpha.
    Constant,
    /// alpha_k = alpha / (1 + k / tau).
    Shrinking,
}

impl Schedule {
    /// The short name.
    pub fn name(self) -> &'static str {
        match self {
            Schedule::Constant => "constant",
            Schedule::Shrinking => "shrinking",
        }
    }
}

/// The current settings of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Which estimator makes the step.
    pub critic: Critic,
    /// The basis of the incompatible critic.
    pub critic_features: CriticBasis,
    /// Subtract V(s) in REINFORCE.
    pub baseline: bool,
    /// Step size alpha (alpha_0 under the shrinking schedule).
    pub alpha: f64,
    /// Constant or shrinking step sizes.
    pub schedule: Schedule,
    /// tau of the shrinking schedule.
    pub tau: f64,
    /// K, episodes per sampled estimate.
    pub episodes: usize,
    /// H, the episode cut.
    pub horizon: usize,
    /// The seed of the episode generator.
    pub seed: u64,
    /// REINFORCE weighs step t by gamma^t (Theorem 1 with samples); off is the paper's line
    /// and most practitioners' code, whose expected direction is not g*.
    pub discount_score: bool,
    /// The value-based learners' exploration: each action gets epsilon / 4, the greedy ones
    /// share the rest.
    pub epsilon: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings::DEFAULT
    }
}

impl Settings {
    /// The settings when nothing (no preset, no world's recommendation) says otherwise: the
    /// true gradient at alpha = 20, every other knob at its table default.
    pub const DEFAULT: Settings = Settings {
        critic: Critic::True,
        critic_features: CriticBasis::Axes,
        baseline: true,
        alpha: 20.0,
        schedule: Schedule::Constant,
        tau: 100.0,
        episodes: 1,
        horizon: DEFAULT_HORIZON,
        seed: 1,
        discount_score: true,
        epsilon: DEFAULT_EPSILON,
    };

    /// Check every field against [`KNOBS`].
    pub fn validate(&self) -> Result<()> {
        for knob in LIVE_KNOBS {
            Change::new(knob, self.get(knob))?;
        }
        Ok(())
    }

    /// The sampled estimator's options.
    pub fn sample_options(&self) -> SampleOptions {
        SampleOptions {
            episodes: self.episodes,
            horizon: self.horizon,
            baseline: self.baseline,
            discount_score: self.discount_score,
        }
    }

    /// alpha_k for step k (counted from theta = 0).
    pub fn step_size(&self, k: u64) -> f64 {
        match self.schedule {
            Schedule::Constant => self.alpha,
            Schedule::Shrinking => self.alpha / (1.0 + k as f64 / self.tau),
        }
    }

    /// The value of one knob.
    pub fn get(&self, knob: Knob) -> Value {
        match knob {
            Knob::Critic => Value::Name(self.critic.name()),
            Knob::CriticFeatures => Value::Name(self.critic_features.name()),
            Knob::Baseline => Value::Switch(self.baseline),
            Knob::Alpha => Value::Number(self.alpha),
            Knob::Schedule => Value::Name(self.schedule.name()),
            Knob::Tau => Value::Number(self.tau),
            Knob::Episodes => Value::Number(self.episodes as f64),
            Knob::Horizon => Value::Number(self.horizon as f64),
            Knob::Seed => Value::Number(self.seed as f64),
            Knob::DiscountScore => Value::Switch(self.discount_score),
            Knob::Epsilon => Value::Number(self.epsilon),
        }
    }

    /// Apply a (validated) change; returns whether anything changed.
    pub fn apply(&mut self, change: Change) -> bool {
        let before = *self;
        match change {
            Change::Critic(c) => self.critic = c,
            Change::CriticFeatures(b) => self.critic_features = b,
            Change::Baseline(b) => self.baseline = b,
            Change::Alpha(a) => self.alpha = a,
            Change::Schedule(s) => self.schedule = s,
            Change::Tau(t) => self.tau = t,
            Change::Episodes(k) => self.episodes = k,
            Change::Horizon(h) => self.horizon = h,
            Change::Seed(s) => self.seed = s,
            Change::DiscountScore(b) => self.discount_score = b,
            Change::Epsilon(e) => self.epsilon = e,
        }
        *self != before
    }
}

/// A knob that can be turned while a run goes on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Knob {
    /// The estimator.
    Critic,
    /// The incompatible critic's features.
    CriticFeatures,
    /// The value baseline of sampled returns.
    Baseline,
    /// The step size alpha.
    Alpha,
    /// Constant or shrinking steps.
    Schedule,
    /// tau of the shrinking schedule.
    Tau,
    /// K, episodes per sampled estimate.
    Episodes,
    /// H, the episode cut.
    Horizon,
    /// The seed of the episode stream.
    Seed,
    /// gamma^t in REINFORCE's sum.
    DiscountScore,
    /// epsilon of the value-based learners.
    Epsilon,
}

/// Every live knob, in the order links write them.
pub const LIVE_KNOBS: [Knob; 11] = [
    Knob::Critic,
    Knob::CriticFeatures,
    Knob::Baseline,
    Knob::Alpha,
    Knob::Schedule,
    Knob::Tau,
    Knob::Episodes,
    Knob::Horizon,
    Knob::Seed,
    Knob::DiscountScore,
    Knob::Epsilon,
];

/// A knob's value, as the table and the codecs see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// One of the knob's choices.
    Name(&'static str),
    /// On or off.
    Switch(bool),
    /// A number (whole for whole-number knobs).
    Number(f64),
}

/// What a knob accepts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Accepts {
    /// One of these (value, label) pairs.
    Choice(&'static [(&'static str, &'static str)]),
    /// On or off.
    Switch,
    /// A number in `[min, max]` (`min` excluded when `open_min`), whole when `whole`.
    Number {
        /// Least value.
        min: f64,
        /// Greatest value.
        max: f64,
        /// `min` itself is refused.
        open_min: bool,
        /// Only whole numbers.
        whole: bool,
        /// The page's slider: (min, max, step); a step of 0 means a logarithmic slider.
        slider: Option<(f64, f64, f64)>,
    },
}

/// One row of the table: everything about a setting that more than one place needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnobSpec {
    /// The setting's name in run descriptions (`critic_features`).
    pub name: &'static str,
    /// Its key in links (`cf`).
    pub key: &'static str,
    /// Its label on the page ("Critic features").
    pub label: &'static str,
    /// One sentence of help.
    pub help: &'static str,
    /// What it accepts.
    pub accepts: Accepts,
    /// Its value when nothing (no preset) says otherwise.
    pub default: Value,
    /// Can it change while the run goes on? (World and features fix K; the rest do not.)
    pub live: bool,
    /// When it matters: `(knob name, values)`, e.g. episodes only when the critic is
    /// `sampled`; `None` when it always matters. The page greys it otherwise.
    pub relevant: Option<(&'static str, &'static [&'static str])>,
}

/// The estimators, for menus.
pub static CRITIC_CHOICES: &[(&str, &str)] = &[
    ("true", "True gradient (exact Q)"),
    ("compatible", "Compatible critic"),
    ("incompatible", "Incompatible critic"),
    ("unweighted", "Compatible features, unweighted fit"),
    ("natural", "Natural gradient"),
    ("sampled", "Sampled returns (REINFORCE)"),
    (
        "sampled-compatible",
        "Actor-critic: compatible critic from samples",
    ),
    (
        "sampled-natural",
        "Actor-critic: natural gradient from samples",
    ),
    ("sarsa", "Learner: SARSA (value-based, \u{3b5}-greedy)"),
    (
        "q-learning",
        "Learner: Q-learning (value-based, \u{3b5}-greedy)",
    ),
];

/// The value-based learners among [`CRITIC_CHOICES`] (the page groups them apart).
pub const LEARNERS: &[&str] = &["sarsa", "q-learning"];

/// The menu group of a choice of `knob` (by its run-description name), if its menu has
/// groups: the critic's estimators apart from the value-based learners, which are no policy
/// gradient at all.
pub fn choice_group(knob: &str, value: &str) -> Option<&'static str> {
    match knob {
        "critic" if LEARNERS.contains(&value) => Some("Value-based learners (no policy gradient)"),
        "critic" => Some("Policy-gradient estimators"),
        _ => None,
    }
}

/// A few words on a choice of `knob` (by its run-description name) that its menu shows
/// beside the label: what each built-in world is for.
pub fn choice_note(knob: &str, value: &str) -> Option<&'static str> {
    match knob {
        "world" => crate::gallery::purpose(value),
        _ => None,
    }
}

/// The gradient estimators that sample K episodes per step (where K matters).
const SAMPLING: &[&str] = &["sampled", "sampled-compatible", "sampled-natural"];
/// Everything that draws episodes (where H and the seed matter): the samplers and learners.
const EPISODIC: &[&str] = &[
    "sampled",
    "sampled-compatible",
    "sampled-natural",
    "sarsa",
    "q-learning",
];
/// The policy feature sets, for menus.
pub static FEATURE_CHOICES: &[(&str, &str)] = &[
    ("tabular", "Tabular"),
    ("rowcol", "Rows and columns"),
    ("coords", "Coordinates"),
    ("aliased", "Aliased: every state looks the same"),
];
/// The incompatible critic's bases, for menus.
pub static CRITIC_FEATURE_CHOICES: &[(&str, &str)] = &[
    ("axes", "Axes (up = down, left = right)"),
    ("tabular", "Tabular, not centred"),
    ("rowcol", "Rows and columns, not centred"),
    ("coords", "Coordinates, not centred"),
    ("aliased", "Aliased, not centred"),
];
/// The built-in worlds the page's menu offers: all of them (the 100 x 100 field is drawn on
/// the page's canvas grid, issue 10).
pub static WORLD_CHOICES: &[(&str, &str)] = &crate::gallery::BUILTIN_WORLDS;
/// The step-size schedules, for menus.
pub static SCHEDULE_CHOICES: &[(&str, &str)] = &[
    ("constant", "Constant"),
    ("shrinking", "Shrinking: \u{3b1} / (1 + k / \u{3c4})"),
];

/// The whole table: the run-level settings (world, features) first, then the live knobs in
/// [`LIVE_KNOBS`] order.
pub static KNOBS: [KnobSpec; 13] = [
    KnobSpec {
        name: "world",
        key: "world",
        label: "World",
        help: "The gridworld the agent walks in. Changing it starts a new run; a run file may also bring a world of its own.",
        accepts: Accepts::Choice(WORLD_CHOICES),
        default: Value::Name("classic"),
        live: false,
        relevant: None,
    },
    KnobSpec {
        name: "features",
        key: "features",
        label: "Policy features",
        help: "What the policy can tell apart: Tabular gives every cell and move a parameter of its own, Rows and columns one per row and one per column, Coordinates a few numbers per move, Aliased one set for every cell. Changing it starts a new run.",
        accepts: Accepts::Choice(FEATURE_CHOICES),
        default: Value::Name("tabular"),
        live: false,
        relevant: None,
    },
    KnobSpec {
        name: "critic",
        key: "critic",
        label: "Gradient estimate",
        help: "How each step finds its direction: the exact gradient, a critic's estimate of it (Theorem 2), sampled episodes, or, apart, a value-based learner that is no policy gradient at all.",
        accepts: Accepts::Choice(CRITIC_CHOICES),
        default: Value::Name("true"),
        live: true,
        relevant: None,
    },
    KnobSpec {
        name: "critic_features",
        key: "cf",
        label: "Critic features",
        help: "The features the incompatible critic is fitted on. Not centred: the policy's average feature is not subtracted, so the critic is not compatible with the policy and its gradient can point the wrong way.",
        accepts: Accepts::Choice(CRITIC_FEATURE_CHOICES),
        default: Value::Name("axes"),
        live: true,
        relevant: Some(("critic", &["incompatible"])),
    },
    KnobSpec {
        name: "baseline",
        key: "baseline",
        label: "Value baseline",
        help: "Sampled returns: subtract the value V(s) of the cell from each return. The mean step stays the same; it varies less from step to step.",
        accepts: Accepts::Switch,
        default: Value::Switch(true),
        live: true,
        relevant: Some(("critic", &["sampled"])),
    },
    KnobSpec {
        name: "alpha",
        key: "alpha",
        label: "Step size",
        help: "How far each step moves the policy's parameters \u{3b8} along the estimate (\u{3b1}): too small crawls, too large overshoots.",
        accepts: Accepts::Number {
            min: MIN_ALPHA,
            max: MAX_ALPHA,
            open_min: false,
            whole: false,
            slider: Some((MIN_ALPHA, MAX_ALPHA, 0.0)),
        },
        default: Value::Number(20.0),
        live: true,
        relevant: None,
    },
    KnobSpec {
        name: "schedule",
        key: "schedule",
        label: "Step sizes",
        help: "The same step size every step, or one that shrinks as Theorem 3 asks: smaller and smaller, yet adding up to no limit.",
        accepts: Accepts::Choice(SCHEDULE_CHOICES),
        default: Value::Name("constant"),
        live: true,
        relevant: None,
    },
    KnobSpec {
        name: "tau",
        key: "tau",
        label: "Shrink after",
        help: "When the shrinking step size is down to half: after this many steps (\u{3c4}).",
        accepts: Accepts::Number {
            min: 0.0,
            max: 1e9,
            open_min: true,
            whole: false,
            slider: Some((1.0, 10000.0, 0.0)),
        },
        default: Value::Number(100.0),
        live: true,
        relevant: Some(("schedule", &["shrinking"])),
    },
    KnobSpec {
        name: "episodes",
        key: "k",
        label: "Episodes",
        help: "Sampled returns and the actor-critics: how many episodes each step samples (K). More episodes, a steadier step that costs more.",
        accepts: Accepts::Number {
            min: 1.0,
            max: MAX_EPISODES as f64,
            open_min: false,
            whole: true,
            slider: Some((1.0, 64.0, 1.0)),
        },
        default: Value::Number(1.0),
        live: true,
        relevant: Some(("critic", SAMPLING)),
    },
    KnobSpec {
        name: "horizon",
        key: "h",
        label: "Longest episode",
        help: "Sampled episodes stop after this many moves (H) if they have not ended: a cap that keeps a wandering policy's episodes finite.",
        accepts: Accepts::Number {
            min: 1.0,
            max: MAX_HORIZON as f64,
            open_min: false,
            whole: true,
            slider: None,
        },
        default: Value::Number(DEFAULT_HORIZON as f64),
        live: true,
        relevant: Some(("critic", EPISODIC)),
    },
    KnobSpec {
        name: "seed",
        key: "seed",
        label: "Episode seed",
        help: "The number the sampled episodes' random draws start from: the same seed gives the same episodes, so a run replays exactly.",
        accepts: Accepts::Number {
            min: 0.0,
            max: MAX_SEED as f64,
            open_min: false,
            whole: true,
            slider: None,
        },
        default: Value::Number(1.0),
        live: true,
        relevant: Some(("critic", EPISODIC)),
    },
    KnobSpec {
        name: "discount_score",
        key: "ds",
        label: "Discount later moves",
        help: "Sampled returns: weigh the move made t steps into an episode by \u{3b3}^t, as Theorem 1 asks. Off is the paper's REINFORCE line, whose average is not the true gradient.",
        accepts: Accepts::Switch,
        default: Value::Switch(true),
        live: true,
        relevant: Some(("critic", &["sampled"])),
    },
    KnobSpec {
        name: "epsilon",
        key: "eps",
        label: "Exploration (\u{3b5})",
        help: "The value-based learners: how often a move is random. Each move gets \u{3b5} / 4; the best-looking moves share the rest.",
        accepts: Accepts::Number {
            min: 0.0,
            max: 1.0,
            open_min: false,
            whole: false,
            slider: Some((0.0, 1.0, 0.01)),
        },
        default: Value::Number(DEFAULT_EPSILON),
        live: true,
        relevant: Some(("critic", LEARNERS)),
    },
];

impl Knob {
    /// Its row of [`KNOBS`].
    pub fn spec(self) -> &'static KnobSpec {
        let i = LIVE_KNOBS.iter().position(|&k| k == self).unwrap_or(0);
        &KNOBS[2 + i]
    }

    /// The knob with this run-description name.
    pub fn from_name(name: &str) -> Option<Knob> {
        LIVE_KNOBS.into_iter().find(|k| k.spec().name == name)
    }

    /// The knob with this link key.
    pub fn from_key(key: &str) -> Option<Knob> {
        LIVE_KNOBS.into_iter().find(|k| k.spec().key == key)
    }
}

impl KnobSpec {
    /// What it accepts, in words, for error messages.
    pub fn expected(&self) -> String {
        match self.accepts {
            Accepts::Choice(list) => {
                let names: Vec<&str> = list.iter().map(|&(v, _)| v).collect();
                format!("one of {}", names.join(", "))
            }
            Accepts::Switch => "on or off".into(),
            Accepts::Number {
                min,
                max,
                open_min,
                whole,
                ..
            } => {
                let kind = if whole { "a whole number" } else { "a number" };
                if open_min {
                    format!("{kind} greater than {min} and at most {max}")
                } else {
                    format!("{kind} from {min} to {max}")
                }
            }
        }
    }

    /// The error for a refused value.
    pub fn refuse(&self, got: impl std::fmt::Display) -> Error {
        Error::Knob {
            name: self.name,
            expected: self.expected(),
            got: json::clip(&got.to_string()),
        }
    }

    /// Check a value against the table (names must be one of the choices, numbers in range).
    pub fn check(&self, v: Value) -> Result<Value> {
        match (self.accepts, v) {
            (Accepts::Choice(list), Value::Name(n)) => list
                .iter()
                .find(|&&(c, _)| c == n)
                .map(|&(c, _)| Value::Name(c))
                .ok_or_else(|| self.refuse(format!("'{n}'"))),
            (Accepts::Switch, Value::Switch(b)) => Ok(Value::Switch(b)),
            (
                Accepts::Number {
                    min,
                    max,
                    open_min,
                    whole,
                    ..
                },
                Value::Number(x),
            ) => {
                let above = if open_min { x > min } else { x >= min };
                if x.is_finite() && above && x <= max && (!whole || x.fract() == 0.0) {
                    Ok(Value::Number(x))
                } else {
                    Err(self.refuse(crate::error::number_text(x)))
                }
            }
            (_, other) => Err(self.refuse(value_text(other))),
        }
    }

    /// Read a value from its text form (a choice name, `on`/`off`, or a plain decimal
    /// number: no hex, no `Infinity`, no whole number too large to be exact).
    pub fn parse(&self, text: &str) -> Result<Value> {
        let v = match self.accepts {
            Accepts::Choice(list) => list
                .iter()
                .find(|&&(c, _)| c == text)
                .map(|&(c, _)| Value::Name(c))
                .ok_or_else(|| self.refuse(format!("'{text}'")))?,
            Accepts::Switch => match text {
                "on" | "true" => Value::Switch(true),
                "off" | "false" => Value::Switch(false),
                _ => return Err(self.refuse(format!("'{text}'"))),
            },
            Accepts::Number { whole, .. } => {
                let x = if whole {
                    parse_whole(text)
                } else {
                    crate::json::parse_decimal(text)
                };
                let v = Value::Number(x.ok_or_else(|| self.refuse(format!("'{text}'")))?);
                // Out of range: the text as written ("1e-400", not the 0 it parses to).
                return self.check(v).map_err(|_| self.refuse(format!("'{text}'")));
            }
        };
        self.check(v)
    }
}

/// A whole number written with digits only, below 2^53.
pub fn parse_whole(text: &str) -> Option<f64> {
    if text.is_empty() || text.len() > 16 || !text.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let n: u64 = text.parse().ok()?;
    (n <= MAX_SEED).then_some(n as f64)
}

/// One knob set to one value: what the page's controls send and run descriptions record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Change {
    /// The estimator.
    Critic(Critic),
    /// The incompatible critic's basis.
    CriticFeatures(CriticBasis),
    /// The value baseline on or off.
    Baseline(bool),
    /// The step size alpha.
    Alpha(f64),
    /// The schedule.
    Schedule(Schedule),
    /// tau.
    Tau(f64),
    /// K, episodes per sampled estimate.
    Episodes(usize),
    /// H, the episode cut.
    Horizon(usize),
    /// A new seed for the episode stream ("New sample").
    Seed(u64),
    /// gamma^t in REINFORCE on or off.
    DiscountScore(bool),
    /// The learners' epsilon.
    Epsilon(f64),
}

impl Change {
    /// A checked change of `knob` to `v`.
    pub fn new(knob: Knob, v: Value) -> Result<Change> {
        let spec = knob.spec();
        let v = spec.check(v)?;
        let name = |v| match v {
            Value::Name(n) => n,
            _ => "",
        };
        let num = |v| match v {
            Value::Number(x) => x,
            _ => f64::NAN,
        };
        let bad = || spec.refuse(value_text(v));
        Ok(match knob {
            Knob::Critic => Change::Critic(Critic::from_name(name(v)).map_err(|_| bad())?),
            Knob::CriticFeatures => {
                Change::CriticFeatures(CriticBasis::from_name(name(v)).map_err(|_| bad())?)
            }
            Knob::Baseline => Change::Baseline(v == Value::Switch(true)),
            Knob::Alpha => Change::Alpha(num(v)),
            Knob::Schedule => Change::Schedule(match name(v) {
                "shrinking" => Schedule::Shrinking,
                _ => Schedule::Constant,
            }),
            Knob::Tau => Change::Tau(num(v)),
            Knob::Episodes => Change::Episodes(num(v) as usize),
            Knob::Horizon => Change::Horizon(num(v) as usize),
            Knob::Seed => Change::Seed(num(v) as u64),
            Knob::DiscountScore => Change::DiscountScore(v == Value::Switch(true)),
            Knob::Epsilon => Change::Epsilon(num(v)),
        })
    }

    /// Read `knob` from its text form.
    pub fn parse(knob: Knob, text: &str) -> Result<Change> {
        Change::new(knob, knob.spec().parse(text)?)
    }

    /// Which knob this sets.
    pub fn knob(self) -> Knob {
        match self {
            Change::Critic(_) => Knob::Critic,
            Change::CriticFeatures(_) => Knob::CriticFeatures,
            Change::Baseline(_) => Knob::Baseline,
            Change::Alpha(_) => Knob::Alpha,
            Change::Schedule(_) => Knob::Schedule,
            Change::Tau(_) => Knob::Tau,
            Change::Episodes(_) => Knob::Episodes,
            Change::Horizon(_) => Knob::Horizon,
            Change::Seed(_) => Knob::Seed,
            Change::DiscountScore(_) => Knob::DiscountScore,
            Change::Epsilon(_) => Knob::Epsilon,
        }
    }

    /// The value it sets.
    pub fn value(self) -> Value {
        let mut s = Settings::default();
        s.apply(self);
        s.get(self.knob())
    }

    /// The value in its text form (what links write): names, `on`/`off`, shortest numbers.
    pub fn text(self) -> String {
        value_text(self.value())
    }
}

/// A value's text form.
pub fn value_text(v: Value) -> String {
    match v {
        Value::Name(n) => n.to_string(),
        Value::Switch(b) => if b { "on" } else { "off" }.to_string(),
        Value::Number(x) => json::Num(x).to_string(),
    }
}

impl crate::gallery::Recommended {
    /// Every live setting of the recommended run: the defaults with its estimator, step
    /// size and episode cut.
    pub fn settings(&self) -> Settings {
        let mut s = Settings::DEFAULT;
        s.critic = self.critic;
        s.alpha = self.alpha;
        if let Some(h) = self.horizon {
            s.horizon = h;
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_refused_number_is_quoted_as_written_or_in_short() {
        let alpha = Knob::Alpha.spec();
        for (text, shown) in [
            ("1e-400", "'1e-400'"),
            ("1e308", "'1e308'"),
            ("5000", "'5000'"),
        ] {
            let e = alpha.parse(text).unwrap_err().to_string();
            assert!(e.ends_with(&format!("got {shown}")), "{e}");
        }
        let e = alpha.check(Value::Number(1e308)).unwrap_err().to_string();
        assert!(e.ends_with("got 1e308"), "{e}");
        assert_eq!(crate::error::number_text(0.5), "0.5");
        assert_eq!(crate::error::number_text(2e-9), "2e-9");
    }
}
