//! The plain view models handed to JavaScript. Field names are camelCase for the page.

use pglab_core as core;
use serde::Serialize;
use wasm_bindgen::prelude::*;

use core::settings::{Accepts, Value, KNOBS, LIVE_KNOBS};
use core::{CellKind, N_ACTIONS};

pub(crate) fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsError> {
    // Plain objects, not Maps, so the page can read fields directly.
    let ser = serde_wasm_bindgen::Serializer::json_compatible();
    value
        .serialize(&ser)
        .map_err(|e| JsError::new(&format!("could not build the view model: {e}")))
}

/// What `readLink` returns.
#[derive(Serialize)]
pub struct LinkView {
    /// The run description as JSON text, or `null`.
    pub recipe: Option<String>,
    /// One sentence per ignored part.
    pub notices: Vec<String>,
}

/// A knob value as JavaScript sees it: a string, a boolean or a number.
#[derive(Serialize, Clone, Copy)]
#[serde(untagged)]
pub enum ValueView {
    Name(&'static str),
    Switch(bool),
    Number(f64),
}

impl From<Value> for ValueView {
    fn from(v: Value) -> Self {
        match v {
            Value::Name(n) => ValueView::Name(n),
            Value::Switch(b) => ValueView::Switch(b),
            Value::Number(x) => ValueView::Number(x),
        }
    }
}

/// The live settings, by the knob table's names.
fn settings(s: &core::Settings) -> Vec<(&'static str, ValueView)> {
    LIVE_KNOBS
        .iter()
        .map(|&k| (k.spec().name, s.get(k).into()))
        .collect()
}

/// Serialise a list of (name, value) pairs as one object.
struct Fields(Vec<(&'static str, ValueView)>);

impl Serialize for Fields {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = ser.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// A preset for menus.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub struct PresetView {
    name: &'static str,
    title: &'static str,
    story: &'static str,
    world: &'static str,
    features: &'static str,
    /// The starting settings, by knob name (`critic`, `critic_features`, `alpha`, ...).
    settings: Fields,
}

pub fn presets() -> Vec<PresetView> {
    core::PRESETS
        .iter()
        .map(|p| PresetView {
            name: p.name,
            title: p.title,
            story: p.story,
            world: p.world,
            features: p.features.name(),
            settings: Fields(settings(&p.settings)),
        })
        .collect()
}

/// A choice of a menu.
#[derive(Serialize)]
pub struct ChoiceView {
    value: &'static str,
    label: &'static str,
}

/// A row of the knob table.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub struct KnobView {
    name: &'static str,
    key: &'static str,
    label: &'static str,
    help: &'static str,
    live: bool,
    /// "choice", "switch" or "number".
    kind: &'static str,
    choices: Vec<ChoiceView>,
    min: Option<f64>,
    max: Option<f64>,
    open_min: bool,
    whole: bool,
    /// `[min, max, step]` of the page's slider; step 0 means a logarithmic slider.
    slider: Option<[f64; 3]>,
    default: ValueView,
    /// What it accepts, in words.
    expected: String,
}

pub fn knobs() -> Vec<KnobView> {
    KNOBS
        .iter()
        .map(|k| {
            let (kind, choices, range) = match k.accepts {
                Accepts::Choice(list) => (
                    "choice",
                    list.iter()
                        .map(|&(value, label)| ChoiceView { value, label })
                        .collect(),
                    None,
                ),
                Accepts::Switch => ("switch", Vec::new(), None),
                Accepts::Number {
                    min,
                    max,
                    open_min,
                    whole,
                    slider,
                } => (
                    "number",
                    Vec::new(),
                    Some((min, max, open_min, whole, slider)),
                ),
            };
            KnobView {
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
                default: k.default.into(),
                expected: k.expected(),
            }
        })
        .collect()
}

/// One cell of the grid.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub struct CellView {
    row: usize,
    col: usize,
    /// "open", "swapped", "wall" or "terminal".
    kind: &'static str,
    /// A terminal's name and reward.
    name: Option<String>,
    reward: Option<f64>,
    /// pi(a|s) for up, right, down, left (empty for non-live cells).
    probs: Vec<f64>,
    /// A(s, a) in the same order.
    adv: Vec<f64>,
    /// Q(s, a) in the same order.
    q: Vec<f64>,
    v: f64,
    d: f64,
}

/// A terminal, for legends.
#[derive(Serialize)]
pub struct TerminalView {
    row: usize,
    col: usize,
    reward: f64,
    name: String,
}

/// A log line.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub struct EventView {
    step: u64,
    /// "loaded", "optimal", "changed", "reset" or "new-sample".
    kind: &'static str,
    message: String,
}

/// The return curve as parallel arrays.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub struct HistoryView {
    steps: Vec<u64>,
    returns: Vec<f64>,
    /// `null` where undefined.
    alignments: Vec<Option<f64>>,
}

/// Everything the page draws.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Snapshot {
    rows: usize,
    cols: usize,
    start: [usize; 2],
    gamma: f64,
    step_reward: f64,
    /// The built-in world's name (`classic`, `corridor`), or `null` for a world of its own.
    world: Option<&'static str>,
    terminals: Vec<TerminalView>,
    cells: Vec<CellView>,
    /// The policy's feature set and K.
    features: &'static str,
    parameters: usize,
    /// Index into `cells` of the inspected cell.
    selected: Option<usize>,
    /// The current critic's centred values f_w(s, a) at the selected cell (the fit the next
    /// step uses), `null` without a selection or without a fit.
    selected_fw: Option<Vec<f64>>,
    step: u64,
    /// Steps since the start, across resets.
    clock: u64,
    /// J(theta) now.
    ret: f64,
    /// J*.
    optimal: f64,
    reached_optimal: bool,
    /// cos(g_hat, g*) of the last step; `null` before the first step or when undefined.
    alignment: Option<f64>,
    /// The last step's critic error, `null` without a fit.
    critic_error: Option<f64>,
    /// alpha_k of the last step (the current alpha before any step).
    step_size: f64,
    /// |g*| at the current theta.
    grad_norm: f64,
    /// The critic the last step used (the current one before any step).
    last_critic: &'static str,
    /// The current settings by knob name.
    settings: Fields,
    preset: Option<&'static str>,
    history: HistoryView,
    /// The kept events (at most 200), oldest first, less those the caller has seen.
    events: Vec<EventView>,
    /// How many events were ever logged; pass it back as `eventsAfter`.
    events_total: u64,
}

impl Snapshot {
    /// The view of `sim`; `events_after` of the events ever logged are left out (the caller
    /// has them already).
    pub(crate) fn new(sim: &core::Simulation, selected: Option<usize>, events_after: u64) -> Self {
        let world = sim.world();
        let eval = sim.evaluation();
        let policy = sim.policy();
        let cells = (0..world.n_states())
            .map(|s| {
                let c = world.cell(s);
                let live = world.is_live(s);
                let pick = |v: &[f64]| -> Vec<f64> {
                    if live {
                        v[s * N_ACTIONS..(s + 1) * N_ACTIONS].to_vec()
                    } else {
                        Vec::new()
                    }
                };
                let (kind, terminal) = match world.kind(s) {
                    CellKind::Open => ("open", None),
                    CellKind::Swapped => ("swapped", None),
                    CellKind::Wall => ("wall", None),
                    CellKind::Terminal(i) => ("terminal", world.terminals().get(i)),
                };
                CellView {
                    row: c.row,
                    col: c.col,
                    kind,
                    name: terminal.map(|t| t.name.clone()),
                    reward: terminal.map(|t| t.reward),
                    probs: pick(policy.probs()),
                    adv: pick(&eval.adv),
                    q: pick(&eval.q),
                    v: eval.v[s],
                    d: eval.d[s],
                }
            })
            .collect();
        let selected_fw = selected.filter(|&s| world.is_live(s)).and_then(|s| {
            sim.critic_fit()
                .map(|fit| fit.f[s * N_ACTIONS..(s + 1) * N_ACTIONS].to_vec())
        });
        let points = sim.history().points();
        let history = HistoryView {
            steps: points.iter().map(|p| p.step).collect(),
            returns: points.iter().map(|p| p.ret).collect(),
            alignments: points.iter().map(|p| p.alignment).collect(),
        };
        let total = sim.events_total();
        let kept = sim.events().count() as u64;
        // The first kept event's ordinal among all events ever logged.
        let first = total.saturating_sub(kept);
        let skip = events_after.saturating_sub(first).min(kept) as usize;
        let events = sim
            .events()
            .skip(skip)
            .map(|e| EventView {
                step: e.step,
                kind: match e.kind {
                    core::EventKind::Loaded { .. } => "loaded",
                    core::EventKind::ReachedOptimal { .. } => "optimal",
                    core::EventKind::Changed { .. } => "changed",
                    core::EventKind::Reset => "reset",
                    core::EventKind::NewSample { .. } => "new-sample",
                },
                message: e.message(),
            })
            .collect();
        let s = sim.settings();
        let last = sim.last_record();
        let start = world.start();
        Snapshot {
            rows: world.rows(),
            cols: world.cols(),
            start: [start.row, start.col],
            gamma: world.gamma(),
            step_reward: world.step_reward(),
            world: world.spec().builtin_name(),
            terminals: world
                .terminals()
                .iter()
                .map(|t| TerminalView {
                    row: t.at.row,
                    col: t.at.col,
                    reward: t.reward,
                    name: t.name.clone(),
                })
                .collect(),
            cells,
            features: sim.features().set().name(),
            parameters: sim.features().dim(),
            selected,
            selected_fw,
            step: sim.step_count(),
            clock: sim.clock(),
            ret: sim.ret(),
            optimal: sim.optimal_return(),
            reached_optimal: sim.reached_optimal(),
            alignment: last.and_then(|r| r.alignment),
            critic_error: last.and_then(|r| r.critic_error),
            step_size: last.map_or(s.step_size(sim.step_count()), |r| r.step_size),
            grad_norm: core::estimators::norm(sim.gradient()),
            last_critic: last.map_or(s.critic, |r| r.critic).name(),
            settings: Fields(settings(s)),
            preset: sim.preset().map(|p| p.name),
            history,
            events,
            events_total: total,
        }
    }
}
