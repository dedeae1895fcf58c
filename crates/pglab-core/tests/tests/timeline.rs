//! The timeline: going back to step k equals a plain loop of k steps with the same edits;
//! "Continue from here" then stepping equals a fresh run of the truncated plan; "Undo"
//! equals the run never having had the change. The expectations come from driving a fresh
//! run by hand (`step`, `set`, `reset`), never from the timeline's own replay.

use pglab_core::settings::Knob;
use pglab_core::{Change, Edit, EventKind, Simulation, CHECKPOINT_EVERY};

/// Timed edits: (clock, edit), applied when the run's clock reaches it, before the step.
type Plan = Vec<(u64, Edit)>;

/// A fresh run of `preset` driven by hand for `n` steps, applying `plan` on the way.
fn drive(preset: &str, plan: &[(u64, Edit)], n: u64) -> Simulation {
    let mut sim = Simulation::from_preset(preset, None).unwrap();
    for k in 0..=n {
        for &(at, e) in plan.iter().filter(|(at, _)| *at == k) {
            assert_eq!(at, sim.clock());
            match e {
                Edit::Set(c) => sim.set(c).unwrap(),
                Edit::Reset => sim.reset(),
            }
        }
        if k < n {
            sim.step().unwrap();
        }
    }
    sim
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Same theta, settings, counters and last step, and the next step the same, bit for bit
/// (which also checks the generator).
fn assert_same(mut a: Simulation, mut b: Simulation, what: &str) {
    assert_eq!(a.clock(), b.clock(), "{what}: clock");
    assert_eq!(a.step_count(), b.step_count(), "{what}: step");
    assert_eq!(bits(a.theta()), bits(b.theta()), "{what}: theta");
    assert_eq!(a.ret().to_bits(), b.ret().to_bits(), "{what}: return");
    assert_eq!(a.settings(), b.settings(), "{what}: settings");
    assert_eq!(a.last_record(), b.last_record(), "{what}: last record");
    assert_eq!(a.reached_optimal(), b.reached_optimal(), "{what}: reached");
    assert_eq!(
        a.history().downhill(),
        b.history().downhill(),
        "{what}: downhill"
    );
    assert_eq!(a.history().steps(), b.history().steps(), "{what}: steps");
    let (ra, rb) = (a.step().unwrap(), b.step().unwrap());
    assert_eq!(ra, rb, "{what}: the next step");
    assert_eq!(
        bits(a.theta()),
        bits(b.theta()),
        "{what}: theta after a step"
    );
}

fn set(knob: Knob, v: f64) -> Edit {
    Edit::Set(Change::new(knob, pglab_core::settings::Value::Number(v)).unwrap())
}

/// Edits of several kinds, a reset among them, for REINFORCE (the generator matters).
fn plan() -> Plan {
    vec![
        (17, set(Knob::Alpha, 3.0)),
        (40, Edit::Set(Change::Baseline(false))),
        (40, set(Knob::Episodes, 2.0)),
        (70, Edit::Reset),
        (101, Edit::Set(Change::Seed(99))),
        (130, set(Knob::Alpha, 8.0)),
    ]
}

#[test]
fn going_back_to_any_step_equals_a_plain_loop() {
    for preset in [
        "true-gradient",
        "reinforce",
        "few-features",
        "value-methods",
        "actor-critic",
    ] {
        let live = drive(preset, &[], 150);
        for k in [0, 1, 2, 31, 32, 33, 64, 65, 100, 149, 150] {
            let at = live.at(k).unwrap();
            assert_same(at, drive(preset, &[], k), &format!("{preset} at {k}"));
        }
        assert!(live.at(151).is_err(), "no step beyond the run");
    }
}

#[test]
fn going_back_replays_the_edits_timed_before_and_at_the_step() {
    let plan = plan();
    let live = drive("reinforce", &plan, 160);
    for k in [
        0, 16, 17, 18, 40, 41, 63, 64, 69, 70, 71, 96, 101, 128, 130, 159, 160,
    ] {
        let at = live.at(k).unwrap();
        assert_same(at, drive("reinforce", &plan, k), &format!("at {k}"));
    }
    // The live run is untouched.
    assert_same(live.clone(), drive("reinforce", &plan, 160), "live");
}

#[test]
fn continue_from_here_then_stepping_equals_a_fresh_run_of_the_truncated_plan() {
    let plan = plan();
    for k in [5, 40, 66, 70, 90, 101, 140] {
        let mut sim = drive("reinforce", &plan, 160);
        assert!(sim.branch(k).unwrap());
        let kept: Plan = plan.iter().copied().filter(|(at, _)| *at <= k).collect();
        let dropped = plan.len() - kept.len();
        // The recipe is the truncated one, and the log says what was dropped.
        let mut expect = drive("reinforce", &kept, k).recipe();
        assert_eq!(sim.recipe(), expect, "recipe after branching at {k}");
        let last = sim.events().last().unwrap();
        assert_eq!(
            last.kind,
            EventKind::Branched {
                at: k,
                steps: 160 - k,
                changes: dropped
            }
        );
        assert!(last.message().contains("dropped"), "{}", last.message());
        // A change after branching, then more steps: the same as the plan done fresh.
        sim.run(7).unwrap();
        sim.set(Change::Alpha(2.5)).unwrap();
        sim.run(25).unwrap();
        let mut fresh_plan = kept.clone();
        fresh_plan.push((k + 7, Edit::Set(Change::Alpha(2.5))));
        let fresh = drive("reinforce", &fresh_plan, k + 32);
        expect = fresh.recipe();
        assert_eq!(sim.recipe(), expect);
        // 192 steps at most: the curve keeps every point, so it is the fresh one exactly.
        assert_eq!(
            sim.history().points(),
            fresh.history().points(),
            "curve at {k}"
        );
        assert_eq!(
            sim.marks().collect::<Vec<_>>(),
            fresh.marks().collect::<Vec<_>>()
        );
        assert_same(sim, fresh, &format!("branched at {k}"));
    }
}

#[test]
fn continue_from_the_current_step_does_nothing() {
    let mut sim = drive("true-gradient", &[], 10);
    let events = sim.events_total();
    assert!(!sim.branch(10).unwrap());
    assert_eq!(sim.events_total(), events);
    assert!(sim.branch(11).is_err());
}

#[test]
fn undo_equals_the_run_without_its_last_change() {
    let mut plan = plan();
    let mut sim = drive("reinforce", &plan, 160);
    while let Some((at, edit)) = plan.pop() {
        assert!(sim.can_undo());
        let logged = sim.events_total();
        assert!(sim.undo().unwrap());
        // One line for the undo; the replay behind it logs nothing.
        assert_eq!(sim.events_total(), logged + 1);
        let expect = drive("reinforce", &plan, 160);
        assert_eq!(
            sim.recipe(),
            expect.recipe(),
            "after undoing {edit:?} at {at}"
        );
        assert!(matches!(
            sim.events().last().unwrap().kind,
            EventKind::Undone { at: a, .. } if a == at
        ));
        assert_same(
            sim.clone(),
            expect,
            &format!("after undoing {edit:?} at {at}"),
        );
    }
    assert!(!sim.can_undo());
    assert!(!sim.undo().unwrap());
}

#[test]
fn undo_before_the_first_step_puts_the_starting_setting_back() {
    let mut sim = Simulation::from_preset("true-gradient", None).unwrap();
    let start = *sim.settings();
    assert!(!sim.can_undo());
    sim.set(Change::Alpha(5.0)).unwrap();
    // A second change of one knob before a step is one change (a slider drag).
    sim.set(Change::Alpha(7.0)).unwrap();
    sim.set(Change::Baseline(false)).unwrap();
    sim.run(12).unwrap();
    assert!(sim.undo().unwrap());
    assert_eq!(sim.settings().baseline, start.baseline);
    assert_eq!(sim.settings().alpha, 7.0);
    let mut fresh = Simulation::from_preset("true-gradient", None).unwrap();
    fresh.set(Change::Alpha(7.0)).unwrap();
    fresh.run(12).unwrap();
    assert_same(sim.clone(), fresh, "after undoing the baseline");
    assert!(sim.undo().unwrap());
    assert_eq!(*sim.settings(), start);
    assert!(!sim.undo().unwrap());
}

#[test]
fn a_jump_replays_at_most_one_checkpoint_interval() {
    let live = drive("true-gradient", &[], 10_000);
    assert_eq!(live.checkpoint_every(), CHECKPOINT_EVERY);
    // Going back to 9,999 replays fewer than CHECKPOINT_EVERY steps: its curve counts are the
    // checkpoint's plus the replayed ones, while its points are only the replayed ones.
    let at = live.at(9_999).unwrap();
    assert!((at.history().points().len() as u64) <= CHECKPOINT_EVERY);
    assert_same(at, drive("true-gradient", &[], 9_999), "at 9,999");
}

#[test]
fn undo_in_slices_equals_undo_whole() {
    let plan = plan();
    let mut whole = drive("reinforce", &plan, 160);
    whole.undo().unwrap();
    let mut sliced = drive("reinforce", &plan, 160);
    let mut replay = sliced.undo_begin().unwrap().expect("a change to undo");
    assert!(
        sliced.clock() < 160,
        "back at a checkpoint, the rest to replay"
    );
    while sliced.replay_partial(&mut replay, 3).unwrap().is_some() {}
    assert_eq!(sliced.recipe(), whole.recipe());
    assert_eq!(sliced.events_total(), whole.events_total());
    assert_eq!(sliced.history().points(), whole.history().points());
    assert_same(sliced, whole, "undo in slices");
}

#[test]
fn continue_from_before_a_reset_restores_a_checkpoint_not_the_start() {
    // Issue 8: after a reset, "Continue from here" to a step before it replayed the whole
    // run from the start (the reset had dropped that segment's curve). The run now keeps the
    // curve a reset ends, so the branch is a checkpoint and at most CHECKPOINT_EVERY steps.
    let plan = plan();
    for k in [5, 40, 50, 66] {
        let mut sim = drive("reinforce", &plan, 160);
        let before = sim.replayed();
        assert!(sim.branch(k).unwrap());
        let replayed = sim.replayed();
        assert!(
            replayed <= CHECKPOINT_EVERY,
            "branch to {k} replayed {replayed} steps (before: {before})"
        );
        // And it is still the fresh run of the truncated plan, curve included.
        let kept: Plan = plan.iter().copied().filter(|(at, _)| *at <= k).collect();
        let fresh = drive("reinforce", &kept, k);
        assert_eq!(
            sim.history().points(),
            fresh.history().points(),
            "curve at {k}"
        );
        assert_same(sim, fresh, &format!("branched at {k}"));
    }
    // More resets than the run keeps curves of: the oldest segments are replayed from the
    // start again, and are still right.
    let resets: Plan = (1..=pglab_core::MAX_SEGMENTS as u64 + 2)
        .map(|i| (20 * i, Edit::Reset))
        .collect();
    let end = 20 * (pglab_core::MAX_SEGMENTS as u64 + 3);
    for (k, cheap) in [(18, false), (end - 30, true)] {
        let mut sim = drive("reinforce", &resets, end);
        assert!(sim.branch(k).unwrap());
        assert_eq!(
            sim.replayed() <= CHECKPOINT_EVERY,
            cheap,
            "branch to {k}: {} steps",
            sim.replayed()
        );
        let kept: Plan = resets.iter().copied().filter(|(at, _)| *at <= k).collect();
        let fresh = drive("reinforce", &kept, k);
        assert_eq!(
            sim.history().points(),
            fresh.history().points(),
            "curve at {k}"
        );
        assert_same(sim, fresh, &format!("branched at {k} among many resets"));
    }
}

#[test]
fn the_curves_before_resets_are_the_runs_without_them_and_the_marks_keep_their_clocks() {
    // Resets at 30 and 70; edits between them. Each earlier curve is what a run stopped at
    // its reset drew (driven by hand, no reset after), begun where that segment began.
    let plan: Plan = vec![
        (10, set(Knob::Alpha, 3.0)),
        (30, Edit::Reset),
        (45, Edit::Set(Change::Baseline(false))),
        (70, Edit::Reset),
    ];
    let sim = drive("reinforce", &plan, 90);
    let earlier: Vec<_> = sim.earlier_curves().collect();
    assert_eq!(earlier.len(), 2);
    for (i, &(begun, end)) in [(0u64, 30u64), (30, 70)].iter().enumerate() {
        let before: Plan = plan.iter().copied().filter(|(at, _)| *at < end).collect();
        let stopped = drive("reinforce", &before, end);
        assert_eq!(earlier[i].0, begun, "segment {i} begins at {begun}");
        assert_eq!(
            earlier[i].1.points(),
            stopped.history().points(),
            "segment {i}'s curve"
        );
    }
    assert_eq!(sim.segment_start(), 70);
    assert_eq!(
        sim.run_marks().collect::<Vec<_>>(),
        plan,
        "every edit at its clock"
    );
    // A run with more resets than it keeps curves of marks only what its curves cover.
    let many: Plan = (1..=pglab_core::MAX_SEGMENTS as u64 + 2)
        .map(|i| (10 * i, Edit::Reset))
        .collect();
    let sim = drive("reinforce", &many, 200);
    let first = sim.earlier_curves().next().unwrap().0;
    assert_eq!(sim.earlier_curves().count(), pglab_core::MAX_SEGMENTS);
    assert_eq!(
        first,
        10 * 2,
        "the oldest kept curve began at the second reset"
    );
    // Its mark is the reset that began it; the first reset's is gone with the first curve.
    let marks: Vec<u64> = sim.run_marks().map(|(at, _)| at).collect();
    assert_eq!(
        marks,
        (2..=pglab_core::MAX_SEGMENTS as u64 + 2)
            .map(|i| 10 * i)
            .collect::<Vec<_>>()
    );
}

/// The run before a Continue, its link and the next step, against `expect` (a run driven by
/// hand through the whole plan: no timeline, no replay).
fn assert_rejoined(sim: &Simulation, expect: Simulation, what: &str) {
    assert_eq!(sim.recipe(), expect.recipe(), "{what}: recipe");
    assert_eq!(
        sim.recipe().to_query(),
        expect.recipe().to_query(),
        "{what}: link"
    );
    assert_eq!(
        sim.marks().collect::<Vec<_>>(),
        expect.marks().collect::<Vec<_>>(),
        "{what}: marks"
    );
    assert_same(sim.clone(), expect, what);
}

#[test]
fn undo_after_continue_puts_back_the_dropped_steps_and_changes() {
    // Issue 22 item 7: Undo after "Continue from here" reverted the last kept change (the
    // critic switch at 60) instead, and the dropped steps and changes were lost.
    let plan: Plan = vec![
        (20, set(Knob::Alpha, 3.0)),
        (60, Edit::Set(Change::Critic(pglab_core::Critic::Sampled))),
        (90, Edit::Set(Change::Baseline(false))),
        (120, Edit::Reset),
        (140, Edit::Set(Change::Seed(5))),
    ];
    for k in [0, 5, 59, 60, 61, 100, 130, 159] {
        let mut sim = drive("true-gradient", &plan, 160);
        let before = sim.recipe().to_query();
        assert!(sim.branch(k).unwrap());
        let dropped = plan.iter().filter(|(at, _)| *at > k).count();
        let logged = sim.events_total();
        assert!(sim.can_undo());
        assert!(sim.undo().unwrap());
        // One line, with the counts of what came back.
        assert_eq!(sim.events_total(), logged + 1, "one log line at {k}");
        let last = sim.events().last().unwrap();
        assert_eq!(
            last.kind,
            EventKind::Rejoined {
                at: k,
                steps: 160 - k,
                changes: dropped
            },
            "at {k}"
        );
        assert!(
            last.message()
                .starts_with(&format!("Undo: Continue from step {k} reverted")),
            "{}",
            last.message()
        );
        assert_eq!(
            sim.recipe().to_query(),
            before,
            "the link before Continue, at {k}"
        );
        assert_rejoined(&sim, drive("true-gradient", &plan, 160), &format!("at {k}"));
        // Then the plan's own changes come off one by one, as if there never was a Continue.
        let mut rest = plan.clone();
        while let Some((at, _)) = rest.pop() {
            assert!(sim.undo().unwrap());
            assert!(matches!(
                sim.events().last().unwrap().kind,
                EventKind::Undone { at: a, .. } if a == at
            ));
        }
        assert!(!sim.undo().unwrap());
        assert_same(
            sim,
            drive("true-gradient", &[], 160),
            &format!("all undone, {k}"),
        );
    }
}

#[test]
fn undo_takes_back_what_came_after_a_continue_first_then_the_continue() {
    let plan = plan();
    let mut sim = drive("reinforce", &plan, 160);
    // Continue from 40 (dropping 70's reset and later), then steps and two changes, one
    // of them of a knob changed at 40 already (the episodes): recorded beside it.
    assert!(sim.branch(40).unwrap());
    sim.set(Change::Episodes(3)).unwrap();
    sim.run(10).unwrap();
    sim.set(Change::Alpha(4.0)).unwrap();
    sim.run(5).unwrap();
    let mut after: Plan = plan.iter().copied().filter(|(at, _)| *at <= 40).collect();
    after.push((40, set(Knob::Episodes, 3.0)));
    after.push((50, set(Knob::Alpha, 4.0)));
    assert_same(
        sim.clone(),
        drive("reinforce", &after, 55),
        "after the Continue",
    );
    // Undo the step size, then the episodes: the run is the Continue's, at clock 55.
    assert!(sim.undo().unwrap());
    assert!(sim.undo().unwrap());
    let kept: Plan = plan.iter().copied().filter(|(at, _)| *at <= 40).collect();
    assert_same(
        sim.clone(),
        drive("reinforce", &kept, 55),
        "back to the Continue's run",
    );
    // Undo the Continue: the plan's run, to 160 (the end before the Continue).
    assert!(sim.undo().unwrap());
    assert_rejoined(&sim, drive("reinforce", &plan, 160), "the Continue undone");
    // Undo the plan's last change next, as always.
    assert!(sim.undo().unwrap());
    let mut shorter = plan.clone();
    shorter.pop();
    assert_same(
        sim,
        drive("reinforce", &shorter, 160),
        "and the last change",
    );
}

#[test]
fn undo_after_continue_and_more_steps_goes_on_to_the_later_clock() {
    // Steps taken after the Continue beyond the old end: undo keeps the clock (as an undo of
    // a change does) and replays the plan's run that far.
    let plan = plan();
    let mut sim = drive("reinforce", &plan, 160);
    assert!(sim.branch(90).unwrap());
    sim.run(100).unwrap();
    assert!(sim.undo().unwrap());
    assert_rejoined(&sim, drive("reinforce", &plan, 190), "to 190");
}

#[test]
fn nested_continues_undo_in_turn() {
    let plan = plan();
    let mut sim = drive("reinforce", &plan, 160);
    assert!(sim.branch(120).unwrap());
    assert!(sim.branch(30).unwrap());
    assert!(sim.undo().unwrap());
    let to120: Plan = plan.iter().copied().filter(|(at, _)| *at <= 120).collect();
    assert_rejoined(
        &sim,
        drive("reinforce", &to120, 120),
        "the second Continue undone",
    );
    assert!(sim.undo().unwrap());
    assert_rejoined(&sim, drive("reinforce", &plan, 160), "both undone");
}

#[test]
fn continue_to_the_start_then_a_starting_setting_undoes_in_order() {
    let plan = plan();
    let mut sim = drive("reinforce", &plan, 160);
    assert!(sim.branch(0).unwrap());
    let start = *sim.settings();
    sim.set(Change::Alpha(6.5)).unwrap();
    sim.run(3).unwrap();
    assert_ne!(*sim.settings(), start);
    assert!(sim.undo().unwrap());
    assert_eq!(*sim.settings(), start, "the starting step size back");
    assert_eq!(sim.clock(), 3);
    assert!(sim.undo().unwrap());
    assert_rejoined(
        &sim,
        drive("reinforce", &plan, 160),
        "the Continue to 0 undone",
    );
}

#[test]
fn undo_after_continue_in_slices_equals_undo_whole() {
    let plan = plan();
    let mut whole = drive("reinforce", &plan, 160);
    whole.branch(33).unwrap();
    whole.undo().unwrap();
    let mut sliced = drive("reinforce", &plan, 160);
    sliced.branch(33).unwrap();
    let mut replay = sliced.undo_begin().unwrap().expect("a Continue to undo");
    while sliced.replay_partial(&mut replay, 3).unwrap().is_some() {}
    assert_eq!(sliced.events_total(), whole.events_total());
    assert_eq!(sliced.history().points(), whole.history().points());
    assert_rejoined(&sliced, drive("reinforce", &plan, 160), "sliced");
    assert_same(sliced, whole, "undo of a Continue in slices");
}
