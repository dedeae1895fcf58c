//! The benchmark worlds shared by `bench_solve` and `dump_system`: open fields and perfect
//! mazes of k x k with gamma = 0.99, and a seeded tabular policy on each.

use pglab_core::rng::normal_theta;
use pglab_core::{Cell, FeatureSet, Features, Policy, Terminal, World, WorldSpec};

/// The sides benchmarked.
pub const SIDES: [usize; 4] = [10, 20, 50, 100];

fn terminal(row: usize, col: usize, reward: f64, name: &str) -> Terminal {
    Terminal {
        at: Cell::new(row, col),
        reward,
        name: name.into(),
    }
}

/// A k x k field without walls: start bottom-left, a goal top-right, a trap in the middle and
/// a small exit bottom-right; every move costs 0.01.
pub fn open_field(k: usize) -> World {
    World::new(WorldSpec {
        rows: k,
        cols: k,
        start: Cell::new(k - 1, 0),
        gamma: 0.99,
        step_reward: -0.01,
        terminals: vec![
            terminal(0, k - 1, 1.0, "goal"),
            terminal(k / 2, k / 2, -1.0, "trap"),
            terminal(k - 1, k - 1, 0.2, "exit"),
        ],
        walls: vec![],
        swapped: vec![],
    })
    .expect("the open field is valid")
}

/// A k x k perfect maze (randomised depth-first carving, seeded): rooms on even rows and
/// columns, walls elsewhere except the carved passages; start top-left, goal at the far
/// room, a trap at a middle room.
pub fn maze(k: usize, seed: u64) -> World {
    World::new(pglab_core::settings::gallery::maze(k, seed)).expect("the maze is valid")
}

/// Every benchmark world with its name.
pub fn worlds() -> Vec<(String, World)> {
    let mut out = Vec::new();
    for k in SIDES {
        out.push((format!("open {k}x{k}"), open_field(k)));
        out.push((format!("maze {k}x{k}"), maze(k, k as u64)));
    }
    out
}

/// A tabular policy with theta ~ N(0, 1), seeded.
pub fn policy(world: &World) -> Policy {
    let f = Features::new(FeatureSet::Tabular, world);
    Policy::new(world, &f, &normal_theta(f.dim(), 11)).expect("theta is finite")
}
