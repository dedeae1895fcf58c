//! The spread of estimates for the page's worker: [`Spread`] draws REINFORCE estimates at one
//! theta a chunk at a time, [`Seeds`] replays a run description over several seeds. Both are
//! the core's (`pglab_core::instruments::spread`), so the page and `pglab estimate --summary` share one
//! definition of the alignment, the total variance and the band.

use pglab_core as core;
use wasm_bindgen::prelude::*;

use crate::input::{text, whole};
use crate::{js_err, MAX_TEXT};

/// Most estimates one [`Spread`] keeps.
const MAX_SAMPLES: f64 = 100_000.0;
/// Most seeds one [`Seeds`] replays.
const MAX_SEEDS: f64 = 100.0;
/// Most steps a [`Seeds`] replays per seed (the CSV export's bound).
const MAX_SEED_STEPS: u64 = crate::MAX_CSV_ROWS;

/// Most entries a theta may have (a 100 x 100 tabular policy has 40,000).
const MAX_THETA: u32 = 1 << 17;

/// theta: a Float64Array (checked, copied; at most [`MAX_THETA`] entries).
fn theta_of(v: &JsValue) -> Result<Vec<f64>, JsError> {
    crate::input::float64s("theta", v, MAX_THETA)
}

fn recipe_of(v: &JsValue) -> Result<core::Recipe, JsError> {
    let json = text("the run description", v, MAX_TEXT)?;
    core::Recipe::from_json(&json).map_err(js_err)
}

/// A NaN for "none" (an alignment of a zero estimate, a mean of no alignments).
fn or_nan(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::NAN)
}

/// REINFORCE estimates at one theta, drawn in chunks.
#[wasm_bindgen]
pub struct Spread {
    inner: core::instruments::spread::Sampling,
}

#[wasm_bindgen]
impl Spread {
    /// REINFORCE at `theta` (a Float64Array of K) in the world and features of the run
    /// description (JSON text), with the K, H, seed and gamma^t weighting it ends with, the
    /// value baseline on or off (`baseline`, a boolean). Throws on a bad description or theta.
    #[wasm_bindgen(constructor)]
    pub fn new(recipe: JsValue, theta: JsValue, baseline: JsValue) -> Result<Spread, JsError> {
        let recipe = recipe_of(&recipe)?;
        let theta = theta_of(&theta)?;
        let baseline = baseline
            .as_bool()
            .ok_or_else(|| crate::input::wrong("baseline", "true or false", &baseline))?;
        core::instruments::spread::Sampling::reinforce(&recipe, &theta, baseline)
            .map(|inner| Spread { inner })
            .map_err(js_err)
    }

    /// Draw `n` more estimates (a whole number; at most 100,000 in all); returns how many
    /// there are. A non-finite estimate throws.
    pub fn sample(&mut self, n: JsValue) -> Result<f64, JsError> {
        let have = self.inner.estimates().len() as f64;
        let n = whole("the number of estimates", &n, 0.0, MAX_SAMPLES - have)?;
        self.inner
            .sample(n as usize)
            .map(|m| m as f64)
            .map_err(js_err)
    }

    /// Episodes (K) and episode cut (H) each estimate samples, as `[K, H]`.
    pub fn options(&self) -> Vec<f64> {
        let s = self.inner.settings();
        vec![s.episodes as f64, s.horizon as f64]
    }

    /// The alignments cos(g_hat, g*) of the estimates so far, NaN where an estimate (or g*)
    /// has norm 0.
    pub fn alignments(&self) -> Vec<f64> {
        self.inner
            .summary()
            .alignments
            .into_iter()
            .map(or_nan)
            .collect()
    }

    /// `[M, mean alignment (NaN if none), estimates without one, total variance]`, the total
    /// variance being (1 / M) sum |g_hat - mean|^2.
    pub fn summary(&self) -> Vec<f64> {
        let s = self.inner.summary();
        vec![
            s.samples as f64,
            or_nan(s.mean_alignment),
            s.undefined() as f64,
            s.total_variance,
        ]
    }
}

/// A run description replayed over several seeds, in chunks.
#[wasm_bindgen]
pub struct Seeds {
    inner: core::instruments::spread::SeedRuns,
}

#[wasm_bindgen]
impl Seeds {
    /// Begin `count` (1 to 100) replays of the run description (JSON text), seed i being
    /// every seed of it plus i. Throws for more than 100,000 steps.
    #[wasm_bindgen(constructor)]
    pub fn new(recipe: JsValue, count: JsValue) -> Result<Seeds, JsError> {
        let count = whole("the number of seeds", &count, 1.0, MAX_SEEDS)?;
        let recipe = recipe_of(&recipe)?;
        if recipe.steps > MAX_SEED_STEPS {
            return Err(JsError::new(
                "several seeds replay at most 100,000 steps; this run is longer",
            ));
        }
        core::instruments::spread::SeedRuns::new(&recipe, count as usize)
            .map(|inner| Seeds { inner })
            .map_err(js_err)
    }

    /// Take up to `n` more steps over all seeds; returns the steps still to take.
    pub fn advance(&mut self, n: JsValue) -> Result<f64, JsError> {
        let n = whole("the number of steps", &n, 0.0, crate::MAX_STEPS_PER_CALL)?;
        self.inner
            .advance(n)
            .map(|left| left as f64)
            .map_err(js_err)
    }

    /// Steps in all (seeds times the run's steps).
    pub fn total(&self) -> f64 {
        (self.inner.steps() * self.inner.count() as u64) as f64
    }

    /// The band at clock 0, 1, ..., steps, concatenated: the lower quartiles, then the
    /// medians, then the upper quartiles (each steps + 1 long once every seed is done).
    pub fn band(&self) -> Vec<f64> {
        let b = self.inner.band();
        let mut out = b.lower;
        out.extend(b.median);
        out.extend(b.upper);
        out
    }
}
