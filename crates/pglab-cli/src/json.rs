//! The JSON shapes of SPEC 8. Vectors laid out `[s * 4 + a]` print as `rows*cols` arrays of 4.

use pglab_core::{World, N_ACTIONS};
use serde::Serialize;
use serde_json::Value;

/// `pglab world`.
#[derive(Serialize)]
pub struct WorldJson {
    pub rows: usize,
    pub cols: usize,
    pub start: [usize; 2],
    pub goal: [usize; 2],
    pub trap: [usize; 2],
    pub gamma: f64,
    pub walls: Vec<[usize; 2]>,
    pub optimal_return: f64,
}

impl WorldJson {
    pub fn new(world: &World) -> Self {
        let rc = |c: pglab_core::Cell| [c.row, c.col];
        WorldJson {
            rows: world.rows(),
            cols: world.cols(),
            start: rc(world.start()),
            goal: rc(world.goal()),
            trap: rc(world.trap()),
            gamma: world.gamma(),
            walls: world.walls().iter().copied().map(rc).collect(),
            optimal_return: pglab_core::optimal_return(world),
        }
    }
}

/// One line of `pglab run`.
#[derive(Serialize)]
pub struct StepJson<'a> {
    pub step: u64,
    #[serde(rename = "return")]
    pub ret: f64,
    /// `null` when undefined (a zero estimate or gradient).
    pub alignment: Option<f64>,
    pub grad_norm: f64,
    pub critic: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theta: Option<Vec<[f64; N_ACTIONS]>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grad: Option<Vec<[f64; N_ACTIONS]>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimate: Option<Vec<[f64; N_ACTIONS]>>,
}

/// A flat `[s * 4 + a]` vector as rows of 4.
pub fn rows_of_four(v: &[f64]) -> Vec<[f64; N_ACTIONS]> {
    v.chunks_exact(N_ACTIONS)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect()
}

/// Read theta from JSON text: exactly `n_states` arrays of 4 finite numbers.
pub fn parse_theta(text: &str, n_states: usize) -> Result<Vec<f64>, String> {
    let shape = format!("expected a JSON array of {n_states} arrays of 4 numbers");
    let value: Value = serde_json::from_str(text).map_err(|e| format!("{shape}: {e}"))?;
    // Accept both the bare layout and the {"theta": ...} line that --theta-seed prints.
    let value = match value {
        Value::Object(mut m) => m.remove("theta").ok_or_else(|| shape.clone())?,
        v => v,
    };
    let rows = value.as_array().ok_or_else(|| shape.clone())?;
    if rows.len() != n_states {
        return Err(format!("{shape}, got {} arrays", rows.len()));
    }
    let mut theta = Vec::with_capacity(n_states * N_ACTIONS);
    for (s, row) in rows.iter().enumerate() {
        let row = row
            .as_array()
            .filter(|r| r.len() == N_ACTIONS)
            .ok_or_else(|| format!("{shape}; entry {s} is not an array of 4"))?;
        for x in row {
            match x.as_f64() {
                Some(x) if x.is_finite() => theta.push(x),
                _ => return Err(format!("{shape}; entry {s} holds {x}, not a finite number")),
            }
        }
    }
    Ok(theta)
}
