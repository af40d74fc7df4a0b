//! The bodies' poses between avian's step and the hands': each root collider's
//! `GlobalTransform` moved on to the hands' step time, and back to avian's poses before its
//! next step.

use avian3d::prelude::{
    AngularVelocity, ComputedCenterOfMass, LinearVelocity, Physics, PhysicsTime, Position, Rotation,
};
use std::time::Duration;

use bevy::prelude::*;

use super::super::clock::HandClock;

use super::shared::FromAvianCollider;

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
