//! What the avian systems share: the marker of objects made from colliders, each hand's frame
//! at the last two avian steps, and the length of avian's step.

use avian3d::prelude::{Physics, PhysicsTime};
use bevy::prelude::*;

/// Marks a [`HandObject`](crate::plugin::HandObject) made from an avian `Collider`, so it follows the collider.
#[derive(Component, Clone, Copy, Debug, Default, Reflect)]
#[reflect(Component)]
pub struct FromAvianCollider;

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
    pub(super) fn velocity_at(&self, point: Vec3, dt: f32) -> Vec3 {
        let local = self.current.to_matrix().inverse().transform_point3(point);
        (point - self.previous.transform_point(local)) / dt
    }

    /// The frame's angular velocity over a step of `dt` (s) (rad/s).
    pub(super) fn angular_velocity(&self, dt: f32) -> Vec3 {
        angular_velocity(self.previous.rotation, self.current.rotation, dt)
    }
}

/// The avian step's length (s): the fixed step at physics' relative speed; zero when paused,
/// or when the App has the feature but not avian's plugins.
pub(super) fn physics_step(time: &Time, physics: Option<&Time<Physics>>) -> f32 {
    match physics {
        Some(physics) if !physics.is_paused() => {
            (time.delta_secs_f64() * physics.relative_speed_f64()) as f32
        }
        _ => 0.0,
    }
}

/// The constant angular velocity (rad/s) that turns `from` into `to` in `dt` (s).
pub(super) fn angular_velocity(from: Quat, to: Quat, dt: f32) -> Vec3 {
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
