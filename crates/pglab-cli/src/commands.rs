//! The three commands. Each validates everything before it prints anything, so a bad value
//! leaves stdout empty.

use std::io::Write;

use pglab_core::estimators::{estimate, Exact};
use pglab_core::rng::{generator, normal_theta};
use pglab_core::{evaluate, Critic, Policy, SampleOptions, Simulation, World, N_ACTIONS};

use crate::args::{Cli, Command, CriticArg, EstimateArgs, RunArgs};
use crate::json::{parse_theta, rows_of_four, StepJson, WorldJson};

type Out<'a> = &'a mut dyn Write;

pub fn run(cli: Cli, out: Out<'_>) -> Result<(), String> {
    match cli.command {
        Command::World => line(out, &WorldJson::new(&World::classic())),
        Command::Run(args) => run_preset(args, out),
        Command::Estimate(args) => estimate_at(args, out),
    }
}

fn critic(c: CriticArg) -> Critic {
    match c {
        CriticArg::True => Critic::True,
        CriticArg::Compatible => Critic::Compatible,
        CriticArg::Incompatible => Critic::Incompatible,
        CriticArg::Sampled => Critic::Sampled,
    }
}

/// A core error about a setting, named by its flag.
fn flag_error(flag: &str, e: pglab_core::Error) -> String {
    format!("invalid value for '{flag}': {e}")
}

fn run_preset(args: RunArgs, out: Out<'_>) -> Result<(), String> {
    let mut sim = Simulation::from_preset(&args.preset, args.seed).map_err(|e| e.to_string())?;
    if let Some(a) = args.alpha {
        sim.set_alpha(a).map_err(|e| flag_error("--alpha", e))?;
    }
    if let Some(k) = args.episodes {
        sim.set_episodes(k)
            .map_err(|e| flag_error("--episodes", e))?;
    }
    if let Some(c) = args.critic {
        sim.set_critic(critic(c));
    }
    if let Some(b) = args.baseline {
        sim.set_baseline(b.is_on());
    }
    for _ in 0..args.steps {
        let report = sim.step().map_err(|e| e.to_string())?;
        let r = report.record;
        let trace = args.trace;
        line(
            out,
            &StepJson {
                step: r.step,
                ret: r.ret,
                alignment: r.alignment,
                grad_norm: r.grad_norm,
                critic: r.critic.name(),
                theta: trace.then(|| rows_of_four(&report.theta)),
                grad: trace.then(|| rows_of_four(&report.grad)),
                estimate: trace.then(|| rows_of_four(&report.estimate)),
            },
        )?;
    }
    Ok(())
}

fn estimate_at(args: EstimateArgs, out: Out<'_>) -> Result<(), String> {
    let world = World::classic();
    let n = world.n_states();
    pglab_core::settings::check_episodes(args.episodes).map_err(|e| flag_error("--episodes", e))?;
    let (theta, print_theta) = match (&args.theta, args.theta_seed) {
        (Some(path), _) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                format!(
                    "invalid value for '--theta': cannot read {}: {e}",
                    path.display()
                )
            })?;
            let theta = parse_theta(&text, n)
                .map_err(|e| format!("invalid value for '--theta': {}: {e}", path.display()))?;
            (theta, false)
        }
        (None, Some(t)) => (normal_theta(n * N_ACTIONS, t), true),
        (None, None) => return Err("one of '--theta FILE' or '--theta-seed T' is required".into()),
    };
    let policy = Policy::from_theta(&world, &theta).map_err(|e| e.to_string())?;
    let eval = evaluate(&world, &policy).map_err(|e| e.to_string())?;
    let exact = Exact {
        world: &world,
        policy: &policy,
        eval: &eval,
    };
    let opts = SampleOptions {
        episodes: args.episodes,
        horizon: pglab_core::settings::DEFAULT_HORIZON,
        baseline: args.baseline.is_on(),
    };
    if print_theta {
        line(out, &serde_json::json!({ "theta": rows_of_four(&theta) }))?;
    }
    let mut rng = generator(args.seed);
    for _ in 0..args.samples {
        let est = estimate(critic(args.critic), exact, opts, &mut rng);
        line(out, &rows_of_four(&est.g_hat))?;
    }
    Ok(())
}

fn line(out: Out<'_>, value: &impl serde::Serialize) -> Result<(), String> {
    serde_json::to_writer(&mut *out, value).map_err(|e| e.to_string())?;
    out.write_all(b"\n").map_err(|e| e.to_string())
}
