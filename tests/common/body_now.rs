//! A body's pose at the frame's time in an avian App, for the avian tests
//! (`#[path]`-included).
#![allow(dead_code)]

use avian3d::prelude::{AngularVelocity, LinearVelocity, Position, Rotation};
use bevy::prelude::*;
use bevy_hand::plugin::avian::AvianStepTime;

/// `body`'s pose (world) at this frame's time: avian's pose moved on by its velocities from
/// its last step ([`AvianStepTime`]). The hand and its bones are where the frame's time puts
/// them, and avian's last step can be up to one of its steps (15.6 ms) earlier: read as avian
/// left it, a body carried at 0.1 m/s seemed 1.6 mm behind the bones holding it.
pub fn body_now(app: &App, body: Entity) -> Transform {
    let world = app.world();
    let position = world.get::<Position>(body).unwrap().0;
    let rotation = world.get::<Rotation>(body).unwrap().0;
    let now = world.resource::<Time<Virtual>>().elapsed();
    let ahead = world
        .resource::<AvianStepTime>()
        .0
        .map_or(0.0, |at| now.saturating_sub(at).as_secs_f32());
    let v = world
        .get::<LinearVelocity>(body)
        .map_or(Vec3::ZERO, |v| v.0);
    let w = world
        .get::<AngularVelocity>(body)
        .map_or(Vec3::ZERO, |w| w.0);
    Transform::from_translation(position + v * ahead)
        .with_rotation((Quat::from_scaled_axis(w * ahead) * rotation).normalize())
}
