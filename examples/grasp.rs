//! The hand in an avian scene: drop objects onto it, then close and open it.
//!
//! ```sh
//! cargo run --release --features viewer,avian --example grasp
//! # drop a ball, close the hand on it after 1 s, screenshot, exit:
//! cargo run --release --features viewer,avian --example grasp -- --drop ball --close-at 1 --screenshot grasp.png --at 2
//! # a soft ball laid in the palm (see `S`), squeezed by the power grasp (`--weightless`
//! # turns the world's gravity off for the hand's bodies):
//! cargo run --release --features viewer,avian --example grasp -- --drop soft --close-at 1 --screenshot soft.png --at 1.5
//! # a 60 mm ball held on the palm while the power grasp closes, let go, the palm turned down:
//! cargo run --release --features viewer,avian --example grasp -- --hold --screenshot held.png --at 4.5
//! # a tip pinch of a cube, let go to avian once it holds:
//! cargo run --release --features viewer,avian --example grasp -- --pinch --screenshot pinch.png --at 3
//! # a lateral (key) pinch of the cube, the thumb's pad on the side of the index:
//! cargo run --release --features viewer,avian --example grasp -- --key-pinch --screenshot key.png --at 3
//! ```
//!
//! Keys: `B` ball (40 mm, 50 g), `C` cube (30 mm, 30 g), `Y` cylinder (30 × 60 mm, 40 g)
//! dropped 10 cm above the palm, `S` a soft ball (40 mm, the tissue's material) laid on it; `G`
//! grasp what was dropped last (a `Grasp`, a power sphere round what lies in the palm; with
//! nothing dropped, the light power grasp preset), `O` let go and back to the light cup it starts in,
//! `P` a tip pinch of a 20 mm cube, `K` a lateral (key) pinch of it, `T` turn the palm down and
//! back up over 2 s, `X` clear. For the pinches and `--hold` the object is held still where
//! the grasp closes on it (the pinches' `GraspControl::placement`) and let go to avian once
//! the grasp holds; the grasp then holds the digits where they stand. The tip pinch's contacts
//! roll over the pulps (`skeleton::PINCH_ROLL`): the generic thumb's pad cannot face the
//! index's at 20 mm, the index pulp's radial flank can.
//! The panel's tendon sliders and presets work as in the `hand` viewer. Every avian collider
//! is an object for the hand's tissue with no component of ours; the bones are kinematic
//! capsules for avian (`bevy_hand::plugin::avian`). `--no-panel` hides the panel.

use std::f32::consts::PI;

use avian3d::prelude::Friction;
use avian3d::prelude::*;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use bevy::window::WindowResolution;
use bevy_egui::EguiPlugin;
use bevy_hand::debug::HandDebugPlugin;
use bevy_hand::plugin::avian::HandAvianSettings;
use bevy_hand::prelude::*;

use bevy_hand::simulation::GraspControl;
use bevy_hand::skeleton::{Preset, SolverOptions};
use bevy_hand::ui::HandPanelPlugin;

#[path = "common/cup.rs"]
mod cup;
use cup::cup;

/// Closes the hand on the object dropped last (a [`Grasp`]: a power sphere, for what lies in
/// the palm), or, with nothing dropped, into the light power grasp preset.
fn close_hand(
    commands: &mut Commands,
    hand: Entity,
    forces: &mut TendonForces,
    last: Option<Entity>,
) {
    match last {
        Some(object) => {
            commands
                .entity(hand)
                .insert(Grasp::new(object).with_force(1.5));
        }
        None => *forces = TendonForces::preset(Preset::Grasp).with_transition(0.4),
    }
}

/// Command-line options.
#[derive(Resource, Default)]
struct Options {
    drop: Option<Kind>,
    close_at: Option<f32>,
    /// Turn the palm down from this time (s).
    turn_at: Option<f32>,
    pinch: bool,
    key_pinch: bool,
    hold: bool,
    screenshot: Option<String>,
    /// Virtual time of the screenshot (s).
    at: f32,
    /// No gravity for the hands' free soft bodies (avian's bodies keep theirs).
    weightless: bool,
    /// Hide the egui panel (`--no-panel`).
    no_panel: bool,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Ball,
    Cube,
    Cylinder,
    Soft,
}

/// A body held still where a grasp closes on it, let go to avian once the grasp holds (`P`,
/// `K`, `--pinch`, `--key-pinch`, `--hold`).
#[derive(Resource)]
struct Placed {
    body: Entity,
    released: bool,
    /// Turn the palm down this long after the release (s).
    turn_after: Option<f32>,
}

/// The palm's turn in progress: when it began (s) and whether it goes down.
#[derive(Resource)]
struct Turn {
    since: f32,
    down: bool,
}

/// Marks what was dropped, so `X` can clear it.
#[derive(Component)]
struct Dropped;

/// The dropped avian bodies (a soft ball is none); `G` grasps the one of the highest entity
/// id, the newest unless ids were reused.
type DroppedBodies<'w, 's> = Query<'w, 's, Entity, (With<Dropped>, With<RigidBody>)>;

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
                    Some("soft") => Some(Kind::Soft),
                    other => {
                        eprintln!("--drop takes ball, cube, cylinder or soft, not {other:?}");
                        std::process::exit(2);
                    }
                }
            }
            "--close-at" => o.close_at = args.next().and_then(|s| s.parse().ok()),
            "--turn-at" => o.turn_at = args.next().and_then(|s| s.parse().ok()),
            "--pinch" => o.pinch = true,
            "--key-pinch" => o.key_pinch = true,
            "--hold" => o.hold = true,
            "--weightless" => o.weightless = true,
            "--no-panel" => o.no_panel = true,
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
    let options = options();
    let weightless = options.weightless;
    let mut app = App::new();
    app.insert_resource(ClearColor(Color::srgb(0.13, 0.14, 0.17)))
        .insert_resource(bevy_hand::ui::PanelShown(!options.no_panel))
        .insert_resource(options)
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
            HandAvianPlugin,
            HandPanelPlugin,
            HandDebugPlugin,
        ))
        .add_systems(Startup, setup)
        .add_systems(
            Update,
            (keys, scripted, placed, turn, screenshot, tell_grasps),
        );
    if weightless {
        app.insert_resource(HandSettings {
            gravity: Vec3::ZERO,
            ..default()
        })
        .insert_resource(HandAvianSettings {
            follow_gravity: false,
            ..default()
        });
    }
    app.run();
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

/// Drops a `kind` 10 cm above the palm's centre; a soft ball is simulated by `hand`'s tissue.
fn drop(
    commands: &mut Commands,
    meshes: &mut Assets<Mesh>,
    materials: &mut Assets<StandardMaterial>,
    kind: Kind,
    hand: Entity,
) {
    let at = Transform::from_xyz(0.08, 0.10, 0.0);
    if kind == Kind::Soft {
        // Laid on the palm, not dropped from 10 cm: it comes to rest on the heel of the hand
        // (on the bones and the tissue; `tests/soft_body.rs`).
        commands.spawn((
            Dropped,
            SoftBall::new(hand, 0.02),
            Transform::from_xyz(0.07, 0.04, 0.0),
        ));
        return;
    }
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
        Kind::Soft => unreachable!("spawned above"),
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
    time: Res<Time>,
    mut commands: Commands,
    (mut meshes, mut materials): (ResMut<Assets<Mesh>>, ResMut<Assets<StandardMaterial>>),
    mut hands: Query<(Entity, &mut TendonForces, &GlobalTransform, Has<Grasp>), With<Hand>>,
    (dropped, everything): (DroppedBodies, Query<Entity, With<Dropped>>),
    turning: Option<Res<Turn>>,
) {
    let Ok((hand, mut forces, hand_transform, grasping)) = hands.single_mut() else {
        return;
    };
    let hand_transform = *hand_transform;
    for (key, kind) in [
        (KeyCode::KeyB, Kind::Ball),
        (KeyCode::KeyC, Kind::Cube),
        (KeyCode::KeyY, Kind::Cylinder),
        (KeyCode::KeyS, Kind::Soft),
    ] {
        if input.just_pressed(key) {
            drop(&mut commands, &mut meshes, &mut materials, kind, hand);
        }
    }
    for (key, kind) in [
        (KeyCode::KeyP, GraspKind::TipPinch),
        (KeyCode::KeyK, GraspKind::LateralPinch),
    ] {
        if input.just_pressed(key) {
            start_pinch(
                &mut commands,
                (&mut meshes, &mut materials),
                (hand, &hand_transform),
                kind,
            );
        }
    }
    if input.just_pressed(KeyCode::KeyT) {
        let down = turning.is_none_or(|t| !t.down);
        commands.insert_resource(Turn {
            since: time.elapsed_secs(),
            down,
        });
    }
    if input.just_pressed(KeyCode::KeyG) {
        close_hand(&mut commands, hand, &mut forces, dropped.iter().max());
    }
    if input.just_pressed(KeyCode::KeyO) {
        // A grasp lets go to its open pre-shape; without one, back to the cup.
        if grasping {
            commands.entity(hand).remove::<Grasp>();
        } else {
            *forces = cup();
        }
        commands.remove_resource::<Placed>();
    }
    if input.just_pressed(KeyCode::KeyX) {
        commands.entity(hand).remove::<Grasp>();
        commands.remove_resource::<Placed>();
        for e in &everything {
            commands.entity(e).despawn();
        }
    }
}

/// `--drop` at 0.5 s (the hand cupped), the grasp at `--close-at` s.
fn scripted(
    options: Res<Options>,
    time: Res<Time>,
    mut done: Local<(bool, bool, bool, bool)>,
    mut commands: Commands,
    (mut meshes, mut materials): (ResMut<Assets<Mesh>>, ResMut<Assets<StandardMaterial>>),
    mut hands: Query<(Entity, &mut TendonForces, &GlobalTransform), With<Hand>>,
    dropped: DroppedBodies,
) {
    let Ok((hand, mut forces, hand_transform)) = hands.single_mut() else {
        return;
    };
    let hand_transform = *hand_transform;
    if let (Some(kind), false) = (options.drop, done.0)
        && time.elapsed_secs() >= 0.5
    {
        drop(&mut commands, &mut meshes, &mut materials, kind, hand);
        done.0 = true;
    }
    if (options.hold || options.pinch || options.key_pinch) && !done.2 && time.elapsed_secs() >= 0.5
    {
        let assets = (&mut *meshes, &mut *materials);
        if options.hold {
            place_ball_to_hold(&mut commands, assets, (hand, &hand_transform));
        } else {
            let kind = if options.key_pinch {
                GraspKind::LateralPinch
            } else {
                GraspKind::TipPinch
            };
            start_pinch(&mut commands, assets, (hand, &hand_transform), kind);
        }
        done.2 = true;
    }
    if let (Some(at), false) = (options.turn_at, done.3)
        && time.elapsed_secs() >= at
    {
        commands.insert_resource(Turn {
            since: at,
            down: true,
        });
        done.3 = true;
    }
    if let (Some(at), false) = (options.close_at, done.1)
        && time.elapsed_secs() >= at
    {
        close_hand(&mut commands, hand, &mut forces, dropped.iter().max());
        done.1 = true;
    }
}

/// The side of the pinched cube (m).
const CUBE: f32 = 0.02;

/// Puts a kinematic 20 mm cube where a pinch of `kind` closes on it (its
/// `GraspControl::placement` in the hand's frame) and asks `hand` for the pinch; [`placed`]
/// lets the cube go once the pinch holds.
fn start_pinch(
    commands: &mut Commands,
    (meshes, materials): (&mut Assets<Mesh>, &mut Assets<StandardMaterial>),
    (hand, frame): (Entity, &GlobalTransform),
    kind: GraspKind,
) {
    let size = bevy::math::DVec3::splat(f64::from(CUBE));
    let Some(placement) = GraspControl::new(
        &HandModel::generic(),
        kind,
        0,
        [1.0; Digit::COUNT],
        size,
        &SolverOptions::default(),
    )
    .ok()
    .and_then(|c| c.placement()) else {
        warn!("{kind:?}: the generic hand cannot pinch a {CUBE} m cube");
        return;
    };
    let at = frame.compute_transform()
        * Transform::from_translation(placement.translation.as_vec3())
            .with_rotation(placement.rotation.as_quat());
    let body = commands
        .spawn((
            Dropped,
            RigidBody::Kinematic,
            Collider::cuboid(CUBE, CUBE, CUBE),
            Mass(0.01),
            Friction::new(0.8),
            Mesh3d(meshes.add(Cuboid::new(CUBE, CUBE, CUBE))),
            MeshMaterial3d(materials.add(Color::srgb(0.9, 0.6, 0.3))),
            at,
        ))
        .id();
    commands
        .entity(hand)
        .insert(Grasp::new(body).with_kind(kind).with_force(2.0));
    commands.insert_resource(Placed {
        body,
        released: false,
        turn_after: None,
    });
}

/// The palm-down hold: a 60 mm, 100 g ball held just off the palm while the power sphere
/// closes on it, let go once it holds, and 0.5 s later the palm turns down. Held 10 mm
/// farther out, the fingers close round it in the air and it drops into the palm when let
/// go, out of the grip.
fn place_ball_to_hold(
    commands: &mut Commands,
    (meshes, materials): (&mut Assets<Mesh>, &mut Assets<StandardMaterial>),
    (hand, frame): (Entity, &GlobalTransform),
) {
    let at = frame.transform_point(Vec3::new(0.09, -0.045, 0.005));
    let body = commands
        .spawn((
            Dropped,
            RigidBody::Kinematic,
            Collider::sphere(0.03),
            Mass(0.1),
            Friction::new(0.8),
            Mesh3d(meshes.add(Sphere::new(0.03))),
            MeshMaterial3d(materials.add(Color::srgb(0.35, 0.55, 0.9))),
            Transform::from_translation(at),
        ))
        .id();
    commands
        .entity(hand)
        .insert(Grasp::new(body).with_force(3.0));
    commands.insert_resource(Placed {
        body,
        released: false,
        turn_after: Some(0.5),
    });
}

/// Lets the placed body go to avian once the hand's grasp holds it (and turns the palm down
/// after, if asked); a grasp that fails lets it go at once.
fn placed(
    time: Res<Time>,
    placed: Option<ResMut<Placed>>,
    mut commands: Commands,
    hands: Query<&GraspState, With<Hand>>,
) {
    let Some(mut placed) = placed else {
        return;
    };
    let Some(state) = hands.iter().find(|s| s.object == placed.body) else {
        return;
    };
    if placed.released || state.phase == GraspPhase::Closing {
        return;
    }
    if let Ok(mut e) = commands.get_entity(placed.body) {
        e.insert(RigidBody::Dynamic);
    }
    if let Some(after) = placed.turn_after {
        commands.insert_resource(Turn {
            since: time.elapsed_secs() + after,
            down: true,
        });
    }
    placed.released = true;
}

/// Logs what the grasps say: held, failed (naming the digits that closed without touching)
/// or released.
fn tell_grasps(
    mut held: MessageReader<GraspHeld>,
    mut failed: MessageReader<GraspFailed>,
    mut released: MessageReader<GraspReleased>,
) {
    for m in held.read() {
        info!("{:?} holds {}", m.kind, m.object);
    }
    for m in failed.read() {
        warn!("the grasp of {} failed: {:?} missed", m.object, m.digits);
    }
    for m in released.read() {
        info!("let go of {}", m.object);
    }
}

/// Turns the palm down (about the forearm's axis, world X, as a forearm pronates) or back up
/// over 2 s.
fn turn(time: Res<Time>, turn: Option<Res<Turn>>, mut hands: Query<&mut Transform, With<Hand>>) {
    let Some(turn) = turn else {
        return;
    };
    let s = ((time.elapsed_secs() - turn.since) / 2.0).clamp(0.0, 1.0);
    let angle = PI * if turn.down { 1.0 - s } else { s };
    for mut t in &mut hands {
        t.rotation = Quat::from_rotation_x(angle);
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
