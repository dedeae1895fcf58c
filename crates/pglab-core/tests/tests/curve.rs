//! What the return curve and the exports read from the core: the CSV of a run against the
//! steps as taken, one log line per drag, the change marks of the curve, the downhill count.

use pglab_core::instruments::export::{csv_of, csv_row, CSV_HEADER};
use pglab_core::{Change, Critic, Edit, EventKind, Recipe, Simulation, StepRecord};

/// A run with changes at several steps and a reset, as the page would make it, with the
/// record of every step as it was taken.
fn edited_run() -> (Simulation, Vec<StepRecord>) {
    let mut sim = Simulation::from_preset("reinforce", None).unwrap();
    let mut records = Vec::new();
    let mut run = |sim: &mut Simulation, n| {
        for _ in 0..n {
            records.push(sim.step().unwrap().record);
        }
    };
    run(&mut sim, 7);
    sim.set(Change::Baseline(false)).unwrap();
    run(&mut sim, 5);
    sim.set(Change::Critic(Critic::Compatible)).unwrap();
    sim.set(Change::Alpha(3.5)).unwrap();
    run(&mut sim, 4);
    sim.reset();
    run(&mut sim, 3);
    sim.set(Change::Critic(Critic::Sampled)).unwrap();
    run(&mut sim, 6);
    (sim, records)
}

#[test]
fn the_csv_is_every_step_of_the_run_bit_for_bit() {
    let (sim, want) = edited_run();
    let csv = csv_of(&sim.recipe(), 1000).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], CSV_HEADER);
    assert_eq!(lines.len() - 1, want.len());
    assert_eq!(want.len(), 25);
    for (line, r) in lines[1..].iter().zip(&want) {
        assert_eq!(*line, csv_row(r));
        // The text reads back to the same bits.
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[0].parse::<u64>().unwrap(), r.step);
        assert_eq!(f[1].parse::<f64>().unwrap().to_bits(), r.ret.to_bits());
        let alignment = (!f[2].is_empty()).then(|| f[2].parse::<f64>().unwrap());
        assert_eq!(alignment.map(f64::to_bits), r.alignment.map(f64::to_bits));
        assert_eq!(
            f[3].parse::<f64>().unwrap().to_bits(),
            r.grad_norm.to_bits()
        );
        assert_eq!(f[4], r.critic.name());
        let err = (!f[5].is_empty()).then(|| f[5].parse::<f64>().unwrap());
        assert_eq!(err.map(f64::to_bits), r.critic_error.map(f64::to_bits));
        assert_eq!(
            f[6].parse::<f64>().unwrap().to_bits(),
            r.step_size.to_bits()
        );
    }
    // Steps restart at 0 after the reset; the compatible critic has an error, sampled none.
    assert_eq!(want[16].step, 0);
    assert!(want[12].critic_error.is_some() && want[0].critic_error.is_none());
}

#[test]
fn a_csv_longer_than_asked_is_refused_before_any_work() {
    let mut recipe = Recipe::fresh(Some(pglab_core::preset("true-gradient").unwrap()));
    recipe.steps = 1_000_000;
    let e = csv_of(&recipe, 100_000).unwrap_err().to_string();
    assert!(e.contains("at most 100000 steps"), "{e}");
    recipe.steps = 0;
    assert_eq!(csv_of(&recipe, 0).unwrap(), format!("{CSV_HEADER}\n"));
}

#[test]
fn one_drag_is_one_log_line_and_one_change() {
    let mut sim = Simulation::from_preset("true-gradient", None).unwrap();
    sim.run(4).unwrap();
    let before = sim.events().count();
    for a in [21.0, 25.0, 30.0, 42.0] {
        sim.set(Change::Alpha(a)).unwrap();
    }
    let kept: Vec<_> = sim.events().skip(before).collect();
    assert_eq!(kept.len(), 1);
    assert!(kept[0].merges);
    assert_eq!(
        kept[0].kind,
        EventKind::Changed {
            setting: "Step size",
            from: "20".into(),
            to: "42".into()
        }
    );
    assert_eq!(
        sim.recipe().changes,
        vec![(4, Edit::Set(Change::Alpha(42.0)))]
    );
    // Another knob between, or a step, makes a new line.
    sim.set(Change::Critic(Critic::Natural)).unwrap();
    sim.set(Change::Alpha(5.0)).unwrap();
    sim.step().unwrap();
    sim.set(Change::Alpha(6.0)).unwrap();
    let fresh: Vec<_> = sim.events().skip(before + 1).collect();
    assert_eq!(fresh.len(), 3);
    assert!(fresh.iter().all(|e| !e.merges));
}

#[test]
fn marks_are_the_edits_on_the_current_curve() {
    let (sim, _) = edited_run();
    let marks: Vec<(u64, Edit)> = sim.marks().collect();
    // Since the reset at clock 16: the reset itself at step 0, the critic at step 3.
    assert_eq!(
        marks,
        vec![
            (0, Edit::Reset),
            (3, Edit::Set(Change::Critic(Critic::Sampled)))
        ]
    );
    let mut fresh = Simulation::from_preset("true-gradient", None).unwrap();
    fresh.set(Change::Alpha(5.0)).unwrap(); // before the first step: the start, no mark
    fresh.run(3).unwrap();
    fresh.set(Change::Alpha(6.0)).unwrap();
    assert_eq!(
        fresh.marks().collect::<Vec<_>>(),
        vec![(3, Edit::Set(Change::Alpha(6.0)))]
    );
}

#[test]
fn the_downhill_count_is_every_step_below_zero_alignment() {
    let mut sim = Simulation::from_preset("reinforce", None).unwrap();
    sim.set(Change::Baseline(false)).unwrap();
    let mut want = 0;
    for _ in 0..3000 {
        let r = sim.step().unwrap().record;
        want += u64::from(r.alignment.is_some_and(|a| a < 0.0));
    }
    assert!(want > 100, "{want}");
    assert_eq!(sim.history().downhill(), want);
    assert_eq!(sim.history().steps(), 3000);
    sim.reset();
    assert_eq!((sim.history().downhill(), sim.history().steps()), (0, 0));
}
