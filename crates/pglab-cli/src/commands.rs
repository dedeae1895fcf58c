//! The commands. Each checks everything it was given before it prints anything, so a
//! bad value leaves stdout empty.

use std::io::Write;

use pglab_core::estimators::estimate;
use pglab_core::estimators::learners::Learner;
use pglab_core::exact::critic::Basis;
use pglab_core::instruments::class_best::{class_best, AscentOptions, PolicyClass};
use pglab_core::instruments::export::{csv_row, CSV_HEADER};
use pglab_core::rng::{generator, normal_theta};
use pglab_core::settings::Change;
use pglab_core::settings::LIVE_KNOBS;
use pglab_core::simulation::recipe::MAX_REPLAY_STEPS;
use pglab_core::Critic;
use pglab_core::{
    evaluate, optimal_return, policy_gradient, preset, CriticBasis, Features, Knob, Oracle, Policy,
    Recipe, Settings, Simulation, World, WorldSpec,
};

use crate::args::{
    flag_of, Cli, Command, DescribeArgs, EpisodeArgs, EstimateArgs, RunArgs, WorldArgs,
};
use crate::input::{self, usage, Failure};
use crate::output;

type Out<'a> = &'a mut dyn Write;

/// Steps `run` takes when neither --steps nor a recipe says.
const DEFAULT_STEPS: u64 = 100;

pub fn run(cli: Cli, out: Out<'_>) -> Result<(), Failure> {
    match cli.command {
        Command::World(args) => world(args, out),
        Command::Run(args) => run_steps(args, out),
        Command::Estimate(args) => estimate_at(args, out),
        Command::Episode(args) => episodes(args, out),
        Command::Describe(args) => describe(args, out),
    }
}

fn line(out: Out<'_>, text: &str) -> Result<(), Failure> {
    out.write_all(text.as_bytes())?;
    out.write_all(b"\n")?;
    Ok(())
}

fn world(args: WorldArgs, out: Out<'_>) -> Result<(), Failure> {
    let spec = input::world("--world", args.world.as_deref())?.unwrap_or_else(WorldSpec::classic);
    let world = World::new(spec).map_err(|e| usage("--world", e))?;
    let best = match input::features("--features", args.features.as_deref())? {
        None => None,
        Some(set) => {
            let mut settings = Settings::default();
            for (knob, flag, text) in [
                (Knob::Critic, "--critic", args.critic.as_deref()),
                (Knob::Epsilon, "--epsilon", args.epsilon.as_deref()),
            ] {
                if let Some(change) = input::knob(flag, knob, text)? {
                    settings.apply(change);
                }
            }
            let class = PolicyClass::of_run(settings.critic, set, settings.epsilon);
            let best = class_best(&world, class, AscentOptions::default())
                .map_err(|e| Failure::Stopped(format!("the class best was refused: {e}")))?;
            Some(best)
        }
    };
    line(
        out,
        &output::world_line(world.spec(), optimal_return(&world), best.as_ref()),
    )
}

/// The run the flags describe: a recipe (replayed, printed) and the steps after it.
fn run_recipe(args: &RunArgs) -> Result<(Recipe, u64), Failure> {
    let extra = args
        .steps
        .as_deref()
        .map(|t| input::whole("--steps", t, 0))
        .transpose()?;
    if let Some(path) = &args.recipe {
        return Ok((read_recipe(path)?, extra.unwrap_or(0)));
    }
    if let Some(link) = &args.link {
        return Ok((read_link(link, args.panel.as_deref())?, extra.unwrap_or(0)));
    }
    let world = input::world("--world", args.world.as_deref())?;
    let builtin = args.world.as_deref().and_then(input::builtin_name);
    let mut recipe = match (args.preset.as_deref(), builtin) {
        // A built-in world without a preset: its recommended run (the page's World menu
        // starts the same), under the flags given.
        (None, Some(name)) => Recipe::recommended(name).map_err(|e| usage("--world", e))?,
        (name, _) => {
            let p = preset(name.unwrap_or("true-gradient")).map_err(|e| usage("--preset", e))?;
            Recipe::fresh(Some(p))
        }
    };
    if let Some(spec) = world {
        recipe.world = spec;
    }
    if let Some(f) = input::features("--features", args.features.as_deref())? {
        recipe.features = f;
    }
    if let Some(name) = args.learner.as_deref() {
        // `--learner L` is `--critic L` for the value-based learners, with their own default
        // step size (the gradient's 20 makes TD diverge).
        let learner = Learner::from_name(name).map_err(|e| usage("--learner", e))?;
        let critic = Critic::from_name(learner.name()).map_err(|e| usage("--learner", e))?;
        recipe.start.apply(Change::Critic(critic));
        recipe.start.apply(Change::Alpha(LEARNER_ALPHA));
    }
    for (knob, text) in &args.knobs.given {
        if let Some(change) = input::knob(&flag_of(*knob), *knob, text.as_deref())? {
            recipe.start.apply(change);
        }
    }
    Ok((recipe, extra.unwrap_or(DEFAULT_STEPS)))
}

/// A run description file, read strictly by the core.
fn read_recipe(path: &std::path::Path) -> Result<Recipe, Failure> {
    let text = input::read_file(path, "--recipe")?;
    Recipe::from_json(&text).map_err(|e| usage("--recipe", format!("{}: {e}", input::shown(path))))
}

/// The run description a file or a link reads as, checked as `run` checks it (the settings,
/// the edits' order, the world), printed as the core writes it.
fn describe(args: DescribeArgs, out: Out<'_>) -> Result<(), Failure> {
    let (recipe, flag) = match (&args.recipe, &args.link) {
        (Some(path), _) => (read_recipe(path)?, "--recipe"),
        (None, Some(link)) => (read_link(link, args.panel.as_deref())?, "--link"),
        (None, None) => {
            return Err(Failure::Usage(
                "one of '--recipe FILE' or '--link QUERY' is required".into(),
            ))
        }
    };
    recipe.validate().map_err(|e| usage(flag, e))?;
    World::new(recipe.world.clone()).map_err(|e| usage(flag, e))?;
    line(out, &recipe.to_json())
}

/// The link keys the pages read themselves, which are no setting of a run: the side-by-side
/// part (`web/js/main.js`) and the embedded page's controls (`web/embed/embed.js`).
const PAGE_KEYS: [&str; 2] = [pglab_core::simulation::compare::LINK_KEY, "controls"];

/// A permalink's query (the address before '?' and a '#' fragment are dropped), read
/// strictly: a part the core could not apply (an unknown key or preset, a bad value, a change
/// that cannot be read: what the page shows as a notice and goes on without) is refused, so
/// what runs is the run the link describes or nothing. The pages' own keys ([`PAGE_KEYS`])
/// pass. With `--panel N` the run is panel N of the
/// side-by-side part; that part must be well formed and the panel's setup apply whole.
fn read_link(link: &str, panel: Option<&str>) -> Result<Recipe, Failure> {
    let query = link.split_once('?').map_or(link, |(_, q)| q);
    let query = query.split_once('#').map_or(query, |(q, _)| q);
    let panel_query;
    let (query, lead) = match panel {
        None => (query, String::new()),
        // Panel N of the side-by-side part: the link of its own setup.
        Some(text) => {
            let read = pglab_core::simulation::compare::read(query).ok_or_else(|| {
                usage(
                    "--panel",
                    format!(
                        "'{}' has no side-by-side part (compare=SETUP,SETUP,...)",
                        pglab_core::error::clip(link)
                    ),
                )
            })?;
            if let Some(first) = read.notices.first() {
                return Err(refused("compare: ", first, read.notices.len()));
            }
            let n = read.setups.len();
            let i = input::whole("--panel", text, 1)?;
            if i as usize > n {
                return Err(usage(
                    "--panel",
                    format!("the link has {n} panels; --panel must be from 1 to {n}"),
                ));
            }
            let setup = &read.setups[i as usize - 1];
            if setup.preset.is_empty() {
                // The page would show a preset of its own choosing in its place.
                return Err(usage(
                    "--link",
                    format!("panel {i} of the side-by-side part names no preset"),
                ));
            }
            panel_query = setup.query();
            (panel_query.as_str(), format!("panel {i}: "))
        }
    };
    let read = Recipe::from_query(query, &PAGE_KEYS, MAX_REPLAY_STEPS);
    if let Some(first) = read.notices.first() {
        return Err(refused(&lead, first, read.ignored));
    }
    read.recipe.ok_or_else(|| {
        let keys: Vec<&str> = pglab_core::simulation::recipe::LINK_KEYS
            .into_iter()
            .chain(LIVE_KNOBS.iter().map(|k| k.spec().key))
            .collect();
        usage(
            "--link",
            format!(
                "'{}' names no run (it holds none of the keys {})",
                pglab_core::error::clip(link),
                keys.join(", ")
            ),
        )
    })
}

/// The refusal of a link with `count` parts that cannot be applied: the first, as the page's
/// notice says it but for the page's going on without it, and how many more.
fn refused(lead: &str, first: &str, count: usize) -> Failure {
    let part = first.strip_prefix("ignored ").unwrap_or(first);
    let part = part.strip_suffix("; the last is used").unwrap_or(part);
    let more = match count.saturating_sub(1) {
        0 => String::new(),
        1 => " (and 1 more part that cannot be applied)".to_string(),
        n => format!(" (and {n} more parts that cannot be applied)"),
    };
    usage("--link", format!("{lead}{part}{more}"))
}

/// Replay `recipe` step by step from its start, its timed edits applied at their steps, one
/// line per step; then `extra` more steps.
fn run_steps(args: RunArgs, out: Out<'_>) -> Result<(), Failure> {
    let (recipe, extra) = run_recipe(&args)?;
    let flag = if args.recipe.is_some() {
        "--recipe"
    } else if args.link.is_some() {
        "--link"
    } else {
        "--preset"
    };
    recipe.validate().map_err(|e| usage(flag, e))?;
    let mut start = recipe.clone();
    start.steps = 0;
    start.changes.clear();
    let mut sim = Simulation::from_recipe(&start).map_err(|e| usage(flag, e))?;
    let set = recipe.features;
    let step = |sim: &mut Simulation, out: Out<'_>| -> Result<(), Failure> {
        let clock = sim.clock();
        let report = sim
            .step()
            .map_err(|e| Failure::Stopped(format!("step {clock} was refused: {e}")))?;
        if args.csv {
            line(out, &csv_row(&report.record))
        } else {
            line(
                out,
                &output::step_line(&report, sim.world(), set, args.trace),
            )
        }
    };
    if args.csv {
        line(out, CSV_HEADER)?;
    }
    let mut pending = recipe.changes.iter().peekable();
    for k in 0..=recipe.steps {
        while let Some(&(_, edit)) = pending.next_if(|(at, _)| *at == k) {
            sim.apply(edit)
                .map_err(|e| Failure::Stopped(format!("the edit at step {k} was refused: {e}")))?;
        }
        if k < recipe.steps {
            step(&mut sim, out)?;
        }
    }
    for _ in 0..extra {
        step(&mut sim, out)?;
    }
    Ok(())
}

/// Most paths one `episode` prints.
const MAX_EPISODES: u64 = 100_000;

/// The paths "Show an episode" draws for the run a link describes: paths k, k + 1, ... of
/// the run at its step, one JSON object per line (the core's, as the page reads it).
fn episodes(args: EpisodeArgs, out: Out<'_>) -> Result<(), Failure> {
    let from = args
        .from
        .as_deref()
        .map_or(Ok(0), |t| input::whole("--from", t, 0))?;
    let count = args
        .count
        .as_deref()
        .map_or(Ok(1), |t| input::whole("--count", t, 1))?;
    if count > MAX_EPISODES {
        return Err(usage(
            "--count",
            format!("at most {MAX_EPISODES} paths are printed at once, got {count}"),
        ));
    }
    let recipe = read_link(&args.link, None)?;
    recipe.validate().map_err(|e| usage("--link", e))?;
    let sim = Simulation::from_recipe(&recipe).map_err(|e| usage("--link", e))?;
    for k in 0..count {
        // The page's counter is a JavaScript number: past 2^53 - 1 there is no such path.
        let shown = from
            .checked_add(k)
            .filter(|&x| x <= pglab_core::settings::MAX_SEED);
        let shown = shown.ok_or_else(|| usage("--from", "a path's number is at most 2^53 - 1"))?;
        let path = pglab_core::instruments::trajectory::shown(&sim, shown);
        line(
            out,
            &pglab_core::text::write_json(&path.record(sim.world())),
        )?;
    }
    Ok(())
}

fn estimate_at(args: EstimateArgs, out: Out<'_>) -> Result<(), Failure> {
    let spec = input::world("--world", args.world.as_deref())?.unwrap_or_else(WorldSpec::classic);
    let world = World::new(spec).map_err(|e| usage("--world", e))?;
    let set = input::features("--features", args.features.as_deref())?
        .unwrap_or(pglab_core::FeatureSet::Tabular);
    let mut settings = Settings::default();
    for (knob, text) in args.knobs.given.iter().map(|(k, t)| (*k, t.as_deref())) {
        if let Some(change) = input::knob(&flag_of(knob), knob, text)? {
            settings.apply(change);
        }
    }
    let samples = input::whole("--samples", &args.samples, 1)?;
    let features = Features::new(set, &world);
    let (theta, flag) = match (&args.theta, &args.theta_seed) {
        (Some(path), _) => {
            let text = input::read_file(path, "--theta")?;
            let theta = output::parse_theta(&text, set, &world)
                .map_err(|e| usage("--theta", format!("{}: {e}", input::shown(path))))?;
            (theta, "--theta")
        }
        (None, Some(t)) => {
            let seed = input::whole("--theta-seed", t, 0)?;
            (normal_theta(features.dim(), seed), "--theta-seed")
        }
        (None, None) => {
            return Err(Failure::Usage(
                "one of '--theta FILE' or '--theta-seed T' is required".into(),
            ))
        }
    };
    let policy = Policy::new(&world, &features, &theta).map_err(|e| usage(flag, e))?;
    let eval = evaluate(&world, &policy).map_err(|e| usage(flag, e))?;
    let grad = policy_gradient(&world, &features, &policy, &eval);
    let oracle = Oracle {
        world: &world,
        features: &features,
        policy: &policy,
        eval: &eval,
        grad: &grad,
    };
    let critic_phi = match settings.critic_features {
        CriticBasis::Axes => None,
        CriticBasis::Set(f) => Some(Features::new(f, &world)),
    };
    let basis = critic_phi.as_ref().map_or(Basis::Axes, Basis::Phi);
    if args.theta.is_none() {
        line(out, &output::theta_line(&theta, set))?;
    }
    let mut rng = generator(settings.seed);
    // Running sums, not the estimates: memory of one estimate whatever --samples is.
    let mut summary = args
        .summary
        .then(|| pglab_core::instruments::spread::Accumulator::new(&grad));
    for i in 0..samples {
        let est = estimate(
            settings.critic,
            oracle,
            basis,
            settings.sample_options(),
            &mut rng,
        );
        if est.g_hat.iter().any(|x| !x.is_finite()) {
            return Err(Failure::Stopped(format!(
                "estimate {i} is not finite (NaN or infinity) at this theta"
            )));
        }
        line(
            out,
            &pglab_core::text::write_json(&output::Layout(&est.g_hat, set)),
        )?;
        if let Some(acc) = summary.as_mut() {
            acc.push(&est.g_hat);
        }
    }
    if let Some(acc) = &summary {
        line(out, &output::summary_line(acc))?;
    }
    Ok(())
}

/// The learner's TD step size unless --alpha says (the gradient's default, 20, diverges).
const LEARNER_ALPHA: f64 = 0.1;

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    /// Every knob's flag exists and is refused beside --recipe and --link (none is silently
    /// ignored), and the run settings too.
    #[test]
    fn every_knob_flag_is_refused_beside_a_replay() {
        let flags = LIVE_KNOBS
            .iter()
            .map(|&k| flag_of(k))
            .chain(crate::args::RUN_SETTINGS.iter().map(|s| format!("--{s}")));
        for flag in flags {
            assert!(
                Cli::try_parse_from(["pglab", "run", &flag, "1"]).is_ok(),
                "{flag} is a flag of run"
            );
            for replay in ["--recipe", "--link"] {
                let e = Cli::try_parse_from(["pglab", "run", replay, "x", &flag, "1"])
                    .expect_err(&format!("{flag} beside {replay}"));
                assert_eq!(e.kind(), clap::error::ErrorKind::ArgumentConflict, "{flag}");
            }
        }
    }
}
