//! The plain view model handed to JavaScript. Field names are camelCase for the page.

use pglab_core as core;
use serde::Serialize;
use wasm_bindgen::prelude::*;

use core::{CellKind, N_ACTIONS};

pub(crate) fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsError> {
    // Plain objects, not Maps, so the page can read fields directly.
    let ser = serde_wasm_bindgen::Serializer::json_compatible();
    value
        .serialize(&ser)
        .map_err(|e| JsError::new(&format!("could not build the view model: {e}")))
}

/// A preset for menus.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub struct PresetView {
    name: &'static str,
    title: &'static str,
    story: &'static str,
    critic: &'static str,
    baseline: bool,
    alpha: f64,
    episodes: usize,
    seed: u64,
}

impl From<&core::Preset> for PresetView {
    fn from(p: &core::Preset) -> Self {
        PresetView {
            name: p.name,
            title: p.title,
            story: p.story,
            critic: p.settings.critic.name(),
            baseline: p.settings.baseline,
            alpha: p.settings.alpha,
            episodes: p.settings.episodes,
            seed: p.settings.seed,
        }
    }
}

/// One cell of the grid.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub struct CellView {
    row: usize,
    col: usize,
    /// "open", "wall", "goal" or "trap".
    kind: &'static str,
    /// pi(a|s) for up, right, down, left (empty for non-live cells).
    probs: Vec<f64>,
    /// A(s, a) in the same order.
    adv: Vec<f64>,
    /// Q(s, a) in the same order.
    q: Vec<f64>,
    v: f64,
    d: f64,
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
    goal: [usize; 2],
    trap: [usize; 2],
    gamma: f64,
    cells: Vec<CellView>,
    /// Index into `cells` of the inspected cell.
    selected: Option<usize>,
    step: u64,
    /// J(theta) now.
    ret: f64,
    /// J*.
    optimal: f64,
    reached_optimal: bool,
    /// cos(g_hat, g*) of the last step; `null` before the first step or when undefined.
    alignment: Option<f64>,
    /// |g*| at the current theta.
    grad_norm: f64,
    /// The critic the last step used (the current one before any step).
    last_critic: &'static str,
    critic: &'static str,
    baseline: bool,
    alpha: f64,
    episodes: usize,
    seed: u64,
    preset: Option<&'static str>,
    history: HistoryView,
    /// The kept events (at most 200), oldest first, less those the caller has seen.
    events: Vec<EventView>,
    /// How many events were ever logged; pass it back as `eventsAfter`.
    events_total: u64,
}

fn kind_name(k: CellKind) -> &'static str {
    match k {
        CellKind::Open => "open",
        CellKind::Wall => "wall",
        CellKind::Goal => "goal",
        CellKind::Trap => "trap",
    }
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
                CellView {
                    row: c.row,
                    col: c.col,
                    kind: kind_name(world.kind(s)),
                    probs: pick(policy.probs()),
                    adv: pick(&eval.adv),
                    q: pick(&eval.q),
                    v: eval.v[s],
                    d: eval.d[s],
                }
            })
            .collect();
        let rc = |c: core::Cell| [c.row, c.col];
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
        Snapshot {
            rows: world.rows(),
            cols: world.cols(),
            start: rc(world.start()),
            goal: rc(world.goal()),
            trap: rc(world.trap()),
            gamma: world.gamma(),
            cells,
            selected,
            step: sim.step_count(),
            ret: sim.ret(),
            optimal: sim.optimal_return(),
            reached_optimal: sim.reached_optimal(),
            alignment: last.and_then(|r| r.alignment),
            grad_norm: core::estimators::norm(sim.gradient()),
            last_critic: last.map_or(s.critic, |r| r.critic).name(),
            critic: s.critic.name(),
            baseline: s.baseline,
            alpha: s.alpha,
            episodes: s.episodes,
            seed: s.seed,
            preset: sim.preset().map(|p| p.name),
            history,
            events,
            events_total: total,
        }
    }
}
