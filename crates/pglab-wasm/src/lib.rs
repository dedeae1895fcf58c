//! The thin wasm-bindgen layer over `pglab-core`.
//!
//! JavaScript holds an opaque [`Simulation`] handle and reads one plain view model from
//! [`Simulation::snapshot`]; it never sees the core's memory layout. Every argument is taken
//! as a `JsValue` and its type checked here, without coercion (no `valueOf` or getter of the
//! caller's runs while a handle is borrowed); strings are length-checked before they are
//! copied. Every export returns `Result<_, JsError>`: bad input is an exception with a
//! message, and the instance keeps its last good state. Run descriptions cross as the core's
//! JSON text and links as query strings: one codec, the core's, for the page and the CLI.

use pglab_core as core;
use wasm_bindgen::prelude::*;

mod fields;
mod input;
mod instruments;
mod spread;
mod view;

use input::{number, text, whole};

/// Install the panic hook once, so an internal bug shows as a readable console error.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

fn js_err(e: core::Error) -> JsError {
    JsError::new(&e.to_string())
}

/// Most steps one `step(n)` call takes: enough for any fast-forward, small enough that a typo
/// cannot freeze the page.
pub const MAX_STEPS_PER_CALL: f64 = 1_000_000.0;
/// Longest run description or link read (the core caps them again).
pub(crate) const MAX_TEXT: u32 = 4 << 20;
/// Longest name (preset, knob, value) read.
const MAX_NAME: u32 = 64;
/// The largest whole number a JavaScript number holds exactly, 2^53 - 1.
const MAX_SAFE_INTEGER: f64 = 9_007_199_254_740_991.0;

/// A slice's `maxTransitions` (`stepPartial`, `replayPartial`): a whole number from 1 to
/// 2^53 - 1.
fn transitions(max_transitions: &JsValue) -> Result<u64, JsError> {
    whole(
        "the number of transitions",
        max_transitions,
        1.0,
        MAX_SAFE_INTEGER,
    )
}

/// The error of a step refused after `stopped.taken` of `n`.
fn stopped(stopped: core::StoppedAfter, n: u64) -> JsError {
    JsError::new(&format!(
        "stopped after {} of {n} steps: {}",
        stopped.taken, stopped.error
    ))
}

/// The presets, for building menus: `[{name, title, story, world, features, critic, ...}]`.
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsError> {
    view::to_js(&view::presets())
}

/// The built-in worlds and their recommended runs: `[{name, title, purpose, story, world,
/// features, settings}]`, in menu order (choosing one starts its run: `restartWith`).
#[wasm_bindgen]
pub fn worlds() -> Result<JsValue, JsError> {
    view::to_js(&view::worlds())
}

/// The knob table, for building controls: `[{name, key, label, help, live, kind, choices,
/// min, max, openMin, whole, slider, default}]`.
#[wasm_bindgen]
pub fn knobs() -> Result<JsValue, JsError> {
    view::to_js(&view::knobs())
}

/// The estimators with what each is, for the page's story: `[{name, describe}]`.
#[wasm_bindgen]
pub fn critics() -> Result<JsValue, JsError> {
    view::to_js(&instruments::critics())
}

/// Most steps a CSV export replays (a page's replays stop there too); `pglab run --csv`
/// writes longer runs.
pub const MAX_CSV_ROWS: u64 = 100_000;

/// The length of a link string too long to read (in UTF-16 units, each at least a byte of
/// UTF-8, so it is over the core's cap in bytes too), found before it is copied into the
/// module's memory; None for one that may be read (or is not a string).
fn too_long_link(query: &JsValue) -> Option<u32> {
    let units = input::string_length(query)?;
    // One more for the '?' the core strips.
    (units as usize > core::simulation::recipe::MAX_QUERY_BYTES + 1).then_some(units)
}

/// Read a link's query string (`?` optional): `{recipe, notices}` where `recipe` is the run
/// description as JSON text (for [`Simulation::from_recipe`]), or `null` when the query holds
/// no key of ours, and `notices` says what was ignored and why. `known` lists keys the host
/// page reads itself; `maxSteps` caps the replay (a notice says so). Never throws on a bad
/// query, only on arguments of the wrong type.
#[wasm_bindgen(js_name = readLink)]
pub fn read_link(query: JsValue, known: JsValue, max_steps: JsValue) -> Result<JsValue, JsError> {
    if let Some(units) = too_long_link(&query) {
        let notice = format!(
            "the link is {units} characters long; links longer than {} are not read",
            core::simulation::recipe::MAX_QUERY_BYTES
        );
        return view::to_js(&view::Link {
            recipe: None,
            notices: &[notice],
        });
    }
    let query = text("the link", &query, MAX_TEXT)?;
    let known = input::names("known keys", &known)?;
    let known: Vec<&str> = known.iter().map(String::as_str).collect();
    let max_steps = match max_steps.is_undefined() {
        true => core::simulation::recipe::MAX_REPLAY_STEPS,
        false => whole(
            "maxSteps",
            &max_steps,
            0.0,
            core::simulation::recipe::MAX_REPLAY_STEPS as f64,
        )?,
    };
    let read = core::Recipe::from_query(&query, &known, max_steps);
    view::to_js(&view::Link {
        recipe: read.recipe.map(|r| r.to_json()),
        notices: &read.notices,
    })
}

/// Read a link's side-by-side part (`compare=SETUP,SETUP,...`, the core's codec):
/// `{setups: [{preset, knobs: [[key, value], ...]}], notices}`, at most four setups, or `null`
/// when the query has no such part. Never throws on a bad query.
#[wasm_bindgen(js_name = readCompare)]
pub fn read_compare(query: JsValue) -> Result<JsValue, JsError> {
    // Too long to read: readLink says so, once.
    if too_long_link(&query).is_some() {
        return Ok(JsValue::NULL);
    }
    let query = text("the link", &query, MAX_TEXT)?;
    let Some(read) = core::simulation::compare::read(&query) else {
        return Ok(JsValue::NULL);
    };
    view::to_js(&read)
}

/// The side-by-side part of a link for these setups (JSON text of readCompare's `setups`):
/// `compare=...`. Throws on setups of the wrong shape.
#[wasm_bindgen(js_name = compareLink)]
pub fn compare_link(setups: JsValue) -> Result<String, JsError> {
    let json = text("the setups", &setups, MAX_TEXT)?;
    let setups = core::simulation::compare::setups_from_json(&json).map_err(js_err)?;
    Ok(core::simulation::compare::write(&setups))
}

/// One setup's run as a link of its own (`preset=P&KEY=VALUE...`), from the JSON text of one
/// of readCompare's `setups`. Throws on a setup of the wrong shape.
#[wasm_bindgen(js_name = setupQuery)]
pub fn setup_query(setup: JsValue) -> Result<String, JsError> {
    let json = text("the setup", &setup, MAX_TEXT)?;
    let setups =
        core::simulation::compare::setups_from_json(&format!("[{json}]")).map_err(js_err)?;
    match setups.as_slice() {
        [one] => Ok(one.query()),
        _ => Err(JsError::new("the setup must be one object")),
    }
}

/// Check a world file's text (the JSON of `pglab world --world FILE`) without starting a
/// run: `{ok, message, cell, world}` (see the page's editor): `ok` and `world`, the file text
/// as the core writes it, for a world that can run; else `message`, why not, and `cell`, the
/// `[row, col]` it is about or null. Never throws on a bad world, only on an argument that is
/// not a string (or is longer than 4 MiB).
#[wasm_bindgen(js_name = checkWorld)]
pub fn check_world(json: JsValue) -> Result<JsValue, JsError> {
    let json = text("the world", &json, MAX_TEXT)?;
    view::to_js(&view::world_check(core::WorldSpec::from_json(&json)))
}

/// A simulation handle.
#[wasm_bindgen]
pub struct Simulation {
    inner: core::Simulation,
    selected: Option<usize>,
    /// A replay still under way (see [`Simulation::start_replay`]).
    replay: Option<core::Replay>,
    /// The run as it stood at an earlier step, while the timeline shows one (`seek`).
    view: Option<core::Simulation>,
}

fn wrap(inner: core::Simulation) -> Simulation {
    Simulation {
        inner,
        selected: None,
        replay: None,
        view: None,
    }
}

impl Simulation {
    /// The state shown: the earlier step the timeline is at, or the run.
    fn shown(&self) -> &core::Simulation {
        self.view.as_ref().unwrap_or(&self.inner)
    }

    /// The run, to change it: a change while an earlier step is shown continues from that
    /// step first ("Continue from here"; the log says what was dropped).
    fn live(&mut self) -> Result<&mut core::Simulation, JsError> {
        if let Some(v) = self.view.take() {
            self.inner.branch(v.clock()).map_err(js_err)?;
        }
        Ok(&mut self.inner)
    }
}

#[wasm_bindgen]
impl Simulation {
    /// Start the named preset; `seed` (optional) overrides the preset's fixed seed.
    #[wasm_bindgen(constructor)]
    pub fn new(preset: JsValue, seed: JsValue) -> Result<Simulation, JsError> {
        let name = text("preset", &preset, MAX_NAME)?;
        let seed = match seed.is_undefined() || seed.is_null() {
            true => None,
            false => Some(whole("seed", &seed, 0.0, core::settings::MAX_SEED as f64)?),
        };
        core::Simulation::from_preset(&name, seed)
            .map(wrap)
            .map_err(js_err)
    }

    /// Rebuild a run from its description (JSON text, as [`Simulation::recipe`] gives): the
    /// same state, bit for bit. Throws, naming the field, on anything invalid.
    #[wasm_bindgen(js_name = fromRecipe)]
    pub fn from_recipe(recipe: JsValue) -> Result<Simulation, JsError> {
        let json = text("the run description", &recipe, MAX_TEXT)?;
        let recipe = core::Recipe::from_json(&json).map_err(js_err)?;
        core::Simulation::from_recipe(&recipe)
            .map(wrap)
            .map_err(js_err)
    }

    /// Begin replaying a run description (JSON text) without taking its steps yet: the run
    /// at its start. Then call `replay(n)` until it returns 0, so a long replay can run in
    /// chunks between frames (with a progress bar and a way to stop). The state after all
    /// chunks is the same, bit for bit, as `fromRecipe`.
    #[wasm_bindgen(js_name = startReplay)]
    pub fn start_replay(recipe: JsValue) -> Result<Simulation, JsError> {
        let json = text("the run description", &recipe, MAX_TEXT)?;
        let recipe = core::Recipe::from_json(&json).map_err(js_err)?;
        let (inner, replay) = core::Simulation::start_replay(&recipe).map_err(js_err)?;
        Ok(Simulation {
            inner,
            selected: None,
            replay: Some(replay),
            view: None,
        })
    }

    /// Take up to `n` more steps of the replay begun by `startReplay`; returns how many
    /// remain (0 when it is done, and always 0 for a run that is not replaying). A refused
    /// step throws and ends the replay where it stopped.
    pub fn replay(&mut self, n: JsValue) -> Result<f64, JsError> {
        let n = whole("the number of steps", &n, 0.0, MAX_STEPS_PER_CALL)?;
        let Some(mut replay) = self.replay.take() else {
            return Ok(0.0);
        };
        let left = self.inner.replay(&mut replay, n).map_err(js_err)?;
        if left > 0 {
            self.replay = Some(replay);
        }
        Ok(left as f64)
    }

    /// Work on the replay begun by `startReplay` for about `maxTransitions` simulated
    /// transitions (a whole number from 1 to 2^53 - 1), at most one step a call: its edits
    /// due now, then its next step begun or carried on as `stepPartial` does it. Returns
    /// `{done, episodes, of, transitions, left}`: `done` when that step was taken (or there
    /// was none), `episodes` of `of` sampled so far, `transitions` simulated by this call,
    /// `left` the steps still to take (0 when the replay is done, and always for a run that
    /// is not replaying). After the last slice the run is the same, bit for bit, as after
    /// `replay(n)`. A refused step throws and ends the replay where it stopped.
    #[wasm_bindgen(js_name = replayPartial)]
    pub fn replay_partial(&mut self, max_transitions: JsValue) -> Result<JsValue, JsError> {
        let max = transitions(&max_transitions)?;
        let Some(mut replay) = self.replay.take() else {
            return view::to_js(&view::replay_progress(&self.inner, None, 0));
        };
        let progress = self
            .inner
            .replay_partial(&mut replay, max)
            .map_err(js_err)?;
        let left = replay.remaining(self.inner.clock());
        if left > 0 {
            self.replay = Some(replay);
        }
        view::to_js(&view::replay_progress(&self.inner, progress.as_ref(), left))
    }

    /// Take up to `n` more steps of the replay begun by `startReplay` (a whole number, 0 to
    /// 1000000) within about `maxTransitions` simulated transitions in all, as `stepWithin`
    /// takes a run's: `{taken, transitions, done, episodes, of, left}`. The replay equals
    /// `replay(n)`'s, bit for bit, however it is cut. A refused step throws and ends the
    /// replay where it stopped.
    #[wasm_bindgen(js_name = replayWithin)]
    pub fn replay_within(
        &mut self,
        n: JsValue,
        max_transitions: JsValue,
    ) -> Result<JsValue, JsError> {
        let n = whole("the number of steps", &n, 0.0, MAX_STEPS_PER_CALL)?;
        let max = transitions(&max_transitions)?;
        let Some(mut replay) = self.replay.take() else {
            return view::to_js(&view::within(&core::Within::default(), Some(0)));
        };
        let within = self
            .inner
            .replay_within(&mut replay, n, max)
            .map_err(|e| stopped(e, n))?;
        let left = replay.remaining(self.inner.clock());
        if left > 0 {
            self.replay = Some(replay);
        }
        view::to_js(&view::within(&within, Some(left)))
    }

    /// Steps the replay still has to take (0 when not replaying).
    #[wasm_bindgen(js_name = replayRemaining)]
    pub fn replay_remaining(&self) -> f64 {
        self.replay
            .as_ref()
            .map_or(0.0, |r| r.remaining(self.inner.clock()) as f64)
    }

    /// A new run from theta = 0 with `name` (`world` or `features`) set to `value`: what
    /// changing the world or the features means, since both fix the number of parameters.
    /// New features keep this run's current settings; a built-in world brings its
    /// recommended run (features, settings, no preset), a world of its own (JSON) keeps them.
    #[wasm_bindgen(js_name = restartWith)]
    pub fn restart_with(&self, name: JsValue, value: JsValue) -> Result<Simulation, JsError> {
        let name = text("the setting", &name, MAX_NAME)?;
        let value = text(&name, &value, MAX_TEXT)?;
        let now = *self.shown().settings();
        let r = match name.as_str() {
            // A built-in world brings its recommended run; a world of its own keeps the
            // settings (the core decides: Recipe::with_world).
            "world" => self
                .inner
                .recipe()
                .with_world(now, &value)
                .map_err(js_err)?,
            "features" => core::Recipe {
                features: core::FeatureSet::from_name(&value).map_err(js_err)?,
                ..self.inner.recipe().restarted(now)
            },
            other => {
                return Err(JsError::new(&format!(
                    "restartWith takes world or features, got \"{}\"",
                    core::error::clip(other)
                )))
            }
        };
        core::Simulation::from_recipe(&r).map(wrap).map_err(js_err)
    }

    /// This run's world as the file format's JSON text (what `pglab world --world FILE`
    /// reads).
    #[wasm_bindgen(js_name = worldJson)]
    pub fn world_json(&self) -> String {
        self.inner.world().spec().to_json()
    }

    /// What fixes this run's state, as the core's JSON text (for a file or `fromRecipe`).
    pub fn recipe(&self) -> String {
        self.inner.recipe().to_json()
    }

    /// This run as CSV text, one row per step (`step,return,alignment,grad_norm,critic,
    /// critic_error,step_size`, as `pglab run --csv` writes it): its description replayed in
    /// the core, so every step is there, bit for bit. Throws for a run longer than 100,000
    /// steps (before any work) or a refused step.
    pub fn csv(&self) -> Result<String, JsError> {
        core::instruments::export::csv_of(&self.inner.recipe(), MAX_CSV_ROWS).map_err(js_err)
    }

    /// The permalink query of this run (without the `?`).
    pub fn link(&self) -> String {
        self.inner.recipe().to_query()
    }

    /// Take `n` steps (a whole number, 0 to 1000000) and return how many were taken. A
    /// refused step (it would make theta non-finite) throws; the steps before it are kept.
    ///
    /// Stepping, setting a knob, resetting or a new sample ends a replay under way (the run
    /// keeps the steps it replayed).
    pub fn step(&mut self, n: JsValue) -> Result<f64, JsError> {
        let n = whole("the number of steps", &n, 0.0, MAX_STEPS_PER_CALL)?;
        self.replay = None;
        // Whole steps (no transition budget): each is `step()`'s, bit for bit.
        let within = self
            .live()?
            .step_within(n, u64::MAX)
            .map_err(|e| stopped(e, n))?;
        Ok(within.taken as f64)
    }

    /// Take up to `n` steps (a whole number, 0 to 1000000) within about `maxTransitions`
    /// simulated transitions in all (a whole number from 1 to 2^53 - 1): whole steps while the
    /// budget lasts, and a step the budget ends inside stays under way, carried on by
    /// `stepPartial` or another `stepWithin` (as `stepPartial` leaves one). Returns `{taken,
    /// transitions, done, episodes, of}`: `done` false when a step is under way, `episodes` of
    /// `of` sampled. The steps are `step(n)`'s, bit for bit. A refused step throws; the steps
    /// before it are kept.
    #[wasm_bindgen(js_name = stepWithin)]
    pub fn step_within(
        &mut self,
        n: JsValue,
        max_transitions: JsValue,
    ) -> Result<JsValue, JsError> {
        let n = whole("the number of steps", &n, 0.0, MAX_STEPS_PER_CALL)?;
        let max = transitions(&max_transitions)?;
        self.replay = None;
        let within = self
            .live()?
            .step_within(n, max)
            .map_err(|e| stopped(e, n))?;
        view::to_js(&view::within(&within, None))
    }

    /// Work on one step for about `maxTransitions` simulated transitions (a whole number
    /// from 1 to 2^53 - 1), so a step of many sampled episodes can be spread over frames:
    /// returns `{done, episodes, of, transitions}` (`episodes` of `of` sampled so far,
    /// `transitions` simulated by this call). Episodes are never split, so a call may simulate
    /// up to one episode's cut more than asked. The call that samples the last episode takes
    /// the step (`done: true`); exact estimators take it in one call. The step is the same,
    /// bit for bit, as `step(1)`; until it is done the run shows the state before it, and
    /// `cancelStep`, a setting, a reset, a new sample or a replay drops it. A refused step
    /// throws, and the run stays as before it.
    #[wasm_bindgen(js_name = stepPartial)]
    pub fn step_partial(&mut self, max_transitions: JsValue) -> Result<JsValue, JsError> {
        let max = transitions(&max_transitions)?;
        self.replay = None;
        let progress = self.live()?.step_partial(max).map_err(js_err)?;
        view::to_js(&view::progress(&self.inner, &progress))
    }

    /// Drop the step under way (see `stepPartial`), if any: the run is exactly as before it
    /// began. Returns whether there was one.
    #[wasm_bindgen(js_name = cancelStep)]
    pub fn cancel_step(&mut self) -> bool {
        self.inner.cancel_step()
    }

    /// Turn one knob of the table (`knobs()`), by its name: a choice as a string, a switch
    /// as a boolean, a number as a number. Takes effect on the next step.
    pub fn set(&mut self, name: JsValue, value: JsValue) -> Result<(), JsError> {
        let name = text("the setting", &name, MAX_NAME)?;
        let knob = core::Knob::from_name(&name).ok_or_else(|| {
            JsError::new(&format!(
                "unknown setting \"{}\"; the settings are {}",
                core::error::clip(&name),
                core::settings::LIVE_KNOBS
                    .iter()
                    .map(|k| k.spec().name)
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
        let spec = knob.spec();
        let v = match spec.accepts {
            core::settings::Accepts::Choice(_) => spec
                .parse(&text(spec.name, &value, MAX_NAME)?)
                .map_err(js_err)?,
            core::settings::Accepts::Switch => core::settings::Value::Switch(
                value
                    .as_bool()
                    .ok_or_else(|| input::wrong(spec.name, "true or false", &value))?,
            ),
            core::settings::Accepts::Number { .. } => {
                core::settings::Value::Number(number(spec.name, &value)?)
            }
        };
        let change = core::Change::new(knob, v).map_err(js_err)?;
        self.replay = None;
        self.live()?.set(change).map_err(js_err)
    }

    /// theta back to 0, the step count to 0, the episode stream to the start of its seed.
    pub fn reset(&mut self) -> Result<(), JsError> {
        self.replay = None;
        self.live()?.reset();
        Ok(())
    }

    /// A fresh seed for the episode stream; returns the seed. `seed` (a whole number from 0 to
    /// 2^32 - 1) is the browser's entropy drawn by the caller (the facade draws it, so no read
    /// of the host's `crypto` runs inside this call); without one it is drawn here.
    #[wasm_bindgen(js_name = newSample)]
    pub fn new_sample(&mut self, seed: JsValue) -> Result<f64, JsError> {
        let seed = match seed.is_undefined() || seed.is_null() {
            false => whole("seed", &seed, 0.0, f64::from(u32::MAX))?,
            true => {
                let mut bytes = [0u8; 4];
                getrandom::getrandom(&mut bytes)
                    .map_err(|e| JsError::new(&format!("no entropy for a new sample: {e}")))?;
                u64::from(u32::from_le_bytes(bytes))
            }
        };
        self.replay = None;
        self.live()?.new_sample(seed).map_err(js_err)?;
        Ok(seed as f64)
    }

    /// Select the cell shown in the inspector (row 0 at the top).
    #[wasm_bindgen(js_name = selectCell)]
    pub fn select_cell(&mut self, row: JsValue, col: JsValue) -> Result<(), JsError> {
        let w = self.inner.world();
        let row = whole("row", &row, 0.0, w.rows().saturating_sub(1) as f64)?;
        let col = whole("column", &col, 0.0, w.cols().saturating_sub(1) as f64)?;
        let cell = core::Cell::new(row as usize, col as usize);
        self.selected = Some(w.index(cell).map_err(js_err)?);
        Ok(())
    }

    /// Clear the inspector's selection.
    #[wasm_bindgen(js_name = clearSelection)]
    pub fn clear_selection(&mut self) {
        self.selected = None;
    }

    /// The selected cell's index (row-major, row 0 at the top), or undefined when none is.
    /// The handle owns the selection: the page reads it here and in the snapshot.
    #[wasm_bindgen(js_name = selectedIndex)]
    pub fn selected_index(&self) -> Option<u32> {
        self.selected.and_then(|s| u32::try_from(s).ok())
    }

    /// The view model: world, probabilities, d, V, A, J, J*, alignment, critic error,
    /// settings, history, event log, and the selected cell's critic values.
    ///
    /// `eventsAfter` (optional) is how many events the caller has already seen (a previous
    /// snapshot's `eventsTotal`): only newer events are included.
    ///
    /// `withCells` (optional, a boolean, default true): false leaves `cells` empty, for a
    /// grid drawn from `layout()` and `fields()`, so a frame of a large world builds no
    /// object per cell; `cell`, the selected cell's, is always there.
    pub fn snapshot(&self, events_after: JsValue, with_cells: JsValue) -> Result<JsValue, JsError> {
        let after = match events_after.is_undefined() || events_after.is_null() {
            true => 0,
            false => whole("eventsAfter", &events_after, 0.0, MAX_SAFE_INTEGER)?,
        };
        let with_cells = match with_cells.is_undefined() || with_cells.is_null() {
            true => true,
            false => with_cells
                .as_bool()
                .ok_or_else(|| input::wrong("withCells", "true or false", &with_cells))?,
        };
        view::snapshot(
            self.shown(),
            &self.inner,
            self.selected,
            after,
            with_cells,
            |v| view::to_js(v),
        )
    }

    /// The return curves of the segments before the run's last resets that it keeps, oldest
    /// first: `[{begun, steps, returns, alignments}]` (a snapshot's `curvesKey` says when
    /// they change). The run's, also while an earlier step is shown.
    #[wasm_bindgen(js_name = earlierCurves)]
    pub fn earlier_curves(&self) -> Result<JsValue, JsError> {
        view::to_js(&instruments::earlier_curves(&self.inner))
    }

    /// What changes only with the world, read once per run: `{rows, cols, start, gamma,
    /// stepReward, world, terminals: [{row, col, reward, name}], walls: [[row, col]],
    /// swapped: [[row, col]]}`.
    pub fn layout(&self) -> Result<JsValue, JsError> {
        view::to_js(&view::layout(self.shown().world()))
    }

    /// The step shown, every cell at once, as `{pi, adv, d, v}`: `Float64Array`s that are
    /// fresh copies (never views of the module's memory), row-major by cell; `pi` and `adv`
    /// 4 a cell (up, right, down, left) and 0 off the live cells, `d` and `v` 1 a cell.
    pub fn fields(&self) -> Result<JsValue, JsError> {
        fields::to_js(&fields::of(self.shown()))
    }

    /// The largest |theta_self - theta_other| over all entries (0 for identical runs).
    #[wasm_bindgen(js_name = maxThetaDiff)]
    pub fn max_theta_diff(&self, other: &Simulation) -> Result<f64, JsError> {
        let (a, b) = (self.shown().theta(), other.shown().theta());
        if a.len() != b.len() {
            return Err(JsError::new(&format!(
                "the two runs have different numbers of parameters ({} and {})",
                a.len(),
                b.len()
            )));
        }
        Ok(a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max))
    }

    /// "Show an episode": the `shown`-th path shown of this run (a whole number, 0 first),
    /// drawn from the start under the policy of the step shown with a generator of its own,
    /// seeded with the core's `episode_seed(seed, shown)` and cut at the run's horizon:
    /// `{seed, horizon, moves, cells: [[row, col]], actions, rewards, return, end: "terminal"
    /// | "cut", terminal: {row, col, reward, name} | null}`. Changes nothing in the run.
    pub fn episode(&self, shown: JsValue) -> Result<JsValue, JsError> {
        let shown = whole("the episode's number", &shown, 0.0, MAX_SAFE_INTEGER)?;
        // The core's path, as `pglab episode` prints it.
        let sim = self.shown();
        view::to_js(&core::instruments::trajectory::shown(sim, shown).record(sim.world()))
    }

    /// theta as a Float64Array of K entries, a copy.
    pub fn theta(&self) -> Vec<f64> {
        self.shown().theta().to_vec()
    }

    /// Steps taken since the start or the last reset (at the step shown).
    #[wasm_bindgen(js_name = stepCount)]
    pub fn step_count(&self) -> f64 {
        self.shown().step_count() as f64
    }

    /// Steps taken since the start, across resets (the length of the run's description), at
    /// the step shown.
    pub fn clock(&self) -> f64 {
        self.shown().clock() as f64
    }

    /// Show the run as it stood at clock `k` (a whole number from 0 to the run's clock; the
    /// run's own clock shows the run again): theta, settings, grid and readouts of that
    /// step, bit for bit a fresh replay of its first `k` steps, from the core's nearest
    /// checkpoint. The run itself is unchanged until it is changed: a step, a setting, a
    /// reset or a new sample then continues from step `k` (as `continueHere`). Ends a
    /// replay under way.
    pub fn seek(&mut self, k: JsValue) -> Result<(), JsError> {
        let k = whole("the step", &k, 0.0, self.inner.clock() as f64)?;
        self.replay = None;
        self.view = match k == self.inner.clock() {
            true => None,
            false => Some(self.inner.at(k).map_err(js_err)?),
        };
        Ok(())
    }

    /// "Continue from here": make the step shown (`seek`) the end of the run, dropping the
    /// later steps and the changes timed after it. Returns false when the run's end is shown.
    #[wasm_bindgen(js_name = continueHere)]
    pub fn continue_here(&mut self) -> Result<bool, JsError> {
        let Some(v) = self.view.take() else {
            return Ok(false);
        };
        self.inner.branch(v.clock()).map_err(js_err)
    }

    /// "Undo": remove the run's last change; the run goes back to the core's checkpoint
    /// before it, and the rest is a replay to the same step, taken like `startReplay`'s
    /// (`replay(n)` or `replayPartial` until `replayRemaining()` is 0), so a long one can
    /// run between frames. The log line is written at once; the replay logs nothing. The
    /// run's end is shown afterwards. Returns false when there was nothing to undo.
    pub fn undo(&mut self) -> Result<bool, JsError> {
        self.replay = None;
        self.view = None;
        let replay = self.inner.undo_begin().map_err(js_err)?;
        let undone = replay.is_some();
        self.replay = replay.filter(|r| r.remaining(self.inner.clock()) > 0);
        Ok(undone)
    }
}
