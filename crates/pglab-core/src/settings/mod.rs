//! The knobs a person can turn while a run goes on, declared once.
//!
//! [`KNOBS`] names every knob with its link key, label, help and accepted values; the page
//! builds its controls from it, the command line and the link codec check values with it, and
//! an error message quotes it. A [`Change`] is one knob set to one value.

pub mod gallery;
pub mod preset;

use crate::error::{Error, Result};
use crate::estimators::{Critic, SampleOptions};
use crate::exact::critic::CriticBasis;
use crate::policy::features::FeatureSet;

/// Smallest step size accepted: the step-size slider's left end, so every value a link or a
/// file may carry is one the slider can show (below it a run barely moves in 100,000 steps).
pub const MIN_ALPHA: f64 = 0.1;
/// Largest step size accepted, the slider's right end (larger steps only overflow theta or
/// make a policy that never ends).
pub const MAX_ALPHA: f64 = 1000.0;
/// Most episodes per sampled estimate.
pub const MAX_EPISODES: usize = 10_000;
/// Longest episode cut.
pub(crate) const MAX_HORIZON: usize = 10_000;
/// The default episode cut H: gamma^200 = 7e-10 for gamma = 0.9, far below sampling noise.
pub(crate) const DEFAULT_HORIZON: usize = 200;
/// The learners' default exploration rate.
pub(crate) const DEFAULT_EPSILON: f64 = 0.1;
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

/// A live knob's type as the knob table's [`Value`] holds it: a choice's name, a switch, a
/// number (whole-number knobs are checked whole before `from_value`).
trait KnobValue: Sized {
    fn to_value(self) -> Value;
    fn from_value(v: Value) -> Option<Self>;
}

impl KnobValue for Critic {
    fn to_value(self) -> Value {
        Value::Name(self.name())
    }
    fn from_value(v: Value) -> Option<Self> {
        match v {
            Value::Name(n) => Critic::from_name(n).ok(),
            _ => None,
        }
    }
}

impl KnobValue for CriticBasis {
    fn to_value(self) -> Value {
        Value::Name(self.name())
    }
    fn from_value(v: Value) -> Option<Self> {
        match v {
            Value::Name(n) => CriticBasis::from_name(n).ok(),
            _ => None,
        }
    }
}

impl KnobValue for Schedule {
    fn to_value(self) -> Value {
        Value::Name(self.name())
    }
    fn from_value(v: Value) -> Option<Self> {
        match v {
            Value::Name("constant") => Some(Schedule::Constant),
            Value::Name("shrinking") => Some(Schedule::Shrinking),
            _ => None,
        }
    }
}

impl KnobValue for bool {
    fn to_value(self) -> Value {
        Value::Switch(self)
    }
    fn from_value(v: Value) -> Option<Self> {
        match v {
            Value::Switch(b) => Some(b),
            _ => None,
        }
    }
}

impl KnobValue for f64 {
    fn to_value(self) -> Value {
        Value::Number(self)
    }
    fn from_value(v: Value) -> Option<Self> {
        match v {
            Value::Number(x) => Some(x),
            _ => None,
        }
    }
}

impl KnobValue for usize {
    fn to_value(self) -> Value {
        Value::Number(self as f64)
    }
    fn from_value(v: Value) -> Option<Self> {
        f64::from_value(v).map(|x| x as usize)
    }
}

impl KnobValue for u64 {
    fn to_value(self) -> Value {
        Value::Number(self as f64)
    }
    fn from_value(v: Value) -> Option<Self> {
        f64::from_value(v).map(|x| x as u64)
    }
}

/// Declares the live knobs once (its one use is below [`KnobSpec`]): from each row come the
/// field of [`Settings`] with its default, the [`Knob`] and [`Change`] variants,
/// `Settings::get` and `Settings::apply`, `Change::knob` and the typed value of a checked
/// change, and the row of [`KNOBS`] (name, link key, label, help, what it accepts, when it
/// matters).
macro_rules! live_knobs {
    ($(
        $(#[doc = $doc:literal])*
        $variant:ident($field:ident: $ty:ty = $default:expr) {
            key: $key:literal,
            label: $label:literal,
            help: $help:literal,
            accepts: $accepts:expr,
            relevant: $relevant:expr,
        },
    )*) => {
        /// The current settings of a simulation: one field per live knob.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Settings {
            $( $(#[doc = $doc])* pub $field: $ty, )*
        }

        impl Settings {
            /// The settings when nothing (no preset, no world's recommendation) says
            /// otherwise: every knob at its declared default (the true gradient at alpha 20).
            pub(crate) const DEFAULT: Settings = Settings { $( $field: $default, )* };

            /// The value of one knob.
            pub fn get(&self, knob: Knob) -> Value {
                match knob {
                    $( Knob::$variant => self.$field.to_value(), )*
                }
            }

            /// Apply a (validated) change; returns whether anything changed.
            pub fn apply(&mut self, change: Change) -> bool {
                let before = *self;
                match change {
                    $( Change::$variant(x) => self.$field = x, )*
                }
                *self != before
            }
        }

        /// A knob that can be turned while a run goes on.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Knob {
            $( $(#[doc = $doc])* $variant, )*
        }

        /// How many live knobs there are.
        const N_LIVE: usize = [$(stringify!($variant)),*].len();

        /// Every live knob, in the order links write them.
        pub const LIVE_KNOBS: [Knob; N_LIVE] = [$(Knob::$variant),*];

        /// One knob set to one value: what the page's controls send and run descriptions
        /// record.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum Change {
            $( $(#[doc = $doc])* $variant($ty), )*
        }

        impl Change {
            /// Which knob this sets.
            pub fn knob(self) -> Knob {
                match self {
                    $( Change::$variant(_) => Knob::$variant, )*
                }
            }

            /// The change of `knob` to `v`, a value its row has checked; None for a name no
            /// choice has.
            fn of_checked(knob: Knob, v: Value) -> Option<Change> {
                Some(match knob {
                    $( Knob::$variant => Change::$variant(<$ty as KnobValue>::from_value(v)?), )*
                })
            }
        }

        /// The table: the world's and the features' rows, then every live knob's in
        /// [`LIVE_KNOBS`] order.
        pub static KNOBS: [KnobSpec; 2 + N_LIVE] = [
            WORLD_KNOB,
            FEATURES_KNOB,
            $( KnobSpec {
                name: stringify!($field),
                key: $key,
                label: $label,
                help: $help,
                accepts: $accepts,
                live: true,
                relevant: $relevant,
            }, )*
        ];
    };
}

impl Default for Settings {
    fn default() -> Self {
        Settings::DEFAULT
    }
}

impl Settings {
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
}

/// A knob's value, as the table and the codecs see it (in JSON: a string, a boolean or a
/// number).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(untagged)]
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
    /// Can it change while the run goes on? (World and features fix K; the rest do not.)
    pub live: bool,
    /// When it matters: `(knob name, values)`, e.g. episodes only when the critic is
    /// `sampled`; `None` when it always matters. The page greys it otherwise.
    pub relevant: Option<(&'static str, &'static [&'static str])>,
}

/// The estimators, for menus: the name and label of each of `Critic::ALL`, in its order.
pub(crate) static CRITIC_CHOICES: [(&str, &str); Critic::ALL.len()] = {
    let mut out = [("", ""); Critic::ALL.len()];
    let mut i = 0;
    while i < out.len() {
        out[i] = (Critic::ALL[i].name(), Critic::ALL[i].label());
        i += 1;
    }
    out
};

/// A kind of estimator, for the knob table's lists of names.
#[derive(Clone, Copy)]
enum Kind {
    /// The gradient estimators that sample K episodes per step (where K matters).
    Sampling,
    /// The value-based learners.
    Learner,
    /// Everything that draws episodes (where H and the seed matter): both of the above.
    Episodic,
}

/// Is `c` of kind `k`?
const fn is_kind(c: Critic, k: Kind) -> bool {
    match k {
        Kind::Sampling => c.is_sampled(),
        Kind::Learner => c.is_learner(),
        Kind::Episodic => c.is_sampled() || c.is_learner(),
    }
}

/// How many of `Critic::ALL` are of kind `k`.
const fn count_kind(k: Kind) -> usize {
    let (mut n, mut i) = (0, 0);
    while i < Critic::ALL.len() {
        if is_kind(Critic::ALL[i], k) {
            n += 1;
        }
        i += 1;
    }
    n
}

/// The names of the critics of kind `k`, in menu order (`N` of them: `count_kind(k)`).
const fn names_of_kind<const N: usize>(k: Kind) -> [&'static str; N] {
    let mut out = [""; N];
    let (mut i, mut j) = (0, 0);
    while i < Critic::ALL.len() {
        if is_kind(Critic::ALL[i], k) {
            out[j] = Critic::ALL[i].name();
            j += 1;
        }
        i += 1;
    }
    out
}

/// The value-based learners among [`CRITIC_CHOICES`] (the page groups them apart).
pub(crate) static LEARNERS: [&str; count_kind(Kind::Learner)] = names_of_kind(Kind::Learner);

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
        "world" => crate::settings::gallery::purpose(value),
        _ => None,
    }
}

/// The gradient estimators that sample K episodes per step (where K matters).
static SAMPLING: [&str; count_kind(Kind::Sampling)] = names_of_kind(Kind::Sampling);
/// Everything that draws episodes (where H and the seed matter): the samplers and learners.
static EPISODIC: [&str; count_kind(Kind::Episodic)] = names_of_kind(Kind::Episodic);
/// The policy feature sets, for menus (`FeatureSet::ALL`).
pub(crate) static FEATURE_CHOICES: [(&str, &str); FeatureSet::ALL.len()] = {
    let mut out = [("", ""); FeatureSet::ALL.len()];
    let mut i = 0;
    while i < out.len() {
        out[i] = (FeatureSet::ALL[i].name(), FeatureSet::ALL[i].label());
        i += 1;
    }
    out
};
/// The incompatible critic's bases, for menus (`CriticBasis::ALL`).
pub(crate) static CRITIC_FEATURE_CHOICES: [(&str, &str); CriticBasis::ALL.len()] = {
    let mut out = [("", ""); CriticBasis::ALL.len()];
    let mut i = 0;
    while i < out.len() {
        out[i] = (CriticBasis::ALL[i].name(), CriticBasis::ALL[i].label());
        i += 1;
    }
    out
};
/// The built-in worlds the page's menu offers: all of them (the 100 x 100 field is drawn on
/// the page's canvas grid, issue 10).
pub(crate) static WORLD_CHOICES: &[(&str, &str)] = &crate::settings::gallery::BUILTIN_WORLDS;
/// The step-size schedules, for menus.
pub(crate) static SCHEDULE_CHOICES: &[(&str, &str)] = &[
    ("constant", "Constant"),
    ("shrinking", "Shrinking: \u{3b1} / (1 + k / \u{3c4})"),
];

/// The whole table: the run-level settings (world, features) first, then the live knobs in
/// [`LIVE_KNOBS`] order.
/// The world's row of [`KNOBS`]: not live (it fixes the parameters), a new run when changed.
const WORLD_KNOB: KnobSpec = KnobSpec {
    name: "world",
    key: "world",
    label: "World",
    help: "The gridworld the agent walks in. Changing it starts a new run; a run file may also bring a world of its own.",
    accepts: Accepts::Choice(WORLD_CHOICES),
    live: false,
    relevant: None,
};

/// The features' row of [`KNOBS`], likewise.
const FEATURES_KNOB: KnobSpec = KnobSpec {
    name: "features",
    key: "features",
    label: "Policy features",
    help: "What the policy can tell apart: Tabular gives every cell and move a parameter of its own, Rows and columns one per row and one per column, Coordinates a few numbers per move, Aliased one set for every cell. Changing it starts a new run.",
    accepts: Accepts::Choice(&FEATURE_CHOICES),
    live: false,
    relevant: None,
};

// Every live knob, declared once: its field of `Settings` (type and default), its `Knob` and
// `Change` variants and its row of `KNOBS`, in the order links write them. Adding a knob is
// one row here plus the code that uses it (docs/extending.md).
live_knobs! {
    /// The estimator: which one makes the step.
    Critic(critic: Critic = Critic::True) {
        key: "critic",
        label: "Gradient estimate",
        help: "How each step finds its direction: the exact gradient, a critic's estimate of it (Theorem 2), sampled episodes, or, apart, a value-based learner that is no policy gradient at all.",
        accepts: Accepts::Choice(&CRITIC_CHOICES),
        relevant: None,
    },
    /// The basis of the incompatible critic.
    CriticFeatures(critic_features: CriticBasis = CriticBasis::Axes) {
        key: "cf",
        label: "Critic features",
        help: "The features the incompatible critic is fitted on. Not centred: the policy's average feature is not subtracted, so the critic is not compatible with the policy and its gradient can point the wrong way.",
        accepts: Accepts::Choice(&CRITIC_FEATURE_CHOICES),
        relevant: Some(("critic", &["incompatible"])),
    },
    /// Subtract V(s) from sampled returns.
    Baseline(baseline: bool = true) {
        key: "baseline",
        label: "Value baseline",
        help: "Sampled returns: subtract the value V(s) of the cell from each return. The mean step stays the same; it varies less from step to step.",
        accepts: Accepts::Switch,
        relevant: Some(("critic", &["sampled"])),
    },
    /// The step size alpha (alpha_0 under the shrinking schedule).
    Alpha(alpha: f64 = 20.0) {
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
        relevant: None,
    },
    /// Constant or shrinking step sizes.
    Schedule(schedule: Schedule = Schedule::Constant) {
        key: "schedule",
        label: "Step sizes",
        help: "The same step size every step, or one that shrinks as Theorem 3 asks: smaller and smaller, yet adding up to no limit.",
        accepts: Accepts::Choice(SCHEDULE_CHOICES),
        relevant: None,
    },
    /// tau of the shrinking schedule.
    Tau(tau: f64 = 100.0) {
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
        relevant: Some(("schedule", &["shrinking"])),
    },
    /// K, episodes per sampled estimate.
    Episodes(episodes: usize = 1) {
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
        relevant: Some(("critic", &SAMPLING)),
    },
    /// H, the episode cut.
    Horizon(horizon: usize = DEFAULT_HORIZON) {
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
        relevant: Some(("critic", &EPISODIC)),
    },
    /// The seed of the episode stream (a new one: "New sample").
    Seed(seed: u64 = 1) {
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
        relevant: Some(("critic", &EPISODIC)),
    },
    /// REINFORCE weighs step t by gamma^t (Theorem 1 with samples); off is the paper's line
    /// and most practitioners' code, whose expected direction is not g*.
    DiscountScore(discount_score: bool = true) {
        key: "ds",
        label: "Discount later moves",
        help: "Sampled returns: weigh the move made t steps into an episode by \u{3b3}^t, as Theorem 1 asks. Off is the paper's REINFORCE line, whose average is not the true gradient.",
        accepts: Accepts::Switch,
        relevant: Some(("critic", &["sampled"])),
    },
    /// The value-based learners' exploration: each action gets epsilon / 4, the greedy ones
    /// share the rest.
    Epsilon(epsilon: f64 = DEFAULT_EPSILON) {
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
        relevant: Some(("critic", &LEARNERS)),
    },
}

impl Knob {
    /// Its row of [`KNOBS`].
    pub fn spec(self) -> &'static KnobSpec {
        // KNOBS holds the world's and the features' rows, then the live knobs in order.
        &KNOBS[2 + self as usize]
    }

    /// Its value when nothing (no preset, no world's recommendation) says otherwise.
    pub fn default_value(self) -> Value {
        Settings::DEFAULT.get(self)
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
    /// Its value when nothing (no preset, no world's recommendation) says otherwise: a live
    /// knob's declared default; for the world and the features, their first choice (the
    /// classic world, tabular features: what `Recipe::fresh(None)` starts).
    pub fn default_value(&self) -> Value {
        match (Knob::from_name(self.name), self.accepts) {
            (Some(knob), _) => knob.default_value(),
            (None, Accepts::Choice(&[(first, _), ..])) => Value::Name(first),
            (None, _) => Value::Name(""),
        }
    }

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
            got: crate::error::clip(&got.to_string()),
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
                    crate::text::parse_decimal(text)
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

impl Change {
    /// A checked change of `knob` to `v`.
    pub fn new(knob: Knob, v: Value) -> Result<Change> {
        let spec = knob.spec();
        let v = spec.check(v)?;
        Change::of_checked(knob, v).ok_or_else(|| spec.refuse(value_text(v)))
    }

    /// Read `knob` from its text form.
    pub fn parse(knob: Knob, text: &str) -> Result<Change> {
        Change::new(knob, knob.spec().parse(text)?)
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
        Value::Number(x) => crate::text::Num(x).to_string(),
    }
}

impl crate::settings::gallery::Recommended {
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
