//! Shared helpers: an independent, iterative evaluation and small vector tools.

use pglab_core::rng::normal_theta;
use pglab_core::{evaluate, Evaluation, Policy, World, N_ACTIONS};

/// theta ~ N(0, scale^2) for the classic world.
pub fn random_theta(world: &World, seed: u64, scale: f64) -> Vec<f64> {
    normal_theta(world.n_states() * N_ACTIONS, seed)
        .into_iter()
        .map(|x| x * scale)
        .collect()
}

/// Policy and exact evaluation at theta.
pub fn solve(world: &World, theta: &[f64]) -> (Policy, Evaluation) {
    let policy = Policy::from_theta(world, theta).unwrap();
    let eval = evaluate(world, &policy).unwrap();
    (policy, eval)
}

/// J(theta) by the exact solve.
pub fn j_of(world: &World, theta: &[f64]) -> f64 {
    solve(world, theta).1.j
}

/// V and d by fixed-point iteration (no linear solve): V <- r_pi + gamma P V and
/// d <- e_start + gamma P^T d, until the sweep changes by < 1e-14.
pub fn iterative(world: &World, policy: &Policy) -> (Vec<f64>, Vec<f64>) {
    let n = world.n_states();
    let g = world.gamma();
    let mut v = vec![0.0; n];
    let mut d = vec![0.0; n];
    for _ in 0..20_000 {
        let mut nv = vec![0.0; n];
        let mut nd = vec![0.0; n];
        nd[world.start_index()] = 1.0;
        for s in (0..n).filter(|&s| world.is_live(s)) {
            for a in 0..N_ACTIONS {
                let p = policy.prob(s, a);
                let t = world.next(s, a);
                nv[s] += p * (world.reward(s, a) + g * v[t]);
                if world.is_live(t) {
                    nd[t] += g * p * d[s];
                }
            }
        }
        let delta = nv
            .iter()
            .zip(&v)
            .chain(nd.iter().zip(&d))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        v = nv;
        d = nd;
        if delta < 1e-14 {
            break;
        }
    }
    (v, d)
}

pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
