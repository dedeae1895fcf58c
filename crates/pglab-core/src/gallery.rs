//! The built-in worlds beyond the classic grid and the corridor: the cliff walk, four rooms, a
//! maze and a 100 x 100 open field, each fixed (the maze by its seed) so a name is a world.

use crate::rng::{generator, uniform01};
use crate::world::{Cell, Terminal, WorldSpec};

fn terminal(row: usize, col: usize, reward: f64, name: &str) -> Terminal {
    Terminal {
        at: Cell::new(row, col),
        reward,
        name: name.to_string(),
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
