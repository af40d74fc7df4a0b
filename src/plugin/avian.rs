//! avian3d 0.7 in the same App (feature `avian`): every avian `Collider` is an object for the
//! hands, the hands' bones are kinematic bodies for avian, and the tissue's contact force acts
//! on dynamic bodies.
//!
//! ```no_run
//! use avian3d::prelude::*;
//! use bevy::prelude::*;
//! use bevy_hand::prelude::*;
//!
//! App::new()
//!     .add_plugins((DefaultPlugins, PhysicsPlugins::default(), HandPlugin::default()))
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
//! No component to add. In `PreUpdate`:
//! - `colliders_to_objects`: each `Collider` gets a [`HandObject`] of its scaled shape and
//!   its avian `Friction` (or the `DefaultFriction`), kept in step when either changes and
//!   removed with the collider.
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
//! step ([`AvianStepTime`]) to the hands' step time.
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
//!   ([`AvianStepTime`]).
//!
//! The hands step on their own clock (`Time<HandClock>`, 10 ms), avian on `Time<Fixed>`; in
//! each fixed step the hands first step up to the fixed clock's time (`FixedFirst`), then
//! avian steps (`FixedPostUpdate`), so the two interleave whatever the frame rate; a load is
//! held between hand steps, so each avian step applies the latest one for its own δ (sample
//! and hold).

use avian3d::prelude::{
    AngularVelocity, Collider, ColliderOf, ComputedAngularInertia, ComputedCenterOfMass,
    ComputedMass, DefaultFriction, Forces, Friction as AvianFriction, Gravity, GravityScale,
    LinearVelocity, Physics, PhysicsTime, Position, ReadRigidBodyForces, RigidBody, Rotation,
    WriteRigidBodyForces,
};
use std::time::Duration;

use bevy::prelude::*;

use crate::collision::Friction;
use crate::simulation::reaction::BONE_CLEARANCE;
use crate::skeleton::BoneId;

use super::clock::HandClock;
use super::components::Bone;
use super::rig::HandRig;

use super::objects::{HandObject, HandObjectLoad, ObjectShape};

/// Marks a [`HandObject`] made from an avian `Collider`, so it follows the collider.
#[derive(Component, Clone, Copy, Debug, Default, Reflect)]
#[reflect(Component)]
pub struct FromAvianCollider;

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

/// A hand's frame in the world (`HandRig::hand_frame`) at the start and at the end of the
/// current avian step: what its capsules and the bodies it holds move with.
#[derive(Component, Clone, Copy, Debug, Default, Reflect)]
#[reflect(Component)]
pub struct HandAvianFrame {
    /// Where the frame was when the step began (the last step's `current`).
    pub previous: Transform,
    /// Where it is now, which the step moves the capsules to.
    pub current: Transform,
}

impl HandAvianFrame {
    /// The velocity (m/s) over a step of `dt` (s) of the point of the frame now at `point`.
    fn velocity_at(&self, point: Vec3, dt: f32) -> Vec3 {
        let local = self.current.to_matrix().inverse().transform_point3(point);
        (point - self.previous.transform_point(local)) / dt
    }

    /// The frame's angular velocity over a step of `dt` (s) (rad/s).
    fn angular_velocity(&self, dt: f32) -> Vec3 {
        angular_velocity(self.previous.rotation, self.current.rotation, dt)
    }
}

/// The constant angular velocity (rad/s) that turns `from` into `to` in `dt` (s).
fn angular_velocity(from: Quat, to: Quat, dt: f32) -> Vec3 {
    let mut turn = to * from.inverse();
    if turn.w < 0.0 {
        turn = -turn;
    }
    let (axis, angle) = turn.to_axis_angle();
    if angle.is_finite() && angle > 0.0 {
        axis * (angle / dt)
    } else {
        Vec3::ZERO
    }
}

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
/// bone is. A rebuilt rig respawns its bones, and with them these.
pub(crate) fn bone_colliders(
    mut commands: Commands,
    bones: Query<(Entity, &Bone), Without<BoneColliders>>,
    rigs: Query<(&HandRig, &GlobalTransform)>,
) {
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
            frame * local,
        ));
    }
}

/// The avian step's length (s): the fixed step at physics' relative speed; zero when paused,
/// or when the App has the feature but not avian's plugins.
fn physics_step(time: &Time, physics: Option<&Time<Physics>>) -> f32 {
    match physics {
        Some(physics) if !physics.is_paused() => {
            (time.delta_secs_f64() * physics.relative_speed_f64()) as f32
        }
        _ => 0.0,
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

/// The fixed clock's time at the end of avian's last step (`PhysicsSystems::Last`): when the
/// bodies' `Position` and `Rotation` are from.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Reflect)]
#[reflect(Resource)]
pub struct AvianStepTime(pub Option<Duration>);

/// Notes the time of the avian step that just ran ([`AvianStepTime`]).
pub(crate) fn note_avian_step(
    time: Res<Time<Fixed>>,
    physics: Option<Res<Time<Physics>>>,
    mut last: ResMut<AvianStepTime>,
) {
    if physics.is_none_or(|p| !p.is_paused()) {
        last.0 = Some(time.elapsed());
    }
}

/// What [`bodies_to_global_transforms`] reads of a root body: its pose, its velocities and
/// centre of mass when it has them, and the transform it writes.
type RootBody = (
    &'static Position,
    &'static Rotation,
    Option<&'static LinearVelocity>,
    Option<&'static AngularVelocity>,
    Option<&'static ComputedCenterOfMass>,
    &'static mut GlobalTransform,
);

/// Sets the `GlobalTransform` of each root collider entity from avian's `Position` and
/// `Rotation` (its scale kept), so the hands see avian's bodies where its last step left them
/// — moved on by their velocities to the hands' step time. The hands step
/// between avian's steps (100 Hz against 64 Hz), and a body read as avian left it is up to
/// one avian step old: a cube carried at 0.1 m/s was met up to 1.6 mm behind where it was,
/// a jolt at each step against a pinch's 0.2 mm squeeze; held by position, the pinch's
/// digits would feed it back until the cube was thrown. A body moved by its
/// `Transform` rather than its velocity is seen where avian put it.
pub(crate) fn bodies_to_global_transforms(
    time: Res<Time>,
    clock: Option<Res<Time<HandClock>>>,
    last_step: Option<Res<AvianStepTime>>,
    physics: Option<Res<Time<Physics>>>,
    mut bodies: Query<RootBody, (With<FromAvianCollider>, Without<ChildOf>)>,
) {
    let now = match clock {
        Some(clock) => clock.elapsed() + clock.context().dropped(),
        None => time.elapsed(),
    };
    // How long since avian's step, in its time (nothing moves while it is paused).
    let ahead = match (last_step.and_then(|l| l.0), physics) {
        (Some(at), Some(physics)) if !physics.is_paused() => {
            now.saturating_sub(at).as_secs_f32() * physics.relative_speed()
        }
        _ => 0.0,
    };
    for (position, rotation, linear, angular, centre, mut global) in &mut bodies {
        let (mut translation, mut turned) = (position.0, rotation.0);
        if ahead > 0.0 {
            let v = linear.map_or(Vec3::ZERO, |v| v.0);
            let w = angular.map_or(Vec3::ZERO, |w| w.0);
            // The body turns about its centre of mass, which moves at `v`.
            let com = translation + turned * centre.map_or(Vec3::ZERO, |c| c.0);
            let origin_velocity = v + w.cross(translation - com);
            translation += origin_velocity * ahead;
            turned = (Quat::from_scaled_axis(w * ahead) * turned).normalize();
        }
        if translation.is_finite() && turned.is_finite() {
            place(&mut global, translation, turned);
        }
    }
}

/// Puts `global` at `translation` and `rotation`, its scale kept; unchanged if it is there.
fn place(global: &mut GlobalTransform, translation: Vec3, rotation: Quat) {
    let (scale, _, _) = global.to_scale_rotation_translation();
    let pose = GlobalTransform::from(
        Transform::from_translation(translation)
            .with_rotation(rotation)
            .with_scale(scale),
    );
    if *global != pose {
        *global = pose;
    }
}

/// A root body's pose as avian left it, and the transform [`bodies_back_to_avian_poses`]
/// writes.
type AvianPose = (
    &'static Position,
    &'static Rotation,
    &'static mut GlobalTransform,
);

/// Each avian step, first: every root collider's `GlobalTransform` back where avian's last
/// step left it. [`bodies_to_global_transforms`] moves it on to the hands' step time, and
/// avian copies a `GlobalTransform` that differs from its `Position` into it (its
/// `transform_to_position`, which lets users place bodies by their transforms) unless its own
/// propagation has just rewritten it from the body's `Transform`: a body would then be
/// pushed ahead by its velocity once more. Without this, some of `tests/avian.rs`'s figures
/// moved (the still tip pinch of the pads-face test 0.64 mm instead of 0.87, the soft ball
/// 39.8 mm tall after release instead of 39.1) and others, the palm-down hold's, did not.
pub(crate) fn bodies_back_to_avian_poses(
    mut bodies: Query<AvianPose, (With<FromAvianCollider>, Without<ChildOf>)>,
) {
    for (position, rotation, mut global) in &mut bodies {
        place(&mut global, position.0, rotation.0);
    }
}

/// How the hands act on avian's dynamic bodies.
#[derive(Resource, Clone, Copy, Debug, Reflect)]
#[reflect(Resource)]
pub struct HandAvianSettings {
    /// Apply the hands' [`HandObjectLoad`] (the tissue's and the bones' push) to dynamic
    /// bodies each avian step, linearly implicit in the load's stiffness: `m Δv = h (F −
    /// (k h + c) v_rel + G) / (1 + k h²/m + c h/m)` (the module's `apply_hand_loads`). On by
    /// default: it is what holds a pinched cube, which the bones' capsules (inside the bones'
    /// clearance) barely touch, and what makes a ball dropped into the cupped hand stop
    /// rolling. Off, bodies meet only the capsules; the load is reported, not applied.
    pub apply_tissue_loads: bool,
}

impl Default for HandAvianSettings {
    fn default() -> Self {
        Self {
            apply_tissue_loads: true,
        }
    }
}

/// What [`apply_hand_loads`] reads of a body: its kind, mass, inertia, velocities, gravity
/// scale and the forces it takes.
type LoadedBody = (
    &'static RigidBody,
    &'static ComputedMass,
    &'static ComputedAngularInertia,
    Option<&'static GravityScale>,
    &'static Position,
    Forces,
);

/// Applies each collider's [`HandObjectLoad`] to its dynamic body for this avian step of
/// `h` (s): the tissue's and the bones' push (the capsules, inside the bones' clearance,
/// are only the hard stop behind them), as a force at the collider's origin and a torque.
///
/// The load was measured at the last hand step and grows by its
/// [`stiffness`](HandObjectLoad::stiffness) `k` as the body moves into the hand. Applied as
/// it is, explicitly, the step is stable only while `k h² / m < 4` — 160 N/m for a 10 g cube
/// at avian's 64 Hz, where a fingertip's contacts are 10³–10⁴ N/m — and it threw a 50 g ball
/// dropped onto the palm at 7.8 m/s. So the body's velocity change is taken linearly
/// implicit (backward Euler in the load's stiffness and the tissue's
/// [`damping`](HandObjectLoad::damping) `c`, for the body's own mass `m`):
///
/// `m Δv = h (F − (k h + c) v_rel + G) / (1 + k h²/m + c h/m)`, with `G` the body's weight
/// and `v_rel` its velocity relative to the hand's frame; the force applied is that less
/// `G`, which avian adds itself (`implicit_hand_force`). At rest it is exactly the measured `F` (where `F = −G` the
/// body is held); moving, it is damped (for a linear contact of true stiffness `k₀` and no
/// sampling lag the step is stable while `k₀ < 2k + 4m/h²`, derived, not measured; the
/// sample-and-hold between the two clocks is outside that argument). The torque
/// likewise, with the rotational stiffness and the body's smallest principal inertia
/// (kg·m²). `k` is an upper bound (the node springs' sum), so the damping is conservative
/// (a 50 g ball dropped on the palm is not thrown: `tests/avian.rs`), but a body the hand
/// pushes on unbalanced yields at `|F + G| / k h`, where free it would be squeezed out (the
/// palm-down hold of `tests/avian.rs` creeps about 0.5 mm/s with the bones' push carrying
/// friction and this step taking the damping's share of the weight out too).
pub(crate) fn apply_hand_loads(
    time: Res<Time>,
    physics: Option<Res<Time<Physics>>>,
    settings: Res<HandAvianSettings>,
    gravity: Option<Res<Gravity>>,
    loads: Query<(
        Entity,
        &HandObjectLoad,
        &GlobalTransform,
        Option<&ColliderOf>,
    )>,
    frames: Query<&HandAvianFrame>,
    mut bodies: Query<LoadedBody>,
) {
    let h = physics_step(&time, physics.as_deref());
    if !settings.apply_tissue_loads || h <= 0.0 {
        return;
    }
    let g = gravity.map_or(Vec3::ZERO, |g| g.0);
    for (entity, load, transform, body) in &loads {
        if load.contacts == 0 && load.force == Vec3::ZERO && load.torque == Vec3::ZERO {
            continue;
        }
        let body = body.map_or(entity, |b| b.body);
        let Ok((kind, mass, inertia, scale, position, mut forces)) = bodies.get_mut(body) else {
            continue;
        };
        let (m, inertia) = (mass.value(), inertia.value().diagonal().min_element());
        let usable = kind.is_dynamic()
            && load.force.is_finite()
            && load.torque.is_finite()
            && m.is_finite()
            && m > 0.0
            && inertia.is_finite()
            && inertia > 0.0;
        if !usable {
            continue;
        }
        // A root collider's origin is the body's, where avian's step left it: its
        // `GlobalTransform` is moved on to the hands' step time (`bodies_to_global_transforms`).
        let at = if body == entity {
            position.0
        } else {
            transform.translation()
        };
        let frame = load.hand.and_then(|hand| frames.get(hand).ok());
        let (hand_v, hand_w) = frame.map_or((Vec3::ZERO, Vec3::ZERO), |f| {
            (f.velocity_at(at, h), f.angular_velocity(h))
        });
        let v_rel = forces.velocity_at_point(at) - hand_v;
        let w_rel = forces.angular_velocity() - hand_w;
        let weight = g * scale.map_or(1.0, |s| s.0) * m;
        let force = implicit_hand_force(load, m, h, v_rel, weight);
        let kr = load.rotational_stiffness.max(0.0);
        let torque = (load.torque - kr * h * w_rel) / (1.0 + kr * h * h / inertia);
        if force.is_finite() && torque.is_finite() {
            forces.apply_force_at_point(force, at);
            forces.apply_torque(torque);
        }
    }
}

/// The force (N) to apply to a body of mass `m` (kg) for an avian step of `h` (s) so that its
/// velocity change is the linearly implicit one under the hand's `load`, at velocity `v_rel`
/// (m/s) relative to the hand, with its weight `weight` (N) left to avian:
/// `m Δv = h (F + G − (k h + c) v_rel) / (1 + α + β)`, `α = k h²/m`, `β = c h/m`, so the
/// applied force is that less `G`: `(F − (k h + c) v_rel − (α + β) G) / (1 + α + β)`.
fn implicit_hand_force(load: &HandObjectLoad, m: f32, h: f32, v_rel: Vec3, weight: Vec3) -> Vec3 {
    let k = load.stiffness.max(0.0);
    let c = load.damping.max(0.0);
    let (alpha, beta) = (k * h * h / m, c * h / m);
    (load.force - (k * h + c) * v_rel - (alpha + beta) * weight) / (1.0 + alpha + beta)
}

#[cfg(test)]
mod tests {
    use super::*;

    const M: f32 = 0.01;
    const H: f32 = 1.0 / 64.0;

    fn load(force: Vec3, stiffness: f32, damping: f32) -> HandObjectLoad {
        HandObjectLoad {
            force,
            stiffness,
            damping,
            contacts: 1,
            ..Default::default()
        }
    }

    #[test]
    fn a_body_the_hand_holds_against_its_weight_feels_no_net_force() {
        // With the damping's share of the weight left out, a held body would creep along its
        // weight at β G / (k h + c), for a 10 g cube with 4 N·s/m of tissue damping as if it
        // weighed 7× more.
        let weight = Vec3::new(0.0, -9.81 * M, 0.0);
        for (k, c) in [(0.0, 0.0), (3e4, 0.0), (0.0, 4.0), (3e4, 4.0)] {
            let f = implicit_hand_force(&load(-weight, k, c), M, H, Vec3::ZERO, weight);
            assert!(
                (f + weight).length() < 1e-6,
                "k {k} c {c}: net {:?} N",
                f + weight
            );
        }
    }

    #[test]
    fn the_velocity_change_is_backward_euler_in_the_load_s_stiffness_and_damping() {
        let weight = Vec3::new(0.0, -9.81 * M, 0.0);
        let (k, c) = (2e3, 3.0);
        let (force, v) = (Vec3::new(0.3, 0.2, -0.1), Vec3::new(0.05, -0.02, 0.01));
        let f = implicit_hand_force(&load(force, k, c), M, H, v, weight);
        let dv = (f + weight) * H / M;
        // m (v' − v) = h (F − k h v' − c v' + G), solved for v'.
        let v_next = v + dv;
        let residual = M * (v_next - v) - H * (force - k * H * v_next - c * v_next + weight);
        assert!(residual.length() < 1e-7, "{residual:?}");
        // Without stiffness or damping the load is applied as it is.
        let free = implicit_hand_force(&load(force, 0.0, 0.0), M, H, v, weight);
        assert!((free - force).length() < 1e-7);
    }
}
