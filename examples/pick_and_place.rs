//! Pick and place with `Grasp` in an avian scene: a 60 mm, 50 g ball on a table, grasped by a
//! hand held palm down over it, carried 30 cm up while the hand turns 90° (2 s), held 0.5 s,
//! set down along the same path and let go, again and again. Arrows show each bone's push on
//! the ball this step (1 N = 5 cm); a window lists the contacts and their forces, and the
//! contacts as they start and end.
//!
//! ```sh
//! cargo run --release --features viewer,avian --example pick_and_place
//! # screenshot while carried, then exit:
//! cargo run --release --features viewer,avian --example pick_and_place -- --screenshot pick.png --at 3.2
//! # no window: one pick and place, then its figures (µs per update, the ball's drift in the hand)
//! cargo run --release --features viewer,avian --example pick_and_place -- --headless
//! # the same with avian at 64 Hz rather than stepping with the hands (100 Hz)
//! cargo run --release --features viewer,avian --example pick_and_place -- --headless --avian-hz 64
//! ```

use std::time::{Duration, Instant};

use avian3d::prelude::Friction;
use avian3d::prelude::*;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use bevy::time::TimeUpdateStrategy;
use bevy::window::WindowResolution;
use bevy_egui::{EguiContexts, EguiPlugin, EguiPrimaryContextPass, egui};
use bevy_hand::plugin::HandContacts;
use bevy_hand::plugin::avian::AvianStepTime;
use bevy_hand::prelude::*;
use bevy_hand::skeleton::BoneId;

/// The ball's radius (m).
const RADIUS: f32 = 0.03;
/// Where the hand waits over the ball, palm down (m, world).
const OVER: Vec3 = Vec3::new(-0.08, RADIUS + 0.055, -0.005);
/// How long the carry up, and the way back down, take (s).
const CARRY: f32 = 2.0;

#[derive(Resource, Default)]
struct Options {
    headless: bool,
    /// avian at this rate (Hz) rather than stepping with the hands (`--avian-hz`).
    avian_hz: Option<f64>,
    screenshot: Option<String>,
    at: f32,
}

fn options() -> Options {
    let mut o = Options {
        at: 3.2,
        ..default()
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--headless" => o.headless = true,
            "--avian-hz" => o.avian_hz = args.next().and_then(|s| s.parse().ok()),
            "--screenshot" => o.screenshot = args.next(),
            "--at" => o.at = args.next().and_then(|s| s.parse().ok()).unwrap_or(o.at),
            other => {
                eprintln!("unknown argument {other:?}");
                std::process::exit(2);
            }
        }
    }
    o
}

/// Where the pick and place stands: when the grasp held, and when the last cycle began (s).
#[derive(Resource, Default)]
struct Script {
    started: f32,
    held_at: Option<f32>,
    released: bool,
    /// The ball in the hand's frame when the carry began (m), and its farthest drift (m).
    start: Option<Vec3>,
    drift: f32,
    cycles: u32,
    /// How long the last grasp took to hold (s).
    took: Option<f32>,
}

#[derive(Component)]
struct Ball;

/// The contacts' starts and ends as text, the latest last.
#[derive(Resource, Default)]
struct ContactLog(Vec<String>);

fn main() {
    let options = options();
    let mut app = App::new();
    if options.headless {
        app.add_plugins((
            MinimalPlugins,
            TransformPlugin,
            bevy::asset::AssetPlugin::default(),
        ))
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(
            10,
        )));
    } else {
        if options.screenshot.is_some() {
            // One 10 ms step a frame, however slow the frames: a picture of the scene as it
            // runs in real time, not of a renderer too slow for the hands to keep up.
            app.insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(
                10,
            )));
        }
        app.insert_resource(ClearColor(Color::srgb(0.13, 0.14, 0.17)))
            .add_plugins(DefaultPlugins.set(WindowPlugin {
                primary_window: Some(Window {
                    title: "bevy_hand: pick and place".into(),
                    resolution: WindowResolution::new(1280, 800),
                    ..default()
                }),
                ..default()
            }))
            .add_plugins(EguiPlugin::default())
            .add_systems(Startup, scenery)
            .add_systems(Update, (arrows, log_contacts, screenshot))
            .add_systems(EguiPrimaryContextPass, contact_window);
    }
    app.add_plugins((
        PhysicsPlugins::default(),
        HandPlugin::default(),
        HandAvianPlugin,
    ))
    .init_resource::<Script>()
    .init_resource::<ContactLog>()
    .add_systems(Startup, setup)
    .add_systems(Update, script);
    let headless = options.headless;
    if let Some(hz) = options.avian_hz {
        app.insert_resource(bevy_hand::plugin::avian::HandAvianSettings {
            step_avian_with_hands: false,
            ..default()
        })
        .insert_resource(Time::<Fixed>::from_hz(hz));
    }
    app.insert_resource(options);
    if !headless {
        app.run();
        return;
    }
    app.finish();
    app.cleanup();
    // One cycle: settle, grasp, carry up, hold, carry down, let go, rest.
    let mut times = Vec::new();
    while app.world().resource::<Script>().cycles == 0 {
        let start = Instant::now();
        app.update();
        times.push(start.elapsed().as_secs_f64() * 1e6);
        if times.len() > 2000 {
            eprintln!("the grasp never held");
            std::process::exit(1);
        }
    }
    let script = app.world().resource::<Script>();
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    let p95 = sorted[(sorted.len() * 95 / 100).min(sorted.len() - 1)];
    let max = sorted[sorted.len() - 1];
    println!(
        "pick and place of a 60 mm, 50 g ball: held {:.2} s after the grasp began; drift in the hand while carried {:.2} mm",
        script.took.unwrap_or(f32::NAN),
        script.drift * 1e3
    );
    println!(
        "{} updates of 10 ms (the hand's step and avian's): mean {mean:.0} µs, p95 {p95:.0} µs, max {max:.0} µs, median {:.0} µs; real-time factor {:.2}",
        times.len(),
        sorted[sorted.len() / 2],
        1e4 / mean
    );
}

/// The table, the ball and the hand over it.
fn setup(
    mut commands: Commands,
    meshes: Option<ResMut<Assets<Mesh>>>,
    materials: Option<ResMut<Assets<StandardMaterial>>>,
) {
    let (table, ball) = match (meshes, materials) {
        (Some(mut meshes), Some(mut materials)) => (
            Some((
                Mesh3d(meshes.add(Cuboid::new(1.0, 0.04, 1.0))),
                MeshMaterial3d(materials.add(Color::srgb(0.3, 0.32, 0.35))),
            )),
            Some((
                Mesh3d(meshes.add(Sphere::new(RADIUS))),
                MeshMaterial3d(materials.add(Color::srgb(0.35, 0.55, 0.9))),
            )),
        ),
        _ => (None, None),
    };
    let mut t = commands.spawn((
        RigidBody::Static,
        Collider::cuboid(1.0, 0.04, 1.0),
        Transform::from_xyz(0.0, -0.02, 0.0),
    ));
    if let Some(look) = table {
        t.insert(look);
    }
    let mut b = commands.spawn((
        Ball,
        RigidBody::Dynamic,
        Collider::sphere(RADIUS),
        Mass(0.05),
        Friction::new(0.8),
        Transform::from_xyz(0.0, RADIUS, 0.0),
    ));
    if let Some(look) = ball.clone() {
        b.insert(look);
    }
    let windowed = ball.is_some();
    let mut hand = commands.spawn((
        Hand::default(),
        HandTissue::default(),
        Transform::from_translation(OVER),
    ));
    if windowed {
        hand.insert(HandSkin::default());
    }
}

/// A bone's name for the lists ("palm" for the palm pad, on no single bone).
fn name(bone: Option<BoneId>) -> String {
    bone.map_or("palm".into(), |b| match b {
        BoneId::Phalanx(d, s) => format!("{d:?} {}", ["proximal", "middle", "distal"][s.min(2)]),
        other => format!("{other:?}"),
    })
}

/// Camera and lights, for the window; the arrows drawn over the meshes.
fn scenery(mut commands: Commands, mut gizmos: ResMut<GizmoConfigStore>) {
    gizmos.config_mut::<DefaultGizmoConfigGroup>().0.depth_bias = -1.0;
    commands.spawn((
        Camera3d::default(),
        Transform::from_xyz(0.1, 0.4, 0.85).looking_at(Vec3::new(0.0, 0.2, 0.0), Vec3::Y),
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

/// The ball's centre (m, world) at this frame's time: avian's position moved on by its
/// velocity from avian's last step, which can be a fixed step earlier than the frame.
fn ball_now(world: &World, position: &Position, velocity: &LinearVelocity) -> Vec3 {
    let now = world.resource::<Time<Virtual>>().elapsed();
    let ahead = world
        .resource::<AvianStepTime>()
        .0
        .map_or(0.0, |at| now.saturating_sub(at).as_secs_f32());
    position.0 + velocity.0 * ahead
}

/// The pick and place, by the clock: grasp at 0.3 s, carry once the grasp holds (after
/// 0.3 s more to settle), let go on the table, start again 1.5 s later with the ball where it
/// lies.
fn script(world: &mut World) {
    let t = world.resource::<Time<Virtual>>().elapsed_secs();
    let mut hands = world.query_filtered::<Entity, With<Hand>>();
    let mut balls = world.query_filtered::<(Entity, &Position, &LinearVelocity), With<Ball>>();
    let (Some(hand), Some((ball, position, velocity))) = (
        hands.iter(world).next(),
        balls.iter(world).next().map(|(e, p, v)| (e, *p, *v)),
    ) else {
        return;
    };
    let at = ball_now(world, &position, &velocity);
    let state = world.get::<GraspState>(hand).map(|s| s.phase.clone());
    let mut script = std::mem::take(&mut *world.resource_mut::<Script>());
    let local = t - script.started;
    if local >= 0.3 && world.get::<Grasp>(hand).is_none() && !script.released {
        world
            .entity_mut(hand)
            .insert(Grasp::new(ball).with_force(1.5));
    }
    if script.held_at.is_none() && state == Some(GraspPhase::Holding) {
        script.held_at = Some(local);
        script.took = Some(local - 0.3);
    }
    if let Some(held) = script.held_at {
        let s = ((local - held - 0.3) / CARRY).clamp(0.0, 1.0);
        let back = ((local - held - 0.3 - CARRY - 0.5) / CARRY).clamp(0.0, 1.0);
        let e = |s: f32| s * s * (3.0 - 2.0 * s);
        let lift = e(s) - e(back);
        let pose = Transform::from_translation(OVER + Vec3::Y * 0.3 * lift)
            .with_rotation(Quat::from_rotation_y(std::f32::consts::FRAC_PI_2 * lift));
        let frame = *world.get::<GlobalTransform>(hand).unwrap();
        if s > 0.0 && back < 1.0 {
            let in_hand = frame.affine().inverse().transform_point3(at);
            let start = *script.start.get_or_insert(in_hand);
            script.drift = script.drift.max(in_hand.distance(start));
        }
        *world.get_mut::<Transform>(hand).unwrap() = pose;
        if back >= 1.0 && !script.released {
            world.entity_mut(hand).remove::<Grasp>();
            script.released = true;
        }
        if back >= 1.0 && local - held - 0.3 - 2.0 * CARRY - 0.5 > 1.5 {
            script.cycles += 1;
            script.started = t;
            script.held_at = None;
            script.released = false;
            script.start = None;
        }
    }
    *world.resource_mut::<Script>() = script;
}

/// Each bone's push on the ball, as an arrow onto its point (1 N = 5 cm), orange where the
/// bone's own barrier pushes too.
fn arrows(hands: Query<&HandContacts>, mut gizmos: Gizmos) {
    for contacts in &hands {
        for c in &contacts.contacts {
            let color = if c.barrier_force.length() > 0.0 {
                Color::srgb(1.0, 0.45, 0.2)
            } else {
                Color::srgb(1.0, 0.9, 0.2)
            };
            gizmos.arrow(c.point - c.force * 0.05, c.point, color);
        }
    }
}

fn log_contacts(
    mut started: MessageReader<HandContactStart>,
    mut ended: MessageReader<HandContactEnd>,
    mut log: ResMut<ContactLog>,
    time: Res<Time>,
) {
    let t = time.elapsed_secs();
    for s in started.read() {
        log.0.push(format!(
            "{t:6.2} s  + {}  {:.2} N",
            name(s.bone),
            s.force.length()
        ));
    }
    for e in ended.read() {
        log.0.push(format!("{t:6.2} s  - {}", name(e.bone)));
    }
    let n = log.0.len();
    if n > 12 {
        log.0.drain(..n - 12);
    }
}

fn contact_window(
    mut contexts: EguiContexts,
    log: Res<ContactLog>,
    hands: Query<(&HandContacts, Option<&GraspState>)>,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    egui::Window::new("contacts")
        .default_width(300.0)
        .show(ctx, |ui| {
            for (contacts, state) in &hands {
                if let Some(s) = state {
                    let phase = match &s.phase {
                        GraspPhase::Closing => "closing".to_string(),
                        GraspPhase::Holding => "holding".to_string(),
                        GraspPhase::Failed(d) => format!("failed ({} missed)", d.len()),
                    };
                    ui.label(format!("grasp: {:?}, {phase}", s.kind));
                }
                for c in &contacts.contacts {
                    ui.monospace(format!("{:<16} {:.2} N", name(c.bone), c.force.length()));
                }
            }
            ui.separator();
            ui.label("started (+) and ended (−), per frame:");
            for line in &log.0 {
                ui.monospace(line);
            }
        });
    Ok(())
}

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
