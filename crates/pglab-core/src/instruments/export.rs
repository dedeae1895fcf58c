//! A run as a table: one CSV row per step, by replaying its description.
//!
//! Why a replay: the running simulation keeps only a decimated curve ([`crate::history`]), and
//! keeping every step's record would grow without bound. The description replays bit for
//! bit, so its rows are exactly the steps the run took, and the page and `pglab run --csv`
//! write the same text for the same run.

use crate::error::{Error, Result};
use crate::simulation::recipe::Recipe;
use crate::simulation::{Simulation, StepRecord};
use crate::text::Num;

/// The header row: the fields of `pglab run`'s lines, in its order and with its names.
pub const CSV_HEADER: &str = "step,return,alignment,grad_norm,critic,critic_error,step_size";

/// One step's row (no newline). Numbers are the shortest text that reads back to the same
/// bits; an undefined alignment or critic error is an empty field.
pub fn csv_row(r: &StepRecord) -> String {
    let opt = |x: Option<f64>| x.map_or(String::new(), |x| Num(x).to_string());
    format!(
        "{},{},{},{},{},{},{}",
        r.step,
        Num(r.ret),
        opt(r.alignment),
        Num(r.grad_norm),
        r.critic.name(),
        opt(r.critic_error),
        Num(r.step_size)
    )
}

/// The CSV of a run: the header and one row per step of `recipe`, its timed edits applied at
/// their steps. Refuses a run longer than `max_rows` steps before taking any (the caller
/// bounds the work), and stops with the error of a refused step.
pub fn csv_of(recipe: &Recipe, max_rows: u64) -> Result<String> {
    if recipe.steps > max_rows {
        return Err(Error::Knob {
            name: "the run for a CSV export",
            expected: format!(
                "at most {max_rows} steps (`pglab run --recipe FILE --csv` writes any length)"
            ),
            got: format!("{} steps", recipe.steps),
        });
    }
    // The command line's loop: the edits due at a clock, then the step, whose record is the
    // row (a replay would apply a reset due after the step before its record is read).
    let mut start = recipe.clone();
    start.changes.clear();
    start.steps = 0;
    let mut sim = Simulation::from_recipe(&start)?;
    let mut edits = recipe.changes.iter().peekable();
    let mut out = String::with_capacity(64 * (recipe.steps as usize + 1));
    out.push_str(CSV_HEADER);
    out.push('\n');
    for k in 0..recipe.steps {
        while let Some(&(_, edit)) = edits.next_if(|(at, _)| *at == k) {
            sim.apply(edit)?;
        }
        out.push_str(&csv_row(&sim.step()?.record));
        out.push('\n');
    }
    Ok(out)
}
