//! Value-based learners: their TD updates against a hand computation, and on the aliased
//! corridor their epsilon-greedy policies against the stochastic optimum the gradient finds.

use crate::util::{dense_solve, random_vec};
use pglab_core::estimators::learners::{epsilon_greedy, learn_episode, Learner, LearnerOptions};
use pglab_core::estimators::sample_action;
use pglab_core::rng::generator;
use pglab_core::{
    evaluate, Cell, FeatureSet, Features, Simulation, Terminal, World, WorldSpec, N_ACTIONS,
};

/// A 1 x 3 strip: start, an open cell, the goal (+1), a step reward of -0.1, gamma 0.8.
fn strip() -> World {
    World::new(WorldSpec {
        rows: 1,
        cols: 3,
        start: Cell::new(0, 0),
        gamma: 0.8,
        step_reward: -0.1,
        terminals: vec![Terminal {
            at: Cell::new(0, 2),
            reward: 1.0,
            name: "goal".into(),
        }],
        walls: vec![],
        swapped: vec![],
    })
    .unwrap()
}

#[test]
fn td_updates_match_a_hand_computation() {
    // epsilon = 1: every action is drawn uniformly whatever w is, so the test can replay the
    // draws from a copy of the generator and apply each update by hand, table entry by entry.
    let world = strip();
    let features = Features::new(FeatureSet::Tabular, &world);
    for learner in [Learner::Sarsa, Learner::QLearning] {
        for horizon in [1, 2, 3] {
            let w0 = random_vec(features.dim(), 17, 0.5);
            let opts = LearnerOptions {
                alpha: 0.3,
                epsilon: 1.0,
                horizon,
            };
            let mut w = w0.clone();
            let mut rng = generator(23);
            let taken = learn_episode(learner, &world, &features, &mut w, opts, &mut rng).unwrap();

            let mut hand = w0;
            let mut rng = generator(23);
            let uniform = [0.25; N_ACTIONS];
            let q = |w: &[f64], s: usize, a: usize| w[s * N_ACTIONS + a];
            let mut s = world.start_index();
            let mut a = sample_action(&uniform, &mut rng);
            let mut steps = 0;
            for _ in 0..horizon {
                steps += 1;
                let r = world.reward(s, a);
                let next = world.next(s, a);
                let live = world.is_live(next);
                let a2 = live.then(|| sample_action(&uniform, &mut rng));
                let target = match (learner, a2) {
                    (_, None) => r,
                    (Learner::Sarsa, Some(b)) => r + 0.8 * q(&hand, next, b),
                    (Learner::QLearning, Some(_)) => {
                        let best = (0..N_ACTIONS)
                            .map(|b| q(&hand, next, b))
                            .fold(f64::MIN, f64::max);
                        r + 0.8 * best
                    }
                };
                let old = q(&hand, s, a);
                hand[s * N_ACTIONS + a] = old + 0.3 * (target - old);
                match a2 {
                    Some(b) => (s, a) = (next, b),
                    None => break,
                }
            }
            assert_eq!(taken, steps, "{} H = {horizon}", learner.name());
            for (x, y) in w.iter().zip(&hand) {
                assert!(
                    (x - y).abs() < 1e-12,
                    "{} H = {horizon}: {x} vs {y}",
                    learner.name()
                );
            }
        }
    }
}

/// J of a corridor policy moving right with p_r, left with p_l and into a wall (staying)
/// otherwise, from the three Bellman equations (start, swapped, last cell); gamma 1, -1 a
/// step.
fn corridor_return(p_r: f64, p_l: f64) -> f64 {
    let stay = 1.0 - p_r - p_l;
    // V0 = -1 + p_r V1 + (p_l + stay) V0
    // V1 = -1 + p_r V0 + p_l V2 + stay V1  (the swapped cell: right goes left, left right)
    // V2 = -1 + p_l V1 + stay V2           (right reaches the goal)
    let a = vec![
        p_r,
        -p_r,
        0.0,
        -p_r,
        1.0 - stay,
        -p_l,
        0.0,
        -p_l,
        1.0 - stay,
    ];
    dense_solve(a, vec![-1.0; 3])[0]
}

#[test]
fn on_the_aliased_corridor_epsilon_greedy_learners_stay_below_the_stochastic_optimum() {
    let world = World::corridor();
    let features = Features::new(FeatureSet::Aliased, &world);
    let epsilon = 0.1;
    // The class optimum: right with p* = 2 - sqrt 2, left otherwise.
    let p = 2.0 - 2f64.sqrt();
    let j_star = corridor_return(p, 1.0 - p);
    // The best epsilon-greedy policy of the aliased class: the greedy set G is any nonempty
    // subset of the four moves (ties share 1 - epsilon), each move gets epsilon / 4 more.
    let mut best_greedy = f64::NEG_INFINITY;
    for mask in 1u32..16 {
        let g = mask.count_ones() as f64;
        let share = |a: u32| {
            epsilon / 4.0
                + if mask & (1 << a) != 0 {
                    (1.0 - epsilon) / g
                } else {
                    0.0
                }
        };
        // Actions: up 0, right 1, down 2, left 3 (up and down hit the corridor's walls).
        let j = corridor_return(share(1), share(3));
        if j.is_finite() {
            best_greedy = best_greedy.max(j);
        }
    }
    let margin = j_star - best_greedy;
    // Only an exact tie of right and left comes near: -12.63 against -11.66.
    assert!(
        margin > 0.5,
        "J* {j_star}, best epsilon-greedy {best_greedy}"
    );
    for learner in [Learner::Sarsa, Learner::QLearning] {
        let mut best_final = f64::NEG_INFINITY;
        for seed in 0..20 {
            let mut w = vec![0.0; features.dim()];
            let mut rng = generator(seed);
            let opts = LearnerOptions {
                alpha: 0.05,
                epsilon,
                horizon: 1000,
            };
            for _ in 0..300 {
                learn_episode(learner, &world, &features, &mut w, opts, &mut rng).unwrap();
            }
            let policy = epsilon_greedy(&world, &features, &w, epsilon);
            let j = evaluate(&world, &policy).unwrap().j;
            best_final = best_final.max(j);
        }
        assert!(
            best_final <= j_star - margin + 1e-9,
            "{}: best final J {best_final}, J* {j_star}, margin {margin}",
            learner.name()
        );
    }
    // The policy gradient over the same features gets there.
    let mut sim = Simulation::from_preset("stochastic-optimum", None).unwrap();
    sim.run(2000).unwrap();
    assert!(
        (sim.ret() - j_star).abs() < 0.05,
        "gradient J {} vs {j_star}",
        sim.ret()
    );
}

#[test]
fn learner_runs_replay_bit_for_bit_from_their_seed() {
    let world = World::classic();
    let features = Features::new(FeatureSet::RowCol, &world);
    let run = |seed| {
        let mut w = vec![0.0; features.dim()];
        let mut rng = generator(seed);
        let opts = LearnerOptions {
            alpha: 0.1,
            epsilon: 0.2,
            horizon: 200,
        };
        for _ in 0..50 {
            learn_episode(
                Learner::QLearning,
                &world,
                &features,
                &mut w,
                opts,
                &mut rng,
            )
            .unwrap();
        }
        w.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(run(4), run(4));
    assert_ne!(run(4), run(5), "the seed matters");
}

/// A learner run through [`Simulation`] (the page's and the link's path) against the plain
/// loop of TD episodes and exact solves, with an epsilon change and a switch to the gradient
/// mid-run: the same bits, and after the switch theta is read as the softmax's logits.
#[test]
fn a_learner_in_the_simulation_is_the_plain_loop_of_td_episodes() {
    use pglab_core::settings::{Change, Settings};
    use pglab_core::{policy_gradient, Critic, Policy};
    let world = World::corridor();
    let set = FeatureSet::Aliased;
    let features = Features::new(set, &world);
    for (critic, learner) in [
        (Critic::Sarsa, Learner::Sarsa),
        (Critic::QLearning, Learner::QLearning),
    ] {
        let settings = Settings {
            critic,
            alpha: 0.1,
            epsilon: 0.2,
            horizon: 500,
            seed: 9,
            ..Settings::default()
        };
        let mut sim = Simulation::new(World::corridor(), set, settings).unwrap();
        let mut w = vec![0.0; features.dim()];
        let mut rng = generator(9);
        let mut epsilon = 0.2;
        for k in 0..60 {
            if k == 30 {
                sim.set(Change::Epsilon(0.05)).unwrap();
                epsilon = 0.05;
            }
            let policy = epsilon_greedy(&world, &features, &w, epsilon);
            let j = evaluate(&world, &policy).unwrap().j;
            let report = sim.step().unwrap();
            assert_eq!(
                report.record.ret.to_bits(),
                j.to_bits(),
                "{} step {k}",
                learner.name()
            );
            assert_eq!(report.record.alignment, None);
            let opts = LearnerOptions {
                alpha: 0.1,
                epsilon,
                horizon: 500,
            };
            learn_episode(learner, &world, &features, &mut w, opts, &mut rng).unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(sim.theta()), bits(&w), "{} step {k}", learner.name());
        }
        // The switch: the same theta, now the softmax's logits, with its exact gradient.
        sim.set(Change::Critic(Critic::True)).unwrap();
        let policy = Policy::new(&world, &features, &w).unwrap();
        let eval = evaluate(&world, &policy).unwrap();
        assert_eq!(sim.policy().probs(), policy.probs());
        assert_eq!(
            sim.gradient(),
            policy_gradient(&world, &features, &policy, &eval).as_slice()
        );
        assert!(sim.gradient().iter().any(|&g| g != 0.0));
    }
}
