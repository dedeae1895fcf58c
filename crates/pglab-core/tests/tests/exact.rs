//! The exact solve against closed forms and an iterative second method.

use crate::util::*;
use pglab_core::{optimal_return, CellKind, FeatureSet, World};

#[test]
fn classic_reference_values() {
    let w = World::classic();
    let at = At::new(&w, FeatureSet::Tabular, vec![0.0; 100]);
    assert!(
        (at.eval.j - (-0.0511839)).abs() < 5e-8,
        "J(uniform) = {}",
        at.eval.j
    );
    let opt = optimal_return(&w);
    // The shortest path to the goal takes 8 moves: reward on the 8th, discounted by gamma^7.
    assert!((opt - 0.9f64.powi(7)).abs() < 1e-12, "J* = {opt}");
    // Every feature set gives the uniform policy at theta = 0.
    for set in FeatureSet::ALL {
        let k = pglab_core::Features::new(set, &w).dim();
        let other = At::new(&w, set, vec![0.0; k]);
        assert_eq!(other.eval.j, at.eval.j, "{}", set.name());
    }
}

#[test]
fn exact_solve_matches_iterative_evaluation() {
    for seed in 0..4 {
        for world in [World::classic(), walled_world(), World::corridor()] {
            for set in [FeatureSet::Tabular, FeatureSet::RowCol] {
                let at = At::random(&world, set, seed, 1.5);
                let (v, d) = iterative(&world, &at.policy);
                let scale = 1.0 + at.eval.v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                assert!(
                    max_abs_diff(&at.eval.v, &v) < 1e-10 * scale,
                    "V differs (seed {seed})"
                );
                assert!(
                    max_abs_diff(&at.eval.d, &d) < 1e-9 * scale,
                    "d differs (seed {seed})"
                );
            }
        }
    }
}

#[test]
fn corridor_uniform_policy_by_hand() {
    // Uniform over 4 moves; up and down stay. V0 = -1 + (1/4)V1 + (3/4)V0,
    // V1 = -1 + (1/4)V0 + (1/4)V2 + (1/2)V1 (right goes left), V2 = -1 + (1/4)V1 + (1/2)V2.
    let a = vec![0.25, -0.25, 0.0, -0.25, 0.5, -0.25, 0.0, -0.25, 0.5];
    let v = dense_solve(a, vec![-1.0; 3]);
    let at = At::new(&World::corridor(), FeatureSet::Aliased, vec![0.0; 4]);
    assert!(
        (at.eval.j - v[0]).abs() < 1e-12,
        "{} vs {}",
        at.eval.j,
        v[0]
    );
    assert!((optimal_return(&World::corridor()) + 3.0).abs() < 1e-12);
}

#[test]
fn visitation_mass_and_terminal_cells() {
    let w = walled_world();
    let at = At::random(&w, FeatureSet::Tabular, 9, 1.0);
    let total: f64 = at.eval.d.iter().sum();
    // Every episode spends at most sum_t gamma^t = 20 discounted steps in live states.
    assert!(total > 1.0 && total < 20.0, "sum d = {total}");
    assert!(at.eval.d.iter().all(|&x| x >= 0.0));
    for s in 0..w.n_states() {
        if matches!(w.kind(s), CellKind::Terminal(_) | CellKind::Wall) {
            assert_eq!((at.eval.v[s], at.eval.d[s]), (0.0, 0.0));
        }
    }
    assert!(at.eval.d[w.start_index()] >= 1.0);
    for &s in w.live_states() {
        let mean_adv: f64 = (0..4)
            .map(|a| at.policy.prob(s, a) * at.eval.adv[s * 4 + a])
            .sum();
        assert!(mean_adv.abs() < 1e-12);
    }
}

#[test]
fn walled_world_optimum_by_breadth_first_search() {
    // Moves are deterministic, so the best return is the best over terminals of the return of
    // the shortest path to it, -c (1 - gamma^L) / (1 - gamma) + gamma^(L - 1) R, or never
    // ending, -c / (1 - gamma). Path lengths by BFS, independent of value iteration.
    let w = walled_world();
    let n = w.n_states();
    let (g, c) = (w.gamma(), -w.step_reward());
    let mut dist = vec![usize::MAX; n];
    let mut queue = std::collections::VecDeque::from([w.start_index()]);
    dist[w.start_index()] = 0;
    while let Some(s) = queue.pop_front() {
        if !w.is_live(s) {
            continue;
        }
        for a in 0..4 {
            let t = w.next(s, a);
            if dist[t] == usize::MAX {
                dist[t] = dist[s] + 1;
                queue.push_back(t);
            }
        }
    }
    let mut best = -c / (1.0 - g);
    for t in w.terminals() {
        let l = dist[w.index(t.at).unwrap()] as i32;
        best = best.max(-c * (1.0 - g.powi(l)) / (1.0 - g) + g.powi(l - 1) * t.reward);
    }
    assert!(
        (optimal_return(&w) - best).abs() < 1e-10,
        "{} vs {best}",
        optimal_return(&w)
    );
}
