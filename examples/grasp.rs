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
//! # a tip pinch of a cube, let go to avian after 1 s:
//! cargo run --release --features viewer,avian --example grasp -- --pinch --screenshot pinch.png --at 3
//! # a key pinch of the cube closed by position (joint targets), then gripped by force:
//! cargo run --release --features viewer,avian --example grasp -- --key-pinch --screenshot key.png --at 3
//! ```
//!
//! Keys: `B` ball (40 mm, 50 g), `C` cube (30 mm, 30 g), `Y` cylinder (30 × 60 mm, 40 g)
//! dropped 10 cm above the palm, `S` a soft ball (40 mm, the tissue's material) laid on it; `G` close the
//! hand (a power grasp), `O` back to the light cup it starts in, `P` a tip pinch of a 20 mm
//! cube (held still while the pads close, then let go), `K` a key pinch of it (the thumb's pad
//! on the side of the index, the pose reached by joint targets, then gripped by force), `T`
//! turn the palm down and back up over 2 s, `X` clear. The pinches and `--hold` close by
//! force and, as the cube or ball is let go, hold the digits at the angles reached
//! (`JointTargets::holding`), as `tests/avian.rs` does: held by force alone, a grasp creeps.
//! The tip pinch's contacts roll over the pulps (`skeleton::PINCH_ROLL`): the generic thumb's
//! pad cannot face the index's at 20 mm, the index pulp's radial flank can.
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

#[path = "../tests/common/grasp_forces.rs"]
mod grasp_forces;
use bevy_hand::ui::HandPanelPlugin;
use grasp_forces::{
    LATERAL_PINCH_CUBE, TIP_PINCH_CUBE, cup, lateral_pinch_close, lateral_pinch_grip,
    lateral_pinch_targets, power_grasp, tip_pinch_close, tip_pinch_grip,
};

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

/// A body held still where a grasp closes on it while the grasp's forces play, then let go to
/// avian (`P`, `--pinch`, `--hold`).
#[derive(Resource)]
struct Placed {
    /// When it was placed (s, virtual time).
    since: f32,
    body: Entity,
    /// What the hand is driven by from each time (s after `since`), in order.
    script: Vec<(f32, Drive)>,
    next: usize,
    /// When it is let go (s after `since`).
    release_at: f32,
    released: bool,
    /// Turn the palm down this long after the release (s).
    turn_after: Option<f32>,
}

/// One entry of a placed body's script.
#[derive(Clone)]
enum Drive {
    /// These tendon forces.
    Forces(TendonForces),
    /// These joint targets (the forces follow them), or none: the forces stay where the
    /// targets left them.
    Targets(Option<JointTargets>),
    /// Hold these digits at the angles they have reached ([`JointTargets::holding`]): the
    /// grasp held by position, as the tests hold theirs (held by force, it creeps).
    Hold(&'static [Digit]),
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
        .add_systems(Update, (keys, scripted, placed, turn, screenshot));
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
    let at = Transform::from_xyz(0.05, 0.10, 0.0);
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
    mut hands: Query<(Entity, &mut TendonForces, &GlobalTransform), With<Hand>>,
    dropped: Query<Entity, With<Dropped>>,
    turning: Option<Res<Turn>>,
) {
    let Ok((hand, _, hand_transform)) = hands.single() else {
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
    for (key, pinch) in [(KeyCode::KeyP, Pinch::Tip), (KeyCode::KeyK, Pinch::Key)] {
        if input.just_pressed(key) {
            start_pinch(
                &mut commands,
                (&mut meshes, &mut materials),
                (&hand_transform, pinch),
                time.elapsed_secs(),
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
    if [KeyCode::KeyG, KeyCode::KeyO, KeyCode::KeyX]
        .iter()
        .any(|k| input.just_pressed(*k))
    {
        // The user takes over: a pinch's script and its targets stop.
        commands.remove_resource::<Placed>();
        for (hand, _, _) in hands.iter() {
            commands.entity(hand).remove::<JointTargets>();
        }
    }
    let mut hands = hands.iter_mut().map(|(_, f, _)| f);
    if input.just_pressed(KeyCode::KeyG) {
        for mut f in hands.by_ref() {
            *f = power_grasp();
        }
    }
    if input.just_pressed(KeyCode::KeyO) {
        for mut f in hands {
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
    mut done: Local<(bool, bool, bool, bool)>,
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut hands: Query<(Entity, &mut TendonForces, &GlobalTransform), With<Hand>>,
) {
    let Ok((hand, _, hand_transform)) = hands.single() else {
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
        let now = time.elapsed_secs();
        if options.hold {
            place_ball_to_hold(&mut commands, assets, &hand_transform, now);
        } else {
            let pinch = if options.key_pinch {
                Pinch::Key
            } else {
                Pinch::Tip
            };
            start_pinch(&mut commands, assets, (&hand_transform, pinch), now);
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
    let mut hands = hands.iter_mut().map(|(_, f, _)| f);
    if let (Some(at), false) = (options.close_at, done.1)
        && time.elapsed_secs() >= at
    {
        for mut f in hands.by_ref() {
            *f = power_grasp();
        }
        done.1 = true;
    }
}

/// Which pinch of the cube.
#[derive(Clone, Copy)]
enum Pinch {
    /// Thumb pad to index pad, closed by force.
    Tip,
    /// Thumb pad to the index's side, closed by position, gripped by force.
    Key,
}

/// Puts a kinematic 20 mm cube where the pinch closes (`tests/avian.rs`'s pinches): the pads
/// close (0.6 s) and grip (0.4 s), then the cube is let go.
fn start_pinch(
    commands: &mut Commands,
    (meshes, materials): (&mut Assets<Mesh>, &mut Assets<StandardMaterial>),
    (hand, pinch): (&GlobalTransform, Pinch),
    now: f32,
) {
    let ((place, turn), script) = match pinch {
        Pinch::Tip => (
            TIP_PINCH_CUBE,
            vec![
                (0.0, Drive::Forces(tip_pinch_close())),
                (0.6, Drive::Forces(tip_pinch_grip())),
                (1.0, Drive::Hold(&[Digit::Thumb, Digit::Index])),
            ],
        ),
        Pinch::Key => (
            LATERAL_PINCH_CUBE,
            vec![
                (0.0, Drive::Forces(lateral_pinch_close())),
                (0.0, Drive::Targets(Some(lateral_pinch_targets()))),
                (0.6, Drive::Targets(None)),
                (0.6, Drive::Forces(lateral_pinch_grip())),
                (1.0, Drive::Hold(&[Digit::Thumb, Digit::Index])),
            ],
        ),
    };
    let at = hand.compute_transform()
        * Transform::from_translation(Vec3::from(place))
            .with_rotation(Quat::from_scaled_axis(Vec3::from(turn)));
    let body = commands
        .spawn((
            Dropped,
            RigidBody::Kinematic,
            Collider::cuboid(0.02, 0.02, 0.02),
            Mass(0.01),
            Friction::new(0.8),
            Mesh3d(meshes.add(Cuboid::new(0.02, 0.02, 0.02))),
            MeshMaterial3d(materials.add(Color::srgb(0.9, 0.6, 0.3))),
            at,
        ))
        .id();
    commands.insert_resource(Placed {
        since: now,
        body,
        script,
        next: 0,
        release_at: 1.0,
        released: false,
        turn_after: None,
    });
}

/// `tests/avian.rs`'s palm-down hold: a 60 mm, 100 g ball held over the fingers' bases while
/// the power grasp closes (1 s), let go, and 0.5 s later the palm turns down.
fn place_ball_to_hold(
    commands: &mut Commands,
    (meshes, materials): (&mut Assets<Mesh>, &mut Assets<StandardMaterial>),
    hand: &GlobalTransform,
    now: f32,
) {
    let at = hand.transform_point(Vec3::new(0.09, -0.042, 0.0));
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
    commands.insert_resource(Placed {
        since: now,
        body,
        script: vec![
            (0.0, Drive::Forces(power_grasp())),
            (1.0, Drive::Hold(&Digit::ALL)),
        ],
        next: 0,
        release_at: 1.0,
        released: false,
        turn_after: Some(0.5),
    });
}

/// Plays the placed body's script: the hand's forces at their times, then the release (and
/// the palm's turn, if asked). Each step is taken once, by its flag, not in a time window a
/// slow software-rendered frame can miss.
fn placed(
    time: Res<Time>,
    placed: Option<ResMut<Placed>>,
    mut commands: Commands,
    mut hands: Query<(Entity, &mut TendonForces, &JointAngles), With<Hand>>,
) {
    let Some(mut placed) = placed else {
        return;
    };
    let t = time.elapsed_secs() - placed.since;
    while let Some((at, drive)) = placed.script.get(placed.next).cloned()
        && t >= at
    {
        for (hand, mut f, angles) in &mut hands {
            match &drive {
                Drive::Hold(digits) => {
                    commands
                        .entity(hand)
                        .insert(JointTargets::holding(angles, digits));
                }
                Drive::Forces(forces) => *f = forces.clone(),
                Drive::Targets(Some(targets)) => {
                    commands.entity(hand).insert(targets.clone());
                }
                Drive::Targets(None) => {
                    commands.entity(hand).remove::<JointTargets>();
                }
            }
        }
        placed.next += 1;
    }
    if t >= placed.release_at && !placed.released {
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
