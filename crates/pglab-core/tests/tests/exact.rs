//! The exact solve against closed forms and an iterative second method.

use crate::util::*;
use pglab_core::{optimal_return, Cell, Policy, World, WorldSpec, N_ACTIONS};

#[test]
fn classic_reference_values() {
    let w = World::classic();
    let theta = vec![0.0; w.n_states() * N_ACTIONS];
    let j = j_of(&w, &theta);
    assert!((j - (-0.0511839)).abs() < 5e-8, "J(uniform) = {j}");
    let opt = optimal_return(&w);
    // The shortest path to the goal takes 8 moves: reward on the 8th, discounted by gamma^7.
    assert!((opt - 0.9f64.powi(7)).abs() < 1e-12, "J* = {opt}");
    assert!((opt - 0.4782969).abs() < 1e-12);
}

#[test]
fn exact_solve_matches_iterative_evaluation() {
    for seed in 0..5 {
        for world in [World::classic(), walled_world()] {
            let theta = random_theta(&world, seed, 1.5);
            let (policy, eval) = solve(&world, &theta);
            let (v, d) = iterative(&world, &policy);
            assert!(max_abs_diff(&eval.v, &v) < 1e-11, "V differs (seed {seed})");
            assert!(max_abs_diff(&eval.d, &d) < 1e-10, "d differs (seed {seed})");
        }
    }
}

#[test]
fn visitation_mass_and_terminal_cells() {
    let w = World::classic();
    let theta = random_theta(&w, 9, 1.0);
    let (_, eval) = solve(&w, &theta);
    let total: f64 = eval.d.iter().sum();
    // Every episode spends at most sum_t gamma^t = 10 discounted steps in live states.
    assert!(total > 1.0 && total < 10.0, "sum d = {total}");
    assert!(eval.d.iter().all(|&x| x >= 0.0));
    for cell in [w.goal(), w.trap()] {
        let s = w.index(cell).unwrap();
        assert_eq!(eval.v[s], 0.0);
        assert_eq!(eval.d[s], 0.0);
    }
    // d(start) >= 1: the start is visited at t = 0.
    assert!(eval.d[w.start_index()] >= 1.0);
}

#[test]
fn q_and_advantage_are_consistent() {
    let w = World::classic();
    let theta = random_theta(&w, 3, 1.0);
    let (policy, eval) = solve(&w, &theta);
    for s in (0..w.n_states()).filter(|&s| w.is_live(s)) {
        // V(s) = sum_a pi(a|s) Q(s, a), so the advantages average to zero under pi.
        let mean_adv: f64 = (0..4)
            .map(|a| policy.prob(s, a) * eval.adv[s * 4 + a])
            .sum();
        assert!(mean_adv.abs() < 1e-12);
    }
}

/// A world with walls, to exercise the general layout.
pub fn walled_world() -> World {
    let mut spec = WorldSpec::classic();
    spec.walls = vec![Cell::new(2, 1), Cell::new(2, 2), Cell::new(3, 3)];
    World::new(spec).unwrap()
}

#[test]
fn walled_world_optimum_by_breadth_first_search() {
    let w = walled_world();
    // Shortest path length by BFS, independent of value iteration.
    let n = w.n_states();
    let mut dist = vec![usize::MAX; n];
    let mut queue = std::collections::VecDeque::from([w.start_index()]);
    dist[w.start_index()] = 0;
    while let Some(s) = queue.pop_front() {
        if !w.is_live(s) {
            continue;
        }
        for a in 0..4 {
            let t = w.next(s, a);
            if dist[t] == usize::MAX && t != w.index(w.trap()).unwrap() {
                dist[t] = dist[s] + 1;
                queue.push_back(t);
            }
        }
    }
    let steps = dist[w.index(w.goal()).unwrap()];
    let expected = w.gamma().powi(steps as i32 - 1);
    assert!((optimal_return(&w) - expected).abs() < 1e-12);
    let _ = Policy::from_theta(&w, &vec![0.0; n * 4]).unwrap();
}
