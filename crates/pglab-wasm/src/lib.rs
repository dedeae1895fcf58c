//! The thin wasm-bindgen layer over `pglab-core`.
//!
//! JavaScript holds an opaque [`Simulation`] handle and reads one plain view model from
//! [`Simulation::snapshot`]; it never sees the core's memory layout. Every export returns
//! `Result<_, JsError>`: bad input is an exception with a message, and the instance keeps
//! its last good state. Nothing here indexes with, or unwraps, a value JavaScript sent.

use pglab_core as core;
use wasm_bindgen::prelude::*;

mod view;

pub use view::{PresetView, Snapshot};

/// Install the panic hook once, so an internal bug shows as a readable console error.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

fn js_err(e: core::Error) -> JsError {
    JsError::new(&e.to_string())
}

/// A seed from JavaScript: a whole number in [0, 2^53).
fn seed_from_js(seed: f64) -> Result<u64, JsError> {
    const MAX: f64 = 9_007_199_254_740_992.0; // 2^53: every integer below is exact in a JS number
    if seed.is_finite() && seed >= 0.0 && seed < MAX && seed.fract() == 0.0 {
        Ok(seed as u64)
    } else {
        Err(JsError::new(&format!(
            "seed must be a whole number from 0 to 2^53 - 1, got {seed}"
        )))
    }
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

    /// Take up to `n` steps and return how many were taken. A refused step (it would make
    /// theta non-finite) throws; the steps before it are kept.
    pub fn step(&mut self, n: u32) -> Result<u32, JsError> {
        for taken in 0..n {
            if let Err(e) = self.inner.step() {
                return Err(JsError::new(&format!(
                    "stopped after {taken} of {n} steps: {e}"
                )));
            }
        }
        Ok(n)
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
        if !(k.is_finite() && k.fract() == 0.0 && (1.0..=1e4).contains(&k)) {
            return Err(JsError::new(&format!(
                "episodes must be a whole number from 1 to 10000, got {k}"
            )));
        }
        self.inner.set_episodes(k as usize).map_err(js_err)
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
    pub fn select_cell(&mut self, row: u32, col: u32) -> Result<(), JsError> {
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
    pub fn snapshot(&self) -> Result<JsValue, JsError> {
        view::to_js(&Snapshot::new(&self.inner, self.selected))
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
