//! A step taken in slices (`Simulation::step_partial`): bit-identical to whole steps and to an
//! independent REINFORCE loop written here, however it is sliced; an edit, a cancel or a
//! refusal mid-step leaves the run exactly as if the step had never begun.

use crate::util::*;
use pglab_core::estimators::sample_action;
use pglab_core::rng::{generator, Generator};
use pglab_core::simulation::Progress;
use pglab_core::{
    evaluate, Change, Critic, Edit, FeatureSet, Features, Policy, Recipe, Settings, Simulation,
    World,
};

fn settings(episodes: usize, horizon: usize, baseline: bool) -> Settings {
    Settings {
        critic: Critic::Sampled,
        alpha: 2.0,
        episodes,
        horizon,
        baseline,
        seed: 11,
        ..Settings::default()
    }
}

/// One sampled step by hand: K episodes from the start cut at H, each walked backwards,
/// g_hat = (1/K) sum_ep sum_t gamma^t (G_t - b(s_t)) psi(s_t, a_t), then
/// theta + alpha g_hat. The primitives are the core's (an action draw, the score); the loop,
/// the discounting and the step are this test's.
fn reference_step(
    world: &World,
    features: &Features,
    theta: &[f64],
    s: &Settings,
    k: u64,
    rng: &mut Generator,
) -> Vec<f64> {
    let policy = Policy::new(world, features, theta).unwrap();
    let v = evaluate(world, &policy).unwrap().v;
    let gamma = world.gamma();
    let mut g = vec![0.0; features.dim()];
    for _ in 0..s.episodes {
        let mut path = Vec::new(); // (state, action, reward, gamma^t)
        let (mut cell, mut discount) = (world.start_index(), 1.0);
        for _ in 0..s.horizon {
            let a = sample_action(&policy.row(cell), rng);
            path.push((cell, a, world.reward(cell, a), discount));
            discount *= gamma;
            cell = world.next(cell, a);
            if !world.is_live(cell) {
                break;
            }
        }
        let mut ret = 0.0;
        for &(cell, a, r, discount) in path.iter().rev() {
            ret = r + gamma * ret;
            let b = if s.baseline { v[cell] } else { 0.0 };
            features.add_score(&mut g, &policy.row(cell), cell, a, discount * (ret - b));
        }
    }
    let inv_k = 1.0 / s.episodes as f64;
    let alpha = s.step_size(k);
    theta
        .iter()
        .zip(&g)
        .map(|(t, x)| t + alpha * (x * inv_k))
        .collect()
}

/// Take one step in slices of `slice` transitions; returns how many slices said Working.
fn sliced_step(sim: &mut Simulation, slice: u64) -> usize {
    let mut working = 0;
    let mut last = 0;
    loop {
        match sim.step_partial(slice).unwrap() {
            Progress::Working { episodes, of, .. } => {
                assert!(episodes > last && episodes < of, "{episodes} of {of}");
                assert_eq!(sim.pending_step(), Some((episodes, of)));
                last = episodes;
                working += 1;
            }
            Progress::Done { .. } => return working,
        }
    }
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn slices_of_any_size_give_the_theta_of_whole_steps_and_of_a_loop_by_hand() {
    let world = walled_world();
    for (s, features) in [
        (settings(60, 200, true), FeatureSet::Tabular),
        (settings(25, 40, false), FeatureSet::RowCol),
    ] {
        // The reference: the hand-written loop, one generator carried across the steps.
        let f = Features::new(features, &world);
        let mut rng = generator(s.seed);
        let mut theta = vec![0.0; f.dim()];
        for k in 0..4 {
            theta = reference_step(&world, &f, &theta, &s, k, &mut rng);
        }
        let mut whole = Simulation::new(world.clone(), features, s).unwrap();
        whole.run(4).unwrap();
        assert_eq!(bits(whole.theta()), bits(&theta), "{features:?}: step()");
        for slice in [1, 7, 100, 1000, 12_345] {
            let mut sim = Simulation::new(world.clone(), features, s).unwrap();
            let mut working = 0;
            for _ in 0..4 {
                working += sliced_step(&mut sim, slice);
            }
            // Slices of about an episode's length or less must actually split every step
            // (a step is 25 or more episodes).
            if slice <= 100 {
                assert!(working >= 4, "slices of {slice}: {working} Working");
            }
            assert_eq!(
                bits(sim.theta()),
                bits(&theta),
                "{features:?}, slices of {slice}"
            );
            assert_eq!(sim.step_count(), 4);
            assert_eq!(sim.recipe(), whole.recipe());
            assert_eq!(sim.pending_step(), None);
        }
    }
}

#[test]
fn until_it_is_done_a_partial_step_changes_nothing_the_run_shows() {
    let mut sim =
        Simulation::new(walled_world(), FeatureSet::Tabular, settings(50, 100, true)).unwrap();
    sim.run(2).unwrap();
    let before = sim.clone();
    assert!(matches!(
        sim.step_partial(10).unwrap(),
        Progress::Working { .. }
    ));
    assert_eq!(sim.theta(), before.theta());
    assert_eq!(sim.ret().to_bits(), before.ret().to_bits());
    assert_eq!(sim.step_count(), 2);
    assert_eq!(sim.events_total(), before.events_total());
    assert_eq!(sim.recipe(), before.recipe());
}

/// Every kind of edit, applied to a run with a step under way and to one without: the two
/// runs then take the same steps, bit for bit.
#[test]
fn an_edit_during_a_partial_step_discards_it() {
    type EditFn = fn(&mut Simulation);
    let edits: [(&str, EditFn); 7] = [
        ("alpha", |s| s.set(Change::Alpha(3.0)).unwrap()),
        ("baseline", |s| s.set(Change::Baseline(false)).unwrap()),
        ("the same alpha", |s| s.set(Change::Alpha(2.0)).unwrap()),
        ("episodes", |s| s.set(Change::Episodes(30)).unwrap()),
        ("reset", |s| s.reset()),
        ("new sample", |s| s.new_sample(99).unwrap()),
        ("apply", |s| {
            s.apply(Edit::Set(Change::Horizon(50))).unwrap()
        }),
    ];
    for (what, edit) in edits {
        let mut plain =
            Simulation::new(walled_world(), FeatureSet::Tabular, settings(50, 100, true)).unwrap();
        plain.run(2).unwrap();
        let mut begun = plain.clone();
        assert!(
            matches!(begun.step_partial(50).unwrap(), Progress::Working { .. }),
            "{what}"
        );
        edit(&mut plain);
        edit(&mut begun);
        assert_eq!(begun.pending_step(), None, "{what}");
        plain.run(3).unwrap();
        begun.run(3).unwrap();
        assert_eq!(bits(begun.theta()), bits(plain.theta()), "{what}");
        assert_eq!(begun.recipe(), plain.recipe(), "{what}");
        assert_eq!(begun.events_total(), plain.events_total(), "{what}");
    }
}

#[test]
fn cancel_and_replay_discard_a_step_under_way() {
    let s = settings(40, 100, true);
    let mut plain = Simulation::new(walled_world(), FeatureSet::Tabular, s).unwrap();
    plain.run(1).unwrap();
    let mut begun = plain.clone();
    assert!(matches!(
        begun.step_partial(30).unwrap(),
        Progress::Working { .. }
    ));
    assert!(begun.cancel_step());
    assert!(!begun.cancel_step(), "nothing left to cancel");
    plain.run(2).unwrap();
    begun.run(2).unwrap();
    assert_eq!(bits(begun.theta()), bits(plain.theta()));

    // A replay in chunks with a partial step begun between two chunks: the step is dropped.
    let mut recipe = Recipe::fresh(None);
    recipe.world = walled_world().spec().clone();
    recipe.start = s;
    recipe.steps = 4;
    let whole = Simulation::from_recipe(&recipe).unwrap();
    let (mut sim, mut replay) = Simulation::start_replay(&recipe).unwrap();
    assert_eq!(sim.replay(&mut replay, 2).unwrap(), 2);
    assert!(matches!(
        sim.step_partial(30).unwrap(),
        Progress::Working { .. }
    ));
    assert_eq!(sim.replay(&mut replay, 10).unwrap(), 0);
    assert_eq!(sim.pending_step(), None);
    assert_eq!(bits(sim.theta()), bits(whole.theta()));
}

#[test]
fn exact_estimators_take_the_step_in_one_call() {
    for critic in [Critic::True, Critic::Compatible, Critic::Natural] {
        let s = Settings {
            critic,
            ..settings(50, 100, true)
        };
        let mut a = Simulation::new(walled_world(), FeatureSet::RowCol, s).unwrap();
        let mut b = a.clone();
        for _ in 0..3 {
            match a.step_partial(1).unwrap() {
                Progress::Done { transitions, .. } => assert_eq!(transitions, 0),
                p => panic!("{critic:?}: {p:?}"),
            }
        }
        b.run(3).unwrap();
        assert_eq!(bits(a.theta()), bits(b.theta()), "{critic:?}");
    }
}

#[test]
fn a_refused_sliced_step_leaves_everything_as_before_it() {
    // As in the simulation tests: alpha 1000 (the largest) in the corridor drives the policy to one that never
    // finishes, and the solve refuses the step; here it is taken one episode a slice.
    let s = Settings {
        critic: Critic::Sampled,
        alpha: 1e3,
        episodes: 3,
        seed: 5,
        ..Settings::default()
    };
    let mut sim = Simulation::new(World::corridor(), FeatureSet::Aliased, s).unwrap();
    let mut refused = None;
    'steps: for _ in 0..50 {
        let before = sim.clone();
        loop {
            match sim.step_partial(1) {
                Ok(Progress::Working { .. }) => {}
                Ok(Progress::Done { .. }) => break,
                Err(e) => {
                    refused = Some((before, e));
                    break 'steps;
                }
            }
        }
    }
    let (before, e) = refused.expect("a step of alpha 1000 in the corridor is refused");
    assert!(
        matches!(
            e,
            pglab_core::Error::Singular | pglab_core::Error::NonFinite(_)
        ),
        "{e}"
    );
    assert_eq!(sim.pending_step(), None);
    assert_eq!(sim.theta(), before.theta());
    assert_eq!(sim.ret().to_bits(), before.ret().to_bits());
    assert_eq!(sim.events_total(), before.events_total());
    assert_eq!(sim.recipe(), before.recipe());
    // The generator too: with a small step, both draw the same episodes from here on.
    let (mut a, mut b) = (sim, before);
    for s in [&mut a, &mut b] {
        s.set(Change::Alpha(0.1)).unwrap();
    }
    assert_eq!(a.step().unwrap().estimate, b.step().unwrap().estimate);
}

/// A recipe on the walled world with edits at steps 2 to 5 and after the last: more episodes,
/// a reset, a new seed, an exact critic for one step and back, so slices cross every kind of
/// edit.
fn edited_recipe() -> Recipe {
    let mut recipe = Recipe::fresh(None);
    recipe.world = walled_world().spec().clone();
    recipe.start = settings(30, 120, true);
    recipe.changes = vec![
        (2, Edit::Set(Change::Episodes(45))),
        (3, Edit::Reset),
        (3, Edit::Set(Change::Seed(7))),
        (4, Edit::Set(Change::Critic(Critic::True))),
        (5, Edit::Set(Change::Critic(Critic::Sampled))),
        (5, Edit::Set(Change::Baseline(false))),
        (7, Edit::Set(Change::Alpha(1.5))),
    ];
    recipe.steps = 7;
    recipe
}

/// Replay `recipe` with `replay_partial` in slices of `slice` transitions; returns the run and
/// how many slices said Working.
fn sliced_replay(recipe: &Recipe, slice: u64) -> (Simulation, usize) {
    let (mut sim, mut replay) = Simulation::start_replay(recipe).unwrap();
    let mut working = 0;
    let mut last_clock = sim.clock();
    while let Some(progress) = sim.replay_partial(&mut replay, slice).unwrap() {
        match progress {
            Progress::Working { episodes, of, .. } => {
                assert_eq!(
                    sim.clock(),
                    last_clock,
                    "the clock moves only when a step is done"
                );
                assert_eq!(sim.pending_step(), Some((episodes, of)));
                working += 1;
            }
            Progress::Done { .. } => {
                assert_eq!(sim.clock(), last_clock + 1, "one step a call at most");
                last_clock = sim.clock();
            }
        }
    }
    assert_eq!(replay.remaining(sim.clock()), 0);
    (sim, working)
}

#[test]
fn a_replay_in_slices_equals_the_whole_step_replay_and_the_edits_applied_by_hand() {
    let recipe = edited_recipe();
    let whole = Simulation::from_recipe(&recipe).unwrap();
    // The reference by hand: each edit through its setter at its step, then a whole step.
    let mut by_hand = Simulation::new(walled_world(), FeatureSet::Tabular, recipe.start).unwrap();
    for k in 0..recipe.steps {
        for &(_, edit) in recipe.changes.iter().filter(|(at, _)| *at == k) {
            by_hand.apply(edit).unwrap();
        }
        by_hand.step().unwrap();
    }
    assert_eq!(
        bits(whole.theta()),
        bits(by_hand.theta()),
        "replay vs by hand"
    );
    for slice in [1, 50, 700, 5000, u64::MAX] {
        let (sim, working) = sliced_replay(&recipe, slice);
        assert_eq!(bits(sim.theta()), bits(whole.theta()), "slices of {slice}");
        assert_eq!(
            sim.ret().to_bits(),
            whole.ret().to_bits(),
            "slices of {slice}"
        );
        assert_eq!(sim.recipe(), whole.recipe(), "slices of {slice}");
        assert_eq!(
            sim.events_total(),
            whole.events_total(),
            "slices of {slice}"
        );
        assert_eq!(sim.step_count(), whole.step_count(), "slices of {slice}");
        assert_eq!(sim.pending_step(), None);
        // Six of the seven steps are sampled with 30 or more episodes of up to 120 moves:
        // slices of an episode or less split each of them.
        if slice <= 50 {
            assert!(working >= 6 * 10, "slices of {slice}: {working} Working");
        }
        if slice == u64::MAX {
            assert_eq!(working, 0, "an unbounded slice takes each step whole");
        }
        // The generator too: the next steps of both are the same.
        let (mut a, mut b) = (sim, whole.clone());
        a.run(2).unwrap();
        b.run(2).unwrap();
        assert_eq!(bits(a.theta()), bits(b.theta()), "slices of {slice}, after");
    }
}

#[test]
fn a_replay_in_slices_mixes_with_whole_step_chunks_and_edits_due_at_the_start() {
    // Edits at step 0 of a fresh replay are folded into its start; edits at the clock a
    // Replay is handed in at are applied by replay_partial before the step begins.
    let recipe = edited_recipe();
    let whole = Simulation::from_recipe(&recipe).unwrap();
    let (mut sim, mut replay) = Simulation::start_replay(&recipe).unwrap();
    assert_eq!(sim.replay(&mut replay, 2).unwrap(), 5);
    // At clock 2 the episodes edit is already applied; begin step 3 in slices.
    assert_eq!(sim.settings().episodes, 45);
    let mut slices = 0;
    while sim.clock() < 4 {
        sim.replay_partial(&mut replay, 40).unwrap().unwrap();
        slices += 1;
    }
    assert!(slices > 2, "{slices} slices for two steps");
    assert_eq!(sim.replay(&mut replay, 1).unwrap(), 2);
    let (mut left, mut calls) = (1, 0);
    while left > 0 {
        sim.replay_partial(&mut replay, 200).unwrap().unwrap();
        left = replay.remaining(sim.clock());
        calls += 1;
    }
    assert!(calls > 2, "{calls} calls for two steps");
    assert!(sim.replay_partial(&mut replay, 200).unwrap().is_none());
    assert_eq!(bits(sim.theta()), bits(whole.theta()));
    assert_eq!(sim.recipe(), whole.recipe());
}

#[test]
fn a_refused_step_in_a_sliced_replay_keeps_the_steps_before_it() {
    // The corridor at alpha 1000 (as above): some step of a 50-step replay is refused.
    let mut recipe = Recipe::fresh(None);
    recipe.world = World::corridor().spec().clone();
    recipe.features = FeatureSet::Aliased;
    recipe.start = Settings {
        critic: Critic::Sampled,
        alpha: 1e3,
        episodes: 3,
        seed: 5,
        ..Settings::default()
    };
    recipe.steps = 50;
    let (mut whole, mut whole_replay) = Simulation::start_replay(&recipe).unwrap();
    let whole_err = whole.replay(&mut whole_replay, u64::MAX).unwrap_err();
    let (mut sim, mut replay) = Simulation::start_replay(&recipe).unwrap();
    let err = loop {
        let before = sim.clone();
        match sim.replay_partial(&mut replay, 1) {
            Ok(Some(_)) => {}
            Ok(None) => panic!("the replay was not refused"),
            Err(e) => {
                assert_eq!(sim.theta(), before.theta());
                assert_eq!(sim.recipe(), before.recipe());
                break e;
            }
        }
    };
    assert_eq!(err.to_string(), whole_err.to_string());
    assert_eq!(sim.pending_step(), None);
    assert_eq!(sim.clock(), whole.clock(), "refused at the same step");
    assert_eq!(bits(sim.theta()), bits(whole.theta()));
}

/// Steps taken `step_within(n, budget)` at a time until `steps` are done; returns the calls
/// that ended inside a step.
fn within_steps(sim: &mut Simulation, steps: u64, n: u64, budget: u64) -> usize {
    let mut inside = 0;
    while sim.step_count() < steps {
        let before = sim.step_count();
        let w = sim.step_within(n.min(steps - before), budget).unwrap();
        assert_eq!(
            sim.step_count(),
            before + w.taken,
            "taken counts the steps done"
        );
        assert!(w.taken <= n);
        assert_eq!(
            w.pending,
            sim.pending_step(),
            "pending is the step under way"
        );
        if w.pending.is_some() {
            inside += 1;
        }
        // A call never simulates more than its budget and one episode (H = 200) past it.
        assert!(
            w.transitions <= budget.saturating_add(200),
            "{} transitions for a budget of {budget}",
            w.transitions
        );
    }
    inside
}

#[test]
fn steps_within_a_budget_are_the_whole_steps_and_stop_inside_a_dear_one() {
    let world = walled_world();
    let s = settings(60, 200, true);
    let mut whole = Simulation::new(world.clone(), FeatureSet::Tabular, s).unwrap();
    whole.run(6).unwrap();
    for (n, budget) in [
        (1, u64::MAX),
        (6, u64::MAX),
        (3, 1),
        (6, 50),
        (6, 5000),
        (4, 100_000),
    ] {
        let mut sim = Simulation::new(world.clone(), FeatureSet::Tabular, s).unwrap();
        let inside = within_steps(&mut sim, 6, n, budget);
        assert_eq!(
            bits(sim.theta()),
            bits(whole.theta()),
            "n {n}, budget {budget}"
        );
        assert_eq!(sim.recipe(), whole.recipe());
        // A budget below a step's transitions (60 episodes) must end calls inside steps.
        if budget <= 50 {
            assert!(
                inside >= 6,
                "n {n}, budget {budget}: {inside} calls ended inside a step"
            );
        }
        if budget == u64::MAX {
            assert_eq!(inside, 0);
        }
    }
    // Exact steps simulate nothing: only n bounds them.
    let mut exact =
        Simulation::new(world.clone(), FeatureSet::Tabular, Settings::default()).unwrap();
    let w = exact.step_within(5, 1).unwrap();
    assert_eq!((w.taken, w.transitions, w.pending), (5, 0, None));
}

#[test]
fn a_replay_within_budgets_equals_the_whole_step_replay() {
    let recipe = edited_recipe();
    let whole = Simulation::from_recipe(&recipe).unwrap();
    for (n, budget) in [(1, u64::MAX), (100, u64::MAX), (2, 40), (100, 300), (3, 1)] {
        let (mut sim, mut replay) = Simulation::start_replay(&recipe).unwrap();
        let mut inside = 0;
        let mut calls = 0;
        while replay.remaining(sim.clock()) > 0 {
            let before = sim.clock();
            let w = sim.replay_within(&mut replay, n, budget).unwrap();
            assert_eq!(sim.clock(), before + w.taken);
            if w.pending.is_some() {
                inside += 1;
            }
            calls += 1;
            assert!(calls < 10_000, "the replay ends");
        }
        assert_eq!(
            bits(sim.theta()),
            bits(whole.theta()),
            "n {n}, budget {budget}"
        );
        assert_eq!(sim.recipe(), whole.recipe());
        if budget <= 40 {
            assert!(inside > 0, "budget {budget}: some call ended inside a step");
        }
    }
}

#[test]
fn a_refused_step_within_a_budget_keeps_and_counts_the_steps_before_it() {
    // The corridor at alpha 1000: some step of 50 is refused (as above).
    let mut s = Settings {
        critic: Critic::Sampled,
        alpha: 1e3,
        episodes: 3,
        seed: 5,
        ..Settings::default()
    };
    s.horizon = 200;
    let mut whole = Simulation::new(World::corridor(), FeatureSet::Aliased, s).unwrap();
    let mut refused_at = None;
    for k in 0..50 {
        if whole.step().is_err() {
            refused_at = Some(k);
            break;
        }
    }
    let refused_at = refused_at.expect("a step is refused");
    let mut sim = Simulation::new(World::corridor(), FeatureSet::Aliased, s).unwrap();
    let stopped = sim.step_within(50, u64::MAX).unwrap_err();
    assert_eq!(stopped.taken, refused_at);
    assert_eq!(sim.step_count(), refused_at);
    assert_eq!(bits(sim.theta()), bits(whole.theta()));
    assert_eq!(sim.pending_step(), None);
}
