//! # pglab-core
//!
//! The mathematics of Sutton, McAllester, Singh and Mansour, "Policy Gradient Methods for
//! Reinforcement Learning with Function Approximation", solved exactly on a gridworld.
//!
//! A tabular softmax policy pi(a|s) = softmax(theta[s, .]) is evaluated exactly at every step
//! (V, Q, A and the discounted visitation d by a banded linear solve) and stepped with one of
//! four estimators: the true gradient (Theorem 1), a compatible critic (Theorem 2: the same
//! step), an incompatible critic (biased) or sampled returns (REINFORCE).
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

pub mod critic;
pub mod error;
pub mod estimators;
pub mod exact;
pub mod history;
pub mod linalg;
pub mod policy;
pub mod preset;
pub mod recipe;
pub mod rng;
pub mod settings;
pub mod simulation;
pub mod world;

pub use error::{Error, Result};
pub use estimators::{Critic, Estimate, Exact, SampleOptions};
pub use exact::{evaluate, optimal_return, policy_gradient, Evaluation};
pub use policy::Policy;
pub use preset::{preset, Preset, PRESETS, PRESET_NAMES};
pub use recipe::{Change, Recipe};
pub use settings::Settings;
pub use simulation::{Event, EventKind, Simulation, StepRecord, StepReport};
pub use world::{Action, Cell, CellKind, World, WorldSpec, ACTIONS, N_ACTIONS};
