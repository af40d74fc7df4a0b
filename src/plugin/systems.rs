//! The per-step systems of the skeleton: drive and equilibrium.

use std::time::Instant;

use bevy::prelude::*;

use crate::skeleton::{SolverOptions, pose_hand, solve_hand};

use super::components::{Bone, HandDrive, JointAngles, TendonForces};
use super::error::{HandError, HandInputError};
use super::rig::{HandRig, pose_to_transform};
use super::settings::HandSettings;
use super::stats::{HandStats, HandTimings};

/// Stage 1: start a transition when the target changes, then take one sample of it.
pub(crate) fn drive(
    time: Res<Time>,
    mut timings: ResMut<HandTimings>,
    mut hands: Query<(Entity, &mut TendonForces, &mut HandDrive), With<HandRig>>,
    mut errors: MessageWriter<HandInputError>,
) {
    let start = Instant::now();
    let dt = time.delta_secs_f64();
    for (hand, mut forces, mut drive) in &mut hands {
        if forces.target != *drive.transition.target()
            && let Err(error) = drive.transition.retarget(&forces.target, forces.transition)
        {
            warn!("hand {hand}: {error}; keeping the previous forces");
            errors.write(HandInputError {
                hand,
                error: HandError::Force(error),
            });
            forces.target = *drive.transition.target();
            if !forces.transition.is_finite() || forces.transition < 0.0 {
                forces.transition = drive.transition.duration();
            }
        }
        drive.transition.advance(dt);
    }
    timings.drive_us = start.elapsed().as_secs_f64() * 1e6;
}

/// Stage 2: solve each digit's equilibrium, then place every bone by forward kinematics.
pub(crate) fn equilibrium(
    settings: Res<HandSettings>,
    mut timings: ResMut<HandTimings>,
    mut hands: Query<(
        &mut HandRig,
        &HandDrive,
        &mut JointAngles,
        &mut HandStats,
        Option<&GlobalTransform>,
    )>,
    mut bones: Query<&mut Transform, With<Bone>>,
) {
    let start = Instant::now();
    for (mut rig, drive, mut angles, mut stats, global) in &mut hands {
        let gravity = settings.gravity_enabled.then(|| {
            let to_hand = global.map_or(Quat::IDENTITY, |g| g.rotation().inverse());
            (to_hand * settings.gravity).as_dvec3()
        });
        let options = SolverOptions {
            tolerance: settings.solver_tolerance,
            max_iterations: settings.solver_max_iterations,
            gravity,
        };
        let solution = solve_hand(&rig.model, drive.applied(), &angles.angles, &options);
        angles.angles = solution.angles;
        angles.limit_torque = solution.limit_torque;
        angles.drive_torque = solution.drive_torque;
        stats.solver_iterations = solution.iterations;
        stats.kkt_residual = solution.kkt_residual;
        stats.converged = solution.converged;
        stats.transition_progress = drive.progress();
        stats.steps += 1;

        let rig = &mut *rig;
        rig.previous_poses.clone_from(&rig.poses);
        pose_hand(&rig.model, &solution.angles, &mut rig.poses);
        for (&entity, pose) in rig.bones.iter().zip(&rig.poses) {
            if let Ok(mut transform) = bones.get_mut(entity) {
                // Only bones that moved are marked changed, so propagation skips the rest.
                transform.set_if_neq(pose_to_transform(pose));
            }
        }
    }
    timings.equilibrium_us = start.elapsed().as_secs_f64() * 1e6;
}
