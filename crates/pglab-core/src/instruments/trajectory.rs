//! One episode drawn from the start under a policy: the agent's path, for the page to draw.
//!
//! s_0 is the start cell; a_t ~ pi(.|s_t) is drawn by [`sample_action`] from the project's
//! generator seeded with `seed`; s_{t+1} = next(s_t, a_t) and r_{t+1} = r(s_t, a_t). The
//! episode ends on entering a terminal cell, or is cut after H moves (the run's horizon,
//! as the sampled estimators cut theirs). Its return is G_0 = sum_t gamma^t r_{t+1}, the
//! quantity whose mean over episodes is J(theta) = V(s_0) (up to the cut's gamma^H).
//!
//! Pure and separate from a run: it takes a generator of its own, so drawing a path leaves
//! the run's episode stream, theta and history untouched. The seed of the k-th path shown
//! is [`episode_seed`] of the run's seed and k, so the same clicks draw the same paths on
//! every machine.

use serde::Serialize;

use crate::policy::sample_action;
use crate::policy::Policy;
use crate::rng::generator;
use crate::settings::MAX_SEED;
use crate::simulation::Simulation;
use crate::world::{Cell, CellKind, World};

/// How an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// It entered terminal number `i` of [`World::terminals`].
    Terminal(usize),
    /// It was cut after H moves in a live cell.
    Cut,
}

/// A sampled episode: T moves, T + 1 cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The seed its generator started from.
    pub seed: u64,
    /// H, the cut it was drawn with.
    pub horizon: usize,
    /// s_0, ..., s_T: the state indices visited, the start first (a move into a wall or an
    /// edge visits the same cell again); the last is the terminal when it reached one.
    pub states: Vec<usize>,
    /// a_0, ..., a_{T-1} (0 up, 1 right, 2 down, 3 left).
    pub actions: Vec<usize>,
    /// r_1, ..., r_T: r(s_t, a_t), a terminal's reward included.
    pub rewards: Vec<f64>,
    /// G_0 = sum_t gamma^t r_{t+1}.
    pub ret: f64,
    /// A terminal, or the cut.
    pub end: End,
}

impl Trajectory {
    /// T, the number of moves.
    pub fn moves(&self) -> usize {
        self.actions.len()
    }

    /// The path as the page and `pglab episode` write it (see [`EpisodeRecord`]).
    pub fn record<'a>(&'a self, world: &'a World) -> EpisodeRecord<'a> {
        let (end, terminal) = match self.end {
            End::Cut => ("cut", None),
            End::Terminal(i) => (
                "terminal",
                world.terminals().get(i).map(|t| TerminalReached {
                    row: t.at.row,
                    col: t.at.col,
                    reward: t.reward,
                    name: &t.name,
                }),
            ),
        };
        EpisodeRecord {
            seed: self.seed,
            horizon: self.horizon,
            moves: self.moves(),
            cells: self.states.iter().map(|&s| world.cell(s)).collect(),
            actions: &self.actions,
            rewards: &self.rewards,
            ret: self.ret,
            end,
            terminal,
        }
    }
}

/// A path as one JSON object, the same for the page and `pglab episode`. Numbers are finite
/// (a world's rewards are) and written shortest round-trip, so both read the same bits.
#[derive(Debug, Serialize)]
pub struct EpisodeRecord<'a> {
    /// The seed its generator started from.
    pub seed: u64,
    /// H, the cut.
    pub horizon: usize,
    /// T, the number of moves.
    pub moves: usize,
    /// The T + 1 cells visited, `[row, col]`, the start first.
    pub cells: Vec<Cell>,
    /// a_0, ..., a_{T-1} (0 up, 1 right, 2 down, 3 left).
    pub actions: &'a [usize],
    /// r_1, ..., r_T.
    pub rewards: &'a [f64],
    /// G_0.
    #[serde(rename = "return")]
    pub ret: f64,
    /// `"terminal"` or `"cut"`.
    pub end: &'static str,
    /// The terminal entered, or `null` for a cut path.
    pub terminal: Option<TerminalReached<'a>>,
}

/// The terminal an episode entered: `{row, col, reward, name}`.
#[derive(Debug, Serialize)]
pub struct TerminalReached<'a> {
    /// Its row.
    pub row: usize,
    /// Its column.
    pub col: usize,
    /// What entering it paid.
    pub reward: f64,
    /// Its name.
    pub name: &'a str,
}

/// The `shown`-th path shown of a run (0 first): drawn under the run's current policy from
/// the start, cut at its horizon H, seeded with [`episode_seed`] of its seed and `shown`.
pub fn shown(sim: &Simulation, shown: u64) -> Trajectory {
    let settings = sim.settings();
    sample(
        sim.world(),
        sim.policy(),
        settings.horizon,
        episode_seed(settings.seed, shown),
    )
}

/// Draw one episode from the start of `world` under `policy`, cut after `horizon` moves,
/// from a generator seeded with `seed`. A horizon of 0 gives the start alone, cut.
pub fn sample(world: &World, policy: &Policy, horizon: usize, seed: u64) -> Trajectory {
    let mut rng = generator(seed);
    let gamma = world.gamma();
    let mut s = world.start_index();
    let mut states = vec![s];
    let mut actions = Vec::new();
    let mut rewards = Vec::new();
    let mut ret = 0.0;
    let mut discount = 1.0;
    let mut end = End::Cut;
    for _ in 0..horizon {
        let a = sample_action(&policy.row(s), &mut rng);
        let r = world.reward(s, a);
        ret += discount * r;
        discount *= gamma;
        s = world.next(s, a);
        actions.push(a);
        rewards.push(r);
        states.push(s);
        if let CellKind::Terminal(i) = world.kind(s) {
            end = End::Terminal(i);
            break;
        }
    }
    Trajectory {
        seed,
        horizon,
        states,
        actions,
        rewards,
        ret,
        end,
    }
}

/// The seed of the `shown`-th episode shown (0 first) for a run seeded with `run_seed`:
/// SplitMix64's finalizer of the two, kept to 53 bits so the page's numbers hold it exactly
/// and it is a seed the Seed setting accepts. Distinct counters give well-spread seeds, and
/// none is tied to the run's own episode stream.
pub fn episode_seed(run_seed: u64, shown: u64) -> u64 {
    let mut z = run_seed ^ shown.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) & MAX_SEED
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::estimators::{Reinforce, SampleOptions, Sampler, MAX_KEPT_CELLS};
    use crate::world::N_ACTIONS;
    use crate::Simulation;

    /// A preset's run after `steps` steps (far from the uniform policy it starts with).
    fn trained(preset: &str, steps: u64) -> Simulation {
        let mut sim = Simulation::from_preset(preset, None).unwrap();
        sim.run(steps).unwrap();
        sim
    }

    #[test]
    fn every_move_is_the_worlds_own_and_the_return_sums_the_discounted_rewards() {
        for preset in ["true-gradient", "stochastic-optimum", "reinforce"] {
            let sim = trained(preset, 25);
            let (world, policy) = (sim.world(), sim.policy());
            let horizon = sim.settings().horizon;
            for k in 0..300 {
                let t = sample(world, policy, horizon, episode_seed(7, k));
                assert_eq!(t.states[0], world.start_index());
                assert_eq!(t.states.len(), t.moves() + 1);
                assert_eq!(t.rewards.len(), t.moves());
                assert!(t.moves() <= horizon);
                for i in 0..t.moves() {
                    let (s, a) = (t.states[i], t.actions[i]);
                    assert!(world.is_live(s), "{preset}: a move from a dead cell");
                    assert!(a < N_ACTIONS);
                    assert!(policy.prob(s, a) > 0.0, "an action of probability 0");
                    assert_eq!(t.states[i + 1], world.next(s, a));
                    assert_eq!(t.rewards[i].to_bits(), world.reward(s, a).to_bits());
                }
                let last = *t.states.last().unwrap();
                match t.end {
                    End::Terminal(i) => assert_eq!(world.kind(last), CellKind::Terminal(i)),
                    End::Cut => {
                        assert_eq!(t.moves(), horizon);
                        assert!(world.is_live(last));
                    }
                }
                // The return, summed the other way: G = sum_t gamma^t r_{t+1} with powi.
                let g: f64 = (0..t.moves())
                    .map(|i| world.gamma().powi(i as i32) * t.rewards[i])
                    .sum();
                assert!(
                    (g - t.ret).abs() <= 1e-12 * (1.0 + g.abs()),
                    "{g} vs {}",
                    t.ret
                );
            }
        }
    }

    #[test]
    fn first_moves_follow_pi_at_the_start_within_their_standard_errors() {
        let sim = trained("true-gradient", 40);
        let (world, policy) = (sim.world(), sim.policy());
        let pi = policy.row(world.start_index());
        assert!(
            pi.iter().any(|&p| (p - 0.25).abs() > 0.05),
            "a policy far from uniform: {pi:?}"
        );
        let n = 40_000u64;
        let mut counts = [0u64; N_ACTIONS];
        for k in 0..n {
            counts[sample(world, policy, 1, episode_seed(3, k)).actions[0]] += 1;
        }
        for a in 0..N_ACTIONS {
            let p = pi[a];
            let se = (p * (1.0 - p) / n as f64).sqrt();
            let got = counts[a] as f64 / n as f64;
            assert!(
                (got - p).abs() < 4.0 * se + 1e-12,
                "action {a}: {got} vs pi {p} (se {se})"
            );
        }
    }

    #[test]
    fn the_mean_return_is_j_within_its_standard_error() {
        // E[G_0] = V(s_0) = J(theta), solved exactly; the cut adds at most gamma^H.
        for preset in ["true-gradient", "stochastic-optimum"] {
            let sim = trained(preset, 30);
            let (world, policy) = (sim.world(), sim.policy());
            let horizon = sim.settings().horizon;
            let n = 20_000u64;
            let returns: Vec<f64> = (0..n)
                .map(|k| sample(world, policy, horizon, episode_seed(11, k)).ret)
                .collect();
            let mean = returns.iter().sum::<f64>() / n as f64;
            let var = returns.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            let se = (var / n as f64).sqrt();
            let j = sim.ret();
            assert!(
                (mean - j).abs() < 4.0 * se,
                "{preset}: mean return {mean} vs J {j} (se {se})"
            );
        }
    }

    #[test]
    fn a_path_is_the_episode_the_sampled_estimator_draws_from_the_same_seed() {
        // A second implementation of the same draw: REINFORCE's first episode, kept for the page.
        let sim = trained("reinforce", 10);
        let (world, policy) = (sim.world(), sim.policy());
        let opts = SampleOptions {
            episodes: 1,
            horizon: sim.settings().horizon,
            baseline: false,
            discount_score: true,
        };
        for seed in [0, 1, 99, MAX_SEED] {
            let sampler = Sampler {
                world,
                features: sim.features(),
                policy,
                baseline: None,
            };
            let mut r = Reinforce::new(sampler, opts);
            assert!(r.run(sampler, u64::MAX, &mut generator(seed)));
            let kept = r.take_episodes();
            let cells: Vec<u32> = kept.iter().next().unwrap().to_vec();
            let t = sample(world, policy, opts.horizon, seed);
            let ours: Vec<u32> = t.states.iter().map(|&s| s as u32).collect();
            // The estimator keeps an episode's first MAX_KEPT_CELLS cells.
            let kept_len = ours.len().min(MAX_KEPT_CELLS);
            assert_eq!(cells, ours[..kept_len], "seed {seed}");
        }
    }

    #[test]
    fn episode_seeds_are_distinct_and_in_range() {
        let mut seen = std::collections::HashSet::new();
        for run in [0, 1, 42, MAX_SEED] {
            for k in 0..1000 {
                let s = episode_seed(run, k);
                assert!(s <= MAX_SEED);
                assert!(seen.insert(s), "seed {s} twice");
            }
        }
        assert_eq!(episode_seed(5, 3), episode_seed(5, 3));
    }

    #[test]
    fn a_horizon_of_zero_is_the_start_alone() {
        let sim = trained("true-gradient", 0);
        let t = sample(sim.world(), sim.policy(), 0, 1);
        assert_eq!(t.states, vec![sim.world().start_index()]);
        assert_eq!((t.moves(), t.ret, t.end), (0, 0.0, End::Cut));
    }
}
