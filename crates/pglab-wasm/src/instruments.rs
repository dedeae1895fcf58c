//! The view-model types of the page's instruments (the return curve with its change marks,
//! the alignment strip's downhill count) and the estimators' descriptions: kept apart from
//! `view.rs` so the snapshot's core stays one list.

use pglab_core as core;
use serde::Serialize;

use core::Edit;

/// Most change marks a snapshot carries: the return curve draws the latest this many
/// (beyond, they would be a solid band; web/js/views/curve.js reads them all).
const MAX_MARKS: usize = 120;

/// A return curve, decimated, as three lists of one length.
#[derive(Serialize)]
pub(crate) struct Curve {
    /// Step k of each point (within its segment).
    steps: Vec<u64>,
    /// J(theta_k).
    returns: Vec<f64>,
    /// cos(g_hat_k, g*_k), or null where undefined.
    alignments: Vec<Option<f64>>,
}

impl Curve {
    /// The curve of `points`.
    pub(crate) fn of(points: &[core::history::Point]) -> Curve {
        Curve {
            steps: points.iter().map(|p| p.step).collect(),
            returns: points.iter().map(|p| p.ret).collect(),
            alignments: points.iter().map(|p| p.alignment).collect(),
        }
    }
}

/// What a change mark marks.
#[derive(Serialize)]
#[serde(rename_all = "lowercase")]
enum MarkKind {
    /// A knob was set.
    Set,
    /// theta went back to 0.
    Reset,
}

/// One of the run description's edits on the curves drawn.
#[derive(Serialize)]
struct Mark {
    /// The run's clock at the edit.
    clock: u64,
    /// What it was.
    kind: MarkKind,
    /// The knob set (the knob table's name), or null for a reset.
    knob: Option<&'static str>,
    /// Its new value in the knob table's text form, or null for a reset.
    value: Option<String>,
}

/// The instruments' fields of a snapshot.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub(crate) struct Instruments {
    /// Steps since the last reset whose alignment was below 0.
    downhill: u64,
    /// Steps since the last reset, every one (the curve keeps a decimated few).
    recorded: u64,
    /// The clock the current curve began at.
    segment_start: u64,
    /// The edits on the curves drawn (the kept earlier segments' and the current one's), up
    /// to the run's clock, the last [`MAX_MARKS`].
    marks: Vec<Mark>,
    /// How many such edits there are.
    marks_total: usize,
    /// Changes whenever the kept earlier curves do: read them again with `earlierCurves()`.
    curves_key: String,
}

impl Instruments {
    /// The instruments of the run `sim`.
    pub(crate) fn of(sim: &core::Simulation) -> Instruments {
        let h = sim.history();
        // Only the marks the curve draws, so a frame costs the same after 100,000 changes as
        // after 10: those up to the run's clock (a replay's later edits are not reached yet),
        // the last MAX_MARKS of them, and how many there are.
        let end = sim.clock();
        let reached = || sim.run_marks().filter(move |&(clock, _)| clock <= end);
        let total = reached().count();
        let marks = reached()
            .skip(total.saturating_sub(MAX_MARKS))
            .map(|(clock, edit)| match edit {
                Edit::Set(c) => Mark {
                    clock,
                    kind: MarkKind::Set,
                    knob: Some(c.knob().spec().name),
                    value: Some(c.text()),
                },
                Edit::Reset => Mark {
                    clock,
                    kind: MarkKind::Reset,
                    knob: None,
                    value: None,
                },
            })
            .collect();
        Instruments {
            downhill: h.downhill(),
            recorded: h.steps(),
            segment_start: sim.segment_start(),
            marks,
            marks_total: total,
            curves_key: curves_key(sim),
        }
    }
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

/// One kept earlier curve.
#[derive(Serialize)]
pub(crate) struct EarlierCurve {
    /// The clock it began at (a point's clock is `begun + step`).
    begun: u64,
    /// Its points, decimated as the current curve is.
    #[serde(flatten)]
    curve: Curve,
}

/// The kept earlier curves of the run `sim`, oldest first.
pub(crate) fn earlier_curves(sim: &core::Simulation) -> Vec<EarlierCurve> {
    sim.earlier_curves()
        .map(|(begun, h)| EarlierCurve {
            begun,
            curve: Curve::of(&h.points()),
        })
        .collect()
}

/// An estimator with what it is.
#[derive(Serialize)]
pub(crate) struct CriticView {
    /// Its name (the `critic` knob's value).
    name: &'static str,
    /// What it is, in a sentence.
    describe: &'static str,
}

/// The estimators, in menu order.
pub(crate) fn critics() -> Vec<CriticView> {
    core::Critic::ALL
        .iter()
        .map(|c| CriticView {
            name: c.name(),
            describe: c.describe(),
        })
        .collect()
}
