//! Gizmo drawing of joints, limits and tendon torques, and of the tissue's wireframe, springs,
//! prisms and contacts (feature `debug`): what the simulation does inside the skin.
//!
//! ```no_run
//! use bevy::prelude::*;
//! use bevy_hand::debug::{HandDebugPlugin, HandGizmos};
//! use bevy_hand::prelude::*;
//!
//! App::new()
//!     .add_plugins((DefaultPlugins, HandPlugin::default(), HandDebugPlugin))
//!     // The tissue's edges too, besides the joints and contact forces drawn by default.
//!     .insert_resource(HandGizmos { tissue_wireframe: true, ..default() })
//!     .run();
//! ```

use bevy::prelude::*;

use crate::anatomy::JointKind;
use crate::plugin::{Bone, Hand, HandRig, JointAngles};
use crate::skeleton::{BoneId, dof_local_axis, pose_of};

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
    /// Edges of every soft-tissue surface.
    pub tissue_wireframe: bool,
    /// Every soft-tissue spring.
    pub tissue_springs: bool,
    /// The inner edges of the collision prisms (the outer ones are the wireframe).
    pub tissue_prisms: bool,
    /// Nodes resting on another surface this step, with an arrow for the force each took
    /// (5 mm per N).
    pub tissue_contacts: bool,
}

impl Default for HandGizmos {
    fn default() -> Self {
        Self {
            joints: true,
            torques: false,
            torque_scale: 0.2,
            tissue_wireframe: false,
            tissue_springs: false,
            tissue_prisms: false,
            tissue_contacts: true,
        }
    }
}

/// Draws [`HandGizmos`] for every hand.
pub struct HandDebugPlugin;

impl Plugin for HandDebugPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<HandGizmos>()
            .register_type::<HandGizmos>()
            .add_systems(
                PostUpdate,
                (draw_joints, draw_wrist, draw_tissue).after(TransformSystems::Propagate),
            );
    }
}

fn draw_joints(
    settings: Res<HandGizmos>,
    hands: Query<(&Hand, &JointAngles)>,
    bones: Query<(&Bone, &GlobalTransform)>,
    mut gizmos: Gizmos,
) {
    if !settings.joints && !settings.torques {
        return;
    }
    for (bone, global) in &bones {
        let Ok((hand, angles)) = hands.get(bone.hand) else {
            continue;
        };
        // A bone's origin is its proximal joint: a phalanx's MCP or IP, the thumb
        // metacarpal's CMC.
        let (digit_id, joint, segment) = match bone.id {
            BoneId::Phalanx(d, s) => (d, JointKind::Phalangeal, s),
            BoneId::Metacarpal(d) => (d, JointKind::Cmc, 0),
            BoneId::Fixed(_) => continue,
        };
        let digit = hand.model.digit(digit_id);
        let row = digit_id.index();
        let radius = match joint {
            JointKind::Cmc => digit.metacarpal.radius,
            JointKind::Phalangeal => digit.phalanges[segment].radius,
        } as f32;
        let at_this_joint =
            |d: &&crate::anatomy::DofModel| d.kind.joint() == joint && d.segment == segment;
        for dof in digit.dofs.iter().filter(at_this_joint) {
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
                // rotation leaves its own axis fixed (exact for a joint's last DOF: MCP
                // flexion, CMC abduction; the other is drawn in the bone's frame too).
                let axis = global.rotation() * dof_local_axis(dof).as_vec3();
                let torque = angles.drive_torque[row][k] as f32;
                let tip = global.translation() + axis * torque * settings.torque_scale;
                gizmos.arrow(global.translation(), tip, Color::srgb(0.2, 0.4, 1.0));
            }
        }
    }
}

/// The wrist: a sphere at its centre (red while a limit holds it) and its drive torques
/// about its two axes, flexion's on the forearm, deviation's on the palm.
fn draw_wrist(
    settings: Res<HandGizmos>,
    hands: Query<(&HandRig, &JointAngles, &GlobalTransform)>,
    mut gizmos: Gizmos,
) {
    if !settings.joints && !settings.torques {
        return;
    }
    for (rig, angles, forearm) in &hands {
        let Some(wrist) = &rig.model().wrist else {
            continue;
        };
        let side = rig.model().side.z_sign();
        let c = glam::DVec3::from_array(wrist.centre);
        let centre_local = glam::DVec3::new(c.x, c.y, c.z * side).as_vec3();
        let hand = rig.hand_frame(forearm);
        let centre = hand.transform_point(centre_local);
        if settings.joints {
            let held = angles.wrist_limit_torque.iter().any(|&t| t != 0.0);
            let color = if held {
                Color::srgb(0.9, 0.15, 0.1)
            } else {
                Color::srgb(0.1, 0.8, 0.3)
            };
            gizmos.sphere(Isometry3d::from_translation(centre), 0.012, color);
        }
        if settings.torques {
            // Flexion turns about the forearm's −Z, deviation about the palm's −Y; a mirror
            // keeps the flexion axis and flips deviation's (ulnar is −Z on a left hand).
            let axes = [
                forearm.rotation() * Vec3::NEG_Z,
                hand.rotation() * (Vec3::NEG_Y * side as f32),
            ];
            for (axis, torque) in axes.iter().zip(angles.wrist_drive_torque) {
                let tip = centre + *axis * torque as f32 * settings.torque_scale;
                gizmos.arrow(centre, tip, Color::srgb(0.2, 0.4, 1.0));
            }
        }
    }
}

fn draw_tissue(
    settings: Res<HandGizmos>,
    hands: Query<(&HandRig, &GlobalTransform)>,
    mut gizmos: Gizmos,
) {
    if !(settings.tissue_wireframe
        || settings.tissue_springs
        || settings.tissue_prisms
        || settings.tissue_contacts)
    {
        return;
    }
    for (rig, forearm) in &hands {
        let Some(tissue) = &rig.sim.tissue else {
            continue;
        };
        let hand = rig.hand_frame(forearm);
        for (part, surface) in tissue.parts.iter().zip(&tissue.collision.surfaces) {
            let pose = pose_of(&rig.sim.poses, part.bone);
            let to_world = |p: glam::DVec3| hand.transform_point(pose.transform_point(p).as_vec3());
            let m = &part.mesh;
            if settings.tissue_wireframe {
                for t in &m.triangles {
                    let [a, b, c] = t.map(|i| to_world(m.positions[i as usize]));
                    gizmos.linestrip([a, b, c, a], Color::srgb(0.95, 0.7, 0.6));
                }
            }
            if settings.tissue_springs {
                for s in &m.springs {
                    let (a, b) = (
                        to_world(m.positions[s.a as usize]),
                        to_world(m.positions[s.b as usize]),
                    );
                    gizmos.line(a, b, Color::srgba(1.0, 0.9, 0.3, 0.5));
                }
            }
            if settings.tissue_prisms {
                let mut normals = Vec::new();
                m.surface_normals(&mut normals);
                for (i, n) in normals.iter().enumerate() {
                    let p = m.positions[i];
                    gizmos.line(
                        to_world(p),
                        to_world(p - *n * surface.layer.thickness),
                        Color::srgb(0.4, 0.6, 1.0),
                    );
                }
            }
            if settings.tissue_contacts {
                for (i, c) in part.constraints.iter().enumerate() {
                    let crate::tissue::NodeConstraint::Contact { stick, .. } = *c else {
                        continue;
                    };
                    let p = m.positions[i];
                    // Red: held (pinned or by static friction); orange: sliding.
                    let color = if stick {
                        Color::srgb(1.0, 0.1, 0.1)
                    } else {
                        Color::srgb(1.0, 0.6, 0.1)
                    };
                    gizmos.sphere(Isometry3d::from_translation(to_world(p)), 0.0008, color);
                    // The force the contact took in the last integration, 5 mm per newton.
                    let f = part.contact_forces.get(i).copied().unwrap_or_default();
                    gizmos.arrow(to_world(p), to_world(p + f * 0.005), color);
                }
            }
        }
    }
}
