//! The view-model fields of the page's instruments (the return curve's change marks, the
//! alignment strip's downhill count) and the estimators' descriptions: kept apart from
//! `view.rs` so the snapshot's core stays one list.

use pglab_core as core;

use core::json::Value as J;
use core::Edit;

use crate::view::obj;

/// `downhill` (steps since the last reset whose alignment was below 0), `recorded` (steps
/// since the last reset, every one, though the curve keeps a decimated few) and `marks`
/// (`[{step, kind: "set" | "reset", knob, value}]`: the run description's edits on the
/// current curve, `knob` and `value` in the knob table's names and text form).
pub(crate) fn curve_fields(sim: &core::Simulation) -> Vec<(&'static str, J)> {
    let h = sim.history();
    let marks = sim
        .marks()
        .map(|(step, edit)| {
            let (kind, knob, value) = match edit {
                Edit::Set(c) => (
                    "set",
                    J::String(c.knob().spec().name.into()),
                    J::String(c.text()),
                ),
                Edit::Reset => ("reset", J::Null, J::Null),
            };
            obj(vec![
                ("step", J::Number(step as f64)),
                ("kind", J::String(kind.into())),
                ("knob", knob),
                ("value", value),
            ])
        })
        .collect();
    vec![
        ("downhill", J::Number(h.downhill() as f64)),
        ("recorded", J::Number(h.steps() as f64)),
        ("marks", J::Array(marks)),
    ]
}

/// The estimators with what each is: `[{name, describe}]`, in menu order.
pub(crate) fn critics() -> J {
    J::Array(
        core::Critic::ALL
            .iter()
            .map(|c| {
                obj(vec![
                    ("name", J::String(c.name().into())),
                    ("describe", J::String(c.describe().into())),
                ])
            })
            .collect(),
    )
}
