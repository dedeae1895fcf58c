//! What the page draws of a step ("Show the step", the inspector, the sampled episodes): the
//! last step's vectors, their per-move reading phi(s, a) . g, the critic's components, and
//! the kept episodes, each against an independent computation.

use crate::util::*;
use pglab_core::estimators::{sample_action, MAX_KEPT_CELLS, MAX_KEPT_EPISODES};
use pglab_core::exact::critic::Basis;
use pglab_core::rng::generator;
use pglab_core::{
    Cell, Change, Critic, FeatureSet, Features, Policy, Settings, Simulation, Terminal, World,
    WorldSpec, N_ACTIONS,
};

fn sampled(episodes: usize, horizon: usize) -> Settings {
    Settings {
        critic: Critic::Sampled,
        alpha: 1.0,
        episodes,
        horizon,
        seed: 5,
        ..Settings::default()
    }
}

/// The episodes of one step by hand, from the generator of the run's seed: the cells where
/// an action was drawn, then where the episode ended, the first 32 kept, each cut to 200.
fn episodes_by_hand(
    world: &World,
    features: &Features,
    theta: &[f64],
    s: &Settings,
) -> Vec<Vec<u32>> {
    let policy = Policy::new(world, features, theta).unwrap();
    let mut rng = generator(s.seed);
    let mut out = Vec::new();
    for _ in 0..s.episodes {
        let mut cells = Vec::new();
        let mut cell = world.start_index();
        for _ in 0..s.horizon {
            cells.push(cell as u32);
            cell = world.next(cell, sample_action(&policy.row(cell), &mut rng));
            if !world.is_live(cell) {
                break;
            }
        }
        cells.push(cell as u32);
        cells.truncate(MAX_KEPT_CELLS);
        out.push(cells);
    }
    out.truncate(MAX_KEPT_EPISODES);
    out
}

#[test]
fn the_kept_episodes_are_the_ones_the_generator_drew_and_change_nothing() {
    let world = World::classic();
    let s = sampled(40, 1000);
    let mut sim = Simulation::new(world.clone(), FeatureSet::Tabular, s).unwrap();
    assert!(sim.last_step().is_none(), "no step yet");
    let mut twin = sim.clone();
    let report = sim.step().unwrap();
    let last = sim.last_step().unwrap();
    let kept: Vec<Vec<u32>> = last.episodes.iter().map(<[u32]>::to_vec).collect();
    let features = Features::new(FeatureSet::Tabular, &world);
    assert_eq!(
        kept,
        episodes_by_hand(&world, &features, &vec![0.0; 100], &s)
    );
    assert_eq!(kept.len(), MAX_KEPT_EPISODES, "40 episodes, 32 kept");
    for e in &kept {
        assert_eq!(e[0] as usize, world.start_index());
        assert!(
            !world.is_live(*e.last().unwrap() as usize),
            "each ends in a terminal"
        );
    }
    // The vectors are the report's, and a second run steps to the same bits.
    assert_eq!(last.grad, report.grad.as_slice());
    assert_eq!(last.estimate, report.estimate.as_slice());
    twin.step().unwrap();
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(twin.theta()), bits(sim.theta()));
    sim.reset();
    assert!(sim.last_step().is_none(), "a reset forgets the step");
}

#[test]
fn long_episodes_are_cut_to_the_first_cells() {
    // A 20 x 20 field with the only exit in the far corner: a uniform walk from the start
    // takes thousands of moves, so every episode meets the cut at H = 500.
    let world = World::new(WorldSpec {
        rows: 20,
        cols: 20,
        start: Cell::new(19, 0),
        gamma: 0.99,
        step_reward: 0.0,
        terminals: vec![Terminal {
            at: Cell::new(0, 19),
            reward: 1.0,
            name: "exit".into(),
        }],
        walls: vec![],
        swapped: vec![],
    })
    .unwrap();
    let s = sampled(3, 500);
    let mut sim = Simulation::new(world.clone(), FeatureSet::RowCol, s).unwrap();
    sim.step().unwrap();
    let kept: Vec<Vec<u32>> = sim
        .last_step()
        .unwrap()
        .episodes
        .iter()
        .map(<[u32]>::to_vec)
        .collect();
    let features = Features::new(FeatureSet::RowCol, &world);
    let theta = vec![0.0; features.dim()];
    assert_eq!(kept, episodes_by_hand(&world, &features, &theta, &s));
    assert!(
        kept.iter().all(|e| e.len() == MAX_KEPT_CELLS),
        "{:?}",
        kept.iter().map(Vec::len).collect::<Vec<_>>()
    );
}

#[test]
fn exact_estimators_keep_no_episodes() {
    let mut sim = Simulation::from_preset("incompatible-critic", None).unwrap();
    let report = sim.step().unwrap();
    let last = sim.last_step().unwrap();
    assert!(last.episodes.is_empty());
    assert_eq!(last.record.critic, Critic::Incompatible);
    assert_eq!(last.estimate, report.estimate.as_slice());
    assert_ne!(
        last.estimate, last.grad,
        "the incompatible critic is biased"
    );
}

#[test]
fn the_logit_change_is_phi_dot_g_and_for_the_table_d_pi_a() {
    let world = walled_world();
    let (rows, cols) = (world.rows(), world.cols());
    // rowcol: phi(s, a) has a 1 at a (rows + cols) + row and one at a (rows + cols) + rows + col.
    let rc = Features::new(FeatureSet::RowCol, &world);
    let g = random_vec(rc.dim(), 3, 1.0);
    let got = rc.logit_change(&g);
    for s in 0..world.n_states() {
        for a in 0..N_ACTIONS {
            let (r, c) = (s / cols, s % cols);
            let base = a * (rows + cols);
            let want = if world.is_live(s) {
                g[base + r] + g[base + rows + c]
            } else {
                0.0
            };
            assert_eq!(got[s * N_ACTIONS + a], want, "cell {s} move {a}");
        }
    }
    // coords: the change of theta . phi(s, a) from theta to theta + g (it is linear).
    let at = At::random(&world, FeatureSet::Coords, 9, 0.5);
    let g = random_vec(at.features.dim(), 4, 1.0);
    let moved: Vec<f64> = at.theta.iter().zip(&g).map(|(t, x)| t + x).collect();
    let got = at.features.logit_change(&g);
    for &s in world.live_states() {
        for a in 0..N_ACTIONS {
            let diff = at.features.dot(&moved, s, a) - at.features.dot(&at.theta, s, a);
            assert!((got[s * N_ACTIONS + a] - diff).abs() < 1e-12);
        }
    }
    // The table: g itself, and for g* the per-pair term of Theorem 1, d(s) pi(a|s) A(s, a).
    let at = At::random(&world, FeatureSet::Tabular, 2, 1.0);
    let got = at.features.logit_change(&at.grad);
    for &s in world.live_states() {
        for a in 0..N_ACTIONS {
            let k = s * N_ACTIONS + a;
            assert_eq!(got[k], at.grad[k]);
            let term = at.eval.d[s] * at.policy.prob(s, a) * at.eval.adv[k];
            assert!((got[k] - term).abs() < 1e-12, "{} vs {term}", got[k]);
        }
    }
}

#[test]
fn the_critic_components_say_which_moves_share_a_feature() {
    let world = World::classic();
    let s = world.start_index();
    let mut sim = Simulation::from_preset("incompatible-critic", None).unwrap();
    let axes = sim.critic_basis().unwrap();
    assert!(matches!(axes, Basis::Axes));
    let moves: Vec<Vec<usize>> = (0..N_ACTIONS)
        .map(|a| axes.components(&world, s, a))
        .collect();
    assert_eq!(
        moves,
        [vec![2 * s], vec![2 * s + 1], vec![2 * s], vec![2 * s + 1]],
        "up = down, right = left"
    );
    sim.set(Change::Critic(Critic::Compatible)).unwrap();
    let score = sim.critic_basis().unwrap();
    let moves: Vec<Vec<usize>> = (0..N_ACTIONS)
        .map(|a| score.components(&world, s, a))
        .collect();
    assert_eq!(
        moves,
        [
            vec![4 * s],
            vec![4 * s + 1],
            vec![4 * s + 2],
            vec![4 * s + 3]
        ]
    );
    let goal = world.index(Cell::new(0, 4)).unwrap();
    assert!(
        score.components(&world, goal, 0).is_empty(),
        "a terminal has no moves"
    );
    sim.set(Change::Critic(Critic::True)).unwrap();
    assert!(sim.critic_basis().is_none());
}
