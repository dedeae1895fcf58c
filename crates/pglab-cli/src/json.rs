//! The JSON lines of SPEC 8 and 8b, written with the core's JSON writer (shortest round-trip
//! numbers, so a printed theta parses back to the same bits).
//!
//! The trace layout of a vector in R^K: `rows*cols` arrays of 4 (actions up, right, down,
//! left) for tabular features, whose theta is `theta[s * 4 + a]`; a flat array of K otherwise.

use pglab_core::json::Value;
use pglab_core::{ClassBest, FeatureSet, StepReport, World, WorldSpec, N_ACTIONS};

/// A number, or `null` if it is not finite (JSON has no NaN).
pub fn num(x: f64) -> Value {
    if x.is_finite() {
        Value::Number(x)
    } else {
        Value::Null
    }
}

fn opt(x: Option<f64>) -> Value {
    x.map_or(Value::Null, num)
}

fn rows_of_four(v: &[f64]) -> Value {
    Value::Array(
        v.chunks(N_ACTIONS)
            .map(|r| Value::Array(r.iter().copied().map(num).collect()))
            .collect(),
    )
}

/// A vector of K in the trace layout of `set`.
pub fn layout(v: &[f64], set: FeatureSet) -> Value {
    match set {
        FeatureSet::Tabular => rows_of_four(v),
        _ => Value::Array(v.iter().copied().map(num).collect()),
    }
}

/// pi as rows*cols arrays of 4, zero on terminals and walls (the core keeps 0.25 there).
pub fn policy(probs: &[f64], world: &World) -> Value {
    let live: Vec<f64> = probs
        .iter()
        .enumerate()
        .map(|(k, &p)| if world.is_live(k / N_ACTIONS) { p } else { 0.0 })
        .collect();
    rows_of_four(&live)
}

/// One line of `pglab run`.
pub fn step_line(report: &StepReport, world: &World, set: FeatureSet, trace: bool) -> String {
    let r = &report.record;
    let mut fields = vec![
        ("step".to_string(), Value::Number(r.step as f64)),
        ("return".to_string(), num(r.ret)),
        ("alignment".to_string(), opt(r.alignment)),
        // A learner's epsilon-greedy policy has no gradient in theta: g* is undefined.
        (
            "grad_norm".to_string(),
            opt(r.critic.learner().is_none().then_some(r.grad_norm)),
        ),
        ("critic".to_string(), Value::String(r.critic.name().into())),
        ("critic_error".to_string(), opt(r.critic_error)),
        ("step_size".to_string(), num(r.step_size)),
    ];
    if trace {
        fields.push(("theta".into(), layout(&report.theta, set)));
        fields.push(("grad".into(), layout(&report.grad, set)));
        fields.push(("estimate".into(), layout(&report.estimate, set)));
        fields.push(("policy".into(), policy(&report.policy, world)));
    }
    pglab_core::json::write(&Value::Object(fields))
}

/// `pglab world`: the file format plus `optimal_return`.
pub fn world_line(spec: &WorldSpec, optimal: f64, best: Option<&ClassBest>) -> String {
    let mut v = spec.to_value();
    if let Value::Object(fields) = &mut v {
        fields.push(("optimal_return".into(), num(optimal)));
        if let Some(b) = best {
            fields.push(("class_best".into(), num(b.value)));
            fields.push(("class_best_method".into(), Value::String(b.method())));
        }
    }
    pglab_core::json::write(&v)
}

/// `{"theta": ...}`, the first line of `estimate --theta-seed`.
pub fn theta_line(theta: &[f64], set: FeatureSet) -> String {
    pglab_core::json::write(&Value::Object(vec![("theta".into(), layout(theta, set))]))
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
        return v.kind().to_string();
    };
    let numbers = items
        .iter()
        .filter(|x| matches!(x, Value::Number(_)))
        .count();
    let arrays = items
        .iter()
        .filter(|x| matches!(x, Value::Array(_)))
        .count();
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
    let value = pglab_core::json::parse(text, "theta").map_err(|e| e.to_string())?;
    let value = match &value {
        Value::Object(_) => value
            .get("theta")
            .ok_or("an object holding theta needs a \"theta\" member")?,
        v => v,
    };
    let shape = theta_shape(set, world);
    let wrong = || format!("theta must be {shape}, got {}", described(value));
    let Value::Array(items) = value else {
        return Err(wrong());
    };
    let number = |x: &Value| match x {
        Value::Number(x) => Some(*x),
        _ => None,
    };
    match set {
        FeatureSet::Tabular => {
            if items.len() != world.n_states() {
                return Err(wrong());
            }
            let mut theta = Vec::with_capacity(items.len() * N_ACTIONS);
            for (s, row) in items.iter().enumerate() {
                match row {
                    Value::Array(r)
                        if r.len() == N_ACTIONS && r.iter().all(|x| number(x).is_some()) =>
                    {
                        theta.extend(r.iter().filter_map(number));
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
            let theta: Vec<f64> = items.iter().filter_map(number).collect();
            if theta.len() != items.len() || theta.len() != k {
                return Err(wrong());
            }
            Ok(theta)
        }
    }
}

/// The last line of `pglab estimate --summary`.
pub fn summary_line(s: &pglab_core::spread::Accumulator) -> String {
    let fields = vec![
        ("samples".to_string(), Value::Number(s.samples() as f64)),
        ("mean_alignment".to_string(), opt(s.mean_alignment())),
        (
            "undefined_alignments".to_string(),
            Value::Number(s.undefined() as f64),
        ),
        ("total_variance".to_string(), num(s.total_variance())),
    ];
    pglab_core::json::write(&Value::Object(vec![(
        "summary".to_string(),
        Value::Object(fields),
    )]))
}
