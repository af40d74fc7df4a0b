//! avian3d 0.7 in the same App (feature `avian`, plugin [`HandAvianPlugin`]): every avian
//! `Collider` but a `Sensor` is an object for the hands, the hands' bones are kinematic bodies
//! for avian, and the tissue's contact force acts on dynamic bodies.
//!
//! ```no_run
//! use avian3d::prelude::*;
//! use bevy::prelude::*;
//! use bevy_hand::prelude::*;
//!
//! App::new()
//!     .add_plugins((DefaultPlugins, PhysicsPlugins::default()))
//!     .add_plugins((HandPlugin::default(), HandAvianPlugin))
//!     .add_systems(Startup, |mut commands: Commands| {
//!         // Palm up (the hand frame's −Y to the sky), and a 40 mm ball dropped onto the palm:
//!         // the bones and the tissue stop it, and the hand's force acts on it.
//!         let palm_up = Quat::from_rotation_x(std::f32::consts::PI);
//!         commands.spawn((Hand::default(), HandTissue::default(), Transform::from_rotation(palm_up)));
//!         commands.spawn((
//!             RigidBody::Dynamic,
//!             Collider::sphere(0.02),
//!             Transform::from_xyz(0.05, 0.06, 0.0),
//!         ));
//!     })
//!     .run();
//! ```
//!
//! The README's avian example is the same scene run headless, with a check that the ball
//! stays in the palm.
//!
//! No component to add: the plugin is all. In `PreUpdate`:
//! - `gravity_from_avian`: the hands' `HandSettings::gravity` follows avian's `Gravity`.
//! - `colliders_to_objects`: each `Collider` gets a [`HandObject`] of its scaled shape and
//!   its avian `Friction` (or the `DefaultFriction`), kept in step when either changes and
//!   removed with the collider. A `Sensor` (a trigger volume) gets none: the hand passes
//!   through it, as avian's bodies do; nor does a collider whose `CollisionLayers` do not
//!   interact with [`HandAvianSettings::layers`], which the bones' capsules carry.
//! - `bone_colliders`: each metacarpal and phalanx gets a kinematic capsule along it
//!   ([`BoneCollider`]), [`CAPSULE_INSET`] inside the clearance the bones keep from
//!   objects. The rigid contact between a body and the bones is avian's, solved implicitly in
//!   its step: the bones' penalty barriers (10⁴ N/m) fed to a 50 g ball as an explicit force
//!   each 10 ms step are unstable (√(k/m) δ = 4.5 > 2), and the palm pad is too thin to stop
//!   a ball falling 10 cm within a step.
//!
//! In the hands' step, before the objects are read, `bodies_to_global_transforms`: a root
//! collider's `GlobalTransform` from avian's `Position` and `Rotation`, which avian has just
//! stepped but Bevy propagates only in `PostUpdate` — without it the hand would touch a
//! falling ball where it was a frame ago — moved on by its velocities from avian's last
//! step ([`AvianStepTime`]) to the hands' step time. And, in `HandSystems::Drive`,
//! `capsule_loads_to_hands`: the capsules' impulses since the last hand step, averaged over
//! it, as forces on the phalanges ([`PointLoad`](crate::simulation::PointLoad)s, stiff as
//! the bones' barriers) that the next equilibrium balances
//! ([`HandAvianSettings::capsule_reaction`]): a body that gets through the pulp to a bone
//! within a step moves the finger.
//!
//! In each avian step (`FixedPostUpdate`, `PhysicsSystems::First`), in order:
//! - `bodies_back_to_avian_poses`: those `GlobalTransform`s back to avian's poses, which
//!   avian would otherwise take for the user moving the bodies;
//! - `track_hand_frames`: each hand's frame now and at the last avian step
//!   ([`HandAvianFrame`]);
//! - `drive_bone_colliders`: the capsules follow their bones, the hand's own motion as
//!   velocity (friction carries what it holds), the fingers' as displacement;
//! - `apply_hand_loads`: the hands' last [`HandObjectLoad`] on a dynamic body (the tissue's
//!   contacts and the bones' barriers; the capsules sit inside the barriers), as a force and
//!   torque, linearly implicit in the load's stiffness and damping
//!   ([`HandAvianSettings::apply_tissue_loads`]);
//! - and last (`PhysicsSystems::Last`), `note_avian_step`: the step's time
//!   ([`AvianStepTime`]); and `gather_capsule_impulses`: the contact impulses avian's solver
//!   put on each bone's capsule, summed per bone for its hand.
//!
//! The hands step on their own clock (`Time<HandClock>`, 10 ms), avian on `Time<Fixed>`; in
//! each fixed step the hands first step up to the fixed clock's time (`FixedFirst`), then
//! avian steps (`FixedPostUpdate`), so the two interleave whatever the frame rate; a load is
//! held between hand steps, so each avian step applies the latest one for its own δ (sample
//! and hold). At startup `step_avian_with_hands` sets the fixed clock to the hands' δ
//! ([`HandAvianSettings::step_avian_with_hands`]), so that each avian step follows exactly
//! one hand step: against Bevy's default 64 Hz the sample and hold across the two clocks
//! lets a carried object slip several times further.

use avian3d::prelude::{
    AngularVelocity, Collider, ColliderOf, CollisionLayers, ComputedCenterOfMass, DefaultFriction,
    Friction as AvianFriction, Gravity, LinearVelocity, Physics, Position, RigidBody, Rotation,
    Sensor,
};

use bevy::prelude::*;

use crate::contact::Friction;
use crate::simulation::reaction::BONE_CLEARANCE;
use crate::skeleton::BoneId;

use super::components::Bone;
use super::rig::HandRig;

use super::objects::{HandObject, HandObjectLoad, ObjectShape};

mod capsule_loads;
mod loads;
mod plugin;
mod shared;
mod sync;

pub(crate) use capsule_loads::{capsule_loads_to_hands, gather_capsule_impulses};
pub use loads::HandAvianSettings;
pub(crate) use loads::{apply_hand_loads, step_avian_with_hands};
pub use plugin::HandAvianPlugin;
pub use shared::{FromAvianCollider, HandAvianFrame};
use shared::{angular_velocity, physics_step};
pub use sync::AvianStepTime;
pub(crate) use sync::{bodies_back_to_avian_poses, bodies_to_global_transforms, note_avian_step};

/// How far inside the bones' clearance from objects their avian capsules are (m). The bones
/// stop at a body by their barriers (the equilibrium's, `BONE_CLEARANCE` from it), and the
/// barriers' push reaches the body with the tissue's (`apply_hand_loads`); the capsules are
/// the hard stop behind them, for what the 10 ms steps of the hand are too slow to catch (a
/// falling body). Outside the clearance (as when they were a body's only contact with the
/// hand) they would make the barriers' contact a second time.
pub const CAPSULE_INSET: f64 = 1.0e-3;

/// The kinematic capsule put on a bone (`bone_colliders`), naming the bone: it stops avian's
/// bodies at the hand's bones and is no object for the hands. A root entity, moved by its
/// velocity toward the bone each avian step (`drive_bone_colliders`), so avian's contacts see
/// the bone's motion; it is despawned with its bone.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Reflect)]
#[reflect(Component, PartialEq, Debug)]
#[relationship(relationship_target = BoneColliders)]
pub struct BoneCollider(#[entities] pub Entity);

/// The capsule of a bone entity ([`BoneCollider`]).
#[derive(Component, Debug, Default, PartialEq, Eq, Reflect)]
#[reflect(Component, Default)]
#[relationship_target(relationship = BoneCollider, linked_spawn)]
pub struct BoneColliders(Vec<Entity>);

/// How far a bone may move in one avian step before its capsule is put there rather than
/// moved (m): a rebuilt or teleported hand, not a motion.
pub const TELEPORT_DISTANCE: f32 = 0.05;

/// A hand's frame in the world now: computed, not the lagging propagated transform.
fn hand_frame_now(rig: &HandRig, forearm: &GlobalTransform) -> Option<Transform> {
    let frame = rig
        .hand_frame(forearm)
        .compute_transform()
        .with_scale(Vec3::ONE);
    (frame.translation.is_finite() && frame.rotation.is_finite()).then_some(frame)
}

/// A bone's pose in its hand's frame.
fn bone_in_hand(bone: &Bone, rig: &HandRig) -> Option<Transform> {
    let pose = super::rig::pose_to_transform(rig.sim.poses.get(bone.index)?);
    (pose.translation.is_finite() && pose.rotation.is_finite()).then_some(pose)
}

/// Each avian step, first: every hand's [`HandAvianFrame`] moves on (inserted on its first
/// step, at rest).
pub(crate) fn track_hand_frames(
    mut commands: Commands,
    mut hands: Query<(
        Entity,
        &HandRig,
        &GlobalTransform,
        Option<&mut HandAvianFrame>,
    )>,
) {
    for (entity, rig, forearm, frame) in &mut hands {
        let Some(now) = hand_frame_now(rig, forearm) else {
            continue;
        };
        match frame {
            Some(mut frame) => {
                frame.previous = frame.current;
                frame.current = now;
            }
            None => {
                commands.entity(entity).insert(HandAvianFrame {
                    previous: now,
                    current: now,
                });
            }
        }
    }
}

/// Gives each metacarpal and phalanx bone entity a kinematic capsule collider along it
/// (radius: the bone's plus [`BONE_CLEARANCE`] less [`CAPSULE_INSET`], m), placed where the
/// bone is, on the hands' [`HandAvianSettings::layers`]. A rebuilt rig respawns its bones,
/// and with them these.
pub(crate) fn bone_colliders(
    mut commands: Commands,
    avian: Res<HandAvianSettings>,
    bones: Query<(Entity, &Bone), Without<BoneColliders>>,
    capsules: Query<Entity, With<BoneCollider>>,
    rigs: Query<(&HandRig, &GlobalTransform)>,
) {
    if avian.is_changed() {
        for capsule in &capsules {
            commands.entity(capsule).insert(avian.layers);
        }
    }
    for (entity, bone) in &bones {
        let Ok((rig, forearm)) = rigs.get(bone.hand) else {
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
        let (Some(frame), Some(local)) = (hand_frame_now(rig, forearm), bone_in_hand(bone, rig))
        else {
            continue;
        };
        let radius = (radius + BONE_CLEARANCE - CAPSULE_INSET) as f32;
        let length = length as f32;
        commands.spawn((
            BoneCollider(entity),
            Name::new("bone collider"),
            RigidBody::Kinematic,
            Collider::capsule_endpoints(radius, Vec3::ZERO, Vec3::X * length),
            avian.layers,
            frame * local,
        ));
    }
}

/// What [`drive_bone_colliders`] moves: a capsule's bone, pose, velocities and centre of
/// mass.
type CapsuleItem = (
    &'static BoneCollider,
    &'static mut Position,
    &'static mut Rotation,
    &'static mut LinearVelocity,
    &'static mut AngularVelocity,
    &'static ComputedCenterOfMass,
);

/// Moves each bone capsule for this avian step. The hand's motion as a whole (the `Hand`
/// entity's transform and the wrist: its [`HandAvianFrame`]) reaches avian as velocity
/// (m/s, rad/s), so friction carries a held body when the hand moves or turns. The fingers'
/// motion in that frame is a displacement: the capsule is put where the bone now is in the
/// frame as it was, then moved with the frame. The equilibrium is quasi-static, with no
/// inertia: a closing fingertip jumps at up to 2 m/s, and given as a kinematic
/// (infinite-mass) velocity it struck a 100 g ball lying in the palm off the hand (this
/// system's first version); displaced, it presses the body out by avian's depenetration
/// instead. A capsule farther than [`TELEPORT_DISTANCE`] from its target is put there with
/// no velocity.
pub(crate) fn drive_bone_colliders(
    time: Res<Time>,
    physics: Option<Res<Time<Physics>>>,
    bones: Query<&Bone>,
    rigs: Query<(&HandRig, &HandAvianFrame)>,
    mut capsules: Query<CapsuleItem>,
) {
    let dt = physics_step(&time, physics.as_deref());
    if dt <= 0.0 {
        return;
    }
    for (capsule, mut position, mut rotation, mut linear, mut angular, com) in &mut capsules {
        let Some((local, frame)) = bones.get(capsule.0).ok().and_then(|bone| {
            let (rig, frame) = rigs.get(bone.hand).ok()?;
            Some((bone_in_hand(bone, rig)?, frame))
        }) else {
            continue;
        };
        let start = frame.previous * local;
        let target = frame.current * local;
        // Written only when they change: avian's change detection wakes what they touch.
        let jump = target.translation.distance(start.translation) > TELEPORT_DISTANCE;
        let placed = if jump { target } else { start };
        position.set_if_neq(Position(placed.translation));
        rotation.set_if_neq(Rotation(placed.rotation));
        let (mut v, mut w) = (Vec3::ZERO, Vec3::ZERO);
        if !jump {
            w = angular_velocity(start.rotation, target.rotation, dt);
            // avian's linear velocity is its centre of mass's.
            let centre = |pose: &Transform| pose.transform_point(com.0);
            v = (centre(&target) - centre(&start)) / dt;
        }
        linear.set_if_neq(LinearVelocity(v));
        angular.set_if_neq(AngularVelocity(w));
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

/// The hands' gravity is avian's: [`HandSettings::gravity`](crate::plugin::HandSettings::gravity)
/// follows avian's `Gravity` whenever that changes, so one setting moves both, unless
/// [`HandAvianSettings::follow_gravity`] is off.
pub(crate) fn gravity_from_avian(
    gravity: Option<Res<Gravity>>,
    avian: Res<HandAvianSettings>,
    mut settings: ResMut<crate::plugin::HandSettings>,
) {
    if let Some(g) = gravity.filter(|g| g.is_changed())
        && avian.follow_gravity
        && settings.gravity != g.0
    {
        settings.gravity = g.0;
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
    Option<&'static CollisionLayers>,
);

/// The colliders [`colliders_to_objects`] looks at: new to the hands, or changed; never the
/// hand's own bones, nor a sensor (avian's trigger volume, which nothing collides with).
type ColliderToSync = (
    Without<BoneCollider>,
    Without<Sensor>,
    Or<(
        Changed<Collider>,
        Changed<AvianFriction>,
        Changed<CollisionLayers>,
        Without<HandObject>,
    )>,
);

/// The objects made from a collider that has gone or become a sensor.
type OrphanObject = (
    With<FromAvianCollider>,
    Or<(Without<Collider>, With<Sensor>)>,
);

/// Gives each avian `Collider` but a sensor, whose `CollisionLayers` meet the hands'
/// ([`HandAvianSettings::layers`]), a [`HandObject`] and keeps it in step with the collider's
/// shape and friction; removes it when the collider goes, becomes a sensor or stops meeting
/// the hands' layers. A `HandObject` the user put on the entity is left alone.
pub(crate) fn colliders_to_objects(
    mut commands: Commands,
    default_friction: Option<Res<DefaultFriction>>,
    avian: Res<HandAvianSettings>,
    mut colliders: Query<ColliderItem, ColliderToSync>,
    body_friction: Query<&AvianFriction, With<RigidBody>>,
    orphans: Query<Entity, OrphanObject>,
    ours_with_layers: Query<(Entity, Option<&CollisionLayers>), With<FromAvianCollider>>,
) {
    let fallback = default_friction.map_or(AvianFriction::default(), |f| f.0);
    let meets = |layers: Option<&CollisionLayers>| {
        avian
            .layers
            .interacts_with(layers.copied().unwrap_or_default())
    };
    let forget = |commands: &mut Commands, entity: Entity| {
        commands
            .entity(entity)
            .remove::<(HandObject, HandObjectLoad, FromAvianCollider)>();
    };
    if avian.is_changed() {
        // New hand layers: let go of the colliders they do not meet (those they meet without
        // an object are picked up below).
        for (entity, layers) in &ours_with_layers {
            if !meets(layers) {
                forget(&mut commands, entity);
            }
        }
    }
    for (entity, collider, friction, body, object, ours, layers) in &mut colliders {
        if !meets(layers) {
            if ours {
                forget(&mut commands, entity);
            }
            continue;
        }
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
        forget(&mut commands, entity);
    }
}
