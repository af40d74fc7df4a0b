//! Per-hand statistics and stage timings.

use bevy::prelude::*;

use crate::tissue::TissueStepStats;

/// What the last step of one hand cost and how well it converged.
#[derive(Component, Clone, Debug, Default, PartialEq, Reflect)]
#[reflect(Component)]
pub struct HandStats {
    /// Newton iterations of the equilibrium solve, summed over digits.
    pub solver_iterations: u32,
    /// Largest KKT residual of the equilibrium (N·m).
    pub kkt_residual: f64,
    /// Whether every digit met the solver tolerance.
    pub converged: bool,
    /// The contact coupling's fixed-point residual after the last tissue step (N·m): how far
    /// the contact torque the equilibrium balanced is from the one the tissue then measured.
    pub reaction_residual: f64,
    /// How far the hand stands from its [`JointTargets`](super::JointTargets) after the last
    /// equilibrium (rad, the largest over the targeted DOFs); zero without targets.
    pub target_residual: f64,
    /// Fraction of the current force transition done, in [0, 1].
    pub transition_progress: f64,
    /// Fixed steps simulated so far.
    pub steps: u64,
    /// What the last soft-tissue step did (zero for a hand without tissue).
    pub tissue: TissueStepStats,
    /// Surface triangles of the soft tissue (0 for a hand without tissue).
    pub tissue_triangles: usize,
    /// Triangles of the skin (0 for a hand without skin).
    pub skin_triangles: usize,
}

/// Wall-clock time of each stage of this hand's last step (µs), on the [`Hand`](super::Hand)
/// entity. Hands step in parallel, so each keeps its own; the diagnostics sum them.
#[derive(Component, Clone, Debug, Default, PartialEq, Reflect)]
#[reflect(Component)]
pub struct HandTimings {
    /// Drive: force transitions (µs).
    pub drive_us: f64,
    /// Equilibrium, forward kinematics and bone transforms (µs).
    pub equilibrium_us: f64,
    /// Tissue collision detection and resolution (µs).
    pub collision_us: f64,
    /// Tissue integration and volume restoration (µs).
    pub deformation_us: f64,
    /// Skin update from bones and tissue (µs).
    pub skin_us: f64,
    /// Writing deformed tissue vertices into meshes (µs).
    pub upload_us: f64,
    /// Writing deformed skin vertices into meshes (µs).
    pub skin_upload_us: f64,
}

impl HandTimings {
    /// The simulation stages of the step, without the uploads (µs).
    pub fn step_us(&self) -> f64 {
        self.drive_us + self.equilibrium_us + self.collision_us + self.deformation_us + self.skin_us
    }
}
