//! Two hands whose tissue touches ([`HandWorld`]): a right hand palm down and a left hand palm
//! up under it, closing with their fingers between each other's (the clasp), or the right
//! index pressing the left palm (the press). In a window the two hands' tissue is drawn as it
//! deforms; `--headless` prints what a step costs against a single hand, with the bounds.
//!
//! ```sh
//! cargo run --release --features viewer --example two_hands
//! cargo run --release --features viewer --example two_hands -- --scene press
//! cargo run --release --features viewer --example two_hands -- --headless
//! cargo run --release --features viewer --example two_hands -- --screenshot clasp.png --at 1.5
//! cargo run --release --features viewer --example two_hands -- --scenario assets/scenarios/two_hands/press.ron
//! ```
//!
//! `--skin` draws each hand's skin (`HandWorld::set_skin`) instead of its tissue.
//! `--scenario FILE` plays a two-hand scenario file (one with a `second_hand`) as the runner
//! steps it; `cargo run --release --example simulate -- FILE` measures it.

#[path = "common/rng.rs"]
mod rng;
#[path = "common/scenario.rs"]
mod scenario;
#[path = "common/stats.rs"]
mod stats;

use std::f64::consts::PI;

use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use bevy::window::WindowResolution;
use bevy_platform::time::Instant;
use glam::{DQuat, DVec3};

use bevy_hand::anatomy::{Digit, HandModel, TendonKind};
use bevy_hand::plugin::{to_bevy_mesh, write_vertices};
use bevy_hand::simulation::HandWorld;
use bevy_hand::skeleton::{BoneId, BonePose, ForceTable, Preset};
use bevy_hand::skin::SkinConfig;
use bevy_hand::tissue::{TissueConfig, TissueStepOptions};

const DT: f64 = 0.01;

/// Which scene to run.
#[derive(Clone, Copy, PartialEq)]
enum Scene {
    /// Fingers interlaced, both hands closing with the grasp preset's forces.
    Clasp,
    /// The right index pulled by FDP 3 N and FDS 2 N onto the left palm.
    Press,
}

#[derive(Resource, Clone)]
struct Options {
    scene: Scene,
    /// Share of the grasp preset's forces the clasp closes with.
    share: f64,
    headless: bool,
    screenshot: Option<String>,
    /// Simulated time of the screenshot (s).
    at: f64,
    /// A two-hand scenario file to play instead of the scene.
    scenario: Option<String>,
    /// Draw each hand's skin instead of its tissue.
    skin: bool,
}

fn options() -> Options {
    let mut o = Options {
        scene: Scene::Clasp,
        share: 1.0,
        headless: false,
        screenshot: None,
        at: 1.5,
        scenario: None,
        skin: false,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--scene" => {
                o.scene = match args.next().as_deref() {
                    Some("press") => Scene::Press,
                    _ => Scene::Clasp,
                }
            }
            "--share" => o.share = args.next().and_then(|s| s.parse().ok()).unwrap_or(1.0),
            "--headless" => o.headless = true,
            "--screenshot" => o.screenshot = args.next(),
            "--at" => o.at = args.next().and_then(|s| s.parse().ok()).unwrap_or(1.5),
            "--scenario" => o.scenario = args.next(),
            "--skin" => o.skin = true,
            other => eprintln!("unknown argument {other}"),
        }
    }
    o
}

/// The left hand's frame for a scene: palm up, under the right hand.
fn left_root(scene: Scene) -> BonePose {
    let turn = DQuat::from_rotation_x(PI);
    match scene {
        // Fingers of one between the other's: 45 mm below, 6.5 mm across.
        Scene::Clasp => BonePose {
            rotation: turn,
            translation: DVec3::new(0.0, -0.045, 0.0065),
        },
        Scene::Press => press_root(turn),
    }
}

/// The left palm's top 10 mm under the right index's middle phalanx.
fn press_root(turn: DQuat) -> BonePose {
    let probe = world_with(BonePose {
        rotation: turn,
        translation: DVec3::ZERO,
    });
    let nodes = |hand: usize, id: Option<BoneId>| -> Vec<DVec3> {
        let slot = &probe.slots[hand];
        let part = slot
            .parts
            .clone()
            .map(|p| &probe.tissue.parts[p])
            .find(|p| p.id == id)
            .expect("the part");
        let pose = part.bone.map_or(BonePose::default(), |b| probe.poses()[b]);
        part.mesh.positions[..part.mesh.surface_count]
            .iter()
            .map(|&p| pose.transform_point(p))
            .collect()
    };
    let pad = nodes(0, Some(BoneId::Phalanx(Digit::Index, 1)))
        .into_iter()
        .min_by(|a, b| a.y.total_cmp(&b.y))
        .expect("nodes");
    let top = nodes(1, None)
        .into_iter()
        .max_by(|a, b| a.y.total_cmp(&b.y))
        .expect("nodes");
    BonePose {
        rotation: turn,
        translation: pad - top - DVec3::Y * 0.01,
    }
}

fn world_with(left: BonePose) -> HandWorld {
    let right = HandModel::generic();
    let mirrored = right.mirrored();
    HandWorld::new(
        &[(right, BonePose::default()), (mirrored, left)],
        &TissueConfig::default(),
    )
    .expect("a valid world")
}

/// The scene's world, its hands driven.
fn scene_world(o: &Options) -> HandWorld {
    let mut world = world_with(left_root(o.scene));
    let (right, left) = forces(o);
    world.hands[0].drive.retarget(&right, 0.5).expect("forces");
    world.hands[1].drive.retarget(&left, 0.5).expect("forces");
    world
}

/// The right and the left hand's forces (N).
fn forces(o: &Options) -> (ForceTable, ForceTable) {
    match o.scene {
        Scene::Clasp => {
            let mut f = Preset::Grasp.forces();
            for x in f.iter_mut().flatten() {
                *x *= o.share;
            }
            (f, f)
        }
        Scene::Press => {
            let mut f = Preset::Rest.forces();
            f[Digit::Index.index()][TendonKind::Fdp as usize] = 3.0;
            f[Digit::Index.index()][TendonKind::Fds as usize] = 2.0;
            (f, Preset::Rest.forces())
        }
    }
}

/// Steps `world` for `steps`; prints the step's cost and the bounds.
fn measure(name: &str, world: &mut HandWorld, steps: u64) {
    let options = TissueStepOptions::default();
    let mut times = Vec::with_capacity(steps as usize);
    let (mut penetration, mut volume, mut across) = (0.0_f64, 0.0_f64, 0);
    for _ in 0..steps {
        let start = Instant::now();
        let stats = world.step(DT, &options);
        times.push(start.elapsed().as_secs_f64() * 1e6);
        penetration = penetration.max(stats.max_penetration_after);
        volume = volume.max(stats.max_volume_error);
        if world.hands.len() > 1 {
            across = across.max(world.contacts_between(0, 1) + world.contacts_between(1, 0));
        }
    }
    println!(
        "{name}: {}; penetration {:.4} mm, volume error {:.2e}, most nodes across {across}",
        stats::summarize(&times).describe(steps, DT),
        penetration * 1e3,
        volume
    );
}

fn headless(o: &Options) {
    let steps = (o.at.max(0.5) / DT).round() as u64;
    // Rounds alternate a single right hand on the same forces with the pair: the machine is
    // shared, so the two are compared within one run.
    for round in 1..=2 {
        println!("round {round}, {steps} steps of {DT} s:");
        measure("  one hand ", &mut single_hand(o), steps);
        measure("  two hands", &mut scene_world(o), steps);
    }
}

/// A fresh single right hand on the scene's right-hand forces.
fn single_hand(o: &Options) -> HandWorld {
    let mut single = HandWorld::new(
        &[(HandModel::generic(), BonePose::default())],
        &TissueConfig::default(),
    )
    .expect("a valid world");
    single.hands[0]
        .drive
        .retarget(&forces(o).0, 0.5)
        .expect("forces");
    single
}

/// The world being shown, and the steps it has taken.
#[derive(Resource)]
struct Shown(HandWorld, u64);

/// A played scenario: each hand's keyframes, the next one due, and the tissue step it asks for.
#[derive(Resource)]
struct Script {
    keyframes: [Vec<scenario::Keyframe>; 2],
    next: [usize; 2],
    options: TissueStepOptions,
}

/// The world of a two-hand scenario file, and its script.
fn scenario_world(path: &str) -> Result<(HandWorld, Script), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let s: scenario::Scenario = ron::from_str(&text).map_err(|e| format!("{path}:{e}"))?;
    let second = s
        .second_hand
        .as_ref()
        .ok_or_else(|| format!("{path}: no second_hand; the viewer `hand` plays one hand"))?;
    let model = s.model.model().map_err(|e| format!("{path}: {e}"))?;
    let other = model.clone().with_side(second.side);
    let root = second.root().map_err(|e| format!("{path}: {e}"))?;
    let keyframes = [
        scenario::timeline(&s.keyframes, s.random.as_ref(), &model, s.duration),
        scenario::timeline(
            &second.keyframes,
            second.random.as_ref(),
            &other,
            s.duration,
        ),
    ];
    let [Ok(first), Ok(second)] = keyframes else {
        return Err(format!("{path}: random keyframes out of range"));
    };
    let world = HandWorld::new(
        &[(model, BonePose::default()), (other, root)],
        &s.settings.tissue_config(),
    )
    .map_err(|e| format!("{path}: {e}"))?;
    let script = Script {
        keyframes: [first, second],
        next: [0, 0],
        options: s.settings.step_options(),
    };
    Ok((world, script))
}

/// Which tissue part a mesh entity draws.
#[derive(Component)]
struct PartMesh(usize);

/// Which hand's skin a mesh entity draws.
#[derive(Component)]
struct SkinMesh(usize);

fn main() {
    let o = options();
    let mut app = App::new();
    let with_skins = |mut world: HandWorld| {
        if o.skin {
            for hand in 0..world.hands.len() {
                world
                    .set_skin(hand, Some(&SkinConfig::default()))
                    .expect("the default skin");
            }
        }
        world
    };
    if let Some(path) = &o.scenario {
        let (world, script) = scenario_world(path).unwrap_or_else(|e| {
            eprintln!("error: {e}");
            std::process::exit(2);
        });
        if o.headless {
            eprintln!("error: --headless measures the scenes; measure a scenario with `simulate`");
            std::process::exit(2);
        }
        app.insert_resource(Shown(with_skins(world), 0))
            .insert_resource(script);
    } else if o.headless {
        headless(&o);
        return;
    } else {
        app.insert_resource(Shown(with_skins(scene_world(&o)), 0));
    }
    app.insert_resource(ClearColor(Color::srgb(0.13, 0.14, 0.17)))
        .insert_resource(o)
        .add_plugins(DefaultPlugins.set(WindowPlugin {
            primary_window: Some(Window {
                title: "bevy_hand: two hands".into(),
                resolution: WindowResolution::new(1280, 800),
                ..default()
            }),
            ..default()
        }))
        .add_systems(Startup, setup)
        .add_systems(Update, (step, screenshot).chain())
        .run();
}

/// Part `p`'s bone pose in the world, as a transform.
fn part_transform(world: &HandWorld, p: usize) -> Transform {
    let pose = world.tissue.parts[p]
        .bone
        .map_or(BonePose::default(), |b| world.poses()[b]);
    Transform {
        translation: pose.translation.as_vec3(),
        rotation: pose.rotation.as_quat(),
        ..default()
    }
}

/// Hand `hand`'s frame in the world, as a transform.
fn root_transform(world: &HandWorld, hand: usize) -> Transform {
    let root = world.root(hand).unwrap_or_default();
    Transform {
        translation: root.translation.as_vec3(),
        rotation: root.rotation.as_quat(),
        ..default()
    }
}

/// The corners of the box around both hands' tissue (m, world frame).
fn world_box(world: &HandWorld) -> (Vec3, Vec3) {
    let (mut low, mut high) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for part in &world.tissue.parts {
        let pose = part.bone.map_or(BonePose::default(), |b| world.poses()[b]);
        for &p in &part.mesh.positions {
            let p = pose.transform_point(p).as_vec3();
            (low, high) = (low.min(p), high.max(p));
        }
    }
    (low, high)
}

/// The right hand's part on bone `id`.
fn part_index(world: &HandWorld, id: BoneId) -> usize {
    world.slots[0]
        .parts
        .clone()
        .find(|&p| world.tissue.parts[p].id == Some(id))
        .expect("the part")
}

fn setup(
    mut commands: Commands,
    shown: Res<Shown>,
    o: Res<Options>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let colours = [Color::srgb(0.86, 0.62, 0.52), Color::srgb(0.55, 0.68, 0.86)];
    for (hand, slot) in shown.0.slots.iter().enumerate() {
        let material = materials.add(StandardMaterial {
            base_color: colours[hand % 2],
            perceptual_roughness: 0.7,
            ..default()
        });
        if let Some(skin) = shown.0.skin(hand) {
            commands.spawn((
                Mesh3d(meshes.add(to_bevy_mesh(&skin.mesh_data()))),
                MeshMaterial3d(material.clone()),
                root_transform(&shown.0, hand),
                SkinMesh(hand),
            ));
            continue;
        }
        for p in slot.parts.clone() {
            let data = shown.0.tissue.parts[p].mesh.surface_mesh_data();
            commands.spawn((
                Mesh3d(meshes.add(to_bevy_mesh(&data))),
                MeshMaterial3d(material.clone()),
                part_transform(&shown.0, p),
                PartMesh(p),
            ));
        }
    }
    let camera = match o.scene {
        // A played scenario: both hands in view, from above the thumbs' side.
        _ if o.scenario.is_some() => {
            let (low, high) = world_box(&shown.0);
            let centre = (low + high) / 2.0;
            let reach = (high - low).length();
            Transform::from_translation(centre + Vec3::new(0.45, 0.55, 0.7).normalize() * reach)
                .looking_at(centre, Vec3::Y)
        }
        Scene::Clasp => {
            Transform::from_xyz(0.17, 0.03, 0.13).looking_at(Vec3::new(0.085, -0.025, 0.0), Vec3::Y)
        }
        // From the thumb's side, at the index's middle phalanx.
        Scene::Press => {
            let world = &shown.0;
            let bone = world.tissue.parts[part_index(world, BoneId::Phalanx(Digit::Index, 1))]
                .bone
                .expect("a phalanx");
            let focus = world.poses()[bone].translation.as_vec3() + Vec3::new(0.01, -0.01, 0.0);
            Transform::from_translation(focus + Vec3::new(0.02, 0.08, -0.17))
                .looking_at(focus, Vec3::Y)
        }
    };
    commands.spawn((Camera3d::default(), camera));
    commands.spawn((
        DirectionalLight {
            illuminance: 9000.0,
            shadow_maps_enabled: false,
            ..default()
        },
        Transform::from_xyz(0.4, 0.5, 0.5).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.insert_resource(GlobalAmbientLight {
        brightness: 400.0,
        ..default()
    });
}

/// One 10 ms step a frame (slow-motion on a slow machine, so every frame shows a step), and
/// the meshes moved to it.
fn step(
    mut shown: ResMut<Shown>,
    script: Option<ResMut<Script>>,
    mut parts: Query<(&PartMesh, &Mesh3d, &mut Transform), Without<SkinMesh>>,
    mut skins: Query<(&SkinMesh, &Mesh3d, &mut Transform), Without<PartMesh>>,
    mut meshes: ResMut<Assets<Mesh>>,
) {
    let options = match script {
        Some(mut script) => {
            let time = shown.1 as f64 * DT;
            let Script {
                keyframes, next, ..
            } = &mut *script;
            for (hand, field) in [(0, "keyframes"), (1, "second_hand.keyframes")] {
                let sim = &mut shown.0.hands[hand];
                if let Err(e) =
                    scenario::apply_due(sim, &keyframes[hand], &mut next[hand], time, field)
                {
                    eprintln!("error: {e}");
                    std::process::exit(2);
                }
            }
            script.options
        }
        None => TissueStepOptions::default(),
    };
    shown.0.step(DT, &options);
    shown.1 += 1;
    for (part, handle, mut transform) in &mut parts {
        *transform = part_transform(&shown.0, part.0);
        let Some(mut mesh) = meshes.get_mut(&handle.0) else {
            continue;
        };
        let data = shown.0.tissue.parts[part.0].mesh.surface_mesh_data();
        write_vertices(
            &mut mesh,
            data.positions.into_iter(),
            data.normals.into_iter(),
        );
    }
    for (skin, handle, mut transform) in &mut skins {
        *transform = root_transform(&shown.0, skin.0);
        let (Some(surface), Some(mut mesh)) = (shown.0.skin(skin.0), meshes.get_mut(&handle.0))
        else {
            continue;
        };
        write_vertices(
            &mut mesh,
            surface.positions.iter().copied(),
            surface.normals.iter().copied(),
        );
    }
}

/// Saves the screenshot once `--at` seconds are simulated, and exits a few frames later.
fn screenshot(
    o: Res<Options>,
    shown: Res<Shown>,
    mut commands: Commands,
    mut taken: Local<Option<u32>>,
    mut exit: MessageWriter<AppExit>,
) {
    let Some(path) = &o.screenshot else {
        return;
    };
    match *taken {
        None if shown.1 as f64 * DT >= o.at => {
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
