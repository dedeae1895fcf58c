//! Recipes across the boundary: what fixes a run's state, as a plain object JavaScript can
//! write into a permalink and hand back. Everything coming in is checked here before the core
//! sees it; a bad field is an error that names the field and what it accepts.
//!
//! The shape, both ways:
//! `{ preset, start: { critic, baseline, alpha, episodes, horizon, seed }, changes: [{ step, kind, value }], steps }`
//! where `preset` is a preset key or `null`, `kind` is one of `critic`, `baseline`, `alpha`,
//! `episodes`, `horizon`, `seed`, and `value` is a critic name, a boolean or a number.

use pglab_core as core;
use serde::Serialize;
use wasm_bindgen::prelude::*;

use crate::{check_seed, check_whole};

/// A change's value: a critic name, a switch, or a number.
#[derive(Serialize, Debug, Clone, PartialEq)]
#[serde(untagged)]
pub enum ChangeValue {
    /// `baseline`.
    Switch(bool),
    /// `alpha`, `episodes`, `horizon`, `seed`.
    Number(f64),
    /// `critic`.
    Name(String),
}

/// One timed change.
#[derive(Serialize, Debug, Clone, PartialEq)]
pub struct ChangeView {
    step: f64,
    kind: String,
    value: ChangeValue,
}

/// The settings at step 0.
#[derive(Serialize, Debug, Clone, PartialEq)]
pub struct StartView {
    critic: String,
    baseline: bool,
    alpha: f64,
    episodes: f64,
    /// Optional coming in (the default cut H = 200 when absent).
    horizon: Option<f64>,
    seed: f64,
}

/// A recipe as JavaScript sees it.
#[derive(Serialize, Debug, Clone, PartialEq)]
pub struct RecipeView {
    preset: Option<String>,
    start: StartView,
    changes: Vec<ChangeView>,
    steps: f64,
}

impl From<&core::Recipe> for RecipeView {
    fn from(r: &core::Recipe) -> Self {
        let s = &r.start;
        RecipeView {
            preset: r.preset.map(str::to_owned),
            start: StartView {
                critic: s.critic.name().to_owned(),
                baseline: s.baseline,
                alpha: s.alpha,
                episodes: s.episodes as f64,
                horizon: Some(s.horizon as f64),
                seed: s.seed as f64,
            },
            changes: r
                .changes
                .iter()
                .map(|&(step, c)| {
                    let (kind, value) = match c {
                        core::Change::Critic(c) => {
                            ("critic", ChangeValue::Name(c.name().to_owned()))
                        }
                        core::Change::Baseline(b) => ("baseline", ChangeValue::Switch(b)),
                        core::Change::Alpha(a) => ("alpha", ChangeValue::Number(a)),
                        core::Change::Episodes(k) => ("episodes", ChangeValue::Number(k as f64)),
                        core::Change::Horizon(h) => ("horizon", ChangeValue::Number(h as f64)),
                        core::Change::Seed(s) => ("seed", ChangeValue::Number(s as f64)),
                    };
                    ChangeView {
                        step: step as f64,
                        kind: kind.to_owned(),
                        value,
                    }
                })
                .collect(),
            steps: r.steps as f64,
        }
    }
}

fn err(msg: String) -> JsError {
    JsError::new(&format!("recipe: {msg}"))
}

fn critic(name: &str, what: &str) -> Result<core::Critic, JsError> {
    core::Critic::from_name(name).map_err(|e| err(format!("{what}: {e}")))
}

fn alpha(a: f64, what: &str) -> Result<f64, JsError> {
    core::settings::check_alpha(a)
        .map(|()| a)
        .map_err(|e| err(format!("{what}: {e}")))
}

fn episodes(k: f64, what: &str) -> Result<usize, JsError> {
    check_whole(what, k, 1.0, core::settings::MAX_EPISODES as f64)
        .map(|k| k as usize)
        .map_err(err)
}

fn horizon(h: f64, what: &str) -> Result<usize, JsError> {
    check_whole(what, h, 1.0, core::settings::MAX_HORIZON as f64)
        .map(|h| h as usize)
        .map_err(err)
}

fn seed(s: f64, what: &str) -> Result<u64, JsError> {
    check_seed(s).map_err(|e| err(format!("{what}: {e}")))
}

fn number(v: &ChangeValue, what: &str) -> Result<f64, JsError> {
    match v {
        ChangeValue::Number(x) => Ok(*x),
        other => Err(err(format!("{what} must be a number, got {other:?}"))),
    }
}

/// `obj[key]`, or `undefined` when it cannot be read.
fn get(obj: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(obj, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

fn number_field(obj: &JsValue, key: &str, what: &str) -> Result<f64, JsError> {
    let v = get(obj, key);
    v.as_f64()
        .ok_or_else(|| err(format!("{what} must be a number, got {}", describe(&v))))
}

fn string_field(obj: &JsValue, key: &str, what: &str) -> Result<String, JsError> {
    let v = get(obj, key);
    v.as_string()
        .ok_or_else(|| err(format!("{what} must be a string, got {}", describe(&v))))
}

/// A short description of a JS value for messages.
fn describe(v: &JsValue) -> String {
    if let Some(t) = v.as_string() {
        format!("\"{t}\"")
    } else if let Some(x) = v.as_f64() {
        x.to_string()
    } else if let Some(b) = v.as_bool() {
        b.to_string()
    } else if v.is_null() {
        "null".into()
    } else if v.is_undefined() {
        "missing".into()
    } else if js_sys::Array::is_array(v) {
        "an array".into()
    } else {
        "an object".into()
    }
}

impl RecipeView {
    /// Read a recipe object from JavaScript, field by field.
    ///
    /// Read with `Reflect` rather than serde-wasm-bindgen's deserializer, which would add
    /// tens of kilobytes to the module for one object read once per permalink.
    pub fn from_js(value: JsValue) -> Result<Self, JsError> {
        const SHAPE: &str =
            "expected {preset, start: {critic, baseline, alpha, episodes, seed}, changes, steps}";
        if !value.is_object() {
            return Err(err(format!("{SHAPE}, got {}", describe(&value))));
        }
        let preset = match get(&value, "preset") {
            v if v.is_undefined() || v.is_null() => None,
            v => Some(v.as_string().ok_or_else(|| {
                err(format!(
                    "preset must be a preset key or null, got {}",
                    describe(&v)
                ))
            })?),
        };
        let start = get(&value, "start");
        if !start.is_object() {
            return Err(err(format!("{SHAPE}: start is {}", describe(&start))));
        }
        let horizon = match get(&start, "horizon") {
            v if v.is_undefined() || v.is_null() => None,
            _ => Some(number_field(&start, "horizon", "start.horizon")?),
        };
        let start = StartView {
            critic: string_field(&start, "critic", "start.critic")?,
            baseline: get(&start, "baseline")
                .as_bool()
                .ok_or_else(|| err("start.baseline must be true or false".into()))?,
            alpha: number_field(&start, "alpha", "start.alpha")?,
            episodes: number_field(&start, "episodes", "start.episodes")?,
            horizon,
            seed: number_field(&start, "seed", "start.seed")?,
        };
        let list = get(&value, "changes");
        let mut changes = Vec::new();
        if !(list.is_undefined() || list.is_null()) {
            if !js_sys::Array::is_array(&list) {
                return Err(err(format!(
                    "changes must be an array, got {}",
                    describe(&list)
                )));
            }
            for (i, c) in js_sys::Array::from(&list).iter().enumerate() {
                let what = format!("changes[{i}]");
                if !c.is_object() {
                    return Err(err(format!("{what} must be {{step, kind, value}}")));
                }
                let v = get(&c, "value");
                let value = if let Some(b) = v.as_bool() {
                    ChangeValue::Switch(b)
                } else if let Some(x) = v.as_f64() {
                    ChangeValue::Number(x)
                } else if let Some(t) = v.as_string() {
                    ChangeValue::Name(t)
                } else {
                    return Err(err(format!(
                        "{what}.value must be a critic name, a boolean or a number, got {}",
                        describe(&v)
                    )));
                };
                changes.push(ChangeView {
                    step: number_field(&c, "step", &format!("{what}.step"))?,
                    kind: string_field(&c, "kind", &format!("{what}.kind"))?,
                    value,
                });
            }
        }
        Ok(RecipeView {
            preset,
            start,
            changes,
            steps: number_field(&value, "steps", "steps")?,
        })
    }

    /// Check every field and build the core's recipe.
    pub fn to_core(&self) -> Result<core::Recipe, JsError> {
        let preset = match &self.preset {
            None => None,
            Some(name) => Some(
                core::PRESET_NAMES
                    .into_iter()
                    .find(|p| p == name)
                    .ok_or_else(|| {
                        err(format!(
                            "unknown preset \"{name}\" (one of {})",
                            core::PRESET_NAMES.join(", ")
                        ))
                    })?,
            ),
        };
        let s = &self.start;
        let start = core::Settings {
            critic: critic(&s.critic, "start.critic")?,
            baseline: s.baseline,
            alpha: alpha(s.alpha, "start.alpha")?,
            episodes: episodes(s.episodes, "start.episodes")?,
            horizon: match s.horizon {
                Some(h) => horizon(h, "start.horizon")?,
                None => core::settings::DEFAULT_HORIZON,
            },
            seed: seed(s.seed, "start.seed")?,
        };
        let steps = check_whole(
            "steps",
            self.steps,
            0.0,
            core::recipe::MAX_REPLAY_STEPS as f64,
        )
        .map_err(err)?;
        let mut changes = Vec::with_capacity(self.changes.len());
        for (i, c) in self.changes.iter().enumerate() {
            let what = format!("changes[{i}]");
            let step = check_whole(&format!("{what}.step"), c.step, 0.0, self.steps.max(0.0))
                .map_err(err)?;
            let v = &c.value;
            let change = match c.kind.as_str() {
                "critic" => match v {
                    ChangeValue::Name(n) => core::Change::Critic(critic(n, &what)?),
                    other => return Err(err(format!("{what}: a critic name, got {other:?}"))),
                },
                "baseline" => match v {
                    ChangeValue::Switch(b) => core::Change::Baseline(*b),
                    other => return Err(err(format!("{what}: true or false, got {other:?}"))),
                },
                "alpha" => core::Change::Alpha(alpha(number(v, &what)?, &what)?),
                "episodes" => core::Change::Episodes(episodes(number(v, &what)?, &what)?),
                "horizon" => core::Change::Horizon(horizon(number(v, &what)?, &what)?),
                "seed" => core::Change::Seed(seed(number(v, &what)?, &what)?),
                other => {
                    return Err(err(format!(
                        "{what}: unknown kind \"{other}\" (critic, baseline, alpha, episodes, horizon or seed)"
                    )))
                }
            };
            changes.push((step, change));
        }
        let recipe = core::Recipe {
            preset,
            start,
            changes,
            steps,
        };
        recipe.validate().map_err(|e| err(e.to_string()))?;
        Ok(recipe)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)] // a failed unwrap is the test failing
mod tests {
    use super::*;

    #[test]
    fn a_recipe_survives_the_trip_through_its_plain_form() {
        let mut sim = core::Simulation::from_preset("incompatible-critic", None).unwrap();
        sim.run(30).unwrap();
        sim.set_critic(core::Critic::Compatible);
        sim.run(20).unwrap();
        sim.set_alpha(10.0).unwrap();
        sim.new_sample(77);
        sim.set_baseline(false);
        sim.set_episodes(8).unwrap();
        sim.run(5).unwrap();
        let recipe = sim.recipe();
        let back = RecipeView::from(&recipe).to_core().unwrap();
        assert_eq!(back, recipe);
        let again = core::Simulation::from_recipe(&back).unwrap();
        assert_eq!(again.theta(), sim.theta());
        assert_eq!(again.step_count(), 55);
    }
}
