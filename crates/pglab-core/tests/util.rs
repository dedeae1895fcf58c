//! Shared helpers: an independent, iterative evaluation, a dense solver, test worlds and
//! small vector tools.

use pglab_core::rng::normal_theta;
use pglab_core::{
    evaluate, policy_gradient, Cell, Evaluation, FeatureSet, Features, Policy, Terminal, World,
    WorldSpec, N_ACTIONS,
};

/// Everything the exact estimators need at one theta, owned.
pub struct At {
    pub world: World,
    pub features: Features,
    pub theta: Vec<f64>,
    pub policy: Policy,
    pub eval: Evaluation,
    pub grad: Vec<f64>,
}

impl At {
    pub fn new(world: &World, set: FeatureSet, theta: Vec<f64>) -> At {
        let features = Features::new(set, world);
        let policy = Policy::new(world, &features, &theta).unwrap();
        let eval = evaluate(world, &policy).unwrap();
        let grad = policy_gradient(world, &features, &policy, &eval);
        At {
            world: world.clone(),
            features,
            theta,
            policy,
            eval,
            grad,
        }
    }

    /// theta ~ N(0, scale^2) in R^K.
    pub fn random(world: &World, set: FeatureSet, seed: u64, scale: f64) -> At {
        let k = Features::new(set, world).dim();
        At::new(world, set, random_vec(k, seed, scale))
    }

    pub fn oracle(&self) -> pglab_core::Oracle<'_> {
        pglab_core::Oracle {
            world: &self.world,
            features: &self.features,
            policy: &self.policy,
            eval: &self.eval,
            grad: &self.grad,
        }
    }
}

pub fn random_vec(len: usize, seed: u64, scale: f64) -> Vec<f64> {
    normal_theta(len, seed)
        .into_iter()
        .map(|x| x * scale)
        .collect()
}

/// J(theta) by the exact solve.
pub fn j_of(world: &World, features: &Features, theta: &[f64]) -> f64 {
    let policy = Policy::new(world, features, theta).unwrap();
    evaluate(world, &policy).unwrap().j
}

/// V and d by fixed-point iteration (no linear solve): V <- r_pi + gamma P V and
/// d <- e_start + gamma P^T d, until the sweep changes by < 1e-14.
pub fn iterative(world: &World, policy: &Policy) -> (Vec<f64>, Vec<f64>) {
    let n = world.n_states();
    let g = world.gamma();
    let mut v = vec![0.0; n];
    let mut d = vec![0.0; n];
    for _ in 0..200_000 {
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

/// Solve the dense n x n system A x = b by Gaussian elimination with partial pivoting.
pub fn dense_solve(mut a: Vec<f64>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
            .unwrap();
        for j in 0..n {
            a.swap(k * n + j, p * n + j);
        }
        b.swap(k, p);
        for i in k + 1..n {
            let l = a[i * n + k] / a[k * n + k];
            for j in k..n {
                a[i * n + j] -= l * a[k * n + j];
            }
            b[i] -= l * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i * n + j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i * n + i];
    }
    x
}

/// A 6 x 7 world with walls, three terminals, a swapped cell and a step cost.
pub fn walled_world() -> World {
    World::new(WorldSpec {
        rows: 6,
        cols: 7,
        start: Cell::new(5, 0),
        gamma: 0.95,
        step_reward: -0.02,
        terminals: vec![
            Terminal {
                at: Cell::new(0, 6),
                reward: 1.0,
                name: "goal".into(),
            },
            Terminal {
                at: Cell::new(2, 3),
                reward: -1.0,
                name: "pit".into(),
            },
            Terminal {
                at: Cell::new(5, 6),
                reward: 0.5,
                name: "exit".into(),
            },
        ],
        walls: vec![
            Cell::new(3, 1),
            Cell::new(3, 2),
            Cell::new(1, 4),
            Cell::new(4, 5),
        ],
        swapped: vec![Cell::new(4, 2)],
    })
    .unwrap()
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

/// |x - y| / |y|.
pub fn rel_diff(x: &[f64], y: &[f64]) -> f64 {
    let d: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).collect();
    norm(&d) / norm(y)
}

/// Eigenvalues and eigenvectors of a symmetric n x n matrix by cyclic Jacobi rotations
/// (independent of the core's Cholesky): `(values, vectors)` with vector i at `[i * n..]`.
pub fn jacobi_eigen(mut a: Vec<f64>, n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut v = vec![0.0; n * n];
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    for _ in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i * n + j] * a[i * n + j])
            .sum();
        if off < 1e-30 {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p * n + q];
                if apq.abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k * n + p], a[k * n + q]);
                    a[k * n + p] = c * akp - s * akq;
                    a[k * n + q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p * n + k], a[q * n + k]);
                    a[p * n + k] = c * apk - s * aqk;
                    a[q * n + k] = s * apk + c * aqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[k * n + p], v[k * n + q]);
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    let values = (0..n).map(|i| a[i * n + i]).collect();
    // Column i of v is eigenvector i; return them as rows.
    let mut vecs = vec![0.0; n * n];
    for i in 0..n {
        for k in 0..n {
            vecs[i * n + k] = v[k * n + i];
        }
    }
    (values, vecs)
}

/// A seeded random world: 4 to 7 rows and columns, a few walls, two to four terminals with
/// rewards in [-1, 1], a swapped cell, a small step cost; gamma below 1 so any layout is valid.
pub fn random_world(seed: u64) -> World {
    use pglab_core::rng::{generator, uniform01};
    let mut rng = generator(seed);
    let mut pick = |n: usize| (uniform01(&mut rng) * n as f64) as usize;
    let (rows, cols) = (4 + pick(4), 4 + pick(4));
    let mut used = std::collections::HashSet::new();
    let mut cell = |pick: &mut dyn FnMut(usize) -> usize| loop {
        let c = Cell::new(pick(rows), pick(cols));
        if used.insert(c) {
            return c;
        }
    };
    let start = cell(&mut pick);
    let terminals = (0..2 + pick(3))
        .map(|i| Terminal {
            at: cell(&mut pick),
            reward: pick(2001) as f64 / 1000.0 - 1.0,
            name: format!("t{i}"),
        })
        .collect();
    let walls = (0..pick(5)).map(|_| cell(&mut pick)).collect();
    let swapped = vec![cell(&mut pick)];
    World::new(WorldSpec {
        rows,
        cols,
        start,
        gamma: 0.85 + pick(100) as f64 / 1000.0,
        step_reward: -(pick(5) as f64) / 100.0,
        terminals,
        walls,
        swapped,
    })
    .unwrap()
}
