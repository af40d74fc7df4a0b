//! What a hand's last step found, apart from its state: costs, residuals and the forces its
//! targets asked for.

use crate::skeleton::{TargetForces, WristTargetForces};

use super::StageTimings;

/// What the last step of a [`HandSimulation`](super::HandSimulation) reports. Nothing here
/// feeds the next step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepReport {
    /// What each stage of the last step cost.
    pub timings: StageTimings,
    /// The coupling's fixed-point residual after the last tissue stage (N·m): the largest
    /// difference between the contact torque the equilibrium balanced and the one the tissue
    /// then measured at the solved angles. It falls to zero as a contact comes to rest; a step
    /// in which the tissue was at rest measures nothing and keeps it.
    pub reaction_residual: f64,
    /// What the last drive stage found for the targets.
    pub target_forces: TargetForces,
    /// What the last drive stage found for the wrist's targets.
    pub wrist_target_forces: WristTargetForces,
    /// The largest distance of the last equilibrium's angles from the targets it held (rad,
    /// the moving ones during a transition), over the targeted DOFs; zero without targets.
    pub target_residual: f64,
}
