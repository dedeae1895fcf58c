//! The built-in worlds, each declared once (one row of a table: its name, label, purpose, size,
//! how it is built and the run it recommends): the classic grid and the corridor
//! ([`WorldSpec::classic`], [`WorldSpec::corridor`]), the cliff walk, four rooms, a maze and a
//! 100 x 100 open field, each fixed (the maze by its seed) so a name is a world.

use crate::error::{clip, Error, Result};
use crate::estimators::Critic;
use crate::policy::features::FeatureSet;
use crate::rng::{generator, uniform01};
use crate::world::{Cell, Terminal, WorldSpec};

fn terminal(row: usize, col: usize, reward: f64, name: &str) -> Terminal {
    Terminal {
        at: Cell::new(row, col),
        reward,
        name: name.to_string(),
    }
}

/// A built-in world: its name (the command line's, the links' and the page's), its label,
/// what it is for (the World menu says it), its size (to rule most out without building
/// them), how it is built and the run it recommends.
struct Builtin {
    name: &'static str,
    label: &'static str,
    purpose: &'static str,
    size: (usize, usize),
    build: fn() -> WorldSpec,
    recommended: Recommended,
}

/// A built-in world's recommended run: the features and settings (every other one its
/// default: [`Recommended::settings`]) under which a run from
/// theta = 0 visibly learns there (at least 90% of the way from J(theta_0) to the best
/// return of its policy class within 2,000 steps; a test per world checks it), and what
/// that run shows.
///
/// Choosing a built-in world (the page's World menu, `pglab run --world NAME` without a
/// preset) starts this run: [`crate::Recipe::recommended`]. A world's definition and the
/// presets never change with it: a link or a run file carries every setting that differs
/// from the defaults, so it replays as it always did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Recommended {
    /// The policy's features.
    pub features: FeatureSet,
    /// The estimator (on the cliff and the field the true gradient from the uniform policy
    /// falls into a local optimum, see their stories).
    pub critic: Critic,
    /// The step size.
    pub alpha: f64,
    /// The episode cut, or `None` for the default one.
    pub horizon: Option<usize>,
    /// What the run shows, true of these settings (tests check each claim).
    pub story: &'static str,
}

/// This estimator, step size and episode cut with these features.
const fn recommend(
    features: FeatureSet,
    critic: Critic,
    alpha: f64,
    horizon: Option<usize>,
    story: &'static str,
) -> Recommended {
    Recommended {
        features,
        critic,
        alpha,
        horizon,
        story,
    }
}

/// The episode cut where gamma = 0.99: gamma^1000 = 4e-5, where the default cut (200) would
/// drop gamma^200 = 13% of a sampled return's weight. Only the samplers and learners use it.
const LONG_HORIZON: Option<usize> = Some(1000);

/// The built-in worlds, in menu order.
const BUILTINS: &[Builtin] = &[
    Builtin {
        name: "classic",
        label: "Classic 5 x 5",
        purpose: "a goal and a trap: every theorem",
        size: (5, 5),
        build: WorldSpec::classic,
        recommended: recommend(
            FeatureSet::Tabular,
            Critic::True,
            20.0,
            None,
            "The classic 5 x 5 world, a goal (+1) and a trap (-1), one parameter per cell and move: the exact gradient of Theorem 1 climbs to J* = 0.478, past 90% of the way in 28 steps, its alignment 1.00 throughout.",
        ),
    },
    Builtin {
        name: "corridor",
        label: "Short corridor",
        purpose: "the best policy is stochastic",
        size: (1, 4),
        build: WorldSpec::corridor,
        recommended: recommend(
            FeatureSet::Aliased,
            Critic::True,
            0.1,
            None,
            "Sutton and Barto's short corridor, its second cell reversing the moves, seen through features that cannot tell the cells apart: no deterministic policy ever finishes, and the exact gradient finds the best mix of right and left, J = -(6 + 4\u{221a}2) = -11.66, short of J* = -3, which needs to see the cells.",
        ),
    },
    Builtin {
        name: "cliff",
        label: "Cliff walk 4 x 12",
        purpose: "where the plain gradient falls",
        size: (4, 12),
        build: crate::settings::gallery::cliff,
        recommended: recommend(
            FeatureSet::Tabular,
            Critic::Natural,
            1.0,
            None,
            "Sutton and Barto's cliff walk, every move -1 and the cliff -100. From the uniform policy the exact gradient walks into the cliff and stays (J = -101: falling at once beats the uniform walk's -110.7, and the cells past the start, no longer visited, stop learning). The natural gradient improves every cell by its own advantage, visited or not: it goes round, one row clear of the edge (J = -15; along the edge, -13, is best).",
        ),
    },
    Builtin {
        name: "four-rooms",
        label: "Four rooms 11 x 11",
        purpose: "through the doorways",
        size: (11, 11),
        build: crate::settings::gallery::four_rooms,
        recommended: recommend(
            FeatureSet::Tabular,
            Critic::True,
            20.0,
            LONG_HORIZON,
            "The four rooms of Sutton, Precup and Singh, joined by one-cell doorways, the goal in the far corner: the exact gradient finds the way through two doorways, past 90% of the way to J* = 0.826 in 17 steps.",
        ),
    },
    Builtin {
        name: "maze",
        label: "Maze 20 x 20",
        purpose: "one long way round",
        size: (20, 20),
        build: crate::settings::gallery::gallery_maze,
        recommended: recommend(
            FeatureSet::Tabular,
            Critic::True,
            20.0,
            LONG_HORIZON,
            "A 20 x 20 maze, the goal (+1) in the far room, a trap (-1) in a middle one, -0.01 a move: the exact gradient learns the one way through, past 90% of the way to J* = 0.345 in 19 steps.",
        ),
    },
    Builtin {
        name: "field",
        label: "Open field 100 x 100",
        purpose: "10,000 cells",
        size: (100, 100),
        build: crate::settings::gallery::field,
        recommended: recommend(
            FeatureSet::Tabular,
            Critic::Natural,
            30.0,
            LONG_HORIZON,
            "A 100 x 100 field: a goal (+1) at the far corner, a nearer one (+0.5) at the bottom-right, three traps (-1). From the uniform policy the exact gradient only leans towards staying in its corner, down and left into its walls (J creeps from -0.0004 towards 0: the nearest trap outweighs the distant goals). The natural gradient improves every cell whatever its visits and runs along the bottom row to the nearer goal, J* = 0.187, past 90% of the way in 29 steps.",
        ),
    },
];

/// The built-in worlds' (name, label), in menu order.
pub const BUILTIN_WORLDS: [(&str, &str); BUILTINS.len()] = {
    let mut out = [("", ""); BUILTINS.len()];
    let mut i = 0;
    while i < BUILTINS.len() {
        out[i] = (BUILTINS[i].name, BUILTINS[i].label);
        i += 1;
    }
    out
};

/// What built-in world `name` is for, in a few words (the World menu shows it beside the
/// label); `None` for a name that is not one.
pub fn purpose(name: &str) -> Option<&'static str> {
    BUILTINS.iter().find(|b| b.name == name).map(|b| b.purpose)
}

/// The recommended run of built-in world `name` (see [`Recommended`]); `None` for a name
/// that is not one.
pub fn recommended(name: &str) -> Option<&'static Recommended> {
    BUILTINS
        .iter()
        .find(|b| b.name == name)
        .map(|b| &b.recommended)
}

impl WorldSpec {
    /// A built-in world by name (see [`BUILTIN_WORLDS`]).
    pub fn builtin(name: &str) -> Result<Self> {
        match BUILTINS.iter().find(|b| b.name == name) {
            Some(b) => Ok((b.build)()),
            None => Err(Error::InvalidSetting {
                name: "world",
                expected: "classic, corridor, cliff, four-rooms, maze, field, or a world file",
                got: format!("'{}'", clip(name)),
            }),
        }
    }

    /// The name of the built-in world this is, if it is one.
    pub fn builtin_name(&self) -> Option<&'static str> {
        // Most worlds differ in size: skip building those.
        BUILTINS
            .iter()
            .find(|b| b.size == (self.rows, self.cols) && (b.build)() == *self)
            .map(|b| b.name)
    }
}

/// Sutton and Barto's cliff walk (Example 6.6): 4 x 12, start bottom-left, goal bottom-right,
/// the cells between them a cliff (-100, ending the episode here), every move -1, gamma 1.
pub fn cliff() -> WorldSpec {
    let mut terminals: Vec<Terminal> = (1..11).map(|c| terminal(3, c, -100.0, "cliff")).collect();
    terminals.push(terminal(3, 11, 0.0, "goal"));
    WorldSpec {
        rows: 4,
        cols: 12,
        start: Cell::new(3, 0),
        gamma: 1.0,
        step_reward: -1.0,
        terminals,
        walls: Vec::new(),
        swapped: Vec::new(),
    }
}

/// The four rooms of Sutton, Precup and Singh (1999), inside their outer wall: 11 x 11, four
/// rooms joined by one-cell doorways, start in the top-left room, goal (+1) in the far corner
/// of the bottom-right one, gamma 0.99.
pub fn four_rooms() -> WorldSpec {
    const PLAN: [&str; 11] = [
        ".....#.....",
        ".....#.....",
        "...........",
        ".....#.....",
        ".....#.....",
        "#.####.....",
        ".....###.##",
        ".....#.....",
        ".....#.....",
        "...........",
        ".....#.....",
    ];
    let walls = PLAN
        .iter()
        .enumerate()
        .flat_map(|(r, line)| {
            line.bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'#')
                .map(move |(c, _)| Cell::new(r, c))
        })
        .collect();
    WorldSpec {
        rows: 11,
        cols: 11,
        start: Cell::new(0, 0),
        gamma: 0.99,
        step_reward: 0.0,
        terminals: vec![terminal(10, 10, 1.0, "goal")],
        walls,
        swapped: Vec::new(),
    }
}

/// A k x k perfect maze carved by a seeded depth-first search: rooms at even rows and
/// columns, passages between them, start at (0, 0), the goal (+1) in the farthest room and a
/// trap (-1) in a middle one; gamma 0.99 and -0.01 a move, so a shorter way pays.
pub fn maze(k: usize, seed: u64) -> WorldSpec {
    let rooms = k.div_ceil(2);
    let mut open = vec![false; k * k];
    let mut seen = vec![false; rooms * rooms];
    let mut rng = generator(seed);
    let mut stack = vec![(0usize, 0usize)];
    seen[0] = true;
    open[0] = true;
    while let Some(&(r, c)) = stack.last() {
        let mut nbrs = Vec::new();
        if r > 0 && !seen[(r - 1) * rooms + c] {
            nbrs.push((r - 1, c));
        }
        if r + 1 < rooms && !seen[(r + 1) * rooms + c] {
            nbrs.push((r + 1, c));
        }
        if c > 0 && !seen[r * rooms + c - 1] {
            nbrs.push((r, c - 1));
        }
        if c + 1 < rooms && !seen[r * rooms + c + 1] {
            nbrs.push((r, c + 1));
        }
        if nbrs.is_empty() {
            stack.pop();
            continue;
        }
        let i = ((uniform01(&mut rng) * nbrs.len() as f64) as usize).min(nbrs.len() - 1);
        let (nr, nc) = nbrs[i];
        seen[nr * rooms + nc] = true;
        open[(2 * nr) * k + 2 * nc] = true;
        open[(r + nr) * k + (c + nc)] = true; // the passage between (2r, 2c) and (2nr, 2nc)
        stack.push((nr, nc));
    }
    let far = 2 * (rooms - 1);
    let mid = 2 * (rooms / 2);
    let walls = (0..k * k)
        .filter(|&s| !open[s])
        .map(|s| Cell::new(s / k, s % k))
        .filter(|c| (c.row, c.col) != (far, far) && (c.row, c.col) != (mid, mid))
        .collect();
    WorldSpec {
        rows: k,
        cols: k,
        start: Cell::new(0, 0),
        gamma: 0.99,
        step_reward: -0.01,
        terminals: vec![
            terminal(far, far, 1.0, "goal"),
            terminal(mid, mid, -1.0, "trap"),
        ],
        walls,
        swapped: Vec::new(),
    }
}

/// The gallery's maze: 20 x 20, seed 20 (an even side leaves the last row and column walls).
pub fn gallery_maze() -> WorldSpec {
    maze(20, 20)
}

/// A 100 x 100 open field, gamma 0.99: start at the bottom-left corner, a goal (+1) at the
/// top-right, a smaller one (+0.5) nearer at the bottom-right, and three traps (-1) between.
pub fn field() -> WorldSpec {
    WorldSpec {
        rows: 100,
        cols: 100,
        start: Cell::new(99, 0),
        gamma: 0.99,
        step_reward: 0.0,
        terminals: vec![
            terminal(0, 99, 1.0, "goal"),
            terminal(99, 99, 0.5, "near goal"),
            terminal(50, 50, -1.0, "trap"),
            terminal(80, 30, -1.0, "trap"),
            terminal(20, 70, -1.0, "trap"),
        ],
        walls: Vec::new(),
        swapped: Vec::new(),
    }
}
