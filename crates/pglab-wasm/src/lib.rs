//! The thin wasm-bindgen layer over `pglab-core`.
//!
//! JavaScript holds an opaque [`Simulation`] handle and reads one plain view model from
//! [`Simulation::snapshot`]; it never sees the core's memory layout. Every export returns
//! `Result<_, JsError>`: bad input is an exception with a message, and the instance keeps
//! its last good state. Nothing here indexes with, or unwraps, a value JavaScript sent.

use pglab_core as core;
use wasm_bindgen::prelude::*;

mod recipe;
mod view;

pub use recipe::{ChangeValue, ChangeView, RecipeView, StartView};
pub use view::{PresetView, Snapshot};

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

/// A whole number from JavaScript in `[lo, hi]`, or a message naming `what` and the range.
fn check_whole(what: &str, x: f64, lo: f64, hi: f64) -> Result<u64, String> {
    if x.is_finite() && x.fract() == 0.0 && (lo..=hi).contains(&x) {
        Ok(x as u64)
    } else {
        Err(format!(
            "{what} must be a whole number from {lo} to {hi}, got {x}"
        ))
    }
}

/// [`check_whole`] as a JS exception.
fn whole(what: &str, x: f64, lo: f64, hi: f64) -> Result<u64, JsError> {
    check_whole(what, x, lo, hi).map_err(|e| JsError::new(&e))
}

/// A seed from JavaScript: a whole number in [0, 2^53), or a message.
fn check_seed(seed: f64) -> Result<u64, String> {
    const MAX: f64 = 9_007_199_254_740_992.0; // 2^53: every integer below is exact in a JS number
    if seed.is_finite() && (0.0..MAX).contains(&seed) && seed.fract() == 0.0 {
        Ok(seed as u64)
    } else {
        Err(format!(
            "seed must be a whole number from 0 to 2^53 - 1, got {seed}"
        ))
    }
}

/// [`check_seed`] as a JS exception.
fn seed_from_js(seed: f64) -> Result<u64, JsError> {
    check_seed(seed).map_err(|e| JsError::new(&e))
}

/// The presets, for building menus: `[{name, title, story, critic, baseline, alpha, episodes, seed}]`.
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsError> {
    let list: Vec<PresetView> = core::PRESETS.iter().map(PresetView::from).collect();
    view::to_js(&list)
}

/// A simulation handle.
#[wasm_bindgen]
pub struct Simulation {
    inner: core::Simulation,
    selected: Option<usize>,
}

#[wasm_bindgen]
impl Simulation {
    /// Start the named preset; `seed` (optional) overrides the preset's fixed seed.
    #[wasm_bindgen(constructor)]
    pub fn new(preset: &str, seed: Option<f64>) -> Result<Simulation, JsError> {
        let seed = seed.map(seed_from_js).transpose()?;
        let inner = core::Simulation::from_preset(preset, seed).map_err(js_err)?;
        Ok(Simulation {
            inner,
            selected: None,
        })
    }

    /// Rebuild a run from a recipe object (see [`Simulation::recipe`]): the same state, bit for
    /// bit, as the run it was read from. Throws, naming the field, on anything invalid.
    #[wasm_bindgen(js_name = fromRecipe)]
    pub fn from_recipe(recipe: JsValue) -> Result<Simulation, JsError> {
        let recipe = RecipeView::from_js(recipe)?.to_core()?;
        let inner = core::Simulation::from_recipe(&recipe).map_err(js_err)?;
        Ok(Simulation {
            inner,
            selected: None,
        })
    }

    /// What fixes this run's state, as a plain object:
    /// `{preset, start: {critic, baseline, alpha, episodes, horizon, seed}, changes: [{step, kind, value}], steps}`.
    pub fn recipe(&self) -> Result<JsValue, JsError> {
        view::to_js(&RecipeView::from(&self.inner.recipe()))
    }

    /// The episode cut H of the current settings.
    pub fn horizon(&self) -> f64 {
        self.inner.settings().horizon as f64
    }

    /// Take `n` steps (a whole number, 0 to 1000000) and return how many were taken. A
    /// refused step (it would make theta non-finite) throws; the steps before it are kept.
    pub fn step(&mut self, n: f64) -> Result<f64, JsError> {
        let n = whole("the number of steps", n, 0.0, MAX_STEPS_PER_CALL)?;
        for taken in 0..n {
            if let Err(e) = self.inner.step() {
                return Err(JsError::new(&format!(
                    "stopped after {taken} of {n} steps: {e}"
                )));
            }
        }
        Ok(n as f64)
    }

    /// Choose the estimator: "true", "compatible", "incompatible" or "sampled".
    #[wasm_bindgen(js_name = setCritic)]
    pub fn set_critic(&mut self, name: &str) -> Result<(), JsError> {
        let c = core::Critic::from_name(name).map_err(js_err)?;
        self.inner.set_critic(c);
        Ok(())
    }

    /// Turn the value baseline of sampled returns on or off.
    #[wasm_bindgen(js_name = setBaseline)]
    pub fn set_baseline(&mut self, on: bool) {
        self.inner.set_baseline(on);
    }

    /// Set the step size alpha, in (0, 1e6].
    #[wasm_bindgen(js_name = setAlpha)]
    pub fn set_alpha(&mut self, alpha: f64) -> Result<(), JsError> {
        self.inner.set_alpha(alpha).map_err(js_err)
    }

    /// Set K, episodes per sampled estimate (1..=10000).
    #[wasm_bindgen(js_name = setEpisodes)]
    pub fn set_episodes(&mut self, k: f64) -> Result<(), JsError> {
        let k = whole("episodes", k, 1.0, core::settings::MAX_EPISODES as f64)?;
        self.inner.set_episodes(k as usize).map_err(js_err)
    }

    /// Set H, the cut of each sampled episode (1..=10000).
    #[wasm_bindgen(js_name = setHorizon)]
    pub fn set_horizon(&mut self, h: f64) -> Result<(), JsError> {
        let h = whole("horizon", h, 1.0, core::settings::MAX_HORIZON as f64)?;
        self.inner.set_horizon(h as usize).map_err(js_err)
    }

    /// theta back to 0, the step count to 0, the episode stream to the start of its seed.
    pub fn reset(&mut self) {
        self.inner.reset();
    }

    /// A fresh seed for the episode stream, from the browser's entropy; returns the seed.
    #[wasm_bindgen(js_name = newSample)]
    pub fn new_sample(&mut self) -> Result<f64, JsError> {
        let mut bytes = [0u8; 4];
        getrandom::getrandom(&mut bytes)
            .map_err(|e| JsError::new(&format!("no entropy for a new sample: {e}")))?;
        let seed = u64::from(u32::from_le_bytes(bytes));
        self.inner.new_sample(seed);
        Ok(seed as f64)
    }

    /// Reseed the episode stream with a given seed (permalinks replay this way).
    #[wasm_bindgen(js_name = setSeed)]
    pub fn set_seed(&mut self, seed: f64) -> Result<(), JsError> {
        let seed = seed_from_js(seed)?;
        self.inner.new_sample(seed);
        Ok(())
    }

    /// Select the cell shown in the inspector (row 0 at the top).
    #[wasm_bindgen(js_name = selectCell)]
    pub fn select_cell(&mut self, row: f64, col: f64) -> Result<(), JsError> {
        let w = self.inner.world();
        let row = whole("row", row, 0.0, w.rows().saturating_sub(1) as f64)?;
        let col = whole("column", col, 0.0, w.cols().saturating_sub(1) as f64)?;
        let cell = core::Cell::new(row as usize, col as usize);
        self.selected = Some(self.inner.world().index(cell).map_err(js_err)?);
        Ok(())
    }

    /// Clear the inspector's selection.
    #[wasm_bindgen(js_name = clearSelection)]
    pub fn clear_selection(&mut self) {
        self.selected = None;
    }

    /// The view model: grid, probabilities, d, V, A, J, J*, alignment, history, event log.
    ///
    /// `eventsAfter` (optional) is how many events the caller has already seen (a previous
    /// snapshot's `eventsTotal`): only newer events are included, so a page drawing every
    /// frame copies just what changed. Without it, every kept event is included.
    pub fn snapshot(&self, events_after: Option<f64>) -> Result<JsValue, JsError> {
        let after = events_after
            .map(|n| whole("eventsAfter", n, 0.0, 9_007_199_254_740_991.0))
            .transpose()?
            .unwrap_or(0);
        view::to_js(&Snapshot::new(&self.inner, self.selected, after))
    }

    /// The largest |theta_self - theta_other| over all entries (0 for identical runs); for
    /// comparing two runs step by step.
    #[wasm_bindgen(js_name = maxThetaDiff)]
    pub fn max_theta_diff(&self, other: &Simulation) -> Result<f64, JsError> {
        let (a, b) = (self.inner.theta(), other.inner.theta());
        if a.len() != b.len() {
            return Err(JsError::new(&format!(
                "the two runs have different worlds ({} and {} parameters)",
                a.len(),
                b.len()
            )));
        }
        Ok(a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max))
    }

    /// theta as a Float64Array (`theta[s * 4 + a]`), a copy, for comparing runs.
    pub fn theta(&self) -> Vec<f64> {
        self.inner.theta().to_vec()
    }

    /// Steps taken since the start or the last reset.
    #[wasm_bindgen(js_name = stepCount)]
    pub fn step_count(&self) -> f64 {
        self.inner.step_count() as f64
    }
}
