//! Gridworlds: cells, walls, terminal cells with their rewards, "swapped" cells whose moves
//! are mirrored, a step reward and a discount.
//!
//! States are cells indexed `s = row * cols + col`. Terminals and walls are not decision
//! states: they have no actions, V = 0 and d = 0. Everything else is "live". The file format
//! is one JSON object (see [`WorldSpec::from_json`]).

pub mod code;

use crate::error::{Error, Result};
use crate::text::Object;
use serde::{de::Error as _, Deserialize, Deserializer, Serialize, Serializer};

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

/// Largest side a world may have.
pub const MAX_SIDE: usize = 100;
/// Largest |reward| a world may pay (larger ones only overflow the solve).
pub(crate) const MAX_REWARD: f64 = 1e6;
/// Longest terminal name.
pub const MAX_NAME: usize = 24;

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

/// A cell in a file is `[row, col]`.
impl Serialize for Cell {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        [self.row, self.col].serialize(s)
    }
}

/// `[row, col]`, whole numbers from 0 to [`MAX_SIDE`] (whether the cell is on the grid is
/// [`World::new`]'s to say, with the cell).
impl<'de> Deserialize<'de> for Cell {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let [row, col] = <[f64; 2]>::deserialize(d)?;
        match (whole(row, 0), whole(col, 0)) {
            (Some(row), Some(col)) => Ok(Cell::new(row, col)),
            _ => Err(D::Error::custom(format!(
                "expected [row, col] with whole numbers from 0 to {MAX_SIDE}, got [{}, {}]",
                crate::error::number_text(row),
                crate::error::number_text(col)
            ))),
        }
    }
}

/// `x` as a whole number from `lo` to [`MAX_SIDE`].
fn whole(x: f64, lo: usize) -> Option<usize> {
    (x.fract() == 0.0 && (lo as f64..=MAX_SIDE as f64).contains(&x)).then_some(x as usize)
}

/// A grid side in a file: a whole number from 1 to [`MAX_SIDE`].
struct Side(usize);

impl<'de> Deserialize<'de> for Side {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let x = f64::deserialize(d)?;
        whole(x, 1).map(Side).ok_or_else(|| {
            D::Error::custom(format!(
                "expected a whole number from 1 to {MAX_SIDE}, got {}",
                crate::error::number_text(x)
            ))
        })
    }
}

/// A terminal cell: entering it pays `reward` (on top of the step reward) and ends the episode.
/// In a file: `{at, reward, name}` (`name` may be left out).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a terminal {at, reward, name}")]
pub struct Terminal {
    /// Where it is.
    pub at: Cell,
    /// Paid on entering.
    pub reward: f64,
    /// What people call it ("goal", "trap").
    #[serde(default = "Terminal::unnamed")]
    pub name: String,
}

impl Terminal {
    fn unnamed() -> String {
        "terminal".to_string()
    }
}

/// What a cell is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellKind {
    /// A decision state.
    Open,
    /// A decision state whose moves are mirrored (up <-> down, left <-> right).
    Swapped,
    /// Impassable; a move into it leaves the agent in place.
    Wall,
    /// Terminal number `i` of [`World::terminals`].
    Terminal(usize),
}

/// The description of a world before validation: the fields of the file format.
///
/// Two specs are equal when they describe the same world: walls and swapped cells are sets,
/// so their order does not count (a link's world code lists them row by row; a file may not).
/// Serialized, it is the file format (every key written, in this order).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(from = "Object<WorldFile>")]
pub struct WorldSpec {
    /// Grid rows (1..=100).
    pub rows: usize,
    /// Grid columns (1..=100).
    pub cols: usize,
    /// Where every episode starts (a live cell).
    pub start: Cell,
    /// Discount, in (0, 1].
    pub gamma: f64,
    /// Paid on every move.
    pub step_reward: f64,
    /// The terminal cells (at least one).
    pub terminals: Vec<Terminal>,
    /// Impassable cells.
    pub walls: Vec<Cell>,
    /// Live cells whose moves are mirrored.
    pub swapped: Vec<Cell>,
}

/// The file format as read: [`WorldSpec`]'s keys, three of them optional, and what `pglab
/// world` prints beside them (computed from the world: read back and ignored, so its output
/// is a world file too). Any other key is refused.
#[derive(Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a world object {rows, cols, start, gamma, step_reward, terminals, walls, swapped}"
)]
struct WorldFile {
    rows: Side,
    cols: Side,
    start: Cell,
    gamma: f64,
    #[serde(default)]
    step_reward: f64,
    terminals: Vec<Object<Terminal>>,
    #[serde(default)]
    walls: Vec<Cell>,
    #[serde(default)]
    swapped: Vec<Cell>,
    #[serde(default, rename = "optimal_return")]
    _optimal_return: Option<f64>,
    #[serde(default, rename = "class_best")]
    _class_best: Option<f64>,
    #[serde(default, rename = "class_best_method")]
    _class_best_method: Option<String>,
}

impl From<Object<WorldFile>> for WorldSpec {
    fn from(Object(f): Object<WorldFile>) -> Self {
        WorldSpec {
            rows: f.rows.0,
            cols: f.cols.0,
            start: f.start,
            gamma: f.gamma,
            step_reward: f.step_reward,
            terminals: f.terminals.into_iter().map(|t| t.0).collect(),
            walls: f.walls,
            swapped: f.swapped,
        }
    }
}

impl PartialEq for WorldSpec {
    fn eq(&self, other: &Self) -> bool {
        let sorted = |cells: &[Cell]| {
            let mut v = cells.to_vec();
            v.sort_unstable();
            v
        };
        self.rows == other.rows
            && self.cols == other.cols
            && self.start == other.start
            && self.gamma == other.gamma
            && self.step_reward == other.step_reward
            && self.terminals == other.terminals
            && sorted(&self.walls) == sorted(&other.walls)
            && sorted(&self.swapped) == sorted(&other.swapped)
    }
}

impl WorldSpec {
    /// The classic 5 x 5 world: start bottom-left, goal (+1) top-right, trap (-1) at (1, 3).
    pub fn classic() -> Self {
        WorldSpec {
            rows: 5,
            cols: 5,
            start: Cell::new(4, 0),
            gamma: 0.9,
            step_reward: 0.0,
            terminals: vec![terminal(0, 4, 1.0, "goal"), terminal(1, 3, -1.0, "trap")],
            walls: Vec::new(),
            swapped: Vec::new(),
        }
    }

    /// Sutton and Barto's short corridor: 1 x 4, every move costs 1, gamma = 1, and in the
    /// second cell the moves are reversed. With features that cannot tell the cells apart the
    /// best policy is stochastic.
    pub fn corridor() -> Self {
        WorldSpec {
            rows: 1,
            cols: 4,
            start: Cell::new(0, 0),
            gamma: 1.0,
            step_reward: -1.0,
            terminals: vec![terminal(0, 3, 0.0, "goal")],
            walls: Vec::new(),
            swapped: vec![Cell::new(0, 1)],
        }
    }

    /// Read the file format: one JSON object with `rows`, `cols`, `start`, `gamma`,
    /// `step_reward`, `terminals` (`[{at, reward, name}]`), `walls` and `swapped` (lists of
    /// `[row, col]`). `step_reward`, `walls` and `swapped` may be left out; what `pglab world`
    /// prints beside them (`optimal_return`, `class_best`, `class_best_method`) is read and
    /// ignored; other keys are refused.
    pub fn from_json(text: &str) -> Result<Self> {
        crate::text::read_json(text, "the world")
    }

    /// The file format as compact JSON text (every key written).
    pub fn to_json(&self) -> String {
        crate::text::write_json(self)
    }

    /// Why this world cannot be built (the message [`World::new`] gives), with the cell it is
    /// about when it is one cell of the grid (a stranded cell at gamma = 1, a start on a wall,
    /// a cell with two roles, a bad terminal); `None` for a valid world. The page's editor
    /// highlights that cell.
    pub fn problem(&self) -> Option<(String, Option<Cell>)> {
        World::build(self.clone())
            .err()
            .map(|(e, cell)| (e.to_string(), cell))
    }
}

fn terminal(row: usize, col: usize, reward: f64, name: &str) -> Terminal {
    Terminal {
        at: Cell::new(row, col),
        reward,
        name: name.to_string(),
    }
}

fn world_err(why: String) -> Error {
    Error::InvalidWorld(why)
}

/// A validated gridworld. Construct with [`World::new`], [`World::classic`] or [`World::corridor`].
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    spec: WorldSpec,
    kinds: Vec<CellKind>,
    /// `next[s * 4 + a]`: the state a move leads to (only meaningful for live s).
    next: Vec<usize>,
    /// `rewards[s * 4 + a]` = r(s, a).
    rewards: Vec<f64>,
    /// The live states in index order.
    live: Vec<usize>,
    /// The sparse exact solver's symbolic analysis and buffers, a function of the fields
    /// above (built on first use, so a world stays immutable to its users).
    solver: SolverSlot,
}

impl Default for World {
    fn default() -> Self {
        World::classic()
    }
}

impl World {
    /// The classic world (see [`WorldSpec::classic`]).
    pub fn classic() -> Self {
        match World::new(WorldSpec::classic()) {
            Ok(w) => w,
            Err(e) => unreachable!("the classic world is valid: {e}"),
        }
    }

    /// The short corridor (see [`WorldSpec::corridor`]).
    pub fn corridor() -> Self {
        match World::new(WorldSpec::corridor()) {
            Ok(w) => w,
            Err(e) => unreachable!("the corridor is valid: {e}"),
        }
    }

    /// Validate a description and build the transition table.
    pub fn new(spec: WorldSpec) -> Result<Self> {
        World::build(spec).map_err(|(e, _)| e)
    }

    /// [`World::new`], and with an error the cell it is about, when it is about one cell
    /// inside the grid (what [`WorldSpec::problem`] reports).
    fn build(spec: WorldSpec) -> std::result::Result<Self, (Error, Option<Cell>)> {
        let whole = |e: Error| (e, None);
        let (rows, cols) = (spec.rows, spec.cols);
        if rows == 0 || cols == 0 || rows > MAX_SIDE || cols > MAX_SIDE {
            return Err(whole(world_err(format!(
                "rows and cols must each be from 1 to {MAX_SIDE}; the grid is {rows} x {cols}"
            ))));
        }
        let gamma = spec.gamma;
        if !(gamma.is_finite() && gamma > 0.0 && gamma <= 1.0) {
            return Err(whole(world_err(format!(
                "gamma must be greater than 0 and at most 1, got {gamma}"
            ))));
        }
        let finite_reward = |x: f64, what: &str| -> Result<()> {
            if x.is_finite() && x.abs() <= MAX_REWARD {
                Ok(())
            } else {
                Err(world_err(format!(
                    "{what} must be a number from -{MAX_REWARD} to {MAX_REWARD}, got {x}"
                )))
            }
        };
        finite_reward(spec.step_reward, "step_reward").map_err(whole)?;
        if gamma == 1.0 && spec.step_reward > 0.0 {
            return Err(whole(world_err(
                "with gamma = 1 the step_reward must be 0 or negative: a policy that never ends would earn an unbounded return".into(),
            )));
        }
        if spec.terminals.is_empty() {
            return Err(whole(world_err(
                "terminals is empty; a world needs at least one terminal cell".into(),
            )));
        }
        let inside = |c: Cell, what: &str| -> std::result::Result<usize, (Error, Option<Cell>)> {
            if c.row < rows && c.col < cols {
                Ok(c.row * cols + c.col)
            } else {
                Err(whole(world_err(format!(
                    "{what} ({}, {}) is outside the {rows} x {cols} grid",
                    c.row, c.col
                ))))
            }
        };
        // Fill the grid, refusing any cell named twice (by whatever role).
        let mut kinds = vec![CellKind::Open; rows * cols];
        let mut owner: Vec<Option<String>> = vec![None; rows * cols];
        let mut claim = |s: usize,
                         kind: CellKind,
                         what: String|
         -> std::result::Result<(), (Error, Option<Cell>)> {
            if let Some(first) = &owner[s] {
                return Err((
                    world_err(format!(
                        "{what} is the same cell as {first}; every cell has one role"
                    )),
                    Some(Cell::new(s / cols, s % cols)),
                ));
            }
            owner[s] = Some(what);
            kinds[s] = kind;
            Ok(())
        };
        for (i, w) in spec.walls.iter().enumerate() {
            let what = format!("walls[{i}]");
            claim(inside(*w, &what)?, CellKind::Wall, what)?;
        }
        for (i, t) in spec.terminals.iter().enumerate() {
            let what = format!("terminals[{i}] (\"{}\")", crate::error::clip(&t.name));
            let here = |e: Error| (e, (t.at.row < rows && t.at.col < cols).then_some(t.at));
            finite_reward(t.reward, &format!("terminals[{i}].reward")).map_err(here)?;
            if t.name.chars().count() > MAX_NAME || t.name.chars().any(char::is_control) {
                return Err(here(world_err(format!(
                    "terminals[{i}].name must be at most {MAX_NAME} printable characters"
                ))));
            }
            claim(
                inside(t.at, &format!("terminals[{i}]"))?,
                CellKind::Terminal(i),
                what,
            )?;
        }
        for (i, c) in spec.swapped.iter().enumerate() {
            let what = format!("swapped[{i}]");
            claim(inside(*c, &what)?, CellKind::Swapped, what)?;
        }
        let start = inside(spec.start, "the start")?;
        match kinds[start] {
            CellKind::Open | CellKind::Swapped => {}
            _ => {
                return Err((
                    world_err(format!(
                        "the start ({}, {}) is on {}; it must be a live cell",
                        spec.start.row,
                        spec.start.col,
                        owner[start].as_deref().unwrap_or("another cell")
                    )),
                    Some(spec.start),
                ))
            }
        }

        let mut next = vec![0; rows * cols * N_ACTIONS];
        let mut rewards = vec![0.0; rows * cols * N_ACTIONS];
        for s in 0..rows * cols {
            let (r, c) = (s / cols, s % cols);
            for a in ACTIONS {
                // A swapped cell mirrors the move: up <-> down, right <-> left.
                let m = if kinds[s] == CellKind::Swapped {
                    ACTIONS[(a as usize + 2) % N_ACTIONS]
                } else {
                    a
                };
                let target = match m {
                    Action::Up if r > 0 => Some(s - cols),
                    Action::Right if c + 1 < cols => Some(s + 1),
                    Action::Down if r + 1 < rows => Some(s + cols),
                    Action::Left if c > 0 => Some(s - 1),
                    _ => None,
                };
                let to = match target {
                    Some(t) if kinds[t] != CellKind::Wall => t,
                    _ => s,
                };
                let k = s * N_ACTIONS + a as usize;
                next[k] = to;
                rewards[k] = spec.step_reward
                    + match kinds[to] {
                        CellKind::Terminal(i) => spec.terminals[i].reward,
                        _ => 0.0,
                    };
            }
        }
        let live: Vec<usize> = (0..rows * cols)
            .filter(|&s| matches!(kinds[s], CellKind::Open | CellKind::Swapped))
            .collect();
        let world = World {
            spec,
            kinds,
            next,
            rewards,
            live,
            solver: SolverSlot::default(),
        };
        if gamma == 1.0 {
            if let Some(s) = world.stranded_cell() {
                let c = world.cell(s);
                return Err((
                    world_err(format!(
                        "with gamma = 1 every live cell must be able to reach a terminal, and ({}, {}) cannot (J would be undefined); wall it in, add a terminal, or use gamma below 1",
                        c.row, c.col
                    )),
                    Some(c),
                ));
            }
        }
        Ok(world)
    }

    /// The first live cell (in index order) from which no terminal can be reached.
    fn stranded_cell(&self) -> Option<usize> {
        // Backwards from the terminals: a live cell reaches one if some move leads to a cell
        // that does. Repeat until nothing changes (at most n sweeps; each sweep is cheap).
        let mut reaches: Vec<bool> = self
            .kinds
            .iter()
            .map(|k| matches!(k, CellKind::Terminal(_)))
            .collect();
        let mut changed = true;
        while changed {
            changed = false;
            for &s in &self.live {
                if !reaches[s] && (0..N_ACTIONS).any(|a| reaches[self.next(s, a)]) {
                    reaches[s] = true;
                    changed = true;
                }
            }
        }
        self.live.iter().copied().find(|&s| !reaches[s])
    }

    /// The description this world was built from.
    pub fn spec(&self) -> &WorldSpec {
        &self.spec
    }
    /// Grid rows.
    pub fn rows(&self) -> usize {
        self.spec.rows
    }
    /// Grid columns.
    pub fn cols(&self) -> usize {
        self.spec.cols
    }
    /// Number of cells, `rows * cols` (every cell has a state index, live or not).
    pub fn n_states(&self) -> usize {
        self.spec.rows * self.spec.cols
    }
    /// The start cell.
    pub fn start(&self) -> Cell {
        self.spec.start
    }
    /// The terminals, as listed.
    pub fn terminals(&self) -> &[Terminal] {
        &self.spec.terminals
    }
    /// The walls, as listed.
    pub fn walls(&self) -> &[Cell] {
        &self.spec.walls
    }
    /// The swapped cells, as listed.
    pub fn swapped(&self) -> &[Cell] {
        &self.spec.swapped
    }
    /// The discount gamma.
    pub fn gamma(&self) -> f64 {
        self.spec.gamma
    }
    /// The reward of every move.
    pub fn step_reward(&self) -> f64 {
        self.spec.step_reward
    }
    /// The state index of a cell: `row * cols + col`.
    pub fn index(&self, c: Cell) -> Result<usize> {
        if c.row < self.rows() && c.col < self.cols() {
            Ok(c.row * self.cols() + c.col)
        } else {
            Err(Error::OutOfGrid {
                row: c.row,
                col: c.col,
                rows: self.rows(),
                cols: self.cols(),
            })
        }
    }
    /// The cell of a state index.
    pub fn cell(&self, s: usize) -> Cell {
        Cell::new(s / self.cols(), s % self.cols())
    }
    /// The start state's index.
    pub fn start_index(&self) -> usize {
        self.spec.start.row * self.cols() + self.spec.start.col
    }
    /// What the cell of state `s` is.
    pub fn kind(&self, s: usize) -> CellKind {
        self.kinds[s]
    }
    /// True for decision states (open or swapped cells).
    pub fn is_live(&self, s: usize) -> bool {
        matches!(self.kinds[s], CellKind::Open | CellKind::Swapped)
    }
    /// Where action `a` leads from live state `s` (into an edge or a wall: stays put).
    pub fn next(&self, s: usize, a: usize) -> usize {
        self.next[s * N_ACTIONS + a]
    }
    /// r(s, a): the step reward, plus the terminal's reward when the move enters one.
    pub fn reward(&self, s: usize, a: usize) -> f64 {
        self.rewards[s * N_ACTIONS + a]
    }
    /// The live (decision) states in index order.
    pub fn live_states(&self) -> &[usize] {
        &self.live
    }
    /// The slot the exact solver keeps its state for this world in (`crate::exact::sparse`
    /// fills it; the world only carries it).
    pub(crate) fn solver_slot(&self) -> &SolverSlot {
        &self.solver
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
        assert_eq!(w.reward(3, Action::Right as usize), 1.0);
        assert_eq!(w.reward(7, Action::Right as usize), -1.0);
        assert!(!w.is_live(4) && !w.is_live(8));
    }

    #[test]
    fn corridor_mirrors_the_swapped_cell() {
        let w = World::corridor();
        assert_eq!(w.next(1, Action::Right as usize), 0);
        assert_eq!(w.next(1, Action::Left as usize), 2);
        assert_eq!(w.next(0, Action::Up as usize), 0);
        assert_eq!(w.reward(2, Action::Right as usize), -1.0);
        assert_eq!(w.kind(3), CellKind::Terminal(0));
        assert_eq!(WorldSpec::corridor().builtin_name(), Some("corridor"));
    }

    #[test]
    fn a_problem_names_its_cell() {
        assert_eq!(WorldSpec::classic().problem(), None);
        // gamma 1 and a cell walled off from every terminal.
        let mut w = WorldSpec::classic();
        w.gamma = 1.0;
        w.walls = vec![Cell::new(0, 1), Cell::new(1, 0)];
        let (why, cell) = w.problem().unwrap();
        assert_eq!(cell, Some(Cell::new(0, 0)));
        assert!(why.contains("(0, 0) cannot"), "{why}");
        // A start on a wall.
        let mut w = WorldSpec::classic();
        w.walls = vec![Cell::new(4, 0)];
        assert_eq!(w.problem().unwrap().1, Some(Cell::new(4, 0)));
        // Two roles on one cell.
        let mut w = WorldSpec::classic();
        w.swapped = vec![Cell::new(1, 3)];
        assert_eq!(w.problem().unwrap().1, Some(Cell::new(1, 3)));
        // No terminal: no cell to point at.
        let mut w = WorldSpec::classic();
        w.terminals.clear();
        let (why, cell) = w.problem().unwrap();
        assert_eq!(cell, None);
        assert!(why.contains("terminals is empty"), "{why}");
        // Outside the grid: no cell of the grid.
        let mut w = WorldSpec::classic();
        w.walls = vec![Cell::new(9, 9)];
        assert_eq!(w.problem().unwrap().1, None);
    }

    #[test]
    fn the_file_format_round_trips() {
        for spec in [WorldSpec::classic(), WorldSpec::corridor()] {
            assert_eq!(WorldSpec::from_json(&spec.to_json()).unwrap(), spec);
        }
    }
}

/// A slot for state an upper layer keeps per world: the sparse solver's symbolic analysis
/// and buffers (`crate::exact::sparse`), built on the first sparse solve, a function of the world's
/// fields. The world does not know its type: it carries it, shares it with its clones, and
/// leaves it out of equality.
#[derive(Default, Clone)]
pub(crate) struct SolverSlot(
    pub(crate) std::sync::OnceLock<std::sync::Arc<dyn std::any::Any + Send + Sync>>,
);

impl PartialEq for SolverSlot {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for SolverSlot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SolverSlot {{ built: {} }}", self.0.get().is_some())
    }
}
