//! Every built-in world's recommended run learns: from theta = 0 it covers at least 90% of
//! the way from J(theta_0) to the best return of its policy class within 2,000 steps, and
//! what its story says about the run is what the run does.

use pglab_core::settings::gallery::{recommended, BUILTIN_WORLDS};
use pglab_core::{
    optimal_return, AscentOptions, Critic, FeatureSet, PolicyClass, Recipe, Settings, Simulation,
    World, WorldSpec,
};

/// The window the issue gives: 90% of the way within this many steps.
const WINDOW: u64 = 2000;

/// The best return of the recommended run's policy class, computed here apart from the run:
/// with tabular features every policy is in the class, so it is J* (the exact optimum of the
/// world); the aliased corridor's best mix is Sutton and Barto's closed form (below).
fn class_best(name: &str, features: FeatureSet) -> f64 {
    match features {
        FeatureSet::Tabular => {
            optimal_return(&World::new(WorldSpec::builtin(name).unwrap()).unwrap())
        }
        FeatureSet::Aliased if name == "corridor" => corridor_best_mix(),
        other => panic!("{name}: no class best for {} here", other.name()),
    }
}

/// The short corridor seen through aliased features: a policy is one mix (up, right, down,
/// left) everywhere. Up and down only cost a move, so the best mix has them at 0; with p the
/// probability of right, J(p) = (2p - 4) / (p (1 - p)) (Sutton and Barto, Example 13.1),
/// largest at p = 2 - sqrt 2, where it is -(6 + 4 sqrt 2) = -11.657.
fn corridor_best_mix() -> f64 {
    let p = 2.0 - 2f64.sqrt();
    let j = (2.0 * p - 4.0) / (p * (1.0 - p));
    assert!((j + 6.0 + 4.0 * 2f64.sqrt()).abs() < 1e-12);
    j
}

/// What a recommended run did: J(theta_0), the class best, the first step count after which
/// J had covered 90% of the way, and the fraction covered after `steps` steps.
struct Progress {
    j0: f64,
    best: f64,
    passed: Option<u64>,
    fraction: f64,
    sim: Simulation,
}

fn run(name: &str, steps: u64) -> Progress {
    let recipe = Recipe::recommended(name).unwrap();
    let mut sim = Simulation::from_recipe(&recipe).unwrap();
    let (j0, best) = (sim.ret(), class_best(name, recipe.features));
    // The core's class best (the return curve's line) is the same figure.
    let class = PolicyClass::of_run(recipe.start.critic, recipe.features, recipe.start.epsilon);
    let core = pglab_core::class_best(sim.world(), class, AscentOptions::default()).unwrap();
    assert!(
        (core.value - best).abs() < 1e-9 * best.abs().max(1.0),
        "{name}: the core's class best {} vs {best}",
        core.value
    );
    assert!(
        best > j0,
        "{name}: the class best {best} is above J(theta_0) {j0}"
    );
    let fraction = |j: f64| (j - j0) / (best - j0);
    let mut passed = None;
    for k in 1..=steps {
        sim.step()
            .unwrap_or_else(|e| panic!("{name}: step {k}: {e}"));
        if passed.is_none() && fraction(sim.ret()) >= 0.9 {
            passed = Some(k);
        }
    }
    let fraction = fraction(sim.ret());
    Progress {
        j0,
        best,
        passed,
        fraction,
        sim,
    }
}

/// The run of the recommended settings with another estimator from theta = 0.
fn run_with(name: &str, critic: Critic, steps: u64) -> Simulation {
    let mut recipe = Recipe::recommended(name).unwrap();
    recipe.start.critic = critic;
    let mut sim = Simulation::from_recipe(&recipe).unwrap();
    sim.run(steps).unwrap();
    sim
}

fn check_passes(name: &str, p: &Progress, by: u64) {
    let passed = p.passed.unwrap_or_else(|| {
        panic!(
            "{name}: never covered 90% of the way from {} to {} (at the end {:.3})",
            p.j0, p.best, p.fraction
        )
    });
    assert_eq!(
        passed, by,
        "{name}: 90% of the way at step {passed}, the story says {by}"
    );
    assert!(passed <= WINDOW);
}

#[test]
fn every_built_in_world_has_a_recommended_run_and_a_purpose() {
    for (name, _) in BUILTIN_WORLDS {
        let rec = recommended(name).unwrap_or_else(|| panic!("{name} recommends no run"));
        rec.settings().validate().unwrap();
        assert!(!rec.story.is_empty());
        assert!(pglab_core::settings::gallery::purpose(name).is_some_and(|p| p.len() < 40));
        let r = Recipe::recommended(name).unwrap();
        assert_eq!(r.world.builtin_name(), Some(name));
        assert_eq!(
            (r.preset, r.features, r.start),
            (None, rec.features, rec.settings())
        );
    }
    assert!(recommended("mars").is_none());
    assert!(Recipe::recommended("mars").is_err());
}

#[test]
fn a_recommended_run_is_written_out_in_its_link_and_replays_from_it() {
    for (name, _) in BUILTIN_WORLDS {
        let mut r = Recipe::recommended(name).unwrap();
        r.steps = 3;
        let query = r.to_query();
        let read = Recipe::from_query(&query, &[], 10).recipe.unwrap();
        assert_eq!(read, r, "{name}: {query}");
        // The link names every setting that is not a default, so an old reader's defaults
        // cannot change it; and a link naming only the world still means the defaults.
        for (knob, value) in [("alpha", r.start.alpha), ("h", r.start.horizon as f64)] {
            if value != knob_default(knob) {
                assert!(query.contains(&format!("{knob}=")), "{name}: {query}");
            }
        }
        let old = Recipe::from_query(&format!("world={name}&steps=0"), &[], 10);
        let old = old.recipe.unwrap();
        assert_eq!(
            (old.start, old.features),
            (Settings::default(), FeatureSet::Tabular)
        );
    }
}

fn knob_default(key: &str) -> f64 {
    let s = Settings::default();
    match key {
        "alpha" => s.alpha,
        _ => s.horizon as f64,
    }
}

#[test]
fn choosing_a_world_brings_its_recommended_run_and_a_world_of_its_own_keeps_the_settings() {
    let mut now = pglab_core::preset("reinforce").unwrap().settings;
    now.alpha = 3.0;
    let here = Recipe::fresh(Some(pglab_core::preset("reinforce").unwrap()));
    let cliff = here.with_world(now, "cliff").unwrap();
    assert_eq!(cliff, Recipe::recommended("cliff").unwrap());
    let json = pglab_core::settings::gallery::cliff().to_json();
    let own = here.with_world(now, &json).unwrap();
    assert_eq!(own.preset, Some("reinforce"));
    assert_eq!((own.start, own.features), (now, FeatureSet::Tabular));
    assert_eq!(own.world, pglab_core::settings::gallery::cliff());
    assert!(here.with_world(now, "mars").is_err());
}

#[test]
fn the_classic_world_climbs_to_optimal_with_alignment_one() {
    let p = run("classic", WINDOW);
    check_passes("classic", &p, 28);
    assert!((p.best - 0.478).abs() < 5e-4, "J* {}", p.best);
    assert!(p.fraction > 0.99, "{}", p.fraction);
    assert!(p.sim.reached_optimal());
    let mut sim = Simulation::from_recipe(&Recipe::recommended("classic").unwrap()).unwrap();
    for _ in 0..200 {
        let r = sim.step().unwrap().record;
        assert!((r.alignment.unwrap() - 1.0).abs() < 5e-3);
    }
}

#[test]
fn the_aliased_corridor_finds_the_best_mix() {
    let p = run("corridor", WINDOW);
    // The story's figures: the best mix -11.66, short of J* = -3.
    assert!((p.best + 11.657).abs() < 1e-3);
    assert_eq!(optimal_return(p.sim.world()), -3.0);
    assert!(p.passed.is_some_and(|k| k <= 10), "{:?}", p.passed);
    assert!((p.sim.ret() - p.best).abs() < 0.01, "J {}", p.sim.ret());
    // The mix: right / (right + left) = 2 - sqrt 2, up and down near 0.
    let pi = |a| p.sim.policy().prob(0, a);
    assert!((pi(1) / (pi(1) + pi(3)) - (2.0 - 2f64.sqrt())).abs() < 0.01);
    assert!(pi(0) + pi(2) < 0.01);
}

#[test]
fn on_the_cliff_the_true_gradient_falls_in_and_the_natural_gradient_goes_round() {
    let p = run("cliff", WINDOW);
    check_passes("cliff", &p, 8);
    // The story's figures: J(theta_0) -110.7, one row clear of the edge -15, the edge -13.
    assert!((p.j0 + 110.7).abs() < 0.05, "{}", p.j0);
    assert_eq!(p.best, -13.0);
    assert!((p.sim.ret() + 15.0).abs() < 1e-6, "J {}", p.sim.ret());
    // The true gradient from the same start, at this step size and the default one: into the
    // cliff at once (-1 for the move, -100 for the cliff) and there it stays; the cell above
    // the start is no longer visited.
    for alpha in [1.0, 20.0] {
        let mut recipe = Recipe::recommended("cliff").unwrap();
        recipe.start.critic = Critic::True;
        recipe.start.alpha = alpha;
        let mut sim = Simulation::from_recipe(&recipe).unwrap();
        sim.run(WINDOW).unwrap();
        assert!(
            (sim.ret() + 101.0).abs() < 0.01,
            "alpha {alpha}: J {}",
            sim.ret()
        );
        let above = sim.world().index(pglab_core::Cell::new(2, 0)).unwrap();
        assert!(
            sim.evaluation().d[above] < 1e-3,
            "alpha {alpha}: d {}",
            sim.evaluation().d[above]
        );
    }
}

#[test]
fn four_rooms_and_the_maze_are_learnt_by_the_true_gradient() {
    for (name, by, best) in [("four-rooms", 17, 0.826), ("maze", 19, 0.345)] {
        let p = run(name, WINDOW);
        check_passes(name, &p, by);
        assert!((p.best - best).abs() < 5e-4, "{name}: J* {}", p.best);
        assert!(p.fraction > 0.99, "{name}: {}", p.fraction);
    }
}

#[test]
fn on_the_field_the_natural_gradient_runs_to_the_nearer_goal() {
    // 2,000 steps of the 100 x 100 field take half a minute; the run passes 90% at step 29
    // and is within 1e-4 of J* by step 100 (examples/recommended.rs runs all 2,000).
    let p = run("field", 150);
    check_passes("field", &p, 29);
    assert!((p.best - 0.187).abs() < 5e-4, "J* {}", p.best);
    assert!(p.fraction > 0.999, "{}", p.fraction);
    // Along the bottom row to the nearer goal (+0.5 at (99, 99)): right is the likeliest
    // move in every cell of it.
    let w = p.sim.world();
    for col in 0..99 {
        let s = w.index(pglab_core::Cell::new(99, col)).unwrap();
        assert!(p.sim.policy().prob(s, 1) > 0.5, "({}, {col})", 99);
    }
    assert!(p.j0 < 0.0, "the uniform walk loses: {}", p.j0);
}

#[test]
fn on_the_field_the_true_gradient_only_learns_to_stay_in_its_corner() {
    let sim = run_with("field", Critic::True, 100);
    let start = sim.world().start_index();
    let pi = |a| sim.policy().prob(start, a);
    // J rises towards 0, not towards a goal, and the start leans on its walls (down, left).
    assert!(sim.ret() < 0.0 && sim.ret() > -0.0004, "J {}", sim.ret());
    assert!(
        pi(2) > pi(1) && pi(3) > pi(0),
        "{:?}",
        (pi(0), pi(1), pi(2), pi(3))
    );
}
