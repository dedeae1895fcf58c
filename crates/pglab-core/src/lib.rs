//! # pglab-core
//!
//! The mathematics of Sutton, McAllester, Singh and Mansour, "Policy Gradient Methods for
//! Reinforcement Learning with Function Approximation", solved exactly on a gridworld.
//!
//! A linear Gibbs policy pi(a|s) = softmax_a(theta . phi(s, a)) over a feature set (tabular,
//! rows and columns, coordinates, or one aliased state) is evaluated exactly at every step
//! (V, Q, A and the discounted visitation d by a banded linear solve on small worlds and a
//! sparse LU on large ones) and stepped with one
//! estimator: the true gradient (Theorem 1), a compatible critic (Theorem 2: the same step,
//! however wrong the critic is), an incompatible or unweighted critic (biased), the natural
//! gradient, or sampled returns (REINFORCE). A [`Recipe`] describes a run and replays it.
//!
//! Pure: no I/O, no clock, no OS entropy; it builds for `wasm32-unknown-unknown`.
//!
//! ```
//! use pglab_core::Simulation;
//!
//! let mut sim = Simulation::from_preset("true-gradient", None).unwrap();
//! let start = sim.ret();
//! sim.run(50).unwrap();
//! assert!(sim.ret() > start);
//! // The true gradient's step is aligned with itself.
//! assert!((sim.last_record().unwrap().alignment.unwrap() - 1.0).abs() < 1e-12);
//! ```
#![deny(missing_docs)]
#![cfg_attr(test, allow(clippy::unwrap_used))]

// The layers, lowest first; a module uses only its own layer's and those below (checked by
// tests/tests/layers.rs, with no import cycle).
pub mod error;
pub mod history;
pub mod linalg;
pub mod rng;
pub mod text;

pub mod world;

pub mod policy;

pub mod exact;

pub mod estimators;

pub mod settings;

pub mod simulation;

pub mod instruments;

pub use error::{Error, Result};
pub use estimators::{Critic, Episodes, Estimate, Oracle, SampleOptions, Sampler};
pub use exact::critic::{CriticBasis, CriticFit};
pub use exact::{evaluate, evaluate_with, optimal_return, policy_gradient, Evaluation, Method};
pub use instruments::class_best::{class_best, AscentOptions, ClassBest, Found, PolicyClass};
pub use policy::features::{FeatureSet, Features};
pub use policy::Policy;
pub use settings::preset::{preset, Preset, PRESETS, PRESET_NAMES};
pub use settings::{Change, Knob, Schedule, Settings, KNOBS};
pub use simulation::recipe::{Edit, LinkRead, Recipe};
pub use simulation::{
    Event, EventKind, LastStep, Progress, Replay, Simulation, StepRecord, StepReport, StoppedAfter,
    Within, CHECKPOINT_EVERY, MAX_SEGMENTS,
};
pub use world::{Action, Cell, CellKind, Terminal, World, WorldSpec, ACTIONS, N_ACTIONS};
