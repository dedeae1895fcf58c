//! The per-step numbers of every cell as flat arrays, for a grid too large to send as one
//! object per cell (the 100 x 100 field's 10,000 cells cost the JSON snapshot ~150 ms a
//! frame). The page reads them as `Float64Array`s that are copies, made by `fields()`, so
//! nothing it holds points into the module's memory (which moves when it grows).
//!
//! Layout, row-major by state s = row * cols + col: `pi` and `adv` hold 4 entries a cell
//! (moves up, right, down, left), `d` and `v` one. Off the live cells (walls, terminals)
//! `pi` and `adv` are 0, as `pglab run --trace` writes the policy there; `d` and `v` are
//! the core's own values everywhere (0 on walls and terminals).

use pglab_core as core;
use wasm_bindgen::prelude::*;

use core::N_ACTIONS;

/// The arrays of [`crate::Simulation::fields`], computed natively (and tested so).
pub(crate) struct Fields {
    pub pi: Vec<f64>,
    pub adv: Vec<f64>,
    pub d: Vec<f64>,
    pub v: Vec<f64>,
}

/// The live pairs of `per_pair` (4 entries a state), 0 off the live cells.
fn live_pairs(world: &core::World, per_pair: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; world.n_states() * N_ACTIONS];
    for &s in world.live_states() {
        let at = s * N_ACTIONS..(s + 1) * N_ACTIONS;
        if let (Some(to), Some(from)) = (out.get_mut(at.clone()), per_pair.get(at)) {
            to.copy_from_slice(from);
        }
    }
    out
}

pub(crate) fn of(sim: &core::Simulation) -> Fields {
    let world = sim.world();
    let eval = sim.evaluation();
    Fields {
        pi: live_pairs(world, sim.policy().probs()),
        adv: live_pairs(world, &eval.adv),
        d: eval.d.clone(),
        v: eval.v.clone(),
    }
}

/// `{pi, adv, d, v}` as fresh `Float64Array`s (copies out of the module's memory).
pub(crate) fn to_js(f: &Fields) -> Result<JsValue, JsError> {
    let out = js_sys::Object::new();
    for (key, values) in [("pi", &f.pi), ("adv", &f.adv), ("d", &f.d), ("v", &f.v)] {
        let array = js_sys::Float64Array::from(values.as_slice());
        js_sys::Reflect::set(&out, &JsValue::from_str(key), &array)
            .map_err(|_| JsError::new("could not build the fields"))?;
    }
    Ok(out.into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_the_cores_values_and_zero_off_the_live_cells() -> core::Result<()> {
        let mut sim = core::Simulation::from_preset("true-gradient", None)?;
        for _ in 0..5 {
            sim.step()?;
        }
        let f = of(&sim);
        let world = sim.world();
        let n = world.n_states();
        assert_eq!(
            (f.pi.len(), f.adv.len(), f.d.len(), f.v.len()),
            (4 * n, 4 * n, n, n)
        );
        let eval = sim.evaluation();
        for s in 0..n {
            let pairs = s * 4..s * 4 + 4;
            if world.is_live(s) {
                assert_eq!(f.pi[pairs.clone()], sim.policy().probs()[pairs.clone()]);
                assert_eq!(f.adv[pairs.clone()], eval.adv[pairs]);
                let total: f64 = f.pi[s * 4..s * 4 + 4].iter().sum();
                assert!((total - 1.0).abs() < 1e-12, "pi sums to 1 at a live cell");
            } else {
                assert!(f.pi[pairs.clone()]
                    .iter()
                    .chain(&f.adv[pairs])
                    .all(|&x| x == 0.0));
            }
            assert_eq!((f.d[s], f.v[s]), (eval.d[s], eval.v[s]));
        }
        // The terminals are not live: the goal (0, 4) has no moves.
        assert!(!world.is_live(4));
        Ok(())
    }
}
