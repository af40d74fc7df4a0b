//! Gizmo drawing of joints, limits and tendon torques (feature `debug`).

use bevy::prelude::*;

use crate::plugin::{Bone, Hand, JointAngles, Phalanx};
use crate::skeleton::local_axis;

/// What [`HandDebugPlugin`] draws.
#[derive(Resource, Clone, Debug, PartialEq, Reflect)]
#[reflect(Resource)]
pub struct HandGizmos {
    /// A sphere at each joint centre: green when free, red when a limit holds it.
    pub joints: bool,
    /// Each DOF axis, with length proportional to its net tendon torque.
    pub torques: bool,
    /// Axis length per N·m of torque (m/(N·m)).
    pub torque_scale: f32,
}

impl Default for HandGizmos {
    fn default() -> Self {
        Self {
            joints: true,
            torques: false,
            torque_scale: 0.2,
        }
    }
}

/// Draws [`HandGizmos`] for every hand.
pub struct HandDebugPlugin;

impl Plugin for HandDebugPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<HandGizmos>()
            .register_type::<HandGizmos>()
            .add_systems(PostUpdate, draw_joints.after(TransformSystems::Propagate));
    }
}

fn draw_joints(
    settings: Res<HandGizmos>,
    hands: Query<(&Hand, &JointAngles)>,
    bones: Query<(&Bone, &Phalanx, &GlobalTransform)>,
    mut gizmos: Gizmos,
) {
    if !settings.joints && !settings.torques {
        return;
    }
    for (bone, phalanx, global) in &bones {
        let Ok((hand, angles)) = hands.get(bone.hand) else {
            continue;
        };
        let digit = hand.model.digit(phalanx.digit);
        let row = phalanx.digit.index();
        let radius = digit.phalanges[phalanx.segment].radius as f32;
        for dof in digit.dofs.iter().filter(|d| d.segment == phalanx.segment) {
            let k = dof.kind.index();
            let at_limit = angles.limit_torque[row][k] != 0.0;
            if settings.joints {
                let color = if at_limit {
                    Color::srgb(0.9, 0.15, 0.1)
                } else {
                    Color::srgb(0.1, 0.8, 0.3)
                };
                gizmos.sphere(
                    Isometry3d::from_translation(global.translation()),
                    radius * 1.2,
                    color,
                );
            }
            if settings.torques {
                // The axis in the bone's own frame equals the axis before the rotation, since a
                // rotation leaves its own axis fixed.
                let axis = global.rotation() * local_axis(dof.kind.axis()).as_vec3();
                let torque = angles.drive_torque[row][k] as f32;
                let tip = global.translation() + axis * torque * settings.torque_scale;
                gizmos.arrow(global.translation(), tip, Color::srgb(0.2, 0.4, 1.0));
            }
        }
    }
}
