//! Integrating one mesh over part of a step: as many substeps as its integrator needs to be
//! stable, each re-solved while contacts that pulled let go (the active set), then its volume
//! restored.

use glam::DVec3;

use super::config::{TissueStepOptions, TissueStepStats};
use super::constraint::NodeConstraint;
use super::integrate::{Integrator, IntegratorWorkspace, substep};
use super::part::TissuePart;
use super::springs::stiffest_mode;
use super::volume::VolumeWorkspace;

/// Most re-solves of one substep after contacts that pulled let go.
const ACTIVE_SET_PASSES: usize = 4;

/// Reused buffers of the deformation stage.
#[derive(Default)]
pub(super) struct DeformScratch {
    integrator: IntegratorWorkspace,
    pub(super) volume: VolumeWorkspace,
    modes: Vec<(f64, f64, DVec3)>,
    /// Positions and velocities before a substep the active set may solve again.
    saved: (Vec<DVec3>, Vec<DVec3>),
}

/// Integrates one mesh over `h` (s) under its node constraints, in as many substeps as the
/// integrator needs to be stable, and restores its volume.
pub(super) fn integrate(
    part: &mut TissuePart,
    h: f64,
    options: &TissueStepOptions,
    scratch: &mut DeformScratch,
    stats: &mut TissueStepStats,
) {
    let steps = if options.substeps > 0 {
        options.substeps
    } else if options.integrator == Integrator::ImplicitEuler {
        1
    } else {
        let (w2, g) = stiffest_mode(&part.mesh, &mut scratch.modes);
        let stable = options.integrator.stable_step(w2, g);
        ((h / stable).ceil() as u32).max(1)
    };
    stats.integration_substeps = stats.integration_substeps.max(steps);
    let hs = h / steps as f64;
    part.freed.fill(false);
    for _ in 0..steps {
        // Active set: a contact whose force would pull lets go, and the substep is solved
        // again without it. Pinned contacts (no normal) keep the paper's release rule.
        let active_set = part.constraints.iter().any(NodeConstraint::has_normal);
        if active_set {
            scratch.saved.0.clone_from(&part.mesh.positions);
            scratch.saved.1.clone_from(&part.mesh.velocities);
        }
        for attempt in 0..=ACTIVE_SET_PASSES {
            substep(
                &mut part.mesh,
                &part.constraints,
                options.integrator,
                hs,
                &mut scratch.integrator,
                &mut part.contact_forces,
            );
            stats.solver_iterations = stats
                .solver_iterations
                .max(scratch.integrator.cg_iterations);
            stats.solves += 1;
            stats.solver_iterations_total += scratch.integrator.cg_iterations as u64;
            if !active_set || attempt == ACTIVE_SET_PASSES || !part.release_pulling_contacts() {
                break;
            }
            part.mesh.positions.clone_from(&scratch.saved.0);
            part.mesh.velocities.clone_from(&scratch.saved.1);
        }
    }
    part.restore_free_volume(options, h, &mut scratch.volume);
    part.hold_forces_fresh = false;
}
