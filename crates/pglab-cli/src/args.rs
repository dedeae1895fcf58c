//! The argument grammar of SPEC 8 and 8b, with clap.
//!
//! Every value is taken as text and checked by the core's knob table (or by `input.rs`), not
//! by clap, so one table says what a setting accepts and every message quotes at most a clip
//! of what was typed. Value flags take values that start with '-' (`--alpha -1e-5` is a
//! refused alpha, not an unknown flag). clap's own errors are folded to one clipped line.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Arg, ArgMatches, Args, FromArgMatches, Parser, Subcommand};
use pglab_core::settings::{Accepts, LIVE_KNOBS};
use pglab_core::{Knob, PRESET_NAMES};

/// Reproduce the pglab policy-gradient laboratory headlessly, as JSON lines.
#[derive(Debug, Parser)]
#[command(
    name = "pglab",
    version,
    about = "Exact policy-gradient runs on gridworlds, printed as JSON lines.",
    long_about = "pglab solves a linear softmax policy exactly at every step (values, \
action-values, discounted visitation) and steps it with one estimator of the policy gradient: \
the true gradient (Theorem 1), a compatible critic (Theorem 2), an incompatible or unweighted \
critic, the natural gradient, or sampled returns (REINFORCE). Worlds are built in (classic, \
corridor) or read from a JSON file; policies are tabular or over features (rowcol, coords, \
aliased). A run description (--recipe) or a page's permalink (--link) replays a run bit for \
bit. Output is JSON, one object or array per line. Bad input exits 2 with one line on stderr \
and nothing on stdout; a refused step exits 1 after the lines before it; a closed output pipe \
(| head) ends quietly with status 0; a bug (a panic) exits 70 with one line.",
    after_help = "Examples:
  pglab world --world corridor
  pglab run --preset true-gradient --steps 300
  pglab run --preset reinforce --baseline off --seed 3 --trace
  pglab run --world corridor --features aliased --alpha 0.5 --steps 200
  pglab run --link 'preset=reinforce&steps=27&changes=12:baseline=off' --steps 10
  pglab estimate --critic sampled --episodes 10 --samples 100 --theta-seed 1"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print a world as one JSON object: the world file format plus optimal_return (J*).
    #[command(
        after_help = "The keys: rows, cols, start, gamma, step_reward, terminals \
[{at, reward, name}], walls, swapped, optimal_return. Without optimal_return the line is a \
world file that --world reads. With --features also class_best (the best return of that \
policy class) and class_best_method (how it was found: a closed form, value iteration, \
dynamic programming, or ascent from 8 seeded starts to |g*| < 1e-8).

Examples:
  pglab world
  pglab world --world corridor
  pglab world --world corridor --features aliased
  pglab world --world corridor --features aliased --critic sarsa --epsilon 0.1
  pglab world --world my-world.json"
    )]
    World(WorldArgs),
    /// Run for N steps, or replay a recipe or a link; one JSON object per step.
    #[command(
        after_help = "Each line: step, return (J at the start of the step), alignment \
(cos(g_hat, g*), null when undefined), grad_norm (|g*|), critic, critic_error (null without a \
fit), step_size (alpha_k). --trace adds theta, grad (g*), estimate (g_hat) and policy (pi) of \
the state the step started from: theta, grad and estimate as rows*cols arrays of 4 (actions \
up, right, down, left) for tabular features and as flat arrays of K otherwise; policy always as \
rows*cols arrays of 4, zero on terminals and walls. --csv prints the same fields as CSV \
instead (a header, then one row per step; null is an empty field), as the page's Download CSV \
writes it.

Flags override the preset (default true-gradient). With --world naming a built-in world \
and no --preset, the run starts from that world's recommended settings instead (what the \
page's World menu starts; see docs/page.md, Built-in worlds), and flags override those. \
--recipe and --link print one line per \
step of the run they describe (timed edits applied at their steps), then --steps N more; no \
other flag but --trace or --csv may come with them. Both are strict: a part of a link the page \
would leave out with a notice (an unknown key or preset, a bad value, a change that cannot be \
read) is refused, exit 2, naming the first; the pages' own keys compare and controls pass. A step \
that would make theta non-finite stops the run: the lines before it stay printed, one line on \
stderr, exit 1.

Examples:
  pglab run --preset true-gradient --steps 300
  pglab run --preset incompatible-critic --critic-features tabular --steps 50 --trace
  pglab run --preset few-features --features coords --schedule shrinking --tau 50 --steps 100
  pglab run --world my-world.json --critic sampled --episodes 4 --horizon 50 --steps 100
  pglab run --recipe run.json --steps 1 --trace
  pglab run --recipe run.json --csv > run.csv
  pglab run --link 'https://host/?preset=reinforce&steps=27&changes=12:baseline=off'"
    )]
    Run(RunArgs),
    /// Print M independent estimates g_hat at one theta, one JSON array per line.
    #[command(
        after_help = "Estimates are in the trace layout of the chosen features (rows*cols \
arrays of 4 for tabular, flat arrays of K otherwise). --theta FILE reads theta in that same \
layout, bare or as the \"theta\" member of an object (the first line --theta-seed prints, or a \
line of `pglab run --trace`). --theta-seed T draws theta ~ N(0, 1) and prints it first as \
{\"theta\": ...}.

Examples:
  pglab estimate --critic sampled --baseline off --episodes 1 --samples 1000 --theta-seed 4
  pglab estimate --critic sampled --episodes 4 --seed 7 --samples 200 --theta theta.json --summary
  pglab estimate --critic compatible --features rowcol --samples 1 --theta theta.json
  pglab estimate --critic incompatible --critic-features coords --world corridor --samples 1 --theta-seed 2"
    )]
    Estimate(EstimateArgs),
    /// Print the paths the page's "Show an episode" draws for a run, one JSON object per line.
    #[command(
        after_help = "The run is a permalink's query (as `run --link` reads it), replayed to its \
step. Path k (0 first, as the page counts the paths shown of a run) is drawn from the start \
under the run's policy, cut at its horizon H, from the seed episode_seed(seed, k); it leaves \
the run untouched. Each line: seed, horizon, moves (T), cells (the T + 1 cells visited, \
[row, col], the start first), actions (0 up, 1 right, 2 down, 3 left), rewards (the T \
rewards), return (sum gamma^t r_{t+1}), end (terminal or cut) and terminal ({row, col, \
reward, name} or null).

Examples:
  pglab episode --link 'preset=true-gradient&steps=40'
  pglab episode --link 'world=cliff&steps=200' --from 3 --count 5"
    )]
    Episode(EpisodeArgs),
    /// Print the run description a run file or a link reads as: one line of the core's JSON.
    #[command(
        after_help = "The line is the run description as the core writes it (the page's \
Download run writes the same format): preset, world (a built-in name or a world object), \
features, start (every setting), changes and steps, each as the file or the link gave it or, \
left out, as the preset (or the defaults) has it. run --recipe reads it back as the same run. \
The file or link is read as run --recipe and run --link read it, strictly: what they refuse, \
this refuses, exit 2.

Examples:
  pglab describe --link 'preset=reinforce&steps=27&changes=12:baseline=off' > run.json
  pglab describe --recipe run.json
  pglab describe --link 'compare=reinforce~baseline:off,true-gradient' --panel 1"
    )]
    Describe(DescribeArgs),
}

/// Help for a knob flag, from the knob table.
fn knob_help(knob: Knob) -> String {
    let spec = knob.spec();
    format!("{} Accepts {}.", spec.help, spec.expected())
}

/// The --world help, from the core's list of built-in worlds.
fn world_help() -> String {
    let names: Vec<&str> = pglab_core::settings::gallery::BUILTIN_WORLDS
        .iter()
        .map(|&(name, _)| name)
        .collect();
    format!(
        "The world: a built-in one ({}; classic by default), or a world file (JSON, at most 4 MB); \
write ./classic for a file named classic.",
        names.join(", ")
    )
}

fn features_help() -> String {
    let accepts = pglab_core::KNOBS
        .iter()
        .find(|k| k.name == "features")
        .map_or_else(String::new, |spec| format!(" Accepts {}.", spec.expected()));
    format!("The policy's features phi(s, a) (default: the preset's, else tabular).{accepts}")
}

fn preset_help() -> String {
    format!(
        "The preset to start from (default true-gradient): {}.",
        PRESET_NAMES.join(", ")
    )
}

#[derive(Debug, Args)]
pub struct WorldArgs {
    #[arg(long, value_name = "W", help = world_help(), allow_hyphen_values = true)]
    pub world: Option<PathBuf>,
    /// Also print class_best, the best return of the policies over these features (see
    /// class_best_method for how it was found), beside optimal_return (J*, over all policies).
    #[arg(long, value_name = "F", allow_hyphen_values = true)]
    pub features: Option<String>,
    /// The estimator whose class class_best is of (default true): every gradient estimator
    /// holds the softmax policies of the features; sarsa and q-learning their epsilon-greedy
    /// policies (see --epsilon).
    #[arg(
        long,
        value_name = "C",
        requires = "features",
        allow_hyphen_values = true
    )]
    pub critic: Option<String>,
    #[arg(long, value_name = "E", help = knob_help(Knob::Epsilon), requires = "features", allow_hyphen_values = true)]
    pub epsilon: Option<String>,
}

/// Flags that describe a run besides the knobs' (each knob's flag refuses --recipe and --link
/// itself, `KnobFlags`); none of them may come with --recipe or --link (a replay's settings
/// are its own).
pub(crate) const RUN_SETTINGS: [&str; 4] = ["preset", "world", "features", "learner"];

/// A knob's long flag name: its run-description name with dashes (`critic_features`:
/// `critic-features`).
fn long_of(knob: Knob) -> String {
    knob.spec().name.replace('_', "-")
}

/// A knob's flag as typed: `--critic-features`.
pub fn flag_of(knob: Knob) -> String {
    format!("--{}", long_of(knob))
}

/// What a knob's flag takes, for its help line.
fn value_name(knob: Knob) -> &'static str {
    match knob.spec().accepts {
        Accepts::Switch => "on|off",
        Accepts::Choice(_) => "NAME",
        Accepts::Number { whole: true, .. } => "N",
        Accepts::Number { .. } => "X",
    }
}

/// Which knobs a command takes as flags, each flag made from the core's table.
pub trait KnobSet {
    /// The knobs, in the order their flags are listed.
    const KNOBS: &'static [Knob];
    /// The knob flags that must be given.
    const REQUIRED: &'static [Knob] = &[];
    /// The flags each knob flag refuses beside it.
    const CONFLICTS: &'static [&'static str] = &[];
}

/// `run`: every live knob, each refused beside --recipe and --link (a replay's settings are
/// its own).
#[derive(Debug, Clone, Default)]
pub struct RunKnobs;

impl KnobSet for RunKnobs {
    const KNOBS: &'static [Knob] = &LIVE_KNOBS;
    const CONFLICTS: &'static [&'static str] = &["recipe", "link"];
}

/// `estimate`: the knobs an estimate at one theta depends on; the estimator is required.
#[derive(Debug, Clone, Default)]
pub struct EstimateKnobs;

impl KnobSet for EstimateKnobs {
    const KNOBS: &'static [Knob] = &[
        Knob::Critic,
        Knob::Baseline,
        Knob::Episodes,
        Knob::Horizon,
        Knob::CriticFeatures,
        Knob::Seed,
        Knob::DiscountScore,
    ];
    const REQUIRED: &'static [Knob] = &[Knob::Critic];
}

/// A command's knob flags, one per knob of its [`KnobSet`], each with the table's name and
/// help: a knob added to the table is a flag of `run` with no other change. Each takes text,
/// checked by the table (`input::knob`).
#[derive(Debug, Clone)]
pub struct KnobFlags<S> {
    /// What each knob's flag was given, in the set's order.
    pub given: Vec<(Knob, Option<String>)>,
    set: std::marker::PhantomData<S>,
}

impl<S: KnobSet> FromArgMatches for KnobFlags<S> {
    fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
        let given = S::KNOBS
            .iter()
            .map(|&k| (k, matches.get_one::<String>(k.spec().name).cloned()))
            .collect();
        Ok(KnobFlags {
            given,
            set: std::marker::PhantomData,
        })
    }

    fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
        *self = KnobFlags::from_arg_matches(matches)?;
        Ok(())
    }
}

impl<S: KnobSet> Args for KnobFlags<S> {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        S::KNOBS.iter().fold(cmd, |cmd, &knob| {
            cmd.arg(
                Arg::new(knob.spec().name)
                    .long(long_of(knob))
                    .value_name(value_name(knob))
                    .help(knob_help(knob))
                    .allow_hyphen_values(true)
                    .required(S::REQUIRED.contains(&knob))
                    .conflicts_with_all(S::CONFLICTS),
            )
        })
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        KnobFlags::<S>::augment_args(cmd)
    }
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[arg(long, value_name = "NAME", help = preset_help(), allow_hyphen_values = true)]
    pub preset: Option<String>,
    /// Steps to take (records k = 0..N-1; default 100). With --recipe or --link: steps after the replay.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub steps: Option<String>,
    #[arg(long, value_name = "W", help = world_help(), allow_hyphen_values = true)]
    pub world: Option<PathBuf>,
    #[arg(long, value_name = "F", help = features_help(), allow_hyphen_values = true)]
    pub features: Option<String>,
    /// Every live knob's flag, from the knob table (`--alpha`, `--critic-features`, ...).
    #[command(flatten)]
    pub knobs: KnobFlags<RunKnobs>,
    /// Instead of a policy gradient, a value-based learner: sarsa or q-learning (epsilon-greedy
    /// in linear action values w . phi(s, a)); the same as --critic sarsa|q-learning with the
    /// learner's step size 0.1 unless --alpha says. A step is one episode of TD updates, and
    /// each line's return the exact J of the epsilon-greedy policy it was drawn from.
    #[arg(long, value_name = "L", conflicts_with_all = ["critic"], allow_hyphen_values = true)]
    pub learner: Option<String>,
    /// Also print theta, grad (g*), estimate (g_hat) and policy (pi) per step.
    #[arg(long)]
    pub trace: bool,
    /// Print CSV instead: a header, then one row per step with the line's fields in its
    /// order (an empty field for null), as the page's Download CSV writes it.
    #[arg(long, conflicts_with = "trace")]
    pub csv: bool,
    /// Replay a run description (the core's JSON, at most 4 MB).
    #[arg(long, value_name = "FILE", conflicts_with_all = RUN_SETTINGS, allow_hyphen_values = true)]
    pub recipe: Option<PathBuf>,
    /// Replay a permalink: its query string, with or without '?' and the address before it.
    #[arg(long, value_name = "QUERY", conflicts_with_all = RUN_SETTINGS, conflicts_with = "recipe", allow_hyphen_values = true)]
    pub link: Option<String>,
    /// With --link: replay panel N (1 to 4) of the link's side-by-side part
    /// (compare=SETUP,SETUP,...) instead of the page's own simulation.
    #[arg(long, value_name = "N", requires = "link", allow_hyphen_values = true)]
    pub panel: Option<String>,
}

#[derive(Debug, Args)]
#[command(group = clap::ArgGroup::new("at").required(true).args(["theta", "theta_seed"]))]
pub struct EstimateArgs {
    /// The estimator (required) and the knobs an estimate depends on, from the knob table.
    #[command(flatten)]
    pub knobs: KnobFlags<EstimateKnobs>,
    #[arg(long, value_name = "W", help = world_help(), allow_hyphen_values = true)]
    pub world: Option<PathBuf>,
    #[arg(long, value_name = "F", help = features_help(), allow_hyphen_values = true)]
    pub features: Option<String>,
    /// M, how many independent estimates to print (one generator, continued).
    #[arg(long, value_name = "M", required = true, allow_hyphen_values = true)]
    pub samples: String,
    /// theta as JSON in the trace layout (at most 4 MB).
    #[arg(long, value_name = "FILE", allow_hyphen_values = true)]
    pub theta: Option<PathBuf>,
    /// Draw theta ~ N(0, 1) from this seed (printed first as {"theta": ...}).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub theta_seed: Option<String>,
    /// After the estimates, one line {"summary": {samples, mean_alignment,
    /// undefined_alignments, total_variance}}: the mean of cos(g_hat, g*) over the estimates
    /// that have one (norm 0 has none; those are counted) and (1/M) sum |g_hat - mean|^2.
    #[arg(long)]
    pub summary: bool,
}

#[derive(Debug, Args)]
pub struct EpisodeArgs {
    /// The run: a permalink's query string, with or without '?' and the address before it.
    #[arg(
        long,
        value_name = "QUERY",
        required = true,
        allow_hyphen_values = true
    )]
    pub link: String,
    /// The first path's number k (default 0).
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub from: Option<String>,
    /// How many paths to print, k, k + 1, ... (default 1, at most 100000).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub count: Option<String>,
}

#[derive(Debug, Args)]
#[command(group = clap::ArgGroup::new("run").required(true).args(["recipe", "link"]))]
pub struct DescribeArgs {
    /// A run description (the core's JSON, at most 4 MB), as run --recipe reads it.
    #[arg(long, value_name = "FILE", allow_hyphen_values = true)]
    pub recipe: Option<PathBuf>,
    /// A permalink: its query string, with or without '?' and the address before it.
    #[arg(
        long,
        value_name = "QUERY",
        conflicts_with = "recipe",
        allow_hyphen_values = true
    )]
    pub link: Option<String>,
    /// With --link: panel N (1 to 4) of the link's side-by-side part instead.
    #[arg(long, value_name = "N", requires = "link", allow_hyphen_values = true)]
    pub panel: Option<String>,
}

pub enum ParseOutcome {
    /// Help or version was printed; exit with this code.
    Exit(ExitCode),
    /// A usage error, as one line.
    Error(String),
}

/// Parse `std::env::args_os`, folding clap's multi-line errors into one line.
pub fn parse() -> Result<Cli, ParseOutcome> {
    Cli::try_parse().map_err(|e| {
        use clap::error::ErrorKind;
        match e.kind() {
            ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                // A closed pipe (`pglab --help | head -1`) is not an error.
                let _ = e.print();
                ParseOutcome::Exit(ExitCode::SUCCESS)
            }
            // A bare `pglab` is a usage error, in one line like every other.
            ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => ParseOutcome::Error(
                "a command is needed: run, world, estimate, episode or describe (pglab --help explains each)"
                    .into(),
            ),
            _ => ParseOutcome::Error(one_line(&e.render().to_string())),
        }
    })
}

/// Longest message clap may produce for us, after its quoted parts are clipped.
const MAX_LINE: usize = 300;

/// clap's message without the "error:" prefix, tips and usage, on one line, each quoted
/// part clipped (clap quotes what was typed in full).
pub fn one_line(rendered: &str) -> String {
    let line = rendered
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
        .join(" ");
    let line = clip_quoted(&line);
    if line.chars().count() > MAX_LINE {
        let mut t: String = line.chars().take(MAX_LINE).collect();
        t.push('\u{2026}');
        t
    } else {
        line
    }
}

/// Clip every '...' part of a message to the core's quoting length.
fn clip_quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len().min(4 * MAX_LINE));
    let mut rest = s;
    while let Some(open) = rest.find('\'') {
        out.push_str(&rest[..=open]);
        rest = &rest[open + 1..];
        match rest.find('\'') {
            Some(close) => {
                out.push_str(&pglab_core::error::clip(&rest[..close]));
                out.push('\'');
                rest = &rest[close + 1..];
            }
            None => {
                out.push_str(&pglab_core::error::clip(rest));
                return out;
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_parts_are_clipped() {
        let long = "x".repeat(1000);
        let line = one_line(&format!(
            "error: invalid value '{long}' for '--steps <N>'\n\nUsage: pglab\n"
        ));
        assert!(line.len() < 120, "{line}");
        assert!(line.starts_with("invalid value 'xxx"));
        assert!(line.ends_with("for '--steps <N>'"));
        assert_eq!(clip_quoted("a 'b' c 'd"), "a 'b' c 'd");
    }
}
