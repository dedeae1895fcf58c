//! The one error type of the core. Each variant says what was wrong and what is accepted,
//! so a binding can show it to a person unchanged.

use std::fmt;

/// Everything the core can refuse.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// The world description is inconsistent (a start on a wall, two roles for one cell, gamma outside (0, 1], ...).
    InvalidWorld(String),
    /// A setting is out of range: `name` is the setting, `expected` what it accepts, `got` what came.
    InvalidSetting {
        /// The setting's name as a person would type it (e.g. `alpha`).
        name: &'static str,
        /// What it accepts, in words.
        expected: &'static str,
        /// The rejected value, rendered.
        got: String,
    },
    /// A vector had the wrong length for this world.
    Shape {
        /// What was being read.
        what: &'static str,
        /// The length this world needs.
        expected: usize,
        /// The length that came.
        got: usize,
    },
    /// A setting of the knob table refused a value: `expected` is read from the table.
    Knob {
        /// The setting's name (e.g. `alpha`).
        name: &'static str,
        /// What it accepts, in words.
        expected: String,
        /// The rejected value, rendered and clipped.
        got: String,
    },
    /// A text (JSON, a link) could not be read: `what` it was, `why` not.
    Parse {
        /// What was being read ("the world", "the run description").
        what: String,
        /// Why it could not be read, with the place when known.
        why: String,
    },
    /// No preset has this name.
    UnknownPreset {
        /// The name asked for.
        name: String,
        /// The presets there are (the message lists them).
        known: &'static [&'static str],
    },
    /// A linear system had a (numerically) zero pivot: with gamma = 1, a policy that almost never ends.
    Singular,
    /// A step would have put NaN or infinity into theta; the simulation kept its last good state.
    NonFinite(&'static str),
    /// A cell outside the grid.
    OutOfGrid {
        /// Row asked for.
        row: usize,
        /// Column asked for.
        col: usize,
        /// Grid rows.
        rows: usize,
        /// Grid columns.
        cols: usize,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidWorld(why) => write!(f, "invalid world: {why}"),
            Error::InvalidSetting {
                name,
                expected,
                got,
            } => write!(f, "{name} must be {expected}, got {got}"),
            Error::Knob {
                name,
                expected,
                got,
            } => write!(f, "{name} must be {expected}, got {got}"),
            Error::Parse { what, why } => write!(f, "cannot read {what}: {why}"),
            Error::Shape {
                what,
                expected,
                got,
            } => write!(f, "{what} needs {expected} values for this world, got {got}"),
            Error::UnknownPreset { name, known } => write!(
                f,
                "unknown preset '{}'; use one of: {}",
                clip(name),
                known.join(", ")
            ),
            Error::Singular => write!(
                f,
                "the policy almost never reaches a terminal, so its return is unbounded (the linear system is singular); the step was refused; try a smaller step size"
            ),
            Error::NonFinite(what) => write!(
                f,
                "{what}: not finite (NaN or infinity); the step was refused and the last good state kept; try a smaller step size"
            ),
            Error::OutOfGrid {
                row,
                col,
                rows,
                cols,
            } => write!(
                f,
                "cell ({row}, {col}) is outside the {rows} x {cols} grid; rows are 0..{rows} and columns 0..{cols}"
            ),
        }
    }
}

impl std::error::Error for Error {}

/// Shorthand used across the core.
pub type Result<T> = std::result::Result<T, Error>;

/// The member of `all` called `name` (by `name_of`), or an error naming `setting` that lists
/// the names it accepts.
pub(crate) fn by_name<T: Copy>(
    all: &[T],
    name_of: fn(T) -> &'static str,
    name: &str,
    setting: &'static str,
) -> Result<T> {
    all.iter()
        .copied()
        .find(|&x| name_of(x) == name)
        .ok_or_else(|| Error::Knob {
            name: setting,
            expected: format!(
                "one of {}",
                all.iter()
                    .map(|&x| name_of(x))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            got: format!("'{}'", clip(name)),
        })
}

/// A number for a message: plain, or in exponent form when very large or small (1e308, not
/// 309 digits).
pub(crate) fn number_text(x: f64) -> String {
    if x.is_finite() && x != 0.0 && !(1e-6..1e9).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// At most 60 characters of a string, for quoting user input in a message.
pub fn clip(s: &str) -> String {
    const MAX: usize = 60;
    if s.chars().count() <= MAX {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(MAX).collect();
        t.push('\u{2026}');
        t
    }
}
