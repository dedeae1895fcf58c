//! "Show an episode": one path drawn from the start under the policy of the step shown, as
//! plain data for the page to animate (the core's [`core::trajectory`], whose JSON `pglab
//! episode` prints too). The path has a generator of its own, so the run (its episode
//! stream, theta, history and link) is untouched.

use pglab_core as core;

use crate::view::CoreJson;

/// The `shown`-th path shown of `sim` (0 first), as [`core::trajectory::Trajectory::to_value`]
/// writes it.
pub(crate) fn of(sim: &core::Simulation, shown: u64) -> CoreJson {
    CoreJson(core::trajectory::shown(sim, shown).to_value(sim.world()))
}
