//! The class best (the curve's second reference line) against independent computations: the
//! corridor's closed form against a brute-force scan of the exact solve, the tabular class
//! against value iteration by a second method (ascent), the ascent's end point re-solved and
//! compared with random policies, and the epsilon-greedy bests against enumerations.

use crate::util::{iterative, j_of, norm, random_vec, walled_world};
use pglab_core::estimators::learners::epsilon_greedy_row;
use pglab_core::instruments::class_best::{
    class_best, corridor_best, corridor_return, epsilon_soft_moves, gibbs_ascent, needs_ascent,
    AscentOptions, Found, PolicyClass,
};
use pglab_core::{
    evaluate, optimal_return, policy_gradient, Critic, FeatureSet, Features, Policy, World,
    WorldSpec, N_ACTIONS,
};

fn opts() -> AscentOptions {
    AscentOptions::default()
}

/// J of the aliased policy (up, right, down, left) = (u, p (1 - u - d), d, (1 - p)(1 - u - d))
/// on the corridor, by the exact solve of the lab (theta = log pi).
fn corridor_j(p: f64, stay: f64) -> f64 {
    let world = World::corridor();
    let f = Features::new(FeatureSet::Aliased, &world);
    let m = 1.0 - stay;
    let theta = [
        (stay / 2.0).ln(),
        (p * m).ln(),
        (stay / 2.0).ln(),
        ((1.0 - p) * m).ln(),
    ];
    j_of(&world, &f, &theta)
}

#[test]
fn corridor_closed_form_is_the_brute_force_maximum() {
    // The closed form J(p) against the exact solve at a few shares.
    for p in [0.2, 0.5, 0.586, 0.9] {
        let exact = corridor_j(p, 1e-300);
        assert!(
            (corridor_return(p) - exact).abs() < 1e-9 * exact.abs(),
            "p = {p}: {} vs {exact}",
            corridor_return(p)
        );
    }
    // A scan of p in steps of 1e-4 by the exact solve (no formula), refined by golden
    // section: its maximum is the closed form, at 2 - sqrt 2.
    let (mut best_p, mut best_j) = (0.0, f64::NEG_INFINITY);
    for i in 1..10_000 {
        let p = i as f64 * 1e-4;
        let j = corridor_j(p, 1e-12);
        if j > best_j {
            (best_p, best_j) = (p, j);
        }
    }
    let (mut lo, mut hi) = (best_p - 1e-4, best_p + 1e-4);
    let r = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..60 {
        let (a, b) = (hi - r * (hi - lo), lo + r * (hi - lo));
        if corridor_j(a, 1e-12) > corridor_j(b, 1e-12) {
            hi = b;
        } else {
            lo = a;
        }
    }
    let p = (lo + hi) / 2.0;
    assert!((p - (2.0 - 2f64.sqrt())).abs() < 1e-6, "argmax {p}");
    let scanned = corridor_j(p, 1e-12);
    assert!(
        (scanned - corridor_best()).abs() < 1e-8,
        "{scanned} vs {}",
        corridor_best()
    );
    assert!((corridor_best() - -11.657).abs() < 1e-3);
    // Staying put only lengthens the walk: any share of up and down is worse.
    assert!(corridor_j(p, 0.05) < scanned);
    // And the class best of the corridor preset is this closed form, with no ascent.
    let world = World::corridor();
    let class = PolicyClass::of_run(Critic::True, FeatureSet::Aliased, 0.1);
    assert!(!needs_ascent(&world, class));
    let best = class_best(&world, class, opts()).unwrap();
    assert_eq!(best.found, Found::CorridorClosedForm);
    assert_eq!(best.value, corridor_best());
    assert!(!best.reaches_optimal);
    assert_eq!(best.optimal, -3.0);
}

#[test]
fn ascent_finds_the_corridor_closed_form() {
    // The general method, never told the closed form, lands on it.
    let world = World::corridor();
    let best = gibbs_ascent(&world, FeatureSet::Aliased, opts()).unwrap();
    assert!(
        (best.value - corridor_best()).abs() < 1e-7,
        "{} vs {}",
        best.value,
        corridor_best()
    );
    let Found::Ascent {
        grad_norm,
        converged,
        ..
    } = best.found
    else {
        panic!("{:?}", best.found)
    };
    assert!(converged && grad_norm < 1e-8);
    // Its end point moves right 2 - sqrt 2 of the time it moves.
    let f = Features::new(FeatureSet::Aliased, &world);
    let theta = best.argmax.unwrap();
    let pi = Policy::new(&world, &f, &theta).unwrap().row(0);
    let share = pi[1] / (pi[1] + pi[3]);
    assert!((share - (2.0 - 2f64.sqrt())).abs() < 1e-4, "{share}");
}

#[test]
fn tabular_class_is_j_star_and_ascent_reaches_it() {
    for world in [World::classic(), walled_world(), World::corridor()] {
        let star = optimal_return(&world);
        let best = class_best(&world, PolicyClass::Gibbs(FeatureSet::Tabular), opts()).unwrap();
        assert_eq!(best.found, Found::Optimal);
        assert!(best.reaches_optimal);
        // J* by value iteration against J* by a second method: the ascent over a table.
        let climbed = gibbs_ascent(&world, FeatureSet::Tabular, opts()).unwrap();
        assert!(
            (climbed.value - star).abs() < 1e-6 * star.abs().max(1.0),
            "{} vs {star}",
            climbed.value
        );
        assert!(climbed.reaches_optimal);
        assert!((best.value - star).abs() == 0.0);
    }
}

/// The ascent's end point, solved again from its theta: J is the value, |g*| < 1e-8, and no
/// random policy of the class beats it.
fn check_ascent(world: &World, set: FeatureSet) -> f64 {
    let best = class_best(world, PolicyClass::Gibbs(set), opts()).unwrap();
    let Found::Ascent { converged, .. } = best.found else {
        panic!("{set:?}: {:?}", best.found)
    };
    assert!(converged, "{set:?}: {}", best.method());
    let f = Features::new(set, world);
    let theta = best.argmax.clone().unwrap();
    let policy = Policy::new(world, &f, &theta).unwrap();
    // An independent evaluation (fixed-point iteration, no linear solve).
    let (v, d) = iterative(world, &policy);
    assert!((v[world.start_index()] - best.value).abs() < 1e-9);
    let eval = evaluate(world, &policy).unwrap();
    let g = policy_gradient(world, &f, &policy, &eval);
    assert!(norm(&g) < 1e-8, "{set:?}: |g*| = {}", norm(&g));
    assert!(d.iter().all(|x| x.is_finite()));
    for seed in 0..40 {
        for scale in [0.5, 2.0, 6.0] {
            let theta = random_vec(f.dim(), 1000 + seed, scale);
            // With gamma = 1 a random policy may almost never end: no finite J to compare.
            let Ok(e) = evaluate(world, &Policy::new(world, &f, &theta).unwrap()) else {
                continue;
            };
            let j = e.j;
            assert!(
                j <= best.value + 1e-12,
                "{set:?} seed {seed}: {j} > {}",
                best.value
            );
        }
    }
    assert!(best.value <= best.optimal + 1e-12);
    best.value
}

#[test]
fn ascent_converges_and_beats_random_policies() {
    let classic = World::classic();
    let aliased = check_ascent(&classic, FeatureSet::Aliased);
    // One distribution for every cell is far from J*; coordinates reach it.
    assert!(aliased < 0.5 * optimal_return(&classic));
    check_ascent(&classic, FeatureSet::Coords);
    check_ascent(&walled_world(), FeatureSet::RowCol);
    check_ascent(&World::corridor(), FeatureSet::Coords);
}

#[test]
fn ascent_reports_reaching_j_star_in_its_method() {
    let best = class_best(
        &World::classic(),
        PolicyClass::Gibbs(FeatureSet::RowCol),
        opts(),
    )
    .unwrap();
    assert!(best.reaches_optimal);
    assert!(best.method().contains("reach J*"), "{}", best.method());
    let aliased = class_best(
        &World::classic(),
        PolicyClass::Gibbs(FeatureSet::Aliased),
        opts(),
    )
    .unwrap();
    assert_eq!(
        aliased.method(),
        "best for these features, by ascent from 8 starts"
    );
}

/// Every deterministic greedy map of a table, its epsilon-greedy policy solved exactly.
fn enumerate_tables(world: &World, epsilon: f64) -> f64 {
    let live = world.live_states().to_vec();
    let mut best = f64::NEG_INFINITY;
    for code in 0..N_ACTIONS.pow(live.len() as u32) {
        let mut greedy = vec![0; world.n_states()];
        let mut c = code;
        for &s in &live {
            greedy[s] = c % N_ACTIONS;
            c /= N_ACTIONS;
        }
        let policy = Policy::from_rows(world, |s| {
            let mut q = [0.0; N_ACTIONS];
            q[greedy[s]] = 1.0;
            epsilon_greedy_row(&q, epsilon)
        });
        if let Ok(e) = evaluate(world, &policy) {
            best = best.max(e.j);
        }
    }
    best
}

/// A 2 x 3 world with a trap, a swapped cell and a step cost (4 live cells: 256 tables).
fn small_world() -> World {
    let mut spec = WorldSpec::classic();
    spec.rows = 2;
    spec.cols = 3;
    spec.start = pglab_core::Cell::new(1, 0);
    spec.terminals = vec![
        pglab_core::Terminal {
            at: pglab_core::Cell::new(0, 2),
            reward: 1.0,
            name: "goal".into(),
        },
        pglab_core::Terminal {
            at: pglab_core::Cell::new(1, 2),
            reward: -1.0,
            name: "trap".into(),
        },
    ];
    spec.step_reward = -0.05;
    spec.swapped = vec![pglab_core::Cell::new(0, 1)];
    World::new(spec).unwrap()
}

#[test]
fn epsilon_soft_program_is_the_best_of_every_table() {
    for (world, eps) in [
        (World::corridor(), 0.1),
        (World::corridor(), 0.4),
        (small_world(), 0.1),
        (small_world(), 0.7),
    ] {
        let class = PolicyClass::of_run(Critic::Sarsa, FeatureSet::Tabular, eps);
        let best = class_best(&world, class, opts()).unwrap();
        assert_eq!(best.found, Found::EpsilonSoftProgram);
        let brute = enumerate_tables(&world, eps);
        assert!(
            (best.value - brute).abs() < 1e-9,
            "eps {eps}: {} vs {brute}",
            best.value
        );
        assert!(!best.reaches_optimal);
        assert_eq!(epsilon_soft_moves(&world, eps).len(), world.n_states());
    }
}

#[test]
fn aliased_learners_best_greedy_move_on_the_corridor() {
    // By hand: greedy right moves right 1 - 3 eps / 4, left eps / 4 and stays eps / 2; the
    // corridor's J is J(p) / (1 - stay) with p the right share of the moves (each stay is
    // one more step of cost 1). Greedy up or down moves half right, half left.
    let eps: f64 = 0.1;
    let right = corridor_return((1.0 - 0.75 * eps) / (1.0 - 0.5 * eps)) / (1.0 - 0.5 * eps);
    let left = corridor_return((0.25 * eps) / (1.0 - 0.5 * eps)) / (1.0 - 0.5 * eps);
    let still = corridor_return(0.5) / (0.5 * eps);
    let by_hand = right.max(left).max(still);
    let world = World::corridor();
    let class = PolicyClass::of_run(Critic::QLearning, FeatureSet::Aliased, eps);
    let best = class_best(&world, class, opts()).unwrap();
    assert_eq!(best.found, Found::GreedyMoves { moves: 4 });
    assert!(
        (best.value - by_hand).abs() < 1e-9 * by_hand.abs(),
        "{} vs {by_hand}",
        best.value
    );
    // Far below the gradient's stochastic optimum: the value-methods preset's point.
    assert!(best.value < corridor_best() - 5.0);
}

#[test]
fn shared_features_learners_are_bounded_by_the_table() {
    let world = World::classic();
    let eps = 0.1;
    let bound = class_best(
        &world,
        PolicyClass::of_run(Critic::Sarsa, FeatureSet::RowCol, eps),
        opts(),
    )
    .unwrap();
    assert_eq!(bound.found, Found::EpsilonSoftBound);
    assert!(bound.method().contains("upper bound"));
    let f = Features::new(FeatureSet::RowCol, &world);
    for seed in 0..200 {
        let w = random_vec(f.dim(), seed, 1.0);
        let policy = pglab_core::estimators::learners::epsilon_greedy(&world, &f, &w, eps);
        let j = evaluate(&world, &policy).unwrap().j;
        assert!(
            j <= bound.value + 1e-12,
            "seed {seed}: {j} > {}",
            bound.value
        );
    }
}

#[test]
fn classes_of_runs() {
    assert_eq!(
        PolicyClass::of_run(Critic::SampledCompatible, FeatureSet::Coords, 0.3),
        PolicyClass::Gibbs(FeatureSet::Coords)
    );
    assert_eq!(
        PolicyClass::of_run(Critic::Sarsa, FeatureSet::Coords, 0.3),
        PolicyClass::EpsilonGreedy {
            features: FeatureSet::Coords,
            epsilon: 0.3
        }
    );
    let bad = PolicyClass::EpsilonGreedy {
        features: FeatureSet::Tabular,
        epsilon: 1.5,
    };
    assert!(class_best(&World::classic(), bad, opts()).is_err());
}
