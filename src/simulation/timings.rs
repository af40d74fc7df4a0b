//! Wall-clock time of each stage of a step.

use bevy_platform::time::Instant;
use bevy_reflect::Reflect;

/// Wall-clock time the last step of one hand spent in each stage (µs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Reflect)]
pub struct StageTimings {
    /// Drive: the force transition (µs).
    pub drive_us: f64,
    /// Equilibrium and forward kinematics (µs).
    pub equilibrium_us: f64,
    /// Tissue collision: detection, contacts and resolution (µs).
    pub collision_us: f64,
    /// Tissue integration and volume restoration (µs).
    pub deformation_us: f64,
    /// Skin placement over the bones and tissue (µs).
    pub skin_us: f64,
}

impl StageTimings {
    /// The whole step (µs).
    pub fn total_us(&self) -> f64 {
        self.drive_us + self.equilibrium_us + self.collision_us + self.deformation_us + self.skin_us
    }
}

/// Microseconds since `start`. `bevy_platform`'s `Instant` is `std`'s on native targets and
/// works on wasm32, where `std::time::Instant` panics.
pub(crate) fn micros_since(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e6
}
