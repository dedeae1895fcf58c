//! The plain view models handed to JavaScript, written as the core's JSON and parsed by the
//! browser's `JSON.parse` (smaller than a serde serializer in the module, and as fast).
//! Field names are camelCase for the page.

use pglab_core as core;
use wasm_bindgen::prelude::*;

use core::json::Value as J;
use core::settings::{Accepts, Value, KNOBS, LIVE_KNOBS};
use core::{CellKind, N_ACTIONS};

use crate::tree::obj;

pub(crate) fn to_js(value: &J) -> Result<JsValue, JsError> {
    js_sys::JSON::parse(&core::json::write(value))
        .map_err(|_| JsError::new("could not build the view model"))
}

fn num(x: f64) -> J {
    J::Number(x)
}
fn text(s: &str) -> J {
    J::String(s.to_string())
}
fn opt(x: Option<f64>) -> J {
    x.map_or(J::Null, J::Number)
}
fn nums(v: &[f64]) -> J {
    J::Array(v.iter().map(|&x| J::Number(x)).collect())
}
fn list<T>(items: impl IntoIterator<Item = T>, f: impl Fn(T) -> J) -> J {
    J::Array(items.into_iter().map(f).collect())
}

/// What `readLink` returns: `{recipe, notices}`.
pub fn link(recipe: Option<String>, notices: &[String]) -> J {
    obj(vec![
        ("recipe", recipe.map_or(J::Null, J::String)),
        ("notices", list(notices, |n| text(n))),
    ])
}

/// What `checkWorld` returns: `{ok, message, cell, world}`. `ok` for a world that can be
/// run, and then `world` is its file text as the core writes it; otherwise `message` says why
/// not and `cell` is the `[row, col]` it is about, or null when it is about no one cell.
pub fn world_check(read: core::Result<core::WorldSpec>) -> J {
    let (ok, message, cell, world) = match read {
        Err(e) => (false, J::String(e.to_string()), J::Null, J::Null),
        Ok(spec) => match spec.problem() {
            Some((why, cell)) => (
                false,
                J::String(why),
                cell.map_or(J::Null, |c| nums(&[c.row as f64, c.col as f64])),
                J::Null,
            ),
            None => (true, J::Null, J::Null, J::String(spec.to_json())),
        },
    };
    obj(vec![
        ("ok", J::Bool(ok)),
        ("message", message),
        ("cell", cell),
        ("world", world),
    ])
}

/// What `stepPartial` returns: `{done, episodes, of, transitions}`. A step that is done has
/// sampled all of its episodes (none for an exact estimator: 0 of 0).
pub fn progress(sim: &core::Simulation, p: &core::simulation::Progress) -> J {
    obj(progress_fields(sim, p))
}

/// The fields of [`progress`].
fn progress_fields(
    sim: &core::Simulation,
    p: &core::simulation::Progress,
) -> Vec<(&'static str, J)> {
    use core::simulation::Progress;
    let (done, episodes, of, transitions) = match *p {
        Progress::Working {
            episodes,
            of,
            transitions,
        } => (false, episodes, of, transitions),
        Progress::Done { transitions, .. } => {
            let s = sim.settings();
            let of = if s.critic.is_sampled() { s.episodes } else { 0 };
            (true, of, of, transitions)
        }
    };
    vec![
        ("done", J::Bool(done)),
        ("episodes", num(episodes as f64)),
        ("of", num(of as f64)),
        ("transitions", num(transitions as f64)),
    ]
}

/// A slice of a replay (`replayPartial`): `progress`'s fields, `done` and no episodes when
/// there was no step left, and `left`, the steps still to take.
pub fn replay_progress(
    sim: &core::Simulation,
    p: Option<&core::simulation::Progress>,
    left: u64,
) -> J {
    let mut fields = match p {
        Some(p) => progress_fields(sim, p),
        None => vec![
            ("done", J::Bool(true)),
            ("episodes", num(0.0)),
            ("of", num(0.0)),
            ("transitions", num(0.0)),
        ],
    };
    fields.push(("left", num(left as f64)));
    obj(fields)
}

/// What `stepWithin` or `replayWithin` did: `{taken, transitions, done, episodes, of}` (`done`
/// false when the budget ended inside a step, `episodes` of `of` sampled so far), and `left`,
/// a replay's steps still to take.
pub fn within(w: &core::Within, left: Option<u64>) -> J {
    let (episodes, of) = w.pending.unwrap_or((0, 0));
    let mut fields = vec![
        ("taken", num(w.taken as f64)),
        ("transitions", num(w.transitions as f64)),
        ("done", J::Bool(w.pending.is_none())),
        ("episodes", num(episodes as f64)),
        ("of", num(of as f64)),
    ];
    if let Some(left) = left {
        fields.push(("left", num(left as f64)));
    }
    obj(fields)
}

/// A knob value: a string, a boolean or a number.
fn value(v: Value) -> J {
    match v {
        Value::Name(n) => text(n),
        Value::Switch(b) => J::Bool(b),
        Value::Number(x) => num(x),
    }
}

/// The live settings, by the knob table's names.
fn settings(s: &core::Settings) -> J {
    J::Object(
        LIVE_KNOBS
            .iter()
            .map(|&k| (k.spec().name.to_string(), value(s.get(k))))
            .collect(),
    )
}

/// The presets for menus: `[{name, title, story, world, features, settings}]`.
pub fn presets() -> J {
    list(&core::PRESETS, |p| {
        obj(vec![
            ("name", text(p.name)),
            ("title", text(p.title)),
            ("story", text(p.story)),
            ("world", text(p.world)),
            ("features", text(p.features.name())),
            ("settings", settings(&p.settings)),
        ])
    })
}

/// The built-in worlds with their recommended runs, shaped like the presets so the page
/// reads both alike: `[{name, title, purpose, story, world, features, settings}]`, `title`
/// the World menu's label and `world` the name again.
pub fn worlds() -> J {
    list(&core::gallery::BUILTIN_WORLDS, |&(name, label)| {
        let rec = core::gallery::recommended(name);
        obj(vec![
            ("name", text(name)),
            ("title", text(label)),
            (
                "purpose",
                core::gallery::purpose(name).map_or(J::Null, text),
            ),
            ("story", rec.map_or(J::Null, |r| text(r.story))),
            ("world", text(name)),
            ("features", rec.map_or(J::Null, |r| text(r.features.name()))),
            ("settings", rec.map_or(J::Null, |r| settings(&r.settings()))),
        ])
    })
}

/// The knob table: `[{name, key, label, help, live, kind, choices, min, max, openMin, whole,
/// slider, when, default, expected}]`; `slider` is `[min, max, step]`, step 0 meaning
/// logarithmic; `when` is `{knob, values}` (it matters only when that knob has one of those
/// values) or `null` (it always matters).
pub fn knobs() -> J {
    list(&KNOBS, |k| {
        let (kind, choices, range) = match k.accepts {
            Accepts::Choice(c) => (
                "choice",
                list(c, |&(v, l)| {
                    let group = core::settings::choice_group(k.name, v);
                    let note = core::settings::choice_note(k.name, v);
                    obj(vec![
                        ("value", text(v)),
                        ("label", text(l)),
                        ("group", group.map_or(J::Null, text)),
                        ("note", note.map_or(J::Null, text)),
                    ])
                }),
                None,
            ),
            Accepts::Switch => ("switch", J::Array(Vec::new()), None),
            Accepts::Number {
                min,
                max,
                open_min,
                whole,
                slider,
            } => (
                "number",
                J::Array(Vec::new()),
                Some((min, max, open_min, whole, slider)),
            ),
        };
        obj(vec![
            ("name", text(k.name)),
            ("key", text(k.key)),
            ("label", text(k.label)),
            ("help", text(k.help)),
            ("live", J::Bool(k.live)),
            ("kind", text(kind)),
            ("choices", choices),
            ("min", opt(range.map(|r| r.0))),
            ("max", opt(range.map(|r| r.1))),
            ("openMin", J::Bool(range.is_some_and(|r| r.2))),
            ("whole", J::Bool(range.is_some_and(|r| r.3))),
            (
                "slider",
                range
                    .and_then(|r| r.4)
                    .map_or(J::Null, |(a, b, c)| nums(&[a, b, c])),
            ),
            (
                "when",
                k.relevant.map_or(J::Null, |(knob, values)| {
                    obj(vec![
                        ("knob", text(knob)),
                        ("values", list(values, |v| text(v))),
                    ])
                }),
            ),
            ("default", value(k.default_value())),
            ("expected", text(&k.expected())),
        ])
    })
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

/// The last step as the grid draws it, or `null` before the first step: `{step, critic,
/// scale, episodes, of}`. `scale` is the largest |g*| or |g_hat| per pair over the grid (one
/// scale for every cell); `episodes` the cells (state indices) of the first sampled episodes,
/// `of` K (0 for exact estimators).
fn last_step(sim: &core::Simulation, g_star: &[f64], g_hat: &[f64]) -> J {
    let Some(last) = sim.last_step() else {
        return J::Null;
    };
    let sampled = last.record.critic.is_sampled();
    obj(vec![
        ("step", num(last.record.step as f64)),
        ("critic", text(last.record.critic.name())),
        ("scale", num(live_max(sim.world(), &[g_star, g_hat]))),
        (
            "episodes",
            list(last.episodes.iter(), |cells| {
                J::Array(cells.iter().map(|&c| num(f64::from(c))).collect())
            }),
        ),
        (
            "of",
            num(if sampled {
                sim.settings().episodes as f64
            } else {
                0.0
            }),
        ),
    ])
}

/// What the critic's features look like at cell `s`: `{basis, moves}`, `moves[a]` the
/// components x(s, a) is built from (moves that list the same component share it), or
/// `null` without a critic. `basis` is `score` (the compatible features, built from the
/// policy's), `axes` or the feature set the incompatible critic uses.
fn critic_features(sim: &core::Simulation, s: usize) -> J {
    let Some(basis) = sim.critic_basis() else {
        return J::Null;
    };
    let name = match basis {
        core::critic::Basis::Score(_) => "score",
        core::critic::Basis::Axes => "axes",
        core::critic::Basis::Phi(f) => f.set().name(),
    };
    obj(vec![
        ("basis", text(name)),
        ("features", text(sim.features().set().name())),
        (
            "moves",
            list(0..N_ACTIONS, |a| {
                list(basis.components(sim.world(), s, a), |i| num(i as f64))
            }),
        ),
    ])
}

/// One cell as the inspector and the SVG grid read it: `{row, col, kind, name, reward,
/// probs, adv, q, v, d, fw, gStar, gHat}`, the per-move lists empty off the live cells (and
/// `fw`, `gStar`, `gHat` empty when there is no critic or no step yet).
fn cell_view(sim: &core::Simulation, s: usize, fw: &[f64], g_star: &[f64], g_hat: &[f64]) -> J {
    let world = sim.world();
    let eval = sim.evaluation();
    let c = world.cell(s);
    let live = world.is_live(s);
    // Empty off the live cells, and for a vector that is not there (no critic, no step).
    let pick = |v: &[f64]| match v.get(s * N_ACTIONS..(s + 1) * N_ACTIONS) {
        Some(x) if live => nums(x),
        _ => J::Array(Vec::new()),
    };
    let (kind, terminal) = match world.kind(s) {
        CellKind::Open => ("open", None),
        CellKind::Swapped => ("swapped", None),
        CellKind::Wall => ("wall", None),
        CellKind::Terminal(i) => ("terminal", world.terminals().get(i)),
    };
    obj(vec![
        ("row", num(c.row as f64)),
        ("col", num(c.col as f64)),
        ("kind", text(kind)),
        ("name", terminal.map_or(J::Null, |t| text(&t.name))),
        ("reward", opt(terminal.map(|t| t.reward))),
        ("probs", pick(sim.policy().probs())),
        ("adv", pick(&eval.adv)),
        ("q", pick(&eval.q)),
        ("v", num(eval.v.get(s).copied().unwrap_or(0.0))),
        ("d", num(eval.d.get(s).copied().unwrap_or(0.0))),
        ("fw", pick(fw)),
        ("gStar", pick(g_star)),
        ("gHat", pick(g_hat)),
    ])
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

/// What changes only with the world, for a grid drawn from `fields()`: `{rows, cols, start,
/// gamma, stepReward, world, terminals: [{row, col, reward, name}], walls: [[row, col]],
/// swapped: [[row, col]]}`, the lists in the world file's order.
pub(crate) fn layout(world: &core::World) -> J {
    let at = |c: &core::Cell| nums(&[c.row as f64, c.col as f64]);
    obj(vec![
        ("rows", num(world.rows() as f64)),
        ("cols", num(world.cols() as f64)),
        ("start", at(&world.start())),
        ("gamma", num(world.gamma())),
        ("stepReward", num(world.step_reward())),
        ("world", world.spec().builtin_name().map_or(J::Null, text)),
        ("terminals", terminals(world)),
        ("walls", list(world.walls(), at)),
        ("swapped", list(world.swapped(), at)),
    ])
}

fn terminals(world: &core::World) -> J {
    list(world.terminals(), |t| {
        obj(vec![
            ("row", num(t.at.row as f64)),
            ("col", num(t.at.col as f64)),
            ("reward", num(t.reward)),
            ("name", text(&t.name)),
        ])
    })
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

/// The cache's key of a world and policy class: the world's spec and the class.
fn class_best_key(world: &core::World, class: core::PolicyClass) -> String {
    format!("{}|{class:?}", core::json::write(&world.spec().to_value()))
}

/// `{value, method, key, reachesOptimal, bound}` of a class best, or null.
fn class_best_json(found: Option<core::ClassBest>) -> J {
    found.map_or(J::Null, |b| {
        J::Object(vec![
            ("value".into(), num(b.value)),
            ("method".into(), text(&b.method())),
            ("key".into(), text(b.method_key())),
            ("reachesOptimal".into(), J::Bool(b.reaches_optimal)),
            (
                "bound".into(),
                J::Bool(b.found == core::Found::EpsilonSoftBound),
            ),
        ])
    })
}

/// The curve's second reference line ([`class_best_json`] of the run's policy class), and
/// the class's key when it is left to the worker: `(classBest, classBestWanted)`. The line is
/// null when the class is one the page does not search on its thread (an ascent on a world
/// above [`ASCENT_MAX_CELLS`] cells: then the key is given) or whose search failed.
fn class_best(sim: &core::Simulation) -> (J, J) {
    let s = sim.settings();
    let class = core::PolicyClass::of_run(s.critic, sim.features().set(), s.epsilon);
    let world = sim.world();
    let key = class_best_key(world, class);
    let dear = core::class_best::needs_ascent(world, class) && world.n_states() > ASCENT_MAX_CELLS;
    if dear {
        return (J::Null, text(&key));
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
    (class_best_json(found), J::Null)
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
    let s = core::spread::settings_at_end(&recipe);
    let class = core::PolicyClass::of_run(s.critic, recipe.features, s.epsilon);
    let best = core::class_best(&world, class, core::AscentOptions::default()).ok();
    to_js(&obj(vec![
        ("key", text(&class_best_key(&world, class))),
        ("best", class_best_json(best)),
    ]))
}

/// Everything the page draws: rows, cols, start, gamma, stepReward, world, terminals,
/// cells (each a [`cell_view`], or empty when `with_cells` is false), cell (the selected
/// one's, or null), dMax (the largest d over the live cells), features,
/// parameters, selected, selectedFw, criticFeatures, scales, lastStep, step, clock, ret,
/// optimal, reachedOptimal, classBest and classBestWanted ([`class_best`]), alignment, criticError, stepSize, gradNorm, lastCritic,
/// settings, preset, history, events (`{step, kind, message, setting, merges}`),
/// eventsTotal, and the instruments' downhill, recorded and marks.
///
/// Per cell, `fw` is the critic the next step fits (centred, as it stands in for A; empty
/// without a critic), and `gStar` / `gHat` the last step's g* and g_hat read per move as
/// the change phi(s, a) . g they make in that move's logit per unit step
/// ([`core::Features::logit_change`]: for the table, g's own (s, a) component); empty
/// before the first step. `scales` is `{q, adv}`: the largest |Q| and the largest |A| or
/// |f_w| over the grid, so bars of different cells compare.
///
/// `events_after` of the events ever logged are left out (the caller has them already).
///
/// `sim` is the state shown, `run` the run itself (they differ while the timeline shows an
/// earlier step): the curve, the log and the marks are the run's. `viewing` is the clock
/// shown, or `null` at the run's end; `runClock`, `runStep` and `runRet` the run's clock, step and J;
/// `undoable` whether the run has a change to undo.
pub(crate) fn snapshot(
    sim: &core::Simulation,
    run: &core::Simulation,
    selected: Option<usize>,
    events_after: u64,
    with_cells: bool,
) -> J {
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
        true => list(0..world.n_states(), cell),
        false => J::Array(Vec::new()),
    };
    // The critic the next step uses, at the selected cell: its estimate of A there.
    let live_selected = selected.filter(|&s| world.is_live(s));
    let selected_fw = live_selected
        .and_then(|s| fw.get(s * N_ACTIONS..(s + 1) * N_ACTIONS))
        .map_or(J::Null, nums);
    let scales = obj(vec![
        ("q", num(live_max(world, &[&eval.q]))),
        ("adv", num(live_max(world, &[&eval.adv, fw]))),
    ]);
    let points = run.history().points();
    let history = obj(vec![
        ("steps", list(&points, |p| num(p.step as f64))),
        ("returns", list(&points, |p| num(p.ret))),
        ("alignments", list(&points, |p| opt(p.alignment))),
    ]);
    let total = run.events_total();
    let kept = run.events().count() as u64;
    // The first kept event's ordinal among all events ever logged.
    let first = total.saturating_sub(kept);
    let skip = events_after.saturating_sub(first).min(kept) as usize;
    let events = list(run.events().skip(skip), |e| {
        let kind = match e.kind {
            core::EventKind::Loaded { .. } => "loaded",
            core::EventKind::ReachedOptimal { .. } => "optimal",
            core::EventKind::Changed { .. } => "changed",
            core::EventKind::Reset => "reset",
            core::EventKind::NewSample { .. } => "new-sample",
            core::EventKind::Branched { .. } => "branched",
            core::EventKind::Undone { .. } | core::EventKind::Rejoined { .. } => "undone",
        };
        let setting = match &e.kind {
            core::EventKind::Changed { setting, .. } => text(setting),
            _ => J::Null,
        };
        obj(vec![
            ("step", num(e.step as f64)),
            ("kind", text(kind)),
            ("message", text(&e.message())),
            ("setting", setting),
            ("merges", J::Bool(e.merges)),
        ])
    });
    let s = sim.settings();
    let last = sim.last_record();
    let start = world.start();
    let (best, best_wanted) = class_best(sim);
    let mut fields = vec![
        ("rows", num(world.rows() as f64)),
        ("cols", num(world.cols() as f64)),
        ("start", nums(&[start.row as f64, start.col as f64])),
        ("gamma", num(world.gamma())),
        ("stepReward", num(world.step_reward())),
        ("world", world.spec().builtin_name().map_or(J::Null, text)),
        ("terminals", terminals(world)),
        ("cells", cells),
        ("cell", selected.map_or(J::Null, cell)),
        ("dMax", num(d_max(world, &eval.d))),
        ("features", text(sim.features().set().name())),
        ("parameters", num(sim.features().dim() as f64)),
        ("selected", opt(selected.map(|s| s as f64))),
        ("selectedFw", selected_fw),
        (
            "criticFeatures",
            live_selected.map_or(J::Null, |s| critic_features(sim, s)),
        ),
        ("scales", scales),
        ("lastStep", last_step(sim, &g_star, &g_hat)),
        ("step", num(sim.step_count() as f64)),
        ("clock", num(sim.clock() as f64)),
        ("ret", num(sim.ret())),
        ("optimal", num(sim.optimal_return())),
        ("reachedOptimal", J::Bool(sim.reached_optimal())),
        ("classBest", best),
        ("classBestWanted", best_wanted),
        ("alignment", opt(last.and_then(|r| r.alignment))),
        ("criticError", opt(last.and_then(|r| r.critic_error))),
        (
            "stepSize",
            num(last.map_or(s.step_size(sim.step_count()), |r| r.step_size)),
        ),
        ("gradNorm", num(core::estimators::norm(sim.gradient()))),
        (
            "lastCritic",
            text(last.map_or(s.critic, |r| r.critic).name()),
        ),
        ("settings", settings(s)),
        ("preset", sim.preset().map_or(J::Null, |p| text(p.name))),
        ("history", history),
        ("events", events),
        ("eventsTotal", num(total as f64)),
        (
            "viewing",
            match std::ptr::eq(sim, run) {
                true => J::Null,
                false => num(sim.clock() as f64),
            },
        ),
        ("runClock", num(run.clock() as f64)),
        ("runStep", num(run.step_count() as f64)),
        ("runRet", num(run.ret())),
        ("undoable", J::Bool(run.can_undo())),
    ];
    fields.extend(crate::instruments::curve_fields(run));
    obj(fields)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field<'a>(v: &'a J, k: &str) -> &'a J {
        v.get(k).unwrap_or_else(|| panic!("no {k}"))
    }

    #[test]
    fn world_check_names_the_cell_or_gives_the_world() {
        let ok = world_check(Ok(core::WorldSpec::classic()));
        assert_eq!(field(&ok, "ok"), &J::Bool(true));
        assert_eq!(
            field(&ok, "world"),
            &J::String(core::WorldSpec::classic().to_json())
        );
        let mut stranded = core::WorldSpec::classic();
        stranded.gamma = 1.0;
        stranded.walls = vec![core::Cell::new(0, 1), core::Cell::new(1, 0)];
        let bad = world_check(Ok(stranded));
        assert_eq!(field(&bad, "ok"), &J::Bool(false));
        assert_eq!(field(&bad, "cell"), &nums(&[0.0, 0.0]));
        assert_eq!(field(&bad, "world"), &J::Null);
        let unreadable = world_check(core::WorldSpec::from_json("{\"rows\": 5,"));
        assert_eq!(field(&unreadable, "ok"), &J::Bool(false));
        assert_eq!(field(&unreadable, "cell"), &J::Null);
        assert!(matches!(field(&unreadable, "message"), J::String(m) if !m.is_empty()));
    }
}
