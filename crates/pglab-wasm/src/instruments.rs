//! The view-model fields of the page's instruments (the return curve's change marks, the
//! alignment strip's downhill count) and the estimators' descriptions: kept apart from
//! `view.rs` so the snapshot's core stays one list.

use pglab_core as core;

use core::json::Value as J;
use core::Edit;

use crate::tree::obj;

/// Most change marks a snapshot carries: the return curve draws the latest this many
/// (beyond, they would be a solid band; web/js/views/curve.js reads them all).
const MAX_MARKS: usize = 120;

/// `downhill` (steps since the last reset whose alignment was below 0), `recorded` (steps
/// since the last reset, every one, though the curve keeps a decimated few), `segmentStart`
/// (the clock the current curve began at), `marks` (`[{clock, kind: "set" | "reset", knob,
/// value}]`: the run description's edits on the curves drawn, the kept earlier segments' and
/// the current one's, at the run's clock, up to it, the last [`MAX_MARKS`]; `knob` and
/// `value` in the knob table's names and text form), `marksTotal` (how many there are) and
/// `curvesKey` (changes whenever the kept earlier curves do: read them again
/// with `earlierCurves()`).
pub(crate) fn curve_fields(sim: &core::Simulation) -> Vec<(&'static str, J)> {
    let h = sim.history();
    let begun = sim.segment_start();
    // Only the marks the curve draws, so a frame costs the same after 100,000 changes as
    // after 10: those up to the run's clock (a replay's later edits are not reached yet),
    // the last MAX_MARKS of them, and how many there are.
    let end = sim.clock();
    let reached = || sim.run_marks().filter(move |&(clock, _)| clock <= end);
    let total = reached().count();
    let marks = reached()
        .skip(total.saturating_sub(MAX_MARKS))
        .map(|(clock, edit)| {
            let (kind, knob, value) = match edit {
                Edit::Set(c) => (
                    "set",
                    J::String(c.knob().spec().name.into()),
                    J::String(c.text()),
                ),
                Edit::Reset => ("reset", J::Null, J::Null),
            };
            obj(vec![
                ("clock", J::Number(clock as f64)),
                ("kind", J::String(kind.into())),
                ("knob", knob),
                ("value", value),
            ])
        })
        .collect();
    vec![
        ("downhill", J::Number(h.downhill() as f64)),
        ("recorded", J::Number(h.steps() as f64)),
        ("segmentStart", J::Number(begun as f64)),
        ("marks", J::Array(marks)),
        ("marksTotal", J::Number(total as f64)),
        ("curvesKey", J::String(curves_key(sim))),
    ]
}

/// A short text that changes whenever the kept earlier curves do: each one's start, length
/// and last return (two different curves of one length from one clock end on different
/// returns, except by a coincidence of every bit).
fn curves_key(sim: &core::Simulation) -> String {
    let mut key = String::new();
    for (begun, h) in sim.earlier_curves() {
        let last = h.latest().map_or(0, |p| p.ret.to_bits());
        key.push_str(&format!("{begun}+{}:{last:x};", h.steps()));
    }
    key
}

/// The kept earlier curves, oldest first: `[{begun, steps, returns, alignments}]`, `steps`
/// within each segment (its clock is `begun + step`), decimated as the current curve is.
pub(crate) fn earlier_curves(sim: &core::Simulation) -> J {
    J::Array(
        sim.earlier_curves()
            .map(|(begun, h)| {
                let points = h.points();
                obj(vec![
                    ("begun", J::Number(begun as f64)),
                    (
                        "steps",
                        J::Array(points.iter().map(|p| J::Number(p.step as f64)).collect()),
                    ),
                    (
                        "returns",
                        J::Array(points.iter().map(|p| J::Number(p.ret)).collect()),
                    ),
                    (
                        "alignments",
                        J::Array(
                            points
                                .iter()
                                .map(|p| p.alignment.map_or(J::Null, J::Number))
                                .collect(),
                        ),
                    ),
                ])
            })
            .collect(),
    )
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
