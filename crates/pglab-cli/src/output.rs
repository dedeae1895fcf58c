//! The JSON lines of SPEC 8 and 8b, as serde types (serde_json writes numbers shortest
//! round-trip, so a printed theta parses back to the same bits; a non-finite one as `null`).
//!
//! The trace layout of a vector in R^K: `rows*cols` arrays of 4 (actions up, right, down,
//! left) for tabular features, whose theta is `theta[s * 4 + a]`; a flat array of K otherwise.

use serde::ser::{SerializeSeq, Serializer};
use serde::Serialize;
use serde_json::Value;

use pglab_core::{ClassBest, FeatureSet, StepReport, World, WorldSpec, N_ACTIONS};

/// A vector of K in the trace layout of a feature set.
pub struct Layout<'a>(pub &'a [f64], pub FeatureSet);

impl Serialize for Layout<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.1 {
            FeatureSet::Tabular => {
                let mut seq = s.serialize_seq(Some(self.0.len() / N_ACTIONS))?;
                for row in self.0.chunks(N_ACTIONS) {
                    seq.serialize_element(row)?;
                }
                seq.end()
            }
            _ => self.0.serialize(s),
        }
    }
}

/// One line of `pglab run`; with `--trace`, theta, g*, the estimate and pi too.
#[derive(Serialize)]
pub struct StepLine<'a> {
    /// Steps taken.
    step: u64,
    /// J(theta) after the step.
    #[serde(rename = "return")]
    ret: f64,
    /// cos(g*, estimate), `null` where a norm is 0.
    alignment: Option<f64>,
    /// |g*|; `null` for a learner, whose epsilon-greedy policy has no gradient in theta.
    grad_norm: Option<f64>,
    /// The estimator's name.
    critic: &'static str,
    /// The critic's weighted error, when it has one.
    critic_error: Option<f64>,
    /// The step taken along the estimate.
    step_size: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    theta: Option<Layout<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    grad: Option<Layout<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    estimate: Option<Layout<'a>>,
    /// pi as rows*cols arrays of 4, zero on terminals and walls (the core keeps 0.25 there).
    #[serde(skip_serializing_if = "Option::is_none")]
    policy: Option<Layout<'a>>,
}

/// One line of `pglab run` for `report`.
pub fn step_line(report: &StepReport, world: &World, set: FeatureSet, trace: bool) -> String {
    let r = &report.record;
    let live: Vec<f64>;
    let mut line = StepLine {
        step: r.step,
        ret: r.ret,
        alignment: r.alignment,
        grad_norm: r.critic.learner().is_none().then_some(r.grad_norm),
        critic: r.critic.name(),
        critic_error: r.critic_error,
        step_size: r.step_size,
        theta: None,
        grad: None,
        estimate: None,
        policy: None,
    };
    if trace {
        live = report
            .policy
            .iter()
            .enumerate()
            .map(|(k, &p)| if world.is_live(k / N_ACTIONS) { p } else { 0.0 })
            .collect();
        line.theta = Some(Layout(&report.theta, set));
        line.grad = Some(Layout(&report.grad, set));
        line.estimate = Some(Layout(&report.estimate, set));
        line.policy = Some(Layout(&live, FeatureSet::Tabular));
    }
    pglab_core::text::write_json(&line)
}

/// `pglab world`: the file format plus `optimal_return` (and the class best when asked).
#[derive(Serialize)]
struct WorldLine<'a> {
    #[serde(flatten)]
    spec: &'a WorldSpec,
    optimal_return: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    class_best: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    class_best_method: Option<String>,
}

/// `pglab world`'s line.
pub fn world_line(spec: &WorldSpec, optimal: f64, best: Option<&ClassBest>) -> String {
    pglab_core::text::write_json(&WorldLine {
        spec,
        optimal_return: optimal,
        class_best: best.map(|b| b.value),
        class_best_method: best.map(|b| b.method()),
    })
}

/// `{"theta": ...}`, the first line of `estimate --theta-seed`.
pub fn theta_line(theta: &[f64], set: FeatureSet) -> String {
    #[derive(Serialize)]
    struct ThetaLine<'a> {
        theta: Layout<'a>,
    }
    pglab_core::text::write_json(&ThetaLine {
        theta: Layout(theta, set),
    })
}

/// The last line of `pglab estimate --summary`: `{"summary": {...}}`.
pub fn summary_line(s: &pglab_core::instruments::spread::Accumulator) -> String {
    #[derive(Serialize)]
    struct Summary {
        samples: u64,
        mean_alignment: Option<f64>,
        undefined_alignments: u64,
        total_variance: f64,
    }
    #[derive(Serialize)]
    struct SummaryLine {
        summary: Summary,
    }
    pglab_core::text::write_json(&SummaryLine {
        summary: Summary {
            samples: s.samples() as u64,
            mean_alignment: s.mean_alignment(),
            undefined_alignments: s.undefined() as u64,
            total_variance: s.total_variance(),
        },
    })
}

/// What theta must look like for `set` on `world`, in words.
pub fn theta_shape(set: FeatureSet, world: &World) -> String {
    let (rows, cols) = (world.rows(), world.cols());
    match set {
        FeatureSet::Tabular => format!(
            "an array of {} arrays of 4 numbers (tabular features on this {rows} x {cols} world: one per cell, actions up, right, down, left)",
            rows * cols
        ),
        _ => format!(
            "a flat array of {} numbers ({} features on this {rows} x {cols} world)",
            set.dim(rows, cols),
            set.name()
        ),
    }
}

/// What a value is, for a message about its shape.
fn described(v: &Value) -> String {
    let Value::Array(items) = v else {
        return match v {
            Value::Null => "null",
            Value::Bool(_) => "a boolean",
            Value::Number(_) => "a number",
            Value::String(_) => "a string",
            Value::Array(_) => "an array",
            Value::Object(_) => "an object",
        }
        .to_string();
    };
    let numbers = items.iter().filter(|x| x.is_number()).count();
    let arrays = items.iter().filter(|x| x.is_array()).count();
    let n = items.len();
    if numbers == n {
        format!("an array of {n} numbers")
    } else if arrays == n {
        format!("an array of {n} arrays")
    } else {
        format!("an array of {n} items of mixed kinds")
    }
}

/// Read theta in the trace layout of `set`: bare, or as the `theta` member of an object (the
/// first line of `estimate --theta-seed`, or a line of `run --trace`).
pub fn parse_theta(text: &str, set: FeatureSet, world: &World) -> Result<Vec<f64>, String> {
    let value: Value = pglab_core::text::read_json(text, "theta").map_err(|e| e.to_string())?;
    let value = match &value {
        Value::Object(members) => members
            .get("theta")
            .ok_or("an object holding theta needs a \"theta\" member")?,
        v => v,
    };
    let shape = theta_shape(set, world);
    let wrong = || format!("theta must be {shape}, got {}", described(value));
    let Value::Array(items) = value else {
        return Err(wrong());
    };
    match set {
        FeatureSet::Tabular => {
            if items.len() != world.n_states() {
                return Err(wrong());
            }
            let mut theta = Vec::with_capacity(items.len() * N_ACTIONS);
            for (s, row) in items.iter().enumerate() {
                match row {
                    Value::Array(r) if r.len() == N_ACTIONS && r.iter().all(Value::is_number) => {
                        theta.extend(r.iter().filter_map(Value::as_f64));
                    }
                    other => {
                        return Err(format!(
                            "theta must be {shape}; entry {s} is {}",
                            described(other)
                        ))
                    }
                }
            }
            Ok(theta)
        }
        _ => {
            let k = set.dim(world.rows(), world.cols());
            let theta: Vec<f64> = items.iter().filter_map(Value::as_f64).collect();
            if theta.len() != items.len() || theta.len() != k {
                return Err(wrong());
            }
            Ok(theta)
        }
    }
}
