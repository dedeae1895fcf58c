//! The gridworld: cells, walls, the goal (+1) and the trap (-1), deterministic moves.
//!
//! States are cells indexed `s = row * cols + col`. Goal, trap and walls are not decision
//! states: they have no actions, V = 0 and d = 0. Everything else is "live".

use crate::error::{Error, Result};

/// The four moves, always in this order: up, right, down, left.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Row - 1.
    Up = 0,
    /// Col + 1.
    Right = 1,
    /// Row + 1.
    Down = 2,
    /// Col - 1.
    Left = 3,
}

/// Number of actions in every live state.
pub const N_ACTIONS: usize = 4;

/// The actions in their fixed order.
pub const ACTIONS: [Action; N_ACTIONS] = [Action::Up, Action::Right, Action::Down, Action::Left];

/// Largest side a world may have (editing up to 100 x 100 is on the roadmap).
pub const MAX_SIDE: usize = 100;

/// A grid cell, row 0 at the top.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Cell {
    /// Row, 0 at the top.
    pub row: usize,
    /// Column, 0 at the left.
    pub col: usize,
}

impl Cell {
    /// A cell at (row, col).
    pub const fn new(row: usize, col: usize) -> Self {
        Cell { row, col }
    }
}

/// What a cell is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellKind {
    /// A decision state.
    Open,
    /// Impassable; a move into it leaves the agent in place.
    Wall,
    /// Terminal, +1 on entering.
    Goal,
    /// Terminal, -1 on entering.
    Trap,
}

/// A validated gridworld. Construct with [`World::new`] or [`World::classic`].
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    rows: usize,
    cols: usize,
    start: Cell,
    goal: Cell,
    trap: Cell,
    walls: Vec<Cell>,
    gamma: f64,
    kinds: Vec<CellKind>,
    /// `next[s * 4 + a]`: the state a move leads to (only meaningful for live s).
    next: Vec<usize>,
    /// `rewards[s * 4 + a]` = r(s, a).
    rewards: Vec<f64>,
    /// The live states in index order.
    live: Vec<usize>,
}

/// The description of a world before validation.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldSpec {
    /// Grid rows (1..=100).
    pub rows: usize,
    /// Grid columns (1..=100).
    pub cols: usize,
    /// Where every episode starts (an open cell).
    pub start: Cell,
    /// +1 terminal.
    pub goal: Cell,
    /// -1 terminal.
    pub trap: Cell,
    /// Impassable cells.
    pub walls: Vec<Cell>,
    /// Discount, strictly between 0 and 1.
    pub gamma: f64,
}

impl WorldSpec {
    /// The classic 5 x 5 world of the paper's demo: start bottom-left, goal top-right, trap at (1, 3).
    pub fn classic() -> Self {
        WorldSpec {
            rows: 5,
            cols: 5,
            start: Cell::new(4, 0),
            goal: Cell::new(0, 4),
            trap: Cell::new(1, 3),
            walls: Vec::new(),
            gamma: 0.9,
        }
    }
}

impl Default for World {
    fn default() -> Self {
        World::classic()
    }
}

impl World {
    /// The classic world (see [`WorldSpec::classic`]).
    pub fn classic() -> Self {
        // The classic spec is valid by construction; fall back to an empty error path never taken.
        match World::new(WorldSpec::classic()) {
            Ok(w) => w,
            Err(e) => unreachable!("classic world is valid: {e}"),
        }
    }

    /// Validate a description and build the transition table.
    pub fn new(spec: WorldSpec) -> Result<Self> {
        let WorldSpec {
            rows,
            cols,
            start,
            goal,
            trap,
            walls,
            gamma,
        } = spec;
        if rows == 0 || cols == 0 || rows > MAX_SIDE || cols > MAX_SIDE {
            return Err(Error::InvalidWorld(format!(
                "the grid is {rows} x {cols}; each side must be between 1 and {MAX_SIDE}"
            )));
        }
        if rows * cols < 3 {
            return Err(Error::InvalidWorld(
                "the grid needs at least 3 cells (start, goal and trap)".into(),
            ));
        }
        if !(gamma.is_finite() && gamma > 0.0 && gamma < 1.0) {
            return Err(Error::InvalidWorld(format!(
                "gamma is {gamma}; it must be strictly between 0 and 1"
            )));
        }
        let inside = |c: Cell, what: &str| -> Result<()> {
            if c.row < rows && c.col < cols {
                Ok(())
            } else {
                Err(Error::InvalidWorld(format!(
                    "the {what} ({}, {}) is outside the {rows} x {cols} grid",
                    c.row, c.col
                )))
            }
        };
        inside(start, "start")?;
        inside(goal, "goal")?;
        inside(trap, "trap")?;
        if goal == trap {
            return Err(Error::InvalidWorld(
                "the goal and the trap are the same cell; put them apart".into(),
            ));
        }
        if start == goal || start == trap {
            return Err(Error::InvalidWorld(
                "the start is on the goal or the trap; it must be an open cell".into(),
            ));
        }
        let mut kinds = vec![CellKind::Open; rows * cols];
        for &w in &walls {
            inside(w, "wall")?;
            let k = &mut kinds[w.row * cols + w.col];
            if *k == CellKind::Wall {
                return Err(Error::InvalidWorld(format!(
                    "the wall ({}, {}) is listed twice",
                    w.row, w.col
                )));
            }
            *k = CellKind::Wall;
        }
        for (c, what) in [(start, "start"), (goal, "goal"), (trap, "trap")] {
            if kinds[c.row * cols + c.col] == CellKind::Wall {
                return Err(Error::InvalidWorld(format!(
                    "the {what} ({}, {}) is on a wall",
                    c.row, c.col
                )));
            }
        }
        kinds[goal.row * cols + goal.col] = CellKind::Goal;
        kinds[trap.row * cols + trap.col] = CellKind::Trap;

        let mut next = vec![0; rows * cols * N_ACTIONS];
        for s in 0..rows * cols {
            let (r, c) = (s / cols, s % cols);
            for a in ACTIONS {
                let target = match a {
                    Action::Up if r > 0 => Some((r - 1, c)),
                    Action::Right if c + 1 < cols => Some((r, c + 1)),
                    Action::Down if r + 1 < rows => Some((r + 1, c)),
                    Action::Left if c > 0 => Some((r, c - 1)),
                    _ => None,
                };
                let to = match target {
                    Some((tr, tc)) if kinds[tr * cols + tc] != CellKind::Wall => tr * cols + tc,
                    _ => s,
                };
                next[s * N_ACTIONS + a as usize] = to;
            }
        }
        let rewards = next
            .iter()
            .map(|&to| match kinds[to] {
                CellKind::Goal => 1.0,
                CellKind::Trap => -1.0,
                _ => 0.0,
            })
            .collect();
        let live = (0..rows * cols)
            .filter(|&s| kinds[s] == CellKind::Open)
            .collect();
        let mut walls = walls;
        walls.sort_unstable(); // smaller code than the stable sort, and equal cells were refused above
        Ok(World {
            rows,
            cols,
            start,
            goal,
            trap,
            walls,
            gamma,
            kinds,
            next,
            rewards,
            live,
        })
    }

    /// Grid rows.
    pub fn rows(&self) -> usize {
        self.rows
    }
    /// Grid columns.
    pub fn cols(&self) -> usize {
        self.cols
    }
    /// Number of cells, `rows * cols` (every cell has a state index, live or not).
    pub fn n_states(&self) -> usize {
        self.rows * self.cols
    }
    /// The start cell.
    pub fn start(&self) -> Cell {
        self.start
    }
    /// The goal cell.
    pub fn goal(&self) -> Cell {
        self.goal
    }
    /// The trap cell.
    pub fn trap(&self) -> Cell {
        self.trap
    }
    /// The walls, sorted.
    pub fn walls(&self) -> &[Cell] {
        &self.walls
    }
    /// The discount gamma.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
    /// The state index of a cell: `row * cols + col`.
    pub fn index(&self, c: Cell) -> Result<usize> {
        if c.row < self.rows && c.col < self.cols {
            Ok(c.row * self.cols + c.col)
        } else {
            Err(Error::OutOfGrid {
                row: c.row,
                col: c.col,
                rows: self.rows,
                cols: self.cols,
            })
        }
    }
    /// The cell of a state index.
    pub fn cell(&self, s: usize) -> Cell {
        Cell::new(s / self.cols, s % self.cols)
    }
    /// The start state's index.
    pub fn start_index(&self) -> usize {
        self.start.row * self.cols + self.start.col
    }
    /// What the cell of state `s` is.
    pub fn kind(&self, s: usize) -> CellKind {
        self.kinds[s]
    }
    /// True for decision states (not goal, trap or wall).
    pub fn is_live(&self, s: usize) -> bool {
        self.kinds[s] == CellKind::Open
    }
    /// Where action `a` leads from live state `s` (into an edge or a wall: stays put).
    pub fn next(&self, s: usize, a: usize) -> usize {
        self.next[s * N_ACTIONS + a]
    }
    /// r(s, a): +1 for entering the goal, -1 for the trap, 0 otherwise.
    pub fn reward(&self, s: usize, a: usize) -> f64 {
        self.rewards[s * N_ACTIONS + a]
    }
    /// The live (decision) states in index order.
    pub fn live_states(&self) -> &[usize] {
        &self.live
    }
    /// The description this world was built from.
    pub fn spec(&self) -> WorldSpec {
        WorldSpec {
            rows: self.rows,
            cols: self.cols,
            start: self.start,
            goal: self.goal,
            trap: self.trap,
            walls: self.walls.clone(),
            gamma: self.gamma,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classic_moves_and_rewards() {
        let w = World::classic();
        let s = w.start_index();
        assert_eq!(s, 20);
        assert_eq!(
            w.next(s, Action::Left as usize),
            s,
            "edge leaves the agent in place"
        );
        assert_eq!(w.next(s, Action::Up as usize), 15);
        // (0, 3) -> right enters the goal (0, 4).
        assert_eq!(w.reward(3, Action::Right as usize), 1.0);
        // (1, 2) -> right enters the trap (1, 3).
        assert_eq!(w.reward(7, Action::Right as usize), -1.0);
        assert!(!w.is_live(4) && !w.is_live(8));
    }

    #[test]
    fn rejects_bad_worlds() {
        let mut s = WorldSpec::classic();
        s.trap = s.goal;
        assert!(matches!(World::new(s), Err(Error::InvalidWorld(_))));
        let mut s = WorldSpec::classic();
        s.walls = vec![s.start];
        assert!(World::new(s).is_err());
        for g in [0.0, 1.0, -0.5, f64::NAN, f64::INFINITY] {
            let mut s = WorldSpec::classic();
            s.gamma = g;
            assert!(World::new(s).is_err(), "gamma {g} must be refused");
        }
        let mut s = WorldSpec::classic();
        s.rows = 0;
        assert!(World::new(s).is_err());
        let mut s = WorldSpec::classic();
        s.goal = Cell::new(9, 9);
        assert!(World::new(s).is_err());
    }

    #[test]
    fn walls_block_moves() {
        let mut s = WorldSpec::classic();
        s.walls = vec![Cell::new(3, 0)];
        let w = World::new(s).unwrap();
        assert_eq!(w.next(20, Action::Up as usize), 20);
        assert_eq!(w.kind(15), CellKind::Wall);
    }
}
