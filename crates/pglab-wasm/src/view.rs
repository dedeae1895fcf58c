//! The plain view models handed to JavaScript. Each is a Rust type that derives `Serialize`,
//! so the types below are the schema the page reads (camelCase where the page's names are):
//! `serde_json` writes them as text and the browser's `JSON.parse` reads it (fast, and no
//! getter of the page runs). A non-finite number is written as `null`, an `Option` that is
//! `None` as `null`; a key is left out only where a field says so.

use pglab_core as core;
use serde::{Serialize, Serializer};
use wasm_bindgen::prelude::*;

use core::settings::{Accepts, KNOBS, LIVE_KNOBS};
use core::N_ACTIONS;

use crate::instruments::{Curve, Instruments};

/// A view model as a JavaScript value: its JSON text parsed by `JSON.parse`.
pub(crate) fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    let text =
        serde_json::to_string(value).map_err(|_| JsError::new("could not write the view model"))?;
    js_sys::JSON::parse(&text).map_err(|_| JsError::new("could not build the view model"))
}

/// A cell as `[row, col]`.
type At = [usize; 2];

fn at(c: core::Cell) -> At {
    [c.row, c.col]
}

/// What `readLink` returns.
#[derive(Serialize)]
pub(crate) struct Link<'a> {
    /// The run description as JSON text, or null when the query holds no key of ours.
    pub recipe: Option<String>,
    /// What was ignored and why.
    pub notices: &'a [String],
}

/// What `checkWorld` returns: `world` for a world that can run, else `message` and `cell`.
#[derive(Serialize)]
pub(crate) struct WorldCheck {
    /// Whether the world can be run.
    ok: bool,
    /// Why it cannot, or null.
    message: Option<String>,
    /// The cell the message is about, or null when it is about no one cell.
    cell: Option<At>,
    /// The world's file text as the core writes it, or null.
    world: Option<String>,
}

/// The check of a world file read.
pub(crate) fn world_check(read: core::Result<core::WorldSpec>) -> WorldCheck {
    let no = |message: String, cell: Option<At>| WorldCheck {
        ok: false,
        message: Some(message),
        cell,
        world: None,
    };
    match read {
        Err(e) => no(e.to_string(), None),
        Ok(spec) => match spec.problem() {
            Some((why, cell)) => no(why, cell.map(at)),
            None => WorldCheck {
                ok: true,
                message: None,
                cell: None,
                world: Some(spec.to_json()),
            },
        },
    }
}

/// What `stepPartial` and `replayPartial` return. A step that is done has sampled all of its
/// episodes (none for an exact estimator: 0 of 0).
#[derive(Serialize)]
pub(crate) struct Progress {
    /// Whether the step was taken (or, in a replay, there was none left).
    done: bool,
    /// Episodes sampled so far.
    episodes: usize,
    /// K, or 0 for an exact estimator.
    of: usize,
    /// Transitions this call simulated.
    transitions: u64,
    /// A replay's steps still to take; absent for `stepPartial`.
    #[serde(skip_serializing_if = "Option::is_none")]
    left: Option<u64>,
}

/// What a slice of a step did.
pub(crate) fn progress(sim: &core::Simulation, p: &core::simulation::Progress) -> Progress {
    use core::simulation::Progress as P;
    match *p {
        P::Working {
            episodes,
            of,
            transitions,
        } => Progress {
            done: false,
            episodes,
            of,
            transitions,
            left: None,
        },
        P::Done { transitions, .. } => {
            let s = sim.settings();
            let of = if s.critic.is_sampled() { s.episodes } else { 0 };
            Progress {
                done: true,
                episodes: of,
                of,
                transitions,
                left: None,
            }
        }
    }
}

/// A slice of a replay: [`progress`], `done` and no episodes when there was no step left,
/// and `left`.
pub(crate) fn replay_progress(
    sim: &core::Simulation,
    p: Option<&core::simulation::Progress>,
    left: u64,
) -> Progress {
    let made = p.map(|p| progress(sim, p)).unwrap_or(Progress {
        done: true,
        episodes: 0,
        of: 0,
        transitions: 0,
        left: None,
    });
    Progress {
        left: Some(left),
        ..made
    }
}

/// What `stepWithin` and `replayWithin` return.
#[derive(Serialize)]
pub(crate) struct Within {
    /// Whole steps taken.
    taken: u64,
    /// Transitions simulated.
    transitions: u64,
    /// False when the budget ended inside a step (it stays under way).
    done: bool,
    /// Episodes of the step under way sampled so far (0 when done).
    episodes: usize,
    /// K of the step under way (0 when done).
    of: usize,
    /// A replay's steps still to take; absent for `stepWithin`.
    #[serde(skip_serializing_if = "Option::is_none")]
    left: Option<u64>,
}

/// What a budgeted run of steps did, with a replay's `left`.
pub(crate) fn within(w: &core::Within, left: Option<u64>) -> Within {
    let (episodes, of) = w.pending.unwrap_or((0, 0));
    Within {
        taken: w.taken,
        transitions: w.transitions,
        done: w.pending.is_none(),
        episodes,
        of,
        left,
    }
}

/// A knob value: a string, a boolean or a number.
#[derive(Serialize, Clone, Copy)]
#[serde(untagged)]
enum KnobValue {
    /// A choice's name.
    Name(&'static str),
    /// A switch.
    Switch(bool),
    /// A number.
    Number(f64),
}

impl From<core::settings::Value> for KnobValue {
    fn from(v: core::settings::Value) -> Self {
        match v {
            core::settings::Value::Name(n) => KnobValue::Name(n),
            core::settings::Value::Switch(b) => KnobValue::Switch(b),
            core::settings::Value::Number(x) => KnobValue::Number(x),
        }
    }
}

/// The live settings as an object keyed by the knob table's names, in its order.
struct Settings(core::Settings);

impl Serialize for Settings {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(
            LIVE_KNOBS
                .iter()
                .map(|&k| (k.spec().name, KnobValue::from(self.0.get(k)))),
        )
    }
}

/// A preset for menus.
#[derive(Serialize)]
pub(crate) struct Preset {
    /// Its name (the link's `preset=`).
    name: &'static str,
    /// The menu's label.
    title: &'static str,
    /// What it shows.
    story: &'static str,
    /// Its world's name.
    world: &'static str,
    /// Its feature set's name.
    features: &'static str,
    /// Its settings.
    settings: Settings,
}

/// The presets, in menu order.
pub(crate) fn presets() -> Vec<Preset> {
    core::PRESETS
        .iter()
        .map(|p| Preset {
            name: p.name,
            title: p.title,
            story: p.story,
            world: p.world,
            features: p.features.name(),
            settings: Settings(p.settings),
        })
        .collect()
}

/// A built-in world with its recommended run, shaped like a [`Preset`] so the page reads
/// both alike.
#[derive(Serialize)]
pub(crate) struct BuiltinWorld {
    /// Its name.
    name: &'static str,
    /// The World menu's label.
    title: &'static str,
    /// What it is for, or null.
    purpose: Option<&'static str>,
    /// The recommended run's story, or null without one.
    story: Option<&'static str>,
    /// The name again.
    world: &'static str,
    /// The recommended run's feature set, or null.
    features: Option<&'static str>,
    /// The recommended run's settings, or null.
    settings: Option<Settings>,
}

/// The built-in worlds, in menu order.
pub(crate) fn worlds() -> Vec<BuiltinWorld> {
    core::settings::gallery::BUILTIN_WORLDS
        .iter()
        .map(|&(name, label)| {
            let rec = core::settings::gallery::recommended(name);
            BuiltinWorld {
                name,
                title: label,
                purpose: core::settings::gallery::purpose(name),
                story: rec.map(|r| r.story),
                world: name,
                features: rec.map(|r| r.features.name()),
                settings: rec.map(|r| Settings(r.settings())),
            }
        })
        .collect()
}

/// What values a knob takes.
#[derive(Serialize)]
#[serde(rename_all = "lowercase")]
enum KnobKind {
    /// One of its `choices`.
    Choice,
    /// True or false.
    Switch,
    /// A number from `min` to `max`.
    Number,
}

/// One choice of a choice knob.
#[derive(Serialize)]
struct Choice {
    /// The value (the link's text).
    value: &'static str,
    /// The menu's label.
    label: &'static str,
    /// The menu group it is shown in, or null.
    group: Option<&'static str>,
    /// A note beside it, or null.
    note: Option<&'static str>,
}

/// When a knob matters: only while `knob` has one of `values`.
#[derive(Serialize)]
struct When {
    /// The knob it depends on.
    knob: &'static str,
    /// The values of that knob for which it matters.
    values: &'static [&'static str],
}

/// One row of the knob table, for building controls.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub(crate) struct Knob {
    /// Its name (`set`'s first argument).
    name: &'static str,
    /// Its key in a link.
    key: &'static str,
    /// The control's label.
    label: &'static str,
    /// What it does.
    help: &'static str,
    /// Whether it can change during a run.
    live: bool,
    /// What values it takes.
    kind: KnobKind,
    /// A choice knob's choices (empty for the others).
    choices: Vec<Choice>,
    /// A number's least value, or null.
    min: Option<f64>,
    /// A number's greatest value, or null.
    max: Option<f64>,
    /// Whether `min` itself is refused.
    open_min: bool,
    /// Whether only whole numbers are taken.
    whole: bool,
    /// A number's slider `[min, max, step]` (step 0: logarithmic), or null.
    slider: Option<[f64; 3]>,
    /// When it matters, or null when it always does.
    when: Option<When>,
    /// Its default value.
    default: KnobValue,
    /// What it accepts, in words.
    expected: String,
}

/// The knob table, in its order.
pub(crate) fn knobs() -> Vec<Knob> {
    KNOBS
        .iter()
        .map(|k| {
            let (kind, choices, range) = match k.accepts {
                Accepts::Choice(c) => (
                    KnobKind::Choice,
                    c.iter()
                        .map(|&(value, label)| Choice {
                            value,
                            label,
                            group: core::settings::choice_group(k.name, value),
                            note: core::settings::choice_note(k.name, value),
                        })
                        .collect(),
                    None,
                ),
                Accepts::Switch => (KnobKind::Switch, Vec::new(), None),
                Accepts::Number {
                    min,
                    max,
                    open_min,
                    whole,
                    slider,
                } => (
                    KnobKind::Number,
                    Vec::new(),
                    Some((min, max, open_min, whole, slider)),
                ),
            };
            Knob {
                name: k.name,
                key: k.key,
                label: k.label,
                help: k.help,
                live: k.live,
                kind,
                choices,
                min: range.map(|r| r.0),
                max: range.map(|r| r.1),
                open_min: range.is_some_and(|r| r.2),
                whole: range.is_some_and(|r| r.3),
                slider: range.and_then(|r| r.4).map(|(a, b, c)| [a, b, c]),
                when: k.relevant.map(|(knob, values)| When { knob, values }),
                default: k.default_value().into(),
                expected: k.expected(),
            }
        })
        .collect()
}

/// The largest |x| over the live pairs of per-pair vectors (0 when there are none).
fn live_max(world: &core::World, vs: &[&[f64]]) -> f64 {
    let mut m = 0.0_f64;
    for &s in world.live_states() {
        for v in vs {
            for x in v.get(s * N_ACTIONS..(s + 1) * N_ACTIONS).unwrap_or(&[]) {
                if x.is_finite() {
                    m = m.max(x.abs());
                }
            }
        }
    }
    m
}

/// The last step as the grid draws it.
#[derive(Serialize)]
struct LastStep<'a> {
    /// Its step k.
    step: u64,
    /// The estimator it used.
    critic: &'static str,
    /// The largest |g*| or |g_hat| per pair over the grid (one scale for every cell).
    scale: f64,
    /// The cells (state indices) of its first sampled episodes.
    episodes: Vec<&'a [u32]>,
    /// K, or 0 for an exact estimator.
    of: usize,
}

/// The last step of `sim`, or None before the first step.
fn last_step<'a>(sim: &'a core::Simulation, g_star: &[f64], g_hat: &[f64]) -> Option<LastStep<'a>> {
    let last = sim.last_step()?;
    Some(LastStep {
        step: last.record.step,
        critic: last.record.critic.name(),
        scale: live_max(sim.world(), &[g_star, g_hat]),
        episodes: last.episodes.iter().collect(),
        of: match last.record.critic.is_sampled() {
            true => sim.settings().episodes,
            false => 0,
        },
    })
}

/// What the critic's features look like at one cell.
#[derive(Serialize)]
struct CriticFeatures {
    /// `score` (the compatible features, built from the policy's), `axes` or the feature set
    /// the incompatible critic uses.
    basis: &'static str,
    /// The policy's feature set.
    features: &'static str,
    /// Per move, the components x(s, a) is built from (moves that list one share it).
    moves: Vec<Vec<usize>>,
}

/// The critic's features at cell `s`, or None without a critic.
fn critic_features(sim: &core::Simulation, s: usize) -> Option<CriticFeatures> {
    let basis = sim.critic_basis()?;
    let name = match basis {
        core::exact::critic::Basis::Score(_) => "score",
        core::exact::critic::Basis::Axes => "axes",
        core::exact::critic::Basis::Phi(f) => f.set().name(),
    };
    Some(CriticFeatures {
        basis: name,
        features: sim.features().set().name(),
        moves: (0..N_ACTIONS)
            .map(|a| basis.components(sim.world(), s, a))
            .collect(),
    })
}

/// What a cell is.
#[derive(Serialize)]
#[serde(rename_all = "lowercase")]
enum CellKind {
    /// A decision state.
    Open,
    /// A decision state whose moves are mirrored.
    Swapped,
    /// Impassable.
    Wall,
    /// Where an episode ends.
    Terminal,
}

/// One cell as the inspector and the SVG grid read it. The per-move lists (up, right, down,
/// left) are empty off the live cells, and `fw`, `gStar`, `gHat` also without a critic or
/// before the first step.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct CellView<'a> {
    /// Its row (0 at the top).
    row: usize,
    /// Its column.
    col: usize,
    /// What it is.
    kind: CellKind,
    /// A terminal's name, or null.
    name: Option<&'a str>,
    /// A terminal's reward, or null.
    reward: Option<f64>,
    /// pi(a | s).
    probs: &'a [f64],
    /// A(s, a).
    adv: &'a [f64],
    /// Q(s, a).
    q: &'a [f64],
    /// V(s) (0 where the core has none).
    v: f64,
    /// d(s) (0 where the core has none).
    d: f64,
    /// The critic the next step fits, centred as it stands in for A.
    fw: &'a [f64],
    /// The last step's g* per move, as the change phi(s, a) . g* makes in its logit.
    g_star: &'a [f64],
    /// The last step's g_hat per move, likewise.
    g_hat: &'a [f64],
}

/// Cell `s` of `sim`, `fw`, `g_star` and `g_hat` read per move as [`CellView`] says.
fn cell_view<'a>(
    sim: &'a core::Simulation,
    s: usize,
    fw: &'a [f64],
    g_star: &'a [f64],
    g_hat: &'a [f64],
) -> CellView<'a> {
    let world = sim.world();
    let eval = sim.evaluation();
    let c = world.cell(s);
    let live = world.is_live(s);
    // Empty off the live cells, and for a vector that is not there (no critic, no step).
    let pick = |v: &'a [f64]| match v.get(s * N_ACTIONS..(s + 1) * N_ACTIONS) {
        Some(x) if live => x,
        _ => &[],
    };
    let (kind, terminal) = match world.kind(s) {
        core::CellKind::Open => (CellKind::Open, None),
        core::CellKind::Swapped => (CellKind::Swapped, None),
        core::CellKind::Wall => (CellKind::Wall, None),
        core::CellKind::Terminal(i) => (CellKind::Terminal, world.terminals().get(i)),
    };
    CellView {
        row: c.row,
        col: c.col,
        kind,
        name: terminal.map(|t| t.name.as_str()),
        reward: terminal.map(|t| t.reward),
        probs: pick(sim.policy().probs()),
        adv: pick(&eval.adv),
        q: pick(&eval.q),
        v: eval.v.get(s).copied().unwrap_or(0.0),
        d: eval.d.get(s).copied().unwrap_or(0.0),
        fw: pick(fw),
        g_star: pick(g_star),
        g_hat: pick(g_hat),
    }
}

/// The largest d(s) over the live cells (0 when there are none): the shading's scale.
fn d_max(world: &core::World, d: &[f64]) -> f64 {
    world
        .live_states()
        .iter()
        .filter_map(|&s| d.get(s).copied())
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max)
}

/// A terminal cell.
#[derive(Serialize)]
struct Terminal<'a> {
    /// Its row.
    row: usize,
    /// Its column.
    col: usize,
    /// Paid on entering.
    reward: f64,
    /// What people call it ("goal", "trap").
    name: &'a str,
}

/// The world's fields that both a [`Layout`] and a [`Snapshot`] begin with.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct WorldView<'a> {
    /// Rows of the grid.
    rows: usize,
    /// Columns of the grid.
    cols: usize,
    /// The start cell.
    start: At,
    /// The discount.
    gamma: f64,
    /// The reward of every move.
    step_reward: f64,
    /// The built-in world's name, or null for a world of one's own.
    world: Option<&'static str>,
    /// The terminals, in the world file's order.
    terminals: Vec<Terminal<'a>>,
}

fn world_view(world: &core::World) -> WorldView<'_> {
    WorldView {
        rows: world.rows(),
        cols: world.cols(),
        start: at(world.start()),
        gamma: world.gamma(),
        step_reward: world.step_reward(),
        world: world.spec().builtin_name(),
        terminals: world
            .terminals()
            .iter()
            .map(|t| Terminal {
                row: t.at.row,
                col: t.at.col,
                reward: t.reward,
                name: &t.name,
            })
            .collect(),
    }
}

/// What changes only with the world, for a grid drawn from `fields()`.
#[derive(Serialize)]
pub(crate) struct Layout<'a> {
    /// Size, start, gamma, step reward, name and terminals.
    #[serde(flatten)]
    world: WorldView<'a>,
    /// The walls, in the world file's order.
    walls: Vec<At>,
    /// The swapped cells, in the world file's order.
    swapped: Vec<At>,
}

/// The layout of `world`.
pub(crate) fn layout(world: &core::World) -> Layout<'_> {
    Layout {
        world: world_view(world),
        walls: world.walls().iter().copied().map(at).collect(),
        swapped: world.swapped().iter().copied().map(at).collect(),
    }
}

/// Most cells of a world whose class best the page finds by ascent on its thread (a few
/// tens of ms on the built-in grids of up to 400 cells); above, the page's worker finds it
/// ([`class_best_for`]) and the snapshot names it in `classBestWanted`.
const ASCENT_MAX_CELLS: usize = 400;

thread_local! {
    /// Class bests found so far, per world and policy class (a world's class best never
    /// changes, and the ascent is the dear part of a view).
    static CLASS_BESTS: std::cell::RefCell<Vec<(String, Option<core::ClassBest>)>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

/// The cache's key of a world and policy class: the world's file text and the class.
fn class_best_key(world: &core::World, class: core::PolicyClass) -> String {
    format!("{}|{class:?}", world.spec().to_json())
}

/// The best return of a policy class, the curve's second reference line.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct ClassBest {
    /// sup J over the class (or its bound).
    value: f64,
    /// How it was found, in words.
    method: String,
    /// How it was found, as a key for the page.
    key: &'static str,
    /// Whether the class reaches J* (the curve then draws J* alone).
    reaches_optimal: bool,
    /// Whether `value` is a bound (the epsilon-soft learners'), not a value reached.
    bound: bool,
}

impl From<core::ClassBest> for ClassBest {
    fn from(b: core::ClassBest) -> Self {
        ClassBest {
            value: b.value,
            method: b.method(),
            key: b.method_key(),
            reaches_optimal: b.reaches_optimal,
            bound: b.found == core::Found::EpsilonSoftBound,
        }
    }
}

/// The curve's second reference line of the run's policy class, and the class's key when it
/// is left to the worker: `(classBest, classBestWanted)`. The line is None when the class is
/// one the page does not search on its thread (an ascent on a world above
/// [`ASCENT_MAX_CELLS`] cells: then the key is given) or whose search failed.
fn class_best(sim: &core::Simulation) -> (Option<ClassBest>, Option<String>) {
    let s = sim.settings();
    let class = core::PolicyClass::of_run(s.critic, sim.features().set(), s.epsilon);
    let world = sim.world();
    let key = class_best_key(world, class);
    let dear = core::instruments::class_best::needs_ascent(world, class)
        && world.n_states() > ASCENT_MAX_CELLS;
    if dear {
        return (None, Some(key));
    }
    let found = CLASS_BESTS.with(|cache| {
        if let Some((_, b)) = cache.borrow().iter().find(|(k, _)| *k == key) {
            return b.clone();
        }
        let b = core::class_best(world, class, core::AscentOptions::default()).ok();
        let mut cache = cache.borrow_mut();
        if cache.len() >= 64 {
            cache.remove(0);
        }
        cache.push((key, b.clone()));
        b
    });
    (found.map(ClassBest::from), None)
}

/// What `classBestFor` returns.
#[derive(Serialize)]
struct ClassBestFor {
    /// The class's key, as in a snapshot's `classBestWanted`.
    key: String,
    /// The class best as in a snapshot's `classBest`, or null when the search failed.
    best: Option<ClassBest>,
}

/// The class best of a run description's world and policy class (its features, and the
/// estimator and epsilon it ends with), however large the world: `{key, best}`, `best` as in
/// a snapshot's `classBest` (null when the search failed), `key` as in `classBestWanted`.
/// For the page's worker: an ascent on the 100 x 100 field takes seconds. Throws on a bad
/// description.
#[wasm_bindgen(js_name = classBestFor)]
pub fn class_best_for(recipe: JsValue) -> Result<JsValue, JsError> {
    let json = crate::input::text("the run description", &recipe, crate::MAX_TEXT)?;
    let recipe = core::Recipe::from_json(&json).map_err(crate::js_err)?;
    recipe.validate().map_err(crate::js_err)?;
    let world = core::World::new(recipe.world.clone()).map_err(crate::js_err)?;
    let s = core::instruments::spread::settings_at_end(&recipe);
    let class = core::PolicyClass::of_run(s.critic, recipe.features, s.epsilon);
    let best = core::class_best(&world, class, core::AscentOptions::default()).ok();
    to_js(&ClassBestFor {
        key: class_best_key(&world, class),
        best: best.map(ClassBest::from),
    })
}

/// The largest |Q| and the largest |A| or |f_w| over the grid, so bars of different cells
/// compare.
#[derive(Serialize)]
struct Scales {
    /// The largest |Q(s, a)| over the live pairs.
    q: f64,
    /// The largest |A(s, a)| or |f_w(s, a)| over the live pairs.
    adv: f64,
}

/// What happened, as the log names it.
#[derive(Serialize)]
#[serde(rename_all = "kebab-case")]
enum EventKind {
    /// A preset was loaded.
    Loaded,
    /// J came within 1% of J*.
    Optimal,
    /// A setting changed.
    Changed,
    /// theta back to 0.
    Reset,
    /// A fresh seed.
    NewSample,
    /// The run continued from an earlier step.
    Branched,
    /// A change was undone.
    Undone,
}

impl From<&core::EventKind> for EventKind {
    fn from(k: &core::EventKind) -> Self {
        use core::EventKind as K;
        match k {
            K::Loaded { .. } => EventKind::Loaded,
            K::ReachedOptimal { .. } => EventKind::Optimal,
            K::Changed { .. } => EventKind::Changed,
            K::Reset => EventKind::Reset,
            K::NewSample { .. } => EventKind::NewSample,
            K::Branched { .. } => EventKind::Branched,
            K::Undone { .. } | K::Rejoined { .. } => EventKind::Undone,
        }
    }
}

/// One line of the event log.
#[derive(Serialize)]
struct Event {
    /// The step count when it happened.
    step: u64,
    /// What happened.
    kind: EventKind,
    /// The log's sentence.
    message: String,
    /// The setting that changed (its label), or null.
    setting: Option<&'static str>,
    /// Whether it replaces the line before it (the same setting changed again at one step).
    merges: bool,
}

impl From<&core::Event> for Event {
    fn from(e: &core::Event) -> Self {
        Event {
            step: e.step,
            kind: (&e.kind).into(),
            message: e.message(),
            setting: match e.kind {
                core::EventKind::Changed { setting, .. } => Some(setting),
                _ => None,
            },
            merges: e.merges,
        }
    }
}

/// Everything the page draws, each frame. `sim` is the state shown and `run` the run itself
/// (they differ while the timeline shows an earlier step): the curve, the log and the marks
/// are the run's, the rest the state shown's.
///
/// Per cell, `fw` is the critic the next step fits and `gStar` / `gHat` the last step's g*
/// and g_hat read per move as the change phi(s, a) . g they make in that move's logit per
/// unit step ([`core::Features::logit_change`]: for the table, g's own (s, a) component).
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub(crate) struct Snapshot<'a> {
    /// Size, start, gamma, step reward, name and terminals.
    #[serde(flatten)]
    world: WorldView<'a>,
    /// Every cell, row-major (empty when a large grid reads `fields()` instead).
    cells: Vec<CellView<'a>>,
    /// The selected cell, or null.
    cell: Option<CellView<'a>>,
    /// The largest d over the live cells.
    d_max: f64,
    /// The policy's feature set.
    features: &'static str,
    /// K, the number of parameters.
    parameters: usize,
    /// The selected cell's index, or null.
    selected: Option<usize>,
    /// The critic's estimate of A at the selected cell, if live and there is a critic.
    selected_fw: Option<&'a [f64]>,
    /// The critic's features at the selected cell, if live and there is a critic.
    critic_features: Option<CriticFeatures>,
    /// One scale for the bars of every cell.
    scales: Scales,
    /// The last step, or null before the first.
    last_step: Option<LastStep<'a>>,
    /// Steps since the start or the last reset.
    step: u64,
    /// Steps since the start, across resets.
    clock: u64,
    /// J(theta).
    ret: f64,
    /// J*.
    optimal: f64,
    /// Whether J has come within 1% of J*.
    reached_optimal: bool,
    /// The policy class's best return, or null (see `classBestWanted`).
    class_best: Option<ClassBest>,
    /// The class's key when the page's worker is to find its best, else null.
    class_best_wanted: Option<String>,
    /// The last step's cos(g_hat, g*), or null.
    alignment: Option<f64>,
    /// The last step's critic error, or null.
    critic_error: Option<f64>,
    /// The last step's step size, or the next one's before the first.
    step_size: f64,
    /// |g*| at theta.
    grad_norm: f64,
    /// The estimator of the last step, or the next one's before the first.
    last_critic: &'static str,
    /// The live settings.
    settings: Settings,
    /// The preset's name, or null.
    preset: Option<&'static str>,
    /// The run's return curve since its last reset, decimated.
    history: Curve,
    /// The run's log lines after `eventsAfter`.
    events: Vec<Event>,
    /// Events the run ever logged.
    events_total: u64,
    /// The clock shown, or null at the run's end.
    viewing: Option<u64>,
    /// The run's clock.
    run_clock: u64,
    /// The run's step count.
    run_step: u64,
    /// The run's J.
    run_ret: f64,
    /// Whether the run has a change to undo.
    undoable: bool,
    /// The instruments' fields.
    #[serde(flatten)]
    instruments: Instruments,
}

/// The [`Snapshot`] of `sim` shown in `run`, handed to `out` (it borrows what it is built
/// from). `events_after` of the events ever logged are left out (the caller has them
/// already); `with_cells` false leaves `cells` empty.
pub(crate) fn snapshot<R>(
    sim: &core::Simulation,
    run: &core::Simulation,
    selected: Option<usize>,
    events_after: u64,
    with_cells: bool,
    out: impl FnOnce(&Snapshot<'_>) -> R,
) -> R {
    let world = sim.world();
    let eval = sim.evaluation();
    let fit = sim.critic_fit();
    let fw: &[f64] = fit.as_ref().map_or(&[], |f| f.f.as_slice());
    let (g_star, g_hat) = sim.last_step().map_or((Vec::new(), Vec::new()), |l| {
        let f = sim.features();
        (f.logit_change(l.grad), f.logit_change(l.estimate))
    });
    let cell = |s: usize| cell_view(sim, s, fw, &g_star, &g_hat);
    // Every cell as an object only when asked: a large grid reads `fields()` instead.
    let cells = match with_cells {
        true => (0..world.n_states()).map(cell).collect(),
        false => Vec::new(),
    };
    // The critic the next step uses, at the selected cell: its estimate of A there.
    let live_selected = selected.filter(|&s| world.is_live(s));
    let total = run.events_total();
    let kept = run.events().count() as u64;
    // The first kept event's ordinal among all events ever logged.
    let first = total.saturating_sub(kept);
    let skip = events_after.saturating_sub(first).min(kept) as usize;
    let s = sim.settings();
    let last = sim.last_record();
    let (class_best, class_best_wanted) = class_best(sim);
    out(&Snapshot {
        world: world_view(world),
        cells,
        cell: selected.map(cell),
        d_max: d_max(world, &eval.d),
        features: sim.features().set().name(),
        parameters: sim.features().dim(),
        selected,
        selected_fw: live_selected.and_then(|s| fw.get(s * N_ACTIONS..(s + 1) * N_ACTIONS)),
        critic_features: live_selected.and_then(|s| critic_features(sim, s)),
        scales: Scales {
            q: live_max(world, &[&eval.q]),
            adv: live_max(world, &[&eval.adv, fw]),
        },
        last_step: last_step(sim, &g_star, &g_hat),
        step: sim.step_count(),
        clock: sim.clock(),
        ret: sim.ret(),
        optimal: sim.optimal_return(),
        reached_optimal: sim.reached_optimal(),
        class_best,
        class_best_wanted,
        alignment: last.and_then(|r| r.alignment),
        critic_error: last.and_then(|r| r.critic_error),
        step_size: last.map_or(s.step_size(sim.step_count()), |r| r.step_size),
        grad_norm: core::estimators::norm(sim.gradient()),
        last_critic: last.map_or(s.critic, |r| r.critic).name(),
        settings: Settings(*s),
        preset: sim.preset().map(|p| p.name),
        history: Curve::of(&run.history().points()),
        events: run.events().skip(skip).map(Event::from).collect(),
        events_total: total,
        viewing: (!std::ptr::eq(sim, run)).then(|| sim.clock()),
        run_clock: run.clock(),
        run_step: run.step_count(),
        run_ret: run.ret(),
        undoable: run.can_undo(),
        instruments: Instruments::of(run),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn world_check_names_the_cell_or_gives_the_world() {
        let ok = world_check(Ok(core::WorldSpec::classic()));
        assert!(ok.ok);
        assert_eq!(ok.world, Some(core::WorldSpec::classic().to_json()));
        let mut stranded = core::WorldSpec::classic();
        stranded.gamma = 1.0;
        stranded.walls = vec![core::Cell::new(0, 1), core::Cell::new(1, 0)];
        let bad = world_check(Ok(stranded));
        assert!(!bad.ok);
        assert_eq!(bad.cell, Some([0, 0]));
        assert_eq!(bad.world, None);
        let unreadable = world_check(core::WorldSpec::from_json("{\"rows\": 5,"));
        assert!(!unreadable.ok);
        assert_eq!(unreadable.cell, None);
        assert!(unreadable.message.is_some_and(|m| !m.is_empty()));
    }
}
