//! A world in a few characters for links: `W1_{rows}x{cols}_{row},{col}_{gamma}_{step reward}_
//! {terminals}_{walls}_{swapped}`, every character one a link keeps as it is.
//!
//! - terminals: `row,col,reward,name` joined by `~`, the name as hex of its UTF-8 bytes
//!   (names are short; hex needs no escaping);
//! - walls: a bitmap of rows x cols bits, row-major, six bits a character (`A-Z a-z 0-9 - .`),
//!   or nothing when there are none;
//! - swapped: `row,col` joined by `~`.
//!
//! Why a bitmap: a 100 x 100 maze has about 5,000 wall cells, 40 KB as JSON in a link and
//! 1,667 characters here, under the 2,000 a link should stay within.

use std::fmt::Write as _;

use crate::error::clip;
use crate::error::{Error, Result};
use crate::text::Num;
use crate::world::{Cell, Terminal, WorldSpec};

/// What every world code begins with (the format's version).
pub(crate) const PREFIX: &str = "W1_";

const DIGITS: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-.";

/// The code of a world (see the module's documentation).
pub fn encode(w: &WorldSpec) -> String {
    let mut out = String::from(PREFIX);
    let _ = write!(
        out,
        "{}x{}_{},{}_{}_{}_",
        w.rows,
        w.cols,
        w.start.row,
        w.start.col,
        Num(w.gamma),
        Num(w.step_reward)
    );
    let terminals: Vec<String> = w
        .terminals
        .iter()
        .map(|t| {
            let name: String = t.name.bytes().map(|b| format!("{b:02x}")).collect();
            format!("{},{},{},{name}", t.at.row, t.at.col, Num(t.reward))
        })
        .collect();
    out.push_str(&terminals.join("~"));
    out.push('_');
    if !w.walls.is_empty() {
        let mut bits = vec![false; w.rows * w.cols];
        for c in &w.walls {
            if let Some(b) = bits.get_mut(c.row * w.cols + c.col) {
                *b = true;
            }
        }
        for chunk in bits.chunks(6) {
            let v = chunk
                .iter()
                .enumerate()
                .fold(0usize, |v, (i, &b)| v | (usize::from(b) << (5 - i)));
            out.push(DIGITS[v] as char);
        }
    }
    out.push('_');
    let swapped: Vec<String> = w
        .swapped
        .iter()
        .map(|c| format!("{},{}", c.row, c.col))
        .collect();
    out.push_str(&swapped.join("~"));
    out
}

/// Read a world code. The world it describes is not yet validated (that is
/// [`crate::World::new`]'s job); a code that is not well formed is an error naming the part.
pub fn decode(code: &str) -> Result<WorldSpec> {
    let bad = |what: &str| Error::InvalidSetting {
        name: "world",
        expected: "a world code W1_ROWSxCOLS_ROW,COL_GAMMA_REWARD_TERMINALS_WALLS_SWAPPED",
        got: format!("{what} in '{}'", clip(code)),
    };
    let body = code
        .strip_prefix(PREFIX)
        .ok_or_else(|| bad("no W1_ prefix"))?;
    let fields: Vec<&str> = body.split('_').collect();
    let [size, start, gamma, step, terminals, walls, swapped] = fields[..] else {
        return Err(bad(&format!("{} fields, not 7", fields.len())));
    };
    let whole = |t: &str, what: &str| -> Result<usize> {
        t.parse::<usize>()
            .ok()
            .filter(|&n| n <= 10_000)
            .ok_or_else(|| bad(&format!("{what} '{}'", clip(t))))
    };
    let number = |t: &str, what: &str| -> Result<f64> {
        crate::text::parse_decimal(t)
            .filter(|x| x.is_finite())
            .ok_or_else(|| bad(&format!("{what} '{}'", clip(t))))
    };
    let cell = |t: &str, what: &str| -> Result<Cell> {
        let (r, c) = t
            .split_once(',')
            .ok_or_else(|| bad(&format!("{what} '{}'", clip(t))))?;
        Ok(Cell::new(whole(r, what)?, whole(c, what)?))
    };
    let (rows, cols) = size.split_once('x').ok_or_else(|| bad("the size"))?;
    let (rows, cols) = (whole(rows, "rows")?, whole(cols, "cols")?);
    let mut spec = WorldSpec {
        rows,
        cols,
        start: cell(start, "the start")?,
        gamma: number(gamma, "gamma")?,
        step_reward: number(step, "the step reward")?,
        terminals: Vec::new(),
        walls: Vec::new(),
        swapped: Vec::new(),
    };
    for item in terminals.split('~').filter(|t| !t.is_empty()) {
        let parts: Vec<&str> = item.split(',').collect();
        let [r, c, reward, name] = parts[..] else {
            return Err(bad(&format!("terminal '{}'", clip(item))));
        };
        let bytes = (0..name.len() / 2)
            .map(|i| u8::from_str_radix(name.get(2 * i..2 * i + 2).unwrap_or("?"), 16).ok())
            .collect::<Option<Vec<u8>>>()
            .filter(|_| name.len() % 2 == 0)
            .and_then(|b| String::from_utf8(b).ok())
            .ok_or_else(|| bad(&format!("terminal name '{}'", clip(name))))?;
        spec.terminals.push(Terminal {
            at: Cell::new(whole(r, "a terminal's row")?, whole(c, "a terminal's col")?),
            reward: number(reward, "a terminal's reward")?,
            name: bytes,
        });
    }
    if !walls.is_empty() {
        let n = rows * cols;
        if walls.len() != n.div_ceil(6) {
            return Err(bad(&format!(
                "a wall bitmap of {} characters (a {rows} x {cols} world needs {})",
                walls.len(),
                n.div_ceil(6)
            )));
        }
        for (i, ch) in walls.bytes().enumerate() {
            let v = DIGITS
                .iter()
                .position(|&d| d == ch)
                .ok_or_else(|| bad("a wall bitmap character outside A-Z a-z 0-9 - ."))?;
            for b in 0..6 {
                let s = i * 6 + b;
                if v & (1 << (5 - b)) != 0 {
                    if s >= n {
                        return Err(bad("a wall bit past the last cell"));
                    }
                    spec.walls.push(Cell::new(s / cols, s % cols));
                }
            }
        }
    }
    for item in swapped.split('~').filter(|t| !t.is_empty()) {
        spec.swapped.push(cell(item, "a swapped cell")?);
    }
    Ok(spec)
}
