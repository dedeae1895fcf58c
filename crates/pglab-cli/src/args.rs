//! The argument grammar of SPEC 8, with clap; errors are folded to one line.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Reproduce the pglab policy-gradient laboratory headlessly, as JSON.
#[derive(Debug, Parser)]
#[command(
    name = "pglab",
    version,
    about = "Exact policy-gradient runs on the classic 5 x 5 gridworld, printed as JSON.",
    long_about = "pglab solves a tabular softmax policy exactly at every step (value, action-values, \
discounted visitation) and steps it with one estimator of the policy gradient: the true \
gradient (Theorem 1), a compatible critic (Theorem 2), an incompatible critic, or sampled \
returns (REINFORCE). Output is JSON: one object or array per line.",
    after_help = "Examples:\n  pglab world\n  pglab run --preset true-gradient --steps 300\n  pglab run --preset reinforce --baseline off --seed 3 --trace\n  pglab estimate --critic sampled --episodes 10 --samples 100 --theta-seed 1"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the world as one JSON object (rows, cols, start, goal, trap, gamma, walls, optimal_return).
    #[command(after_help = "Example:\n  pglab world")]
    World,
    /// Run a preset for N steps; one JSON object per step (step, return, alignment, grad_norm, critic).
    #[command(
        after_help = "Flags override the preset. Presets: true-gradient, compatible-critic, incompatible-critic, reinforce.\n\nExamples:\n  pglab run --preset true-gradient --steps 300\n  pglab run --preset incompatible-critic --critic compatible --steps 50 --trace"
    )]
    Run(RunArgs),
    /// Print M independent estimates g_hat at one theta, one JSON array per line.
    #[command(
        after_help = "Examples:\n  pglab estimate --critic sampled --baseline off --episodes 1 --samples 1000 --theta-seed 4\n  pglab estimate --critic compatible --samples 1 --theta theta.json"
    )]
    Estimate(EstimateArgs),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CriticArg {
    True,
    Compatible,
    Incompatible,
    Sampled,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OnOff {
    On,
    Off,
}

impl OnOff {
    pub fn is_on(self) -> bool {
        self == OnOff::On
    }
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// The preset to start from.
    #[arg(long, value_name = "NAME", value_parser = clap::builder::PossibleValuesParser::new(pglab_core::PRESET_NAMES))]
    pub preset: String,
    /// Number of steps to take (records for k = 0..N-1).
    #[arg(long, value_name = "N", default_value_t = 100)]
    pub steps: u64,
    /// Seed of the episode generator (overrides the preset's).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Step size alpha, a number in (0, 1e6].
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    pub alpha: Option<f64>,
    /// The estimator.
    #[arg(long, value_name = "C")]
    pub critic: Option<CriticArg>,
    /// Subtract the exact value V(s) from sampled returns.
    #[arg(long, value_name = "on|off")]
    pub baseline: Option<OnOff>,
    /// K, episodes per sampled estimate (1..=10000).
    #[arg(long, value_name = "K")]
    pub episodes: Option<usize>,
    /// Also print theta, grad (g*) and estimate (g_hat) per step.
    #[arg(long)]
    pub trace: bool,
}

#[derive(Debug, Args)]
#[command(group = clap::ArgGroup::new("at").required(true).args(["theta", "theta_seed"]))]
pub struct EstimateArgs {
    /// The estimator.
    #[arg(long, value_name = "C")]
    pub critic: CriticArg,
    /// Subtract the exact value V(s) from sampled returns.
    #[arg(long, value_name = "on|off", default_value = "on")]
    pub baseline: OnOff,
    /// K, episodes per sampled estimate (1..=10000).
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub episodes: usize,
    /// M, how many independent estimates to print.
    #[arg(long, value_name = "M")]
    pub samples: u64,
    /// Seed of the episode generator.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// A JSON file holding theta as rows*cols arrays of 4 numbers.
    #[arg(long, value_name = "FILE")]
    pub theta: Option<PathBuf>,
    /// Draw theta ~ N(0, 1) from this seed (printed first as {"theta": ...}).
    #[arg(long, value_name = "T")]
    pub theta_seed: Option<u64>,
}

pub enum ParseOutcome {
    /// Help or version was printed; exit with this code.
    Exit(ExitCode),
    /// A usage error, as one line.
    Error(String),
}

/// Parse `std::env::args`, folding clap's multi-line errors into one line.
pub fn parse() -> Result<Cli, ParseOutcome> {
    Cli::try_parse().map_err(|e| {
        use clap::error::ErrorKind;
        match e.kind() {
            ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                let _ = e.print();
                ParseOutcome::Exit(ExitCode::SUCCESS)
            }
            // A bare `pglab` prints help to stderr and is a usage error.
            ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
                let _ = e.print();
                ParseOutcome::Exit(ExitCode::from(2))
            }
            _ => ParseOutcome::Error(one_line(&e.render().to_string())),
        }
    })
}

/// clap's message without the "error:" prefix, tips and usage, on one line.
fn one_line(rendered: &str) -> String {
    rendered
        .lines()
        .map(str::trim)
        .filter(|l| {
            !l.is_empty()
                && !l.starts_with("For more information")
                && !l.starts_with("Usage:")
                && !l.starts_with("tip:")
        })
        .map(|l| l.strip_prefix("error: ").unwrap_or(l))
        .collect::<Vec<_>>()
        .join(" ")
}
