//! The spread of an estimator: many independent estimates at one theta, summarised, and one
//! run replayed over several seeds, summarised step by step.
//!
//! One definition each, shared by the page (through the wasm layer) and `pglab estimate
//! --summary`:
//!
//! - the **alignment** of an estimate is cos(g_hat, g*) ([`cosine`]); an estimate (or a g*)
//!   of norm 0 has none, and is counted apart;
//! - the **mean alignment** is the mean over the estimates that have one;
//! - the **total variance** is the mean squared distance of the estimates from their mean,
//!   (1 / M) sum_i |g_i - g_bar|^2: the trace of their covariance with divisor M (not M - 1);
//! - a seed **band** is, at each step, the median and the quartiles of J over the seeds, by
//!   linear interpolation between order statistics (position p (n - 1) in the sorted values,
//!   as numpy's default and R's type 7).

use crate::error::{Error, Result};
use crate::estimators::{cosine, reinforce, Critic, Sampler};
use crate::exact::{evaluate, policy_gradient, Evaluation};
use crate::policy::features::Features;
use crate::policy::Policy;
use crate::rng::{generator, Generator};
use crate::settings::{Change, Settings, MAX_SEED};
use crate::simulation::recipe::{Edit, Recipe};
use crate::simulation::{Replay, Simulation};
use crate::world::World;

/// What M estimates at one theta come to.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// M, the number of estimates.
    pub samples: usize,
    /// cos(g_i, g*) for each estimate, in order; `None` where either has norm 0.
    pub alignments: Vec<Option<f64>>,
    /// The mean of the alignments there are (`None` when there is none).
    pub mean_alignment: Option<f64>,
    /// (1 / M) sum_i |g_i - g_bar|^2 (0 for M = 0).
    pub total_variance: f64,
    /// g_bar, the mean estimate (empty for M = 0).
    pub mean: Vec<f64>,
}

impl Summary {
    /// How many estimates have no alignment (norm 0).
    pub fn undefined(&self) -> usize {
        self.alignments.iter().filter(|a| a.is_none()).count()
    }
}

/// Summarise estimates (each as long as `grad`) against the exact gradient g*: an
/// [`Accumulator`] fed each in order, and the alignments one by one.
pub fn summarize(estimates: &[Vec<f64>], grad: &[f64]) -> Summary {
    let mut acc = Accumulator::new(grad);
    let alignments = estimates.iter().map(|g| acc.push(g)).collect();
    Summary {
        samples: acc.samples(),
        alignments,
        mean_alignment: acc.mean_alignment(),
        total_variance: acc.total_variance(),
        mean: acc.mean(),
    }
}

/// Running sums of estimates at one theta: what a [`Summary`] says but the alignments one by
/// one, in the memory of a few estimates however many are pushed (`pglab estimate --summary`
/// over 200,000 estimates keeps no list of them). [`summarize`] is one fed in order.
///
/// The mean is the sum of the estimates over M. The total variance is the sum of squared
/// distances from the mean by Welford's update (each estimate's distance from the mean of
/// those before it, times its distance from the mean with it), over M: a sum of terms that
/// are never negative, so it does not cancel as E|g|^2 - |E g|^2 does when the mean is large
/// against the spread. The update runs on the estimates less the first one (the distances do
/// not change), so the running mean it rounds is of the size of the spread, not of the mean.
#[derive(Debug, Clone)]
pub struct Accumulator {
    grad: Vec<f64>,
    samples: usize,
    undefined: usize,
    alignment_sum: f64,
    sum: Vec<f64>,
    /// The first estimate, which the running mean is taken from.
    shift: Vec<f64>,
    /// The mean of the estimates so far less `shift` (Welford's running mean).
    running: Vec<f64>,
    /// The sum of squared distances from the mean so far (Welford's M2, over every entry).
    squares: f64,
}

impl Accumulator {
    /// No estimates yet, against the exact gradient `grad`.
    pub fn new(grad: &[f64]) -> Self {
        Accumulator {
            grad: grad.to_vec(),
            samples: 0,
            undefined: 0,
            alignment_sum: 0.0,
            sum: vec![0.0; grad.len()],
            shift: vec![0.0; grad.len()],
            running: vec![0.0; grad.len()],
            squares: 0.0,
        }
    }

    /// Add one estimate (as long as `grad`; entries past its length are not read); returns
    /// its alignment cos(g_hat, g*), `None` where either has norm 0.
    pub fn push(&mut self, g: &[f64]) -> Option<f64> {
        if self.samples == 0 {
            for (s, x) in self.shift.iter_mut().zip(g) {
                *s = *x;
            }
        }
        self.samples += 1;
        let n = self.samples as f64;
        let entries = g.iter().zip(&self.shift).zip(&mut self.sum);
        for (((x, s), sum), mean) in entries.zip(&mut self.running) {
            *sum += x;
            let x = x - s;
            let before = x - *mean;
            *mean += before / n;
            self.squares += before * (x - *mean);
        }
        let alignment = cosine(g, &self.grad);
        match alignment {
            Some(a) => self.alignment_sum += a,
            None => self.undefined += 1,
        }
        alignment
    }

    /// M, the number of estimates pushed.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// How many estimates have no alignment (norm 0).
    pub fn undefined(&self) -> usize {
        self.undefined
    }

    /// The mean of the alignments there are (`None` when there is none).
    pub fn mean_alignment(&self) -> Option<f64> {
        let defined = self.samples - self.undefined;
        (defined > 0).then(|| self.alignment_sum / defined as f64)
    }

    /// (1 / M) sum_i |g_i - g_bar|^2 (0 for M = 0).
    pub fn total_variance(&self) -> f64 {
        if self.samples == 0 {
            0.0
        } else {
            self.squares / self.samples as f64
        }
    }

    /// g_bar, the mean estimate (empty for M = 0).
    pub fn mean(&self) -> Vec<f64> {
        if self.samples == 0 {
            return Vec::new();
        }
        let m = self.samples as f64;
        self.sum.iter().map(|s| s / m).collect()
    }
}

/// The settings a run description ends with: its start with every knob change applied.
pub fn settings_at_end(recipe: &Recipe) -> Settings {
    let mut s = recipe.start;
    for (_, edit) in &recipe.changes {
        if let Edit::Set(c) = edit {
            s.apply(*c);
        }
    }
    s
}

/// Independent REINFORCE estimates (`sampled`) at one theta, drawn a few at a time from one
/// generator seeded with the settings' seed, exactly as `pglab estimate --critic sampled`
/// draws them.
#[derive(Debug, Clone)]
pub struct Sampling {
    world: World,
    features: Features,
    policy: Policy,
    eval: Evaluation,
    grad: Vec<f64>,
    settings: Settings,
    rng: Generator,
    estimates: Vec<Vec<f64>>,
}

impl Sampling {
    /// Estimates of `settings.critic` (with its baseline, K, H, seed) at `theta`.
    pub fn new(
        world: World,
        features: Features,
        settings: Settings,
        theta: &[f64],
    ) -> Result<Self> {
        settings.validate()?;
        if theta.iter().any(|x| !x.is_finite()) {
            return Err(Error::NonFinite("theta"));
        }
        let policy = Policy::new(&world, &features, theta)?;
        let eval = evaluate(&world, &policy)?;
        let grad = policy_gradient(&world, &features, &policy, &eval);
        Ok(Sampling {
            world,
            features,
            policy,
            eval,
            grad,
            rng: generator(settings.seed),
            settings,
            estimates: Vec::new(),
        })
    }

    /// REINFORCE (`sampled`) at `theta` in the world and features of `recipe`, with the K,
    /// H, seed and gamma^t weighting it ends with, and the baseline on or off as asked.
    pub fn reinforce(recipe: &Recipe, theta: &[f64], baseline: bool) -> Result<Self> {
        recipe.validate()?;
        let world = World::new(recipe.world.clone())?;
        let features = Features::new(recipe.features, &world);
        let settings = Settings {
            critic: Critic::Sampled,
            baseline,
            ..settings_at_end(recipe)
        };
        Sampling::new(world, features, settings, theta)
    }

    /// Draw up to `n` more estimates; returns how many there are. An estimate that is not
    /// finite is refused (and not kept). Each is [`reinforce`] with all K episodes, the
    /// operations [`estimate`](crate::estimators::estimate) does for `sampled`.
    pub fn sample(&mut self, n: usize) -> Result<usize> {
        let sampler = Sampler {
            world: &self.world,
            features: &self.features,
            policy: &self.policy,
            baseline: self.settings.baseline.then_some(self.eval.v.as_slice()),
        };
        for _ in 0..n {
            let g_hat = reinforce(sampler, self.settings.sample_options(), &mut self.rng);
            if g_hat.iter().any(|x| !x.is_finite()) {
                return Err(Error::NonFinite("an estimate at this theta"));
            }
            self.estimates.push(g_hat);
        }
        Ok(self.estimates.len())
    }

    /// The estimates so far, in the order drawn.
    pub fn estimates(&self) -> &[Vec<f64>] {
        &self.estimates
    }

    /// g* at this theta.
    pub fn gradient(&self) -> &[f64] {
        &self.grad
    }

    /// The settings sampled with.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// [`summarize`] of the estimates so far.
    pub fn summary(&self) -> Summary {
        summarize(&self.estimates, &self.grad)
    }
}

/// Seed `i` of a band: every seed of the description (its start and each seed change) plus
/// `i`, wrapping within 0..=MAX_SEED. Seed 0 is the description itself.
pub(crate) fn shifted_seeds(recipe: &Recipe, i: u64) -> Recipe {
    let shift = |s: u64| (s + i) % (MAX_SEED + 1);
    let mut r = recipe.clone();
    r.start.seed = shift(r.start.seed);
    for (_, edit) in &mut r.changes {
        if let Edit::Set(Change::Seed(s)) = edit {
            *s = shift(*s);
        }
    }
    r
}

/// A run description replayed with several seeds (`shifted_seeds` 0, 1, ...), a few steps
/// at a time, keeping J at every step of each.
#[derive(Debug)]
pub struct SeedRuns {
    runs: Vec<(Simulation, Replay)>,
    /// J of each run at clock 0, 1, ... as far as it has gone.
    returns: Vec<Vec<f64>>,
    steps: u64,
    /// The run being advanced (runs are replayed one after the other).
    current: usize,
}

impl SeedRuns {
    /// Begin `count` replays of `recipe` (no steps taken yet).
    pub fn new(recipe: &Recipe, count: usize) -> Result<Self> {
        let mut runs = Vec::with_capacity(count);
        let mut returns = Vec::with_capacity(count);
        for i in 0..count {
            let (sim, replay) = Simulation::start_replay(&shifted_seeds(recipe, i as u64))?;
            returns.push(vec![sim.ret()]);
            runs.push((sim, replay));
        }
        Ok(SeedRuns {
            runs,
            returns,
            steps: recipe.steps,
            current: 0,
        })
    }

    /// Take up to `max_steps` more steps (over all runs); returns the steps still to take.
    /// A refused step fails, naming nothing but the error (the caller knows the seed).
    pub fn advance(&mut self, max_steps: u64) -> Result<u64> {
        let mut budget = max_steps;
        while budget > 0 && self.current < self.runs.len() {
            let (sim, replay) = &mut self.runs[self.current];
            if replay.remaining(sim.clock()) == 0 {
                self.current += 1;
                continue;
            }
            sim.replay(replay, 1)?;
            self.returns[self.current].push(sim.ret());
            budget -= 1;
        }
        Ok(self.remaining())
    }

    /// Steps still to take over all runs.
    pub fn remaining(&self) -> u64 {
        self.runs
            .iter()
            .map(|(sim, replay)| replay.remaining(sim.clock()))
            .sum()
    }

    /// Steps each run takes in all.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// How many runs.
    pub fn count(&self) -> usize {
        self.runs.len()
    }

    /// J of run `i` at clock 0, 1, ... so far.
    pub fn returns(&self, i: usize) -> &[f64] {
        &self.returns[i]
    }

    /// The band over the clock ticks every run has reached.
    pub fn band(&self) -> Band {
        let n = self.returns.iter().map(Vec::len).min().unwrap_or(0);
        let mut band = Band {
            lower: Vec::with_capacity(n),
            median: Vec::with_capacity(n),
            upper: Vec::with_capacity(n),
        };
        let mut column = Vec::with_capacity(self.returns.len());
        for k in 0..n {
            column.clear();
            column.extend(self.returns.iter().map(|r| r[k]));
            insertion_sort(&mut column);
            band.lower.push(quantile(&column, 0.25));
            band.median.push(quantile(&column, 0.5));
            band.upper.push(quantile(&column, 0.75));
        }
        band
    }
}

/// The quartiles and median of J at each clock tick 0, 1, ...
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Band {
    /// The first quartile.
    pub lower: Vec<f64>,
    /// The median.
    pub median: Vec<f64>,
    /// The third quartile.
    pub upper: Vec<f64>,
}

/// The `p`-quantile of sorted values, interpolating linearly at position p (n - 1); NaN for
/// no values.
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let pos = p * (n - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (pos - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Sort a few values (one per seed) in place, by `f64::total_cmp`. An insertion sort: the
/// standard library's sorts would add kilobytes to the page's wasm for ten numbers.
fn insertion_sort(v: &mut [f64]) {
    for i in 1..v.len() {
        let mut j = i;
        while j > 0 && v[j - 1].total_cmp(&v[j]).is_gt() {
            v.swap(j - 1, j);
            j -= 1;
        }
    }
}
