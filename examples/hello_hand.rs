//! Hello hand: a window, a camera, a light, and one hand with soft tissue and skin that
//! closes into a fist two seconds in and opens again two seconds later.
//!
//! ```sh
//! cargo run --release --features viewer --example hello_hand
//! ```

use bevy::prelude::*;
use bevy_hand::prelude::*;

fn main() {
    App::new()
        .add_plugins((DefaultPlugins, HandPlugin::default()))
        .add_systems(Startup, setup)
        .add_systems(Update, close_and_open)
        .run();
}

fn setup(mut commands: Commands) {
    // The hand frame: +X along the fingers, +Y out of the back of the hand (metres). Stand
    // the hand upright with its palm towards the camera.
    let upright = Quat::from_mat3(&Mat3::from_cols(Vec3::Y, Vec3::NEG_Z, Vec3::NEG_X));
    commands.spawn((
        Hand::default(),
        HandTissue::default(),
        HandSkin::default(),
        TendonForces::preset(Preset::Rest),
        Transform::from_rotation(upright),
    ));
    commands.spawn((
        Camera3d::default(),
        Transform::from_xyz(0.0, 0.1, 0.26).looking_at(Vec3::new(0.0, 0.1, 0.0), Vec3::Y),
    ));
    commands.spawn((
        DirectionalLight {
            illuminance: 9000.0,
            ..default()
        },
        Transform::from_xyz(0.4, 0.8, 1.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
}

/// Every two seconds, the tendons switch between a fist and rest over 0.4 s.
fn close_and_open(time: Res<Time>, mut hands: Query<&mut TendonForces>, mut fist: Local<bool>) {
    let closed = (time.elapsed_secs() / 2.0) as u32 % 2 == 1;
    if closed == *fist {
        return;
    }
    *fist = closed;
    let preset = if closed { Preset::Fist } else { Preset::Rest };
    for mut forces in &mut hands {
        *forces = TendonForces::preset(preset).with_transition(0.4);
    }
}
