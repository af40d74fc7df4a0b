//! The hand in an avian scene: drop objects onto it, then close and open it.
//!
//! ```sh
//! cargo run --release --features viewer,avian --example grasp
//! # drop a ball, close the hand on it after 1 s, screenshot, exit:
//! cargo run --release --features viewer,avian --example grasp -- --drop ball --close-at 1 --screenshot grasp.png --at 2
//! ```
//!
//! Keys: `B` ball (40 mm, 50 g), `C` cube (30 mm, 30 g), `Y` cylinder (30 × 60 mm, 40 g),
//! dropped 10 cm above the palm; `G` close the hand (a power grasp), `O` back to the light cup
//! it starts in, `X` clear.
//! The panel's tendon sliders and presets work as in the `hand` viewer. Every avian collider
//! is an object for the hand's tissue with no component of ours; the bones are kinematic
//! capsules for avian (`bevy_hand::plugin::avian`).

use std::f32::consts::PI;

use avian3d::prelude::Friction;
use avian3d::prelude::*;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use bevy::window::WindowResolution;
use bevy_egui::EguiPlugin;
use bevy_hand::debug::HandDebugPlugin;
use bevy_hand::prelude::*;

#[path = "../tests/common/grasp_forces.rs"]
mod grasp_forces;
use bevy_hand::ui::HandPanelPlugin;
use grasp_forces::{cup, power_grasp};

/// Command-line options.
#[derive(Resource, Default)]
struct Options {
    drop: Option<Kind>,
    close_at: Option<f32>,
    screenshot: Option<String>,
    /// Virtual time of the screenshot (s).
    at: f32,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Ball,
    Cube,
    Cylinder,
}

/// Marks what was dropped, so `X` can clear it.
#[derive(Component)]
struct Dropped;

fn options() -> Options {
    let mut o = Options {
        at: 2.0,
        ..default()
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--drop" => {
                o.drop = match args.next().as_deref() {
                    Some("ball") => Some(Kind::Ball),
                    Some("cube") => Some(Kind::Cube),
                    Some("cylinder") => Some(Kind::Cylinder),
                    other => {
                        eprintln!("--drop takes ball, cube or cylinder, not {other:?}");
                        std::process::exit(2);
                    }
                }
            }
            "--close-at" => o.close_at = args.next().and_then(|s| s.parse().ok()),
            "--screenshot" => o.screenshot = args.next(),
            "--at" => o.at = args.next().and_then(|s| s.parse().ok()).unwrap_or(2.0),
            other => {
                eprintln!("unknown argument {other:?}");
                std::process::exit(2);
            }
        }
    }
    o
}

fn main() {
    App::new()
        .insert_resource(ClearColor(Color::srgb(0.13, 0.14, 0.17)))
        .insert_resource(options())
        .add_plugins(DefaultPlugins.set(WindowPlugin {
            primary_window: Some(Window {
                title: "bevy_hand: grasp".into(),
                resolution: WindowResolution::new(1280, 800),
                ..default()
            }),
            ..default()
        }))
        .add_plugins((
            EguiPlugin::default(),
            PhysicsPlugins::default(),
            HandPlugin::default(),
            HandPanelPlugin,
            HandDebugPlugin,
        ))
        .add_systems(Startup, setup)
        .add_systems(Update, (keys, scripted, screenshot))
        .run();
}

/// The hand palm up, fingers along world +X; a floor 15 cm below.
fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    commands.spawn((
        Hand::default(),
        HandTissue::default(),
        HandSkin::default(),
        cup(),
        Transform::from_rotation(Quat::from_rotation_x(PI)),
    ));
    commands.spawn((
        RigidBody::Static,
        Collider::half_space(Vec3::Y),
        Mesh3d(meshes.add(Plane3d::default().mesh().size(1.0, 1.0))),
        MeshMaterial3d(materials.add(Color::srgb(0.3, 0.32, 0.35))),
        Transform::from_xyz(0.0, -0.15, 0.0),
    ));
    commands.spawn((
        Camera3d::default(),
        Transform::from_xyz(0.06, 0.16, 0.26).looking_at(Vec3::new(0.06, 0.0, 0.0), Vec3::Y),
    ));
    commands.spawn((
        DirectionalLight {
            illuminance: 8000.0,
            shadow_maps_enabled: true,
            ..default()
        },
        Transform::from_xyz(0.3, 0.6, 0.4).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.insert_resource(GlobalAmbientLight {
        brightness: 300.0,
        ..default()
    });
}

/// Drops a `kind` 10 cm above the palm's centre.
fn drop(
    commands: &mut Commands,
    meshes: &mut Assets<Mesh>,
    materials: &mut Assets<StandardMaterial>,
    kind: Kind,
) {
    let at = Transform::from_xyz(0.05, 0.10, 0.0);
    let material = MeshMaterial3d(materials.add(Color::srgb(0.35, 0.55, 0.9)));
    let (collider, mesh, mass) = match kind {
        Kind::Ball => (Collider::sphere(0.02), meshes.add(Sphere::new(0.02)), 0.05),
        Kind::Cube => (
            Collider::cuboid(0.03, 0.03, 0.03),
            meshes.add(Cuboid::new(0.03, 0.03, 0.03)),
            0.03,
        ),
        Kind::Cylinder => (
            Collider::cylinder(0.015, 0.06),
            meshes.add(Cylinder::new(0.015, 0.06)),
            0.04,
        ),
    };
    commands.spawn((
        Dropped,
        RigidBody::Dynamic,
        collider,
        Mass(mass),
        Friction::new(0.8),
        Mesh3d(mesh),
        material,
        at,
    ));
}

fn keys(
    input: Res<ButtonInput<KeyCode>>,
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut hands: Query<&mut TendonForces, With<Hand>>,
    dropped: Query<Entity, With<Dropped>>,
) {
    for (key, kind) in [
        (KeyCode::KeyB, Kind::Ball),
        (KeyCode::KeyC, Kind::Cube),
        (KeyCode::KeyY, Kind::Cylinder),
    ] {
        if input.just_pressed(key) {
            drop(&mut commands, &mut meshes, &mut materials, kind);
        }
    }
    if input.just_pressed(KeyCode::KeyG) {
        for mut f in &mut hands {
            *f = power_grasp();
        }
    }
    if input.just_pressed(KeyCode::KeyO) {
        for mut f in &mut hands {
            *f = cup();
        }
    }
    if input.just_pressed(KeyCode::KeyX) {
        for e in &dropped {
            commands.entity(e).despawn();
        }
    }
}

/// `--drop` at 0.5 s (the hand cupped), the grasp at `--close-at` s.
fn scripted(
    options: Res<Options>,
    time: Res<Time>,
    mut done: Local<(bool, bool)>,
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut hands: Query<&mut TendonForces, With<Hand>>,
) {
    if let (Some(kind), false) = (options.drop, done.0)
        && time.elapsed_secs() >= 0.5
    {
        drop(&mut commands, &mut meshes, &mut materials, kind);
        done.0 = true;
    }
    if let (Some(at), false) = (options.close_at, done.1)
        && time.elapsed_secs() >= at
    {
        for mut f in &mut hands {
            *f = power_grasp();
        }
        done.1 = true;
    }
}

/// Saves the screenshot at `--at` seconds of virtual time and exits a few frames later.
fn screenshot(
    options: Res<Options>,
    time: Res<Time>,
    mut commands: Commands,
    mut taken: Local<Option<u32>>,
    mut exit: MessageWriter<AppExit>,
) {
    let Some(path) = &options.screenshot else {
        return;
    };
    match *taken {
        None if time.elapsed_secs() >= options.at => {
            commands
                .spawn(Screenshot::primary_window())
                .observe(save_to_disk(path.clone()));
            *taken = Some(0);
        }
        Some(n) if n >= 5 => {
            exit.write(AppExit::Success);
        }
        Some(n) => *taken = Some(n + 1),
        None => {}
    }
}
