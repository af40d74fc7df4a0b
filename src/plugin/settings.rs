//! The global configuration resource.

use bevy::prelude::*;

use crate::tissue::{CollisionSchedule, ContactModel, Integrator};

/// Simulation settings shared by every hand. Edit it at run time (the viewer's panel does).
#[derive(Resource, Clone, Debug, PartialEq, Reflect)]
#[reflect(Resource)]
pub struct HandSettings {
    /// When `false`, no stage runs.
    pub enabled: bool,
    /// Whether the equilibrium includes the gravity potential of the segment masses. Off by
    /// default, as in the paper.
    pub gravity_enabled: bool,
    /// Gravitational acceleration in world coordinates (m/s²). With the `avian` feature it
    /// follows avian's `Gravity` whenever that changes (`HandAvianSettings::follow_gravity`).
    pub gravity: Vec3,
    /// Equilibrium convergence tolerance, as an angle (rad).
    pub solver_tolerance: f64,
    /// Most Newton iterations per digit per step.
    pub solver_max_iterations: u32,
    /// The soft-tissue integrator.
    pub integrator: Integrator,
    /// Tissue integration substeps per collision substep, or 0 to choose them from the
    /// stiffest-mode estimate so the integrator is stable at any δ.
    pub tissue_substeps: u32,
    /// How a tissue step schedules collision and deformation.
    pub tissue_schedule: CollisionSchedule,
    /// How resting tissue contacts hold their nodes.
    pub tissue_contact_model: ContactModel,
    /// The tissue's contact forces act on the joints, and rigid objects stop the bones
    /// ([`HandOptions::reaction`](crate::simulation::HandOptions::reaction)). On by
    /// default; off is the paper's step.
    pub tissue_reaction: bool,
    /// Step hands in parallel on Bevy's compute pool (the default); `false` steps them one
    /// after another. The results are the same bit for bit either way.
    pub parallel: bool,
}

impl Default for HandSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            gravity_enabled: false,
            gravity: Vec3::new(0.0, -9.81, 0.0),
            solver_tolerance: 1e-10,
            solver_max_iterations: 50,
            integrator: Integrator::default(),
            tissue_substeps: 0,
            tissue_schedule: CollisionSchedule::Swept,
            tissue_contact_model: ContactModel::Pinned,
            tissue_reaction: true,
            parallel: true,
        }
    }
}
