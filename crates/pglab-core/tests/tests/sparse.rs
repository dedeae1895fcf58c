//! The sparse exact solve against a dense Gaussian elimination with partial pivoting, the
//! banded solve and the residual of the Bellman equations, on random walled worlds; Theorem 1
//! by finite differences through the sparse path; singular systems refused.

use crate::util::*;
use pglab_core::exact::sparse::{Numeric, Ordering, Symbolic};
use pglab_core::rng::{generator, uniform01};
use pglab_core::settings::gallery::maze;
use pglab_core::{
    evaluate, evaluate_with, policy_gradient, Cell, Error, Evaluation, FeatureSet, Features,
    Method, Policy, Terminal, World, WorldSpec, N_ACTIONS,
};

/// A seeded random world of `rows x cols`: about 15% walls, two to five terminals with rewards
/// in [-1, 1], about 5% swapped cells, a small step cost. With gamma = 1, live cells that
/// cannot reach a terminal are walled in (and the start moved to one that can), as the world
/// requires.
fn random_grid(rows: usize, cols: usize, gamma: f64, seed: u64) -> World {
    let mut rng = generator(seed);
    let n = rows * cols;
    let mut pick = |k: usize| ((uniform01(&mut rng) * k as f64) as usize).min(k - 1);
    // 0 open, 1 wall, 2 terminal, 3 swapped.
    let mut role = vec![0u8; n];
    let n_terminals = (2 + pick(4)).min(n - 1);
    let mut placed = 0;
    while placed < n_terminals {
        let s = pick(n);
        if role[s] == 0 {
            role[s] = 2;
            placed += 1;
        }
    }
    for r in role.iter_mut() {
        if *r == 0 {
            let x = pick(100);
            *r = if x < 15 {
                1
            } else if x < 20 {
                3
            } else {
                0
            };
        }
    }
    let live = |role: &[u8], s: usize| role[s] == 0 || role[s] == 3;
    if !(0..n).any(|s| live(&role, s)) {
        // Everything drawn was a wall or terminal: reopen one cell.
        if let Some(s) = (0..n).find(|&s| role[s] == 1) {
            role[s] = 0;
        }
    }
    if gamma == 1.0 {
        // Backwards from the terminals over grid moves (a wall blocks, a terminal ends).
        let mut reach: Vec<bool> = role.iter().map(|&r| r == 2).collect();
        let mut changed = true;
        while changed {
            changed = false;
            for s in 0..n {
                if !reach[s] && live(&role, s) {
                    let (r, c) = (s / cols, s % cols);
                    let nb = [
                        (r > 0).then(|| s - cols),
                        (c + 1 < cols).then(|| s + 1),
                        (r + 1 < rows).then(|| s + cols),
                        (c > 0).then(|| s - 1),
                    ];
                    if nb.into_iter().flatten().any(|t| reach[t] && role[t] != 1) {
                        reach[s] = true;
                        changed = true;
                    }
                }
            }
        }
        for s in 0..n {
            if live(&role, s) && !reach[s] {
                role[s] = 1;
            }
        }
    }
    let live_cells: Vec<usize> = (0..n).filter(|&s| live(&role, s)).collect();
    let start = live_cells[pick(live_cells.len())];
    let cell = |s: usize| Cell::new(s / cols, s % cols);
    let spec = WorldSpec {
        rows,
        cols,
        start: cell(start),
        gamma,
        step_reward: -(pick(4) as f64) / 100.0,
        terminals: (0..n)
            .filter(|&s| role[s] == 2)
            .enumerate()
            .map(|(i, s)| Terminal {
                at: cell(s),
                reward: pick(2001) as f64 / 1000.0 - 1.0,
                name: format!("t{i}"),
            })
            .collect(),
        walls: (0..n).filter(|&s| role[s] == 1).map(cell).collect(),
        swapped: (0..n).filter(|&s| role[s] == 3).map(cell).collect(),
    };
    World::new(spec).unwrap()
}

/// I - gamma P_pi over the live cells as a dense row-major matrix, with r_pi and e_start,
/// built from the transition table alone (not from either solver).
fn dense_system(world: &World, policy: &Policy) -> (Vec<usize>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let live = world.live_states().to_vec();
    let n = live.len();
    let mut at = vec![usize::MAX; world.n_states()];
    for (i, &s) in live.iter().enumerate() {
        at[s] = i;
    }
    let mut a = vec![0.0; n * n];
    let mut r = vec![0.0; n];
    for (i, &s) in live.iter().enumerate() {
        a[i * n + i] += 1.0;
        for act in 0..N_ACTIONS {
            let p = policy.prob(s, act);
            r[i] += p * world.reward(s, act);
            let t = world.next(s, act);
            if world.is_live(t) {
                a[i * n + at[t]] -= world.gamma() * p;
            }
        }
    }
    let mut e = vec![0.0; n];
    e[at[world.start_index()]] = 1.0;
    (live, a, r, e)
}

fn transpose(a: &[f64], n: usize) -> Vec<f64> {
    let mut t = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            t[j * n + i] = a[i * n + j];
        }
    }
    t
}

/// The live entries of a cell-indexed vector.
fn on_live(world: &World, x: &[f64]) -> Vec<f64> {
    world.live_states().iter().map(|&s| x[s]).collect()
}

/// max_i |(M x - b)_i| / (|M| |x| + |b|)_i: the componentwise backward error of x, with M
/// applied from the transition table.
fn backward_error(world: &World, policy: &Policy, x: &[f64], transposed: bool) -> f64 {
    let g = world.gamma();
    let n = world.n_states();
    let mut res = vec![0.0; n];
    let mut scale = vec![0.0; n];
    for &s in world.live_states() {
        res[s] += x[s];
        scale[s] += x[s].abs();
        if !transposed {
            for a in 0..N_ACTIONS {
                let p = policy.prob(s, a);
                res[s] -= p * world.reward(s, a);
                scale[s] += (p * world.reward(s, a)).abs();
            }
        } else if s == world.start_index() {
            res[s] -= 1.0;
            scale[s] += 1.0;
        }
        for a in 0..N_ACTIONS {
            let t = world.next(s, a);
            if world.is_live(t) {
                let p = policy.prob(s, a);
                let (row, col) = if transposed { (t, s) } else { (s, t) };
                res[row] -= g * p * x[col];
                scale[row] += (g * p * x[col]).abs();
            }
        }
    }
    world
        .live_states()
        .iter()
        .map(|&s| res[s].abs() / scale[s].max(f64::MIN_POSITIVE))
        .fold(0.0, f64::max)
}

fn check_close(what: &str, x: &[f64], y: &[f64], tol: f64) {
    let rel = if norm(y) == 0.0 {
        norm(x)
    } else {
        rel_diff(x, y)
    };
    assert!(rel < tol, "{what}: relative difference {rel:e}");
}

const GAMMAS: [f64; 4] = [0.5, 0.9, 0.99, 1.0];

#[test]
fn a_one_cell_world_is_refused() {
    // 1 x 1 cannot hold a live start and a terminal; the smallest worlds below are 1 x 2.
    let spec = WorldSpec {
        rows: 1,
        cols: 1,
        start: Cell::new(0, 0),
        gamma: 0.9,
        step_reward: 0.0,
        terminals: vec![Terminal {
            at: Cell::new(0, 0),
            reward: 1.0,
            name: "goal".into(),
        }],
        walls: vec![],
        swapped: vec![],
    };
    assert!(matches!(World::new(spec), Err(Error::InvalidWorld(_))));
}

#[test]
fn sparse_equals_dense_partial_pivoting_and_banded_on_small_worlds() {
    // Dense elimination is O(n^3), so up to 20 x 20 here (unoptimised test builds).
    let sizes = [
        (1, 2),
        (2, 1),
        (1, 7),
        (3, 3),
        (4, 9),
        (9, 4),
        (6, 6),
        (11, 8),
        (13, 13),
        (20, 20),
    ];
    let mut seed = 100;
    for &(rows, cols) in &sizes {
        for gamma in GAMMAS {
            seed += 1;
            let w = random_grid(rows, cols, gamma, seed);
            let f = Features::new(FeatureSet::Tabular, &w);
            let theta = random_vec(f.dim(), seed, 1.0);
            let policy = Policy::new(&w, &f, &theta).unwrap();
            let sparse = evaluate_with(&w, &policy, Method::Sparse).unwrap();
            let banded = evaluate_with(&w, &policy, Method::Banded).unwrap();
            let (live, a, r, e) = dense_system(&w, &policy);
            let n = live.len();
            let v = dense_solve(a.clone(), r);
            let d = dense_solve(transpose(&a, n), e);
            let tag = format!("{rows} x {cols}, gamma {gamma}, seed {seed}");
            check_close(
                &format!("V vs dense, {tag}"),
                &on_live(&w, &sparse.v),
                &v,
                1e-12,
            );
            check_close(
                &format!("d vs dense, {tag}"),
                &on_live(&w, &sparse.d),
                &d,
                1e-12,
            );
            check_close(&format!("V vs band, {tag}"), &sparse.v, &banded.v, 1e-12);
            check_close(&format!("d vs band, {tag}"), &sparse.d, &banded.d, 1e-12);
            check_close(&format!("Q vs band, {tag}"), &sparse.q, &banded.q, 1e-12);
            assert!((sparse.j - banded.j).abs() <= 1e-12 * (1.0 + banded.j.abs()));
        }
    }
}

#[test]
fn sparse_equals_banded_and_solves_the_equations_on_large_worlds() {
    // Up to 60 x 60, walls, terminals and swapped cells: against the band to 1e-12 and a
    // componentwise backward error at rounding level, with the residual taken from the
    // transition table.
    let sizes = [(25, 40), (40, 25), (33, 33), (60, 60)];
    let mut seed = 500;
    for &(rows, cols) in &sizes {
        for gamma in GAMMAS {
            seed += 1;
            let w = random_grid(rows, cols, gamma, seed);
            assert_eq!(Method::for_world(&w), Method::Sparse);
            let f = Features::new(FeatureSet::Tabular, &w);
            let theta = random_vec(f.dim(), seed, 1.0);
            let policy = Policy::new(&w, &f, &theta).unwrap();
            let sparse = evaluate(&w, &policy).unwrap();
            let banded = evaluate_with(&w, &policy, Method::Banded).unwrap();
            let tag = format!("{rows} x {cols}, gamma {gamma}, seed {seed}");
            check_close(&format!("V, {tag}"), &sparse.v, &banded.v, 1e-12);
            check_close(&format!("d, {tag}"), &sparse.d, &banded.d, 1e-12);
            let bv = backward_error(&w, &policy, &sparse.v, false);
            let bd = backward_error(&w, &policy, &sparse.d, true);
            assert!(
                bv < 1e-13 && bd < 1e-13,
                "{tag}: backward errors {bv:e}, {bd:e}"
            );
        }
    }
}

#[test]
fn the_cached_solver_repeats_itself_and_survives_clones() {
    let w = random_grid(30, 30, 0.99, 7);
    let f = Features::new(FeatureSet::Tabular, &w);
    let p1 = Policy::new(&w, &f, &random_vec(f.dim(), 1, 1.0)).unwrap();
    let p2 = Policy::new(&w, &f, &random_vec(f.dim(), 2, 2.0)).unwrap();
    let first = evaluate(&w, &p1).unwrap();
    let other = evaluate(&w, &p2).unwrap();
    assert_ne!(first, other);
    // The same policy after another one: the reused buffers leave nothing behind.
    assert_eq!(evaluate(&w, &p1).unwrap(), first);
    let clone = w.clone();
    assert_eq!(clone, w);
    assert_eq!(evaluate(&clone, &p1).unwrap(), first);
    // A fresh world (symbolic analysis built anew) gives the same bits.
    let fresh = World::new(w.spec().clone()).unwrap();
    assert_eq!(evaluate(&fresh, &p2).unwrap(), other);
    // Two threads solving on one world at once: each gets the same answer.
    let answers: Vec<Evaluation> = std::thread::scope(|sc| {
        let hs: Vec<_> = (0..2)
            .map(|_| sc.spawn(|| evaluate(&w, &p1).unwrap()))
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(answers.iter().all(|e| *e == first));
}

#[test]
fn builtin_worlds_stay_on_the_band() {
    for w in [World::classic(), World::corridor(), walled_world()] {
        assert_eq!(Method::for_world(&w), Method::Banded);
        let f = Features::new(FeatureSet::Tabular, &w);
        let policy = Policy::new(&w, &f, &random_vec(f.dim(), 3, 1.0)).unwrap();
        assert_eq!(
            evaluate(&w, &policy).unwrap(),
            evaluate_with(&w, &policy, Method::Banded).unwrap()
        );
    }
}

#[test]
fn theorem_1_by_finite_differences_on_a_30_by_30_world() {
    let w = random_grid(30, 30, 0.95, 31);
    assert_eq!(Method::for_world(&w), Method::Sparse);
    let h = 1e-5;
    // Coordinates: every component.
    let at = At::random(&w, FeatureSet::Coords, 4, 1.0);
    for i in 0..at.theta.len() {
        let (mut tp, mut tm) = (at.theta.clone(), at.theta.clone());
        tp[i] += h;
        tm[i] -= h;
        let fd = (j_of(&w, &at.features, &tp) - j_of(&w, &at.features, &tm)) / (2.0 * h);
        assert!(
            (fd - at.grad[i]).abs() < 1e-7,
            "coords component {i}: g* = {}, fd = {fd}",
            at.grad[i]
        );
    }
    // Tabular (K = 3600): directional derivatives along random directions, and the
    // components of the start cell.
    let at = At::random(&w, FeatureSet::Tabular, 5, 1.0);
    let k = at.theta.len();
    let mut dirs: Vec<Vec<f64>> = (0..6).map(|i| random_vec(k, 900 + i, 1.0)).collect();
    for a in 0..N_ACTIONS {
        let mut e = vec![0.0; k];
        e[w.start_index() * N_ACTIONS + a] = 1.0;
        dirs.push(e);
    }
    for (i, u) in dirs.iter().enumerate() {
        let shift = |sign: f64| -> Vec<f64> {
            at.theta
                .iter()
                .zip(u)
                .map(|(t, x)| t + sign * h * x)
                .collect()
        };
        let fd = (j_of(&w, &at.features, &shift(1.0)) - j_of(&w, &at.features, &shift(-1.0)))
            / (2.0 * h);
        let g = dot(&at.grad, u);
        assert!(
            (fd - g).abs() < 1e-7 * (1.0 + norm(u)),
            "direction {i}: g*.u = {g}, fd = {fd}"
        );
    }
    // And the gradient through the sparse path is the banded one's.
    let banded = evaluate_with(&w, &at.policy, Method::Banded).unwrap();
    let g_band = policy_gradient(&w, &at.features, &at.policy, &banded);
    check_close("g* sparse vs band", &at.grad, &g_band, 1e-11);
}

#[test]
fn a_policy_that_never_ends_is_refused_not_nan() {
    // gamma = 1 on an open field whose only terminal is at the bottom: "up" with logit 40
    // has probability 1.0 in floating point, so a top-row cell's diagonal is 1 - 1 = 0.
    let w = World::new(WorldSpec {
        rows: 40,
        cols: 40,
        start: Cell::new(20, 20),
        gamma: 1.0,
        step_reward: -1.0,
        terminals: vec![Terminal {
            at: Cell::new(39, 39),
            reward: 0.0,
            name: "exit".into(),
        }],
        walls: vec![],
        swapped: vec![],
    })
    .unwrap();
    let f = Features::new(FeatureSet::Aliased, &w);
    let policy = Policy::new(&w, &f, &[40.0, 0.0, 0.0, 0.0]).unwrap();
    for method in [Method::Sparse, Method::Banded] {
        assert_eq!(
            evaluate_with(&w, &policy, method),
            Err(Error::Singular),
            "{method:?}"
        );
    }
    assert!(Error::Singular
        .to_string()
        .contains("try a smaller step size"));
}

/// Factor and solve with one chosen order, V and d by cell.
fn solve_in(world: &World, policy: &Policy, ordering: Ordering) -> (Vec<f64>, Vec<f64>) {
    let n = world.n_states();
    let sym = Symbolic::with_ordering(world, ordering);
    assert_eq!(sym.ordering(), ordering);
    let mut num = Numeric::new(&sym);
    num.factor(&sym, world.gamma(), policy).unwrap();
    let mut r = vec![0.0; n];
    for &s in world.live_states() {
        for a in 0..N_ACTIONS {
            r[s] += policy.prob(s, a) * world.reward(s, a);
        }
    }
    let mut e = vec![0.0; n];
    e[world.start_index()] = 1.0;
    let (mut v, mut d) = (vec![0.0; n], vec![0.0; n]);
    num.solve(&sym, &r, &mut v);
    num.solve_transposed(&sym, &e, &mut d);
    (v, d)
}

#[test]
fn both_orders_equal_dense_elimination_on_random_worlds_and_mazes() {
    // Random walled worlds (many cycles) and perfect mazes (trees, where minimum degree is the
    // one the solver picks), each order forced, against dense partial pivoting.
    let mut worlds: Vec<World> = Vec::new();
    let mut seed = 900;
    for &(rows, cols) in &[(1, 5), (5, 1), (7, 7), (12, 9), (18, 18)] {
        for gamma in GAMMAS {
            seed += 1;
            worlds.push(random_grid(rows, cols, gamma, seed));
        }
    }
    for (k, seed) in [(5, 1), (7, 2), (10, 3)] {
        let mut spec = maze(k, seed);
        for gamma in GAMMAS {
            spec.gamma = gamma;
            worlds.push(World::new(spec.clone()).unwrap());
        }
    }
    for (i, w) in worlds.iter().enumerate() {
        let f = Features::new(FeatureSet::Tabular, w);
        let theta = random_vec(f.dim(), 40 + i as u64, 1.5);
        let policy = Policy::new(w, &f, &theta).unwrap();
        let (live, a, r, e) = dense_system(w, &policy);
        let n = live.len();
        let v = dense_solve(a.clone(), r);
        let d = dense_solve(transpose(&a, n), e);
        for ordering in [Ordering::NestedDissection, Ordering::MinimumDegree] {
            let (sv, sd) = solve_in(w, &policy, ordering);
            let tag = format!(
                "world {i} ({} x {}, gamma {}), {ordering:?}",
                w.rows(),
                w.cols(),
                w.gamma()
            );
            check_close(&format!("V, {tag}"), &on_live(w, &sv), &v, 1e-12);
            check_close(&format!("d, {tag}"), &on_live(w, &sd), &d, 1e-12);
        }
    }
}

#[test]
fn a_perfect_maze_factors_without_fill_and_an_open_field_by_dissection() {
    // A perfect maze's cells form a tree; eliminated leaf first, every column of L has one
    // entry below the diagonal (its parent), so the fronts hold at most 2 n entries of U and
    // as many of L: no fill. Nested dissection on the same maze stores several times that.
    let w = World::new(maze(25, 7)).unwrap();
    let n = w.live_states().len();
    let md = Symbolic::new(&w);
    assert_eq!(md.ordering(), Ordering::MinimumDegree);
    assert!(
        md.factor_entries() <= 4 * n,
        "{} entries for {n} cells",
        md.factor_entries()
    );
    let nd = Symbolic::with_ordering(&w, Ordering::NestedDissection);
    assert!(nd.factor_entries() > 2 * md.factor_entries());
    // An open field has about n independent cycles: dissection, without trying the other.
    let open = random_open(40, 40);
    assert_eq!(Symbolic::new(&open).ordering(), Ordering::NestedDissection);
}

/// An open `rows x cols` field, one goal in a corner.
fn random_open(rows: usize, cols: usize) -> World {
    World::new(WorldSpec {
        rows,
        cols,
        start: Cell::new(rows - 1, 0),
        gamma: 0.99,
        step_reward: 0.0,
        terminals: vec![Terminal {
            at: Cell::new(0, cols - 1),
            reward: 1.0,
            name: "goal".into(),
        }],
        walls: vec![],
        swapped: vec![],
    })
    .unwrap()
}
