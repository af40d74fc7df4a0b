//! The per-step systems of the skeleton: drive and equilibrium. Each calls one stage method of
//! the hand's [`HandSimulation`](crate::simulation::HandSimulation).

use bevy::prelude::*;

use crate::simulation::is_step;
use crate::skeleton::SolverOptions;

use super::components::{Bone, HandDrive, JointAngles, JointTargets, Palm, TendonForces};
use super::error::{HandError, HandInputError};
use super::rig::{HandRig, pose_to_transform};
use super::settings::HandSettings;
use super::stats::{HandStats, HandTimings};

/// What the drive stage reads and writes of each hand.
type DriveData = (
    Entity,
    &'static mut HandRig,
    &'static mut TendonForces,
    &'static mut HandDrive,
    &'static mut HandTimings,
    Option<Ref<'static, JointTargets>>,
);

/// Stage 1: turn joint targets into forces, or start a transition when the force target
/// changes; then take one sample of it. Serial: it is a few dozen floats per hand, and
/// rejected input is written as messages.
pub(crate) fn drive(
    time: Res<Time>,
    mut hands: Query<DriveData>,
    mut errors: MessageWriter<HandInputError>,
) {
    let dt = time.delta_secs_f64();
    if !is_step(dt) {
        return;
    }
    for (hand, mut rig, mut forces, mut drive, mut timings, targets) in &mut hands {
        let HandRig {
            sim,
            targets_rejected,
            ..
        } = &mut *rig;
        match &targets {
            // Changed, or the simulation was rebuilt without them (once per rejection).
            Some(t) if t.is_changed() || (sim.targets().is_none() && !*targets_rejected) => {
                *targets_rejected = false;
                if let Err(error) = sim.move_to_targets(t.angles, t.transition) {
                    warn!("hand {hand}: {error}; keeping the previous targets");
                    errors.write(HandInputError {
                        hand,
                        error: HandError::Target(error),
                    });
                    *targets_rejected = true;
                }
            }
            None if sim.targets().is_some() => {
                // Removed: the forces stay where the targets left them.
                let _ = sim.set_targets(None);
            }
            _ => {}
        }
        if sim.targets().is_none()
            && (forces.target != *sim.drive.target() || forces.wrist != *sim.drive.wrist_target())
            && let Err(error) =
                sim.drive
                    .retarget_with_wrist(&forces.target, &forces.wrist, forces.transition)
        {
            warn!("hand {hand}: {error}; keeping the previous forces");
            errors.write(HandInputError {
                hand,
                error: HandError::Force(error),
            });
            forces.target = *sim.drive.target();
            forces.wrist = *sim.drive.wrist_target();
            if !forces.transition.is_finite() || forces.transition < 0.0 {
                forces.transition = sim.drive.duration();
            }
        }
        sim.drive(dt);
        if sim.targets().is_some()
            && (forces.target != *sim.drive.target() || forces.wrist != *sim.drive.wrist_target())
        {
            // The forces the targets take, for the panel and for after they are removed.
            forces.target = *sim.drive.target();
            forces.wrist = *sim.drive.wrist_target();
        }
        drive.transition.clone_from(&sim.drive);
        timings.drive_us = sim.report.timings.drive_us;
    }
}

type EquilibriumData = (
    &'static mut HandRig,
    &'static mut JointAngles,
    &'static mut HandStats,
    &'static mut HandTimings,
    Option<&'static GlobalTransform>,
);
type EquilibriumItem<'w, 's> = bevy::ecs::query::QueryItem<'w, 's, EquilibriumData>;

/// Stage 2: solve each hand's equilibrium and place its bones, hands in parallel (see
/// [`HandSettings::parallel`]).
pub(crate) fn equilibrium(
    time: Res<Time>,
    settings: Res<HandSettings>,
    mut hands: Query<EquilibriumData>,
) {
    if !is_step(time.delta_secs_f64()) {
        return;
    }
    let solve = |(mut rig, mut angles, mut stats, mut timings, global): EquilibriumItem| {
        // In the forearm frame: the simulation turns it into the hand frame at the wrist.
        let gravity = settings.gravity_enabled.then(|| {
            let to_forearm = global.map_or(Quat::IDENTITY, |g| g.rotation().inverse());
            (to_forearm * settings.gravity).as_dvec3()
        });
        let sim = &mut rig.sim;
        // Free soft bodies fall under the world's gravity whether or not the digits weigh.
        let to_forearm = global.map_or(Quat::IDENTITY, |g| g.rotation().inverse());
        sim.options.free_body_gravity = Some((to_forearm * settings.gravity).as_dvec3());
        sim.options.reaction = settings.tissue_reaction;
        sim.options.solver = SolverOptions {
            tolerance: settings.solver_tolerance,
            max_iterations: settings.solver_max_iterations,
            gravity,
        };
        let solution = sim.equilibrium();
        angles.angles = solution.angles;
        angles.limit_torque = solution.limit_torque;
        angles.drive_torque = solution.drive_torque;
        angles.contact_torque = solution.contact_torque;
        angles.wrist = sim.wrist.angles;
        angles.wrist_limit_torque = sim.wrist.limit_torque;
        angles.wrist_drive_torque = sim.wrist.drive_torque;
        stats.solver_iterations = solution.iterations;
        stats.kkt_residual = solution.kkt_residual;
        stats.converged = solution.converged;
        stats.target_residual = sim.report.target_residual;
        stats.transition_progress = sim.drive.progress();
        stats.steps += 1;
        timings.equilibrium_us = sim.report.timings.equilibrium_us;
    };
    if settings.parallel {
        hands.par_iter_mut().for_each(solve);
    } else {
        hands.iter_mut().for_each(solve);
    }
}

/// Stage 2, after the solve: the bone entities take their poses. Only bones that moved are
/// marked changed, so transform propagation skips the rest.
pub(crate) fn place_bones(
    hands: Query<&HandRig>,
    mut bones: Query<&mut Transform, (With<Bone>, Without<Palm>)>,
    mut palms: Query<&mut Transform, With<Palm>>,
) {
    for rig in &hands {
        if let Ok(mut transform) = palms.get_mut(rig.palm) {
            transform.set_if_neq(pose_to_transform(&rig.sim.palm));
        }
        for (&entity, pose) in rig.bones.iter().zip(&rig.sim.poses) {
            if let Ok(mut transform) = bones.get_mut(entity) {
                transform.set_if_neq(pose_to_transform(pose));
            }
        }
    }
}
