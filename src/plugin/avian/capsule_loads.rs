//! avian's pushes on the bones' capsules, back to the joints: the other half of the two-way
//! coupling. Each avian step sums the contact impulses avian's solver put on every capsule
//! ([`gather_capsule_impulses`]); each hand step turns what its capsules took since the last
//! one into forces on the phalanges ([`capsule_loads_to_hands`]), which the next equilibrium
//! balances ([`PointLoad`]).

use avian3d::prelude::ContactGraph;
use bevy::prelude::*;

use crate::simulation::PointLoad;
use crate::skeleton::{BARRIER_STIFFNESS, BoneId};

use super::super::components::Bone;
use super::super::rig::HandRig;
use super::{BoneCollider, HandAvianSettings};

/// A hand's capsules' contact impulses since its last step, one entry per bone (so the list
/// stays bounded however long the hand goes without a step), and the time they were taken
/// over (s).
#[derive(Component, Default)]
pub(crate) struct CapsuleImpulses {
    pushes: Vec<BonePush>,
    time: f32,
    /// The loads handed to the simulation, reused.
    loads: Vec<PointLoad>,
}

/// One bone's impulses: their sum (N·s, world), and their points (m, world) summed with
/// the impulses' magnitudes as weights.
struct BonePush {
    bone: BoneId,
    impulse: Vec3,
    weighted_point: Vec3,
    weight: f32,
}

/// After each avian step (`PhysicsSystems::Last`): every capsule's contact impulses, summed
/// per contact point into its hand's [`CapsuleImpulses`]. avian's normal impulse acts on the
/// pair's first collider against the manifold normal (which points from the first to the
/// second), on the second along it.
pub(crate) fn gather_capsule_impulses(
    mut commands: Commands,
    settings: Res<HandAvianSettings>,
    time: Res<Time>,
    contacts: Option<Res<ContactGraph>>,
    capsules: Query<(Entity, &BoneCollider)>,
    bones: Query<&Bone>,
    mut hands: Query<Option<&mut CapsuleImpulses>, With<HandRig>>,
) {
    // Without avian's physics plugins there are no contacts.
    let Some(contacts) = contacts.filter(|_| settings.capsule_reaction) else {
        return;
    };
    let dt = time.delta_secs();
    for (capsule, bone) in &capsules {
        let Ok(bone) = bones.get(bone.0) else {
            continue;
        };
        let Ok(impulses) = hands.get_mut(bone.hand) else {
            continue;
        };
        let Some(mut impulses) = impulses else {
            commands
                .entity(bone.hand)
                .insert(CapsuleImpulses::default());
            continue;
        };
        for pair in contacts
            .contact_pairs_with(capsule)
            .filter(|p| p.is_touching())
        {
            let sign = if pair.collider1 == capsule { -1.0 } else { 1.0 };
            for manifold in &pair.manifolds {
                for point in &manifold.points {
                    let impulse = manifold.normal * (sign * point.normal_impulse);
                    let weight = impulse.length();
                    if weight == 0.0 || !weight.is_finite() || !point.point.is_finite() {
                        continue;
                    }
                    let at = point.point * weight;
                    match impulses.pushes.iter_mut().find(|p| p.bone == bone.id) {
                        Some(p) => {
                            p.impulse += impulse;
                            p.weighted_point += at;
                            p.weight += weight;
                        }
                        None => impulses.pushes.push(BonePush {
                            bone: bone.id,
                            impulse,
                            weighted_point: at,
                            weight,
                        }),
                    }
                }
            }
        }
    }
    for impulses in hands.iter_mut().flatten() {
        // Time passes for every hand, touched or not, so a force is averaged over the
        // whole span between its steps.
        impulses.into_inner().time += dt;
    }
}

/// At each hand step, before the equilibrium: the capsules' impulses since the last step
/// as forces on the phalanges (N, hand frame: the mean over the span), each stiff as the
/// bones' barriers so the equilibrium does not overshoot them; they replace the hand's
/// external loads, and none are set while no capsule is touched.
pub(crate) fn capsule_loads_to_hands(
    mut hands: Query<(&mut HandRig, &GlobalTransform, &mut CapsuleImpulses)>,
) {
    for (mut rig, forearm, mut impulses) in &mut hands {
        let impulses = &mut *impulses;
        if impulses.time <= 0.0 {
            continue;
        }
        let frame = rig.hand_frame(forearm);
        let to_hand = frame.affine().inverse();
        impulses.loads.clear();
        for push in &impulses.pushes {
            if !matches!(push.bone, BoneId::Phalanx(..)) {
                continue;
            }
            let force = to_hand.transform_vector3(push.impulse / impulses.time);
            let point = push.weighted_point / push.weight;
            impulses.loads.push(PointLoad {
                bone: push.bone,
                point: to_hand.transform_point3(point).as_dvec3(),
                force: force.as_dvec3(),
                stiffness: BARRIER_STIFFNESS,
            });
        }
        if !(impulses.loads.is_empty() && rig.sim.external_loads().is_empty()) {
            // Checked above: finite points and forces, a finite stiffness.
            let _ = rig.sim.set_external_loads(&impulses.loads);
        }
        impulses.pushes.clear();
        impulses.time = 0.0;
    }
}
