//! avian3d 0.7 in the same App (feature `avian`): every avian `Collider` is an object for the
//! hands, and the hands push back on dynamic bodies.
//!
//! Three systems, no component to add:
//! - `colliders_to_objects` (`PreUpdate`): each `Collider` gets a [`HandObject`] of its
//!   scaled shape and its avian `Friction` (or the `DefaultFriction`), kept in step when either
//!   changes and removed with the collider.
//! - `bodies_to_global_transforms` (the hands' step, before the objects are read): a root
//!   collider's `GlobalTransform` from avian's `Position` and `Rotation`, which avian has just
//!   stepped but Bevy propagates only in `PostUpdate` — without it the hand would touch a
//!   falling ball where it was a frame ago.
//! - `apply_hand_loads` (`FixedPostUpdate`, in `PhysicsSystems::First`): each avian step,
//!   the hands' last [`HandObjectLoad`] on a collider acts on its `RigidBody::Dynamic` body as
//!   a force at the collider's origin and a torque; kinematic and static bodies only push.
//!
//! - `bone_colliders` (`PreUpdate`): each metacarpal and phalanx gets a kinematic capsule
//!   along it, [`COLLIDER_MARGIN`] wider than the clearance the bones keep from objects. The
//!   rigid contact between a body and the bones is avian's, solved implicitly in its step:
//!   the bones' penalty barriers (10⁴ N/m) fed to a 50 g ball as an explicit force each 10 ms
//!   step are unstable (√(k/m) δ = 4.5 > 2), and the palm pad is too thin to stop a ball
//!   falling 10 cm within a step. So a body rests on the capsules just before the barriers
//!   would engage, and the hand's force on it is the tissue's.
//!
//! The hands step on their own clock (`Time<HandClock>`, 10 ms) after `FixedMain`, avian on
//! `Time<Fixed>` inside it; a load is held between hand steps, so each avian step applies the
//! latest one for its own δ (sample and hold).

use avian3d::prelude::{
    Collider, ColliderOf, DefaultFriction, Forces, Friction as AvianFriction, Position, RigidBody,
    Rotation, WriteRigidBodyForces,
};
use bevy::prelude::*;

use crate::collision::Friction;
use crate::simulation::reaction::BONE_CLEARANCE;
use crate::skeleton::BoneId;

use super::components::Bone;
use super::rig::HandRig;

use super::objects::{HandObject, HandObjectLoad, ObjectShape};

/// Marks a [`HandObject`] made from an avian `Collider`, so it follows the collider.
#[derive(Component, Clone, Copy, Debug, Default, Reflect)]
#[reflect(Component)]
pub struct FromAvianCollider;

/// How much wider than the bones' clearance from objects their avian capsules are (m).
pub const COLLIDER_MARGIN: f64 = 0.5e-3;

/// Marks the kinematic capsule put on a bone (`bone_colliders`): it stops avian's bodies at the
/// hand's bones and is no object for the hands.
#[derive(Component, Clone, Copy, Debug, Default, Reflect)]
#[reflect(Component)]
pub struct BoneCollider;

/// Gives each metacarpal and phalanx bone entity a child with a kinematic capsule collider
/// along it (radius: the bone's plus [`BONE_CLEARANCE`] plus [`COLLIDER_MARGIN`], m). It
/// follows the bone by the transform hierarchy; a rebuilt rig respawns its bones, and with
/// them these.
pub(crate) fn bone_colliders(
    mut commands: Commands,
    bones: Query<(Entity, &Bone, Option<&Children>)>,
    marked: Query<(), With<BoneCollider>>,
    rigs: Query<&HandRig>,
) {
    for (entity, bone, children) in &bones {
        if children.is_some_and(|c| c.iter().any(|e| marked.contains(e))) {
            continue;
        }
        let Ok(rig) = rigs.get(bone.hand) else {
            continue;
        };
        let (radius, length) = match bone.id {
            BoneId::Metacarpal(d) => {
                let m = &rig.model().digit(d).metacarpal;
                (m.radius, m.length)
            }
            BoneId::Phalanx(d, s) => match rig.model().digit(d).phalanges.get(s) {
                Some(p) => (p.radius, p.length),
                None => continue,
            },
            BoneId::Fixed(_) => continue,
        };
        let radius = (radius + BONE_CLEARANCE + COLLIDER_MARGIN) as f32;
        let length = length as f32;
        commands.spawn((
            BoneCollider,
            Name::new("bone collider"),
            RigidBody::Kinematic,
            Collider::capsule_endpoints(radius, Vec3::ZERO, Vec3::X * length),
            Transform::IDENTITY,
            ChildOf(entity),
        ));
    }
}

/// avian's coefficients as ours. avian allows a dynamic coefficient above the static one; a
/// contact then sticks only up to the dynamic one (ours must not exceed the static).
fn friction_of(friction: AvianFriction) -> Friction {
    let dynamic = f64::from(friction.dynamic_coefficient);
    Friction {
        static_coefficient: f64::from(friction.static_coefficient).max(dynamic),
        dynamic_coefficient: dynamic,
    }
}

/// What [`colliders_to_objects`] reads of a collider: its shape, material, body, and the
/// object it already has.
type ColliderItem = (
    Entity,
    Ref<'static, Collider>,
    Option<Ref<'static, AvianFriction>>,
    Option<&'static ColliderOf>,
    Option<&'static mut HandObject>,
    Has<FromAvianCollider>,
);

/// The colliders [`colliders_to_objects`] looks at: new to the hands, or changed; never the
/// hand's own bones.
type ColliderToSync = (
    Without<BoneCollider>,
    Or<(
        Changed<Collider>,
        Changed<AvianFriction>,
        Without<HandObject>,
    )>,
);

/// Root bodies the hands read: avian's pose, and the transform it goes into.
type RootBody = (
    &'static Position,
    &'static Rotation,
    &'static mut GlobalTransform,
);

/// Gives each avian `Collider` a [`HandObject`] and keeps it in step with the collider's shape
/// and friction; removes it when the collider goes. A `HandObject` the user put on the entity
/// is left alone.
pub(crate) fn colliders_to_objects(
    mut commands: Commands,
    default_friction: Option<Res<DefaultFriction>>,
    mut colliders: Query<ColliderItem, ColliderToSync>,
    body_friction: Query<&AvianFriction, With<RigidBody>>,
    orphans: Query<Entity, (With<FromAvianCollider>, Without<Collider>)>,
) {
    let fallback = default_friction.map_or(AvianFriction::default(), |f| f.0);
    for (entity, collider, friction, body, object, ours) in &mut colliders {
        // avian looks a collider's material up on the collider, then on its body.
        let friction_changed = friction.as_ref().is_some_and(|f| f.is_changed());
        let material = friction
            .map(|f| *f)
            .or_else(|| body.and_then(|b| body_friction.get(b.body).ok()).copied());
        let made = || HandObject {
            shape: ObjectShape(collider.shape_scaled().clone()),
            friction: friction_of(material.unwrap_or(fallback)),
        };
        match object {
            None => {
                commands.entity(entity).insert((made(), FromAvianCollider));
            }
            Some(mut object) if ours && (collider.is_changed() || friction_changed) => {
                *object = made();
            }
            Some(_) => {}
        }
    }
    for entity in &orphans {
        commands
            .entity(entity)
            .remove::<(HandObject, HandObjectLoad, FromAvianCollider)>();
    }
}

/// Sets the `GlobalTransform` of each root collider entity from avian's `Position` and
/// `Rotation` (its scale kept), so the hands see avian's bodies where its last step left them.
pub(crate) fn bodies_to_global_transforms(
    mut bodies: Query<RootBody, (With<FromAvianCollider>, Without<ChildOf>)>,
) {
    for (position, rotation, mut global) in &mut bodies {
        let (scale, _, _) = global.to_scale_rotation_translation();
        let fresh = GlobalTransform::from(
            Transform::from_translation(position.0)
                .with_rotation(rotation.0)
                .with_scale(scale),
        );
        if *global != fresh {
            *global = fresh;
        }
    }
}

/// How the hands act on avian's dynamic bodies.
#[derive(Resource, Clone, Copy, Debug, Default, Reflect)]
#[reflect(Resource)]
pub struct HandAvianSettings {
    /// Apply the tissue's [`HandObjectLoad`] to dynamic bodies as a force each avian step.
    /// Off by default: applied explicitly (sampled each 10 ms hand step, held over avian's
    /// steps) the tissue's contact forces, impulsive when a node is caught mid-motion, throw
    /// a light body: a 50 g ball dropped 10 cm onto the open palm left it at 7.8 m/s (test
    /// `a_ball_dropped_10_cm_onto_the_palm_is_stopped_by_its_bones_not_passed_through` with
    /// this on). With it off, bodies meet the hand's bones (kinematic capsules) in avian's
    /// own solver, the tissue deforms around them, and its load is reported, not applied.
    pub apply_tissue_loads: bool,
}

/// Applies each collider's [`HandObjectLoad`] to its dynamic body for this avian step: the
/// force (N) at the collider's origin and the torque (N·m) about it.
pub(crate) fn apply_hand_loads(
    settings: Res<HandAvianSettings>,
    loads: Query<(
        Entity,
        &HandObjectLoad,
        &GlobalTransform,
        Option<&ColliderOf>,
    )>,
    mut bodies: Query<(&RigidBody, Forces)>,
) {
    if !settings.apply_tissue_loads {
        return;
    }
    for (entity, load, transform, body) in &loads {
        if load.contacts == 0 && load.force == Vec3::ZERO && load.torque == Vec3::ZERO {
            continue;
        }
        let body = body.map_or(entity, |b| b.body);
        let Ok((kind, mut forces)) = bodies.get_mut(body) else {
            continue;
        };
        if !kind.is_dynamic() || !load.force.is_finite() || !load.torque.is_finite() {
            continue;
        }
        forces.apply_force_at_point(load.force, transform.translation());
        forces.apply_torque(load.torque);
    }
}
