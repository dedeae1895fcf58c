//! The presets tell their stories; a step that would go non-finite is refused; recipes
//! replay, coalesce and carry their world; logs and history stay bounded.

use crate::util::*;
use pglab_core::settings::{Knob, Schedule};
use pglab_core::{
    optimal_return, Change, Critic, Edit, EventKind, FeatureSet, Recipe, Settings, Simulation,
    World, WorldSpec, PRESETS,
};

fn j_star() -> f64 {
    optimal_return(&World::classic())
}

fn first_near_optimal(sim: &mut Simulation, steps: u64) -> Option<u64> {
    (0..steps).find_map(|k| {
        sim.step().unwrap();
        (sim.ret() >= 0.99 * j_star()).then_some(k + 1)
    })
}

#[test]
fn true_gradient_reaches_optimal_within_300_steps() {
    let mut sim = Simulation::from_preset("true-gradient", None).unwrap();
    let k = first_near_optimal(&mut sim, 300).expect("0.99 J* within 300 steps");
    assert!((50..=300).contains(&k), "reached at step {k}");
    assert!(sim
        .events()
        .any(|e| matches!(e.kind, EventKind::ReachedOptimal { .. })));
}

#[test]
fn compatible_critic_follows_the_true_gradient_tabular_and_with_few_features() {
    for (features, steps) in [(FeatureSet::Tabular, 200), (FeatureSet::RowCol, 200)] {
        let settings = |critic| Settings {
            critic,
            ..PRESETS[0].settings
        };
        let mut a = Simulation::new(World::classic(), features, settings(Critic::True)).unwrap();
        let mut b =
            Simulation::new(World::classic(), features, settings(Critic::Compatible)).unwrap();
        for _ in 0..steps {
            let (ra, rb) = (a.step().unwrap(), b.step().unwrap());
            assert!((rb.record.alignment.unwrap() - 1.0).abs() < 1e-9);
            assert!((ra.record.ret - rb.record.ret).abs() < 1e-9);
            let err: Vec<f64> = rb
                .estimate
                .iter()
                .zip(&rb.grad)
                .map(|(x, y)| x - y)
                .collect();
            assert!(
                norm(&err) <= 1e-9 * norm(&rb.grad),
                "step {}",
                rb.record.step
            );
        }
        assert!(
            max_abs_diff(a.theta(), b.theta()) < 1e-8,
            "{}",
            features.name()
        );
    }
}

#[test]
fn few_features_preset_the_critic_is_wrong_and_the_step_exact() {
    let mut sim = Simulation::from_preset("few-features", None).unwrap();
    let mut errors = Vec::new();
    for _ in 0..200 {
        let r = sim.step().unwrap().record;
        assert!((r.alignment.unwrap() - 1.0).abs() < 1e-9);
        errors.push(r.critic_error.unwrap());
    }
    errors.sort_by(f64::total_cmp);
    assert!(errors[100] > 0.1, "median critic error {}", errors[100]);
    assert!(sim.ret() > 0.5 * j_star(), "J = {}", sim.ret());
}

#[test]
fn incompatible_critic_stalls_at_the_best_tied_policy() {
    let mut sim = Simulation::from_preset("incompatible-critic", None).unwrap();
    let mut sum_align = 0.0;
    for _ in 0..1000 {
        sum_align += sim.step().unwrap().record.alignment.unwrap();
    }
    assert!(sim.ret() < 0.5 * j_star(), "J = {}", sim.ret());
    assert!(
        sum_align / 1000.0 < 0.9,
        "mean alignment {}",
        sum_align / 1000.0
    );
    // Its policy keeps up = down and left = right in every state.
    for &s in sim.world().live_states() {
        let p = sim.policy().row(s);
        assert!(
            (p[0] - p[2]).abs() < 1e-9 && (p[1] - p[3]).abs() < 1e-9,
            "state {s}: {p:?}"
        );
    }
}

#[test]
fn unweighted_natural_and_shrinking_presets() {
    // At theta = 0 the policy is uniform and d(s) / 4 is d(s) pi(a|s): the same fit. Once the
    // policy is not uniform the weights differ, and so does the step.
    let mut sim = Simulation::from_preset("unweighted-critic", None).unwrap();
    let first = sim.step().unwrap().record;
    assert!((first.alignment.unwrap() - 1.0).abs() < 1e-9);
    sim.run(20).unwrap();
    let r = sim.step().unwrap().record;
    assert!(
        r.alignment.unwrap() < 0.99,
        "unweighted alignment {:?}",
        r.alignment
    );

    let mut sim = Simulation::from_preset("natural-gradient", None).unwrap();
    let k = first_near_optimal(&mut sim, 2000).expect("the natural gradient reaches 0.99 J*");
    let mut vanilla = Simulation::from_preset("few-features", None).unwrap();
    let kv = first_near_optimal(&mut vanilla, 5000).unwrap_or(5000);
    assert!(k < kv, "natural {k} steps, plain compatible {kv}");

    let mut sim = Simulation::from_preset("shrinking-steps", None).unwrap();
    let s = *sim.settings();
    assert_eq!(s.schedule, Schedule::Shrinking);
    let first = sim.step().unwrap().record.step_size;
    sim.run(98).unwrap();
    let at_99 = sim.step().unwrap().record.step_size;
    assert_eq!(first, s.alpha);
    assert!((at_99 - s.alpha / (1.0 + 99.0 / s.tau)).abs() < 1e-12);
}

/// The shrinking-steps story's flat start: after the first step J is about 0 and |g*| tiny,
/// J stays below 0.01 through step 400, and it is past 0.47 by step 500.
#[test]
fn shrinking_steps_flat_start_is_a_plateau_then_a_climb() {
    let mut sim = Simulation::from_preset("shrinking-steps", None).unwrap();
    let j0 = sim.ret();
    let first = sim.step().unwrap().record;
    assert!(
        first.grad_norm > 0.05,
        "at theta = 0 the gradient is not small: {}",
        first.grad_norm
    );
    assert!(
        j0 < -0.05 && sim.ret().abs() < 1e-4,
        "the first step lands near J = 0: {j0} -> {}",
        sim.ret()
    );
    for k in 1..400 {
        let r = sim.step().unwrap().record;
        assert!(
            sim.ret() >= 0.0 && sim.ret() < 0.01,
            "flat at step {k}: J = {}",
            sim.ret()
        );
        if k < 100 {
            assert!(
                r.grad_norm < 1e-4,
                "the plateau's gradient at step {k}: {}",
                r.grad_norm
            );
        }
    }
    sim.run(100).unwrap();
    assert!(sim.ret() > 0.47, "climbed by step 500: J = {}", sim.ret());
}

#[test]
fn reinforce_passes_half_of_optimal_within_1000_steps() {
    let mut sim = Simulation::from_preset("reinforce", None).unwrap();
    let mut alignments = Vec::new();
    let passed = (0..1000).any(|_| {
        alignments.push(sim.step().unwrap().record.alignment.unwrap_or(0.0));
        sim.ret() >= 0.5 * j_star()
    });
    assert!(passed, "REINFORCE stayed below 0.5 J*: {}", sim.ret());
    assert!(alignments.iter().any(|&c| c < 0.99));
}

#[test]
fn every_preset_replays_identically_and_its_world_is_built_in() {
    for p in PRESETS {
        let mut a = Simulation::from_preset(p.name, None).unwrap();
        a.run(20).unwrap();
        assert!(WorldSpec::builtin(p.world).is_ok());
        let b = Simulation::from_recipe(&a.recipe()).unwrap();
        assert_eq!(a.theta(), b.theta(), "{}", p.name);
    }
    let run = |seed| {
        let mut s = Simulation::from_preset("reinforce", seed).unwrap();
        s.run(40).unwrap();
        s.theta().to_vec()
    };
    assert_ne!(run(None), run(Some(12345)));
}

#[test]
fn a_recipe_with_its_own_world_features_changes_and_resets_replays() {
    let mut r = Recipe::fresh(None);
    r.world = walled_world().spec().clone();
    r.features = FeatureSet::Coords;
    let mut sim = Simulation::from_recipe(&r).unwrap();
    sim.set(Change::Critic(Critic::Sampled)).unwrap();
    sim.run(7).unwrap();
    sim.set(Change::Episodes(3)).unwrap();
    sim.run(5).unwrap();
    sim.reset();
    sim.set(Change::Alpha(3.5)).unwrap();
    sim.new_sample(99).unwrap();
    sim.run(6).unwrap();
    sim.set(Change::Schedule(Schedule::Shrinking)).unwrap();
    sim.set(Change::Critic(Critic::Natural)).unwrap();
    sim.run(4).unwrap();
    let recipe = sim.recipe();
    assert_eq!(recipe.steps, 22);
    assert_eq!(sim.step_count(), 10);
    assert!(recipe.changes.contains(&(12, Edit::Reset)));
    for text in [recipe.to_json(), recipe.to_query()] {
        let back = if text.starts_with('{') {
            Recipe::from_json(&text).unwrap()
        } else {
            let read = Recipe::from_query(&text, &[], u64::MAX);
            assert!(read.notices.is_empty(), "{:?}", read.notices);
            read.recipe.unwrap()
        };
        assert_eq!(back, recipe);
        let again = Simulation::from_recipe(&back).unwrap();
        assert_eq!(again.theta(), sim.theta());
        assert_eq!(again.world().spec(), walled_world().spec());
        assert_eq!(again.step_count(), 10);
    }
}

#[test]
fn changes_of_one_knob_at_one_step_coalesce() {
    let mut sim = Simulation::from_preset("true-gradient", None).unwrap();
    // Before the first step, changes fold into the start.
    sim.set(Change::Alpha(3.0)).unwrap();
    sim.run(2).unwrap();
    for a in [4.0, 5.0, 6.0, 7.5] {
        sim.set(Change::Alpha(a)).unwrap();
    }
    sim.set(Change::Critic(Critic::Compatible)).unwrap();
    sim.set(Change::Alpha(8.0)).unwrap();
    let r = sim.recipe();
    assert_eq!(r.start.alpha, 3.0);
    assert_eq!(
        r.changes,
        vec![
            (2, Edit::Set(Change::Alpha(8.0))),
            (2, Edit::Set(Change::Critic(Critic::Compatible)))
        ]
    );
    // An unchanged value records nothing; a bad one is refused and changes nothing.
    sim.set(Change::Alpha(8.0)).unwrap();
    assert!(sim.set(Change::Alpha(-1.0)).is_err());
    assert!(sim.set(Change::Episodes(0)).is_err());
    assert!(sim.set(Change::Tau(0.0)).is_err());
    assert_eq!(sim.recipe(), r);
    assert_eq!(sim.settings().alpha, 8.0);
}

#[test]
fn a_non_finite_step_is_refused_and_the_state_kept() {
    let mut sim = Simulation::from_preset("true-gradient", None).unwrap();
    sim.run(3).unwrap();
    sim.set(Change::Alpha(1e3)).unwrap();
    for _ in 0..2000 {
        let before = (
            sim.theta().to_vec(),
            sim.ret(),
            sim.step_count(),
            sim.events_total(),
        );
        match sim.step() {
            Ok(_) => assert!(sim.theta().iter().all(|t| t.is_finite())),
            Err(_) => {
                assert_eq!(
                    before,
                    (
                        sim.theta().to_vec(),
                        sim.ret(),
                        sim.step_count(),
                        sim.events_total()
                    )
                );
                break;
            }
        }
    }
    assert!(sim.theta().iter().all(|t| t.is_finite()));
}

#[test]
fn switching_is_logged_and_takes_effect_next_step() {
    let mut sim = Simulation::from_preset("incompatible-critic", None).unwrap();
    sim.run(5).unwrap();
    let before = sim.events_total();
    sim.set(Change::Critic(Critic::Compatible)).unwrap();
    sim.set(Change::Baseline(false)).unwrap();
    sim.set(Change::Episodes(8)).unwrap();
    let r = sim.step().unwrap().record;
    assert_eq!(r.critic, Critic::Compatible);
    assert!((r.alignment.unwrap() - 1.0).abs() < 1e-9);
    assert_eq!(sim.events_total(), before + 3);
    assert!(sim.events().all(|e| !e.merges));
    let labels: Vec<String> = sim
        .events()
        .skip(sim.events().count() - 3)
        .map(|e| e.message())
        .collect();
    assert!(
        labels[0].starts_with("Gradient estimate: incompatible"),
        "{labels:?}"
    );
    assert!(
        labels[2].starts_with(Knob::Episodes.spec().label),
        "{labels:?}"
    );
}

#[test]
fn history_and_log_stay_bounded() {
    let mut sim = Simulation::from_preset("true-gradient", None).unwrap();
    sim.set(Change::Alpha(1.0)).unwrap();
    for i in 0..3000 {
        sim.step().unwrap();
        if i % 10 == 0 {
            sim.set(Change::Baseline(i % 20 == 0)).unwrap();
        }
    }
    // The even grid's points plus the logarithmic grid's early ones (history.rs).
    assert!(sim.history().points().len() <= 2 * pglab_core::simulation::HISTORY_POINTS);
    assert!(sim.events().count() <= pglab_core::simulation::EVENT_LOG_LEN);
    assert!(sim.events_total() > 200);
}

#[test]
fn the_knob_table_checks_every_setting() {
    use pglab_core::settings::{Value, KNOBS, LIVE_KNOBS};
    assert!(Settings::default().validate().is_ok());
    for k in LIVE_KNOBS {
        let spec = k.spec();
        assert_eq!(
            spec.default_value(),
            Settings::default().get(k),
            "{}",
            spec.name
        );
        let c = Change::new(k, spec.default_value()).unwrap();
        assert_eq!(Change::parse(k, &c.text()).unwrap(), c);
        assert_eq!(Knob::from_key(spec.key), Some(k));
        assert_eq!(Knob::from_name(spec.name), Some(k));
        assert_eq!(c.knob(), k);
    }
    // Each knob's change sets that knob and no other (the declared rows are not crossed).
    let other = |k: Knob| -> &'static str {
        match k {
            Knob::Critic => "critic=sampled",
            Knob::CriticFeatures => "critic_features=tabular",
            Knob::Baseline => "baseline=off",
            Knob::Alpha => "alpha=3.5",
            Knob::Schedule => "schedule=shrinking",
            Knob::Tau => "tau=7",
            Knob::Episodes => "episodes=9",
            Knob::Horizon => "horizon=33",
            Knob::Seed => "seed=12",
            Knob::DiscountScore => "discount_score=off",
            Knob::Epsilon => "epsilon=0.25",
        }
    };
    for k in LIVE_KNOBS {
        let (name, text) = other(k).split_once('=').unwrap();
        assert_eq!(name, k.spec().name);
        let change = Change::parse(k, text).unwrap();
        let mut s = Settings::default();
        assert!(s.apply(change), "{name}={text} changes the settings");
        assert_eq!(pglab_core::settings::value_text(s.get(k)), text);
        for j in LIVE_KNOBS.into_iter().filter(|&j| j != k) {
            assert_eq!(
                s.get(j),
                Settings::default().get(j),
                "{name} moved {}",
                j.spec().name
            );
        }
    }
    // The world's and the features' defaults are what a fresh run starts with.
    let fresh = pglab_core::Recipe::fresh(None);
    assert_eq!(KNOBS[0].default_value(), Value::Name("classic"));
    assert_eq!(fresh.world, pglab_core::WorldSpec::classic());
    assert_eq!(KNOBS[1].default_value(), Value::Name(fresh.features.name()));
    assert_eq!(KNOBS.iter().filter(|k| k.live).count(), LIVE_KNOBS.len());
    for (k, text) in [
        (Knob::Alpha, "0x10"),
        (Knob::Alpha, "Infinity"),
        (Knob::Alpha, "1e999"),
        (Knob::Seed, "9007199254740993"),
        (Knob::Episodes, "+3"),
        (Knob::Critic, "constructor"),
    ] {
        assert!(Change::parse(k, text).is_err(), "{text}");
    }
    assert!(Change::new(Knob::Alpha, Value::Name("x")).is_err());
}

#[test]
fn a_replay_in_chunks_equals_the_whole_replay() {
    let mut sim = Simulation::from_preset("reinforce", None).unwrap();
    sim.run(9).unwrap();
    sim.set(Change::Baseline(false)).unwrap();
    sim.run(4).unwrap();
    sim.reset();
    sim.run(6).unwrap();
    let recipe = sim.recipe();
    let (mut part, mut replay) = Simulation::start_replay(&recipe).unwrap();
    assert_eq!(replay.remaining(part.clock()), 19);
    let mut chunks = 0;
    while part.replay(&mut replay, 4).unwrap() > 0 {
        chunks += 1;
    }
    assert_eq!(chunks, 4);
    assert_eq!(part.theta(), sim.theta());
    assert_eq!(part.recipe(), recipe);
    assert_eq!(part.step_count(), 6);
}

#[test]
fn a_refused_step_leaves_theta_return_generator_and_log_as_they_were() {
    // Fault injection by construction: the corridor (gamma = 1) with a huge sampled step
    // drives the policy to one that never finishes, and the solve refuses it.
    let settings = Settings {
        critic: Critic::Sampled,
        alpha: 1e3,
        episodes: 2,
        seed: 5,
        ..Settings::default()
    };
    let mut sim = Simulation::new(World::corridor(), FeatureSet::Aliased, settings).unwrap();
    let mut refused = None;
    for _ in 0..50 {
        let before = sim.clone();
        match sim.step() {
            Ok(_) => {}
            Err(e) => {
                refused = Some((before, e));
                break;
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
    assert_eq!(sim.theta(), before.theta());
    assert_eq!(sim.ret().to_bits(), before.ret().to_bits());
    assert_eq!(sim.step_count(), before.step_count());
    assert_eq!(sim.events_total(), before.events_total());
    assert_eq!(sim.recipe(), before.recipe());
    // The generator too: with a small step, both draw the same episodes from here on.
    let (mut a, mut b) = (sim, before);
    for s in [&mut a, &mut b] {
        s.set(Change::Alpha(0.1)).unwrap();
    }
    let (ra, rb) = (a.step().unwrap(), b.step().unwrap());
    assert_eq!(ra.estimate, rb.estimate);
}
