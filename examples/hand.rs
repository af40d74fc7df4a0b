//! The viewer: an orbit camera, a lit scene, the hand and the egui panel.
//!
//! ```sh
//! cargo run --release --features viewer --example hand
//! # a screenshot of a pose, then exit:
//! cargo run --release --features viewer --example hand -- --preset fist --screenshot fist.png
//! ```
//!
//! Drag with the left mouse button to orbit (or, pressed on the panel's object, to move it),
//! scroll to zoom. Options: `--preset NAME`, `--pose NAME` (a pose of
//! `assets/poses/library.poses.ron`, held by joint targets),
//! `--screenshot FILE`, `--frames N`, `--yaw RAD`, `--pitch RAD`, `--wireframe`,
//! `--triangles N` (skin budget, default 2000), `--skin-opacity A` (0–1), `--no-skin`,
//! `--no-tissue`, `--no-bones`, `--object ball|cube|cylinder|plate` with `--object-at X,Y,Z`
//! (mm, hand frame: X along the fingers, −Y palmar) and `--object-scale S`, `--no-reaction` (the
//! contacts do not push the joints and objects do not stop the bones: the paper's step), `--transition S` (seconds to reach the
//! preset's forces; 0 by default), `--septum N` (N/m per kg tying each tissue node to its bone;
//! 1e6 by default here, 0 is the paper's tissue), `--scenario FILE` (plays a scenario file of the
//! runner `simulate`: its keyframes at their times and its objects on their paths, with the
//! runner's tissue (no septa), e.g. `assets/scenarios/objects/tip_pinch_cube.ron`), `--wrist
//! F,U` (wrist flexion and ulnar deviation to hold, degrees: with `--pose` its targets, else
//! the wrist's least-effort forces beside the preset's), `--distance M` (camera distance,
//! 0.34 m by default), `--no-panel` (the scene alone, the hand centred; `H` toggles the panel),
//! `--record DIR` with `--record-frames N` (60) and `--record-every K` (2): starts at rest, and
//! once the skin is up and `--frames` have passed, moves to the preset or pose asked for and
//! saves every K-th of the next N×K frames as `DIR/frame_000.png`…, virtual time advancing
//! 1/30 s a frame whatever the renderer's speed (for an animation of a grasp).

use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll};
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use bevy::window::WindowResolution;
use bevy_egui::EguiPlugin;
use bevy_egui::input::EguiWantsInput;
use bevy_hand::debug::HandDebugPlugin;
use bevy_hand::plugin::HandView;
use bevy_hand::prelude::*;
use bevy_hand::skeleton::PoseLibrary;
use bevy_hand::ui::HandPanelPlugin;

#[path = "common/playback.rs"]
mod playback;
#[path = "common/rng.rs"]
mod rng;
#[path = "common/scenario.rs"]
mod scenario;
use playback::{Playback, play_scenario, start_scenario};

/// The viewer ties each tissue node to its bone (N/m per kg of node mass: about 10–60 N/m on
/// a pulp's node at the default resolution; the library's default is 0, the paper's): the
/// mouse can drag an object through a finger, and without the septa the pulp it pushed over
/// its bone settles folded inside out (12 mm off, README).
const VIEWER_SEPTUM_STIFFNESS: f64 = 1e6;

/// Command-line options.
#[derive(Resource, Default)]
struct Options {
    /// A scenario file to play.
    scenario: Option<String>,
    preset: Option<Preset>,
    /// A pose of `assets/poses/library.poses.ron`, as the hand's joint targets.
    pose: Option<(String, JointTargets)>,
    screenshot: Option<String>,
    /// Frames to wait before the screenshot, so the pipelines have compiled.
    frames: u32,
    /// Camera yaw and pitch about the hand (rad).
    yaw: f32,
    pitch: f32,
    /// Start with the tissue wireframe gizmo on.
    wireframe: bool,
    /// Skin triangle budget.
    triangles: usize,
    /// Skin opacity (0–1).
    skin_opacity: f32,
    /// Show the skin, the tissue and the bones.
    skin: bool,
    tissue: bool,
    bones: bool,
    /// A scene object placed from the start, and where (hand frame, m).
    object: Option<bevy_hand::ui::PanelShape>,
    object_at: Vec3,
    /// Its size relative to the panel's base shape.
    object_scale: f32,
    /// The tissue's contacts push the joints.
    reaction: bool,
    /// Seconds to reach the preset's forces (0: at once).
    transition: f64,
    /// Stiffness (N/m per kg of node mass) tying each tissue node to its rest place on its bone.
    septum: f64,
    /// Wrist flexion and ulnar deviation to hold (rad).
    wrist: Option<[f64; 2]>,
    /// Camera distance from its focus (m).
    distance: f32,
    /// Draw the egui panel.
    panel: bool,
    /// A folder to save a frame sequence in.
    record: Option<String>,
    /// How many frames the sequence has, and every how many rendered frames one is saved.
    record_frames: u32,
    record_every: u32,
}

fn options() -> Options {
    let mut o = Options {
        frames: 150,
        yaw: 0.5,
        pitch: 0.2,
        triangles: 2000,
        skin_opacity: 1.0,
        skin: true,
        tissue: true,
        bones: true,
        object_scale: 1.0,
        septum: VIEWER_SEPTUM_STIFFNESS,
        reaction: true,
        distance: 0.34,
        panel: true,
        record_frames: 60,
        record_every: 2,
        ..default()
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--preset" => {
                let name = args.next().unwrap_or_default();
                o.preset = Preset::ALL.into_iter().find(|p| p.name() == name);
                if o.preset.is_none() {
                    eprintln!(
                        "unknown preset {name:?}; use rest, fist, point, extend, pinch or grasp"
                    );
                    std::process::exit(2);
                }
            }
            "--pose" => {
                let name = args.next().unwrap_or_default();
                let library = std::fs::read_to_string("assets/poses/library.poses.ron")
                    .map_err(|e| e.to_string())
                    .and_then(|t| PoseLibrary::from_ron(&t).map_err(|e| e.to_string()))
                    .unwrap_or_else(|e| {
                        eprintln!("assets/poses/library.poses.ron: {e}");
                        std::process::exit(2);
                    });
                let Some(angles) = library.get(&name).and_then(|p| p.targets().ok()) else {
                    let names: Vec<_> = library.poses.iter().map(|p| p.name.as_str()).collect();
                    eprintln!("unknown pose {name:?}; the library has {names:?}");
                    std::process::exit(2);
                };
                o.pose = Some((
                    name,
                    JointTargets {
                        angles,
                        transition: 0.0,
                    },
                ));
            }
            "--screenshot" => o.screenshot = args.next(),
            "--frames" => o.frames = args.next().and_then(|s| s.parse().ok()).unwrap_or(150),
            "--yaw" => o.yaw = args.next().and_then(|s| s.parse().ok()).unwrap_or(o.yaw),
            "--pitch" => o.pitch = args.next().and_then(|s| s.parse().ok()).unwrap_or(o.pitch),
            "--wireframe" => o.wireframe = true,
            "--triangles" => o.triangles = args.next().and_then(|s| s.parse().ok()).unwrap_or(2000),
            "--skin-opacity" => {
                o.skin_opacity = args.next().and_then(|s| s.parse().ok()).unwrap_or(1.0)
            }
            "--no-skin" => o.skin = false,
            "--no-tissue" => o.tissue = false,
            "--no-bones" => o.bones = false,
            "--object" => {
                let name = args.next().unwrap_or_default();
                o.object = bevy_hand::ui::PanelShape::ALL
                    .into_iter()
                    .find(|s| s.name() == name);
                if o.object.is_none() {
                    eprintln!("unknown object {name:?}; use ball, cube, cylinder or plate");
                    std::process::exit(2);
                }
            }
            "--septum" => {
                o.septum = args
                    .next()
                    .and_then(|s| s.parse().ok())
                    .filter(|v: &f64| v.is_finite() && *v >= 0.0)
                    .unwrap_or_else(|| {
                        eprintln!("--septum takes a stiffness ≥ 0 (N/m per kg)");
                        std::process::exit(2);
                    })
            }
            "--object-scale" => {
                o.object_scale = args.next().and_then(|s| s.parse().ok()).unwrap_or(1.0)
            }
            "--no-reaction" => o.reaction = false,
            "--transition" => {
                o.transition = args.next().and_then(|s| s.parse().ok()).unwrap_or(0.0)
            }
            "--scenario" => o.scenario = args.next(),
            "--no-panel" => o.panel = false,
            "--record" => o.record = args.next(),
            "--record-frames" => {
                o.record_frames = args.next().and_then(|s| s.parse().ok()).unwrap_or(60)
            }
            "--record-every" => {
                o.record_every = args.next().and_then(|s| s.parse().ok()).unwrap_or(2).max(1)
            }
            "--distance" => {
                o.distance = args
                    .next()
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(o.distance)
            }
            "--wrist" => {
                let v: Vec<f64> = args
                    .next()
                    .unwrap_or_default()
                    .split(',')
                    .filter_map(|x| x.trim().parse().ok())
                    .collect();
                let [flexion, ulnar] = v[..] else {
                    eprintln!("--wrist takes flexion,ulnar in degrees");
                    std::process::exit(2);
                };
                o.wrist = Some([flexion.to_radians(), ulnar.to_radians()]);
            }
            "--object-at" => {
                let v: Vec<f32> = args
                    .next()
                    .unwrap_or_default()
                    .split(',')
                    .filter_map(|s| s.parse().ok())
                    .collect();
                if v.len() != 3 {
                    eprintln!("--object-at takes x,y,z in mm (hand frame)");
                    std::process::exit(2);
                }
                o.object_at = Vec3::new(v[0], v[1], v[2]) * 1e-3;
            }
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
    let mut app = App::new();
    if let Some(path) = &options.scenario {
        let playback = Playback::read(path).unwrap_or_else(|e| {
            eprintln!("{e}");
            std::process::exit(2);
        });
        app.insert_resource(playback)
            .add_systems(PostStartup, start_scenario)
            .add_systems(HandStep, play_scenario.before(HandSystems::Drive));
    }
    if options.record.is_some() {
        // A frame sequence in steady time: 1/30 s of the hands' time per rendered frame.
        app.insert_resource(bevy::time::TimeUpdateStrategy::ManualDuration(
            std::time::Duration::from_secs_f64(1.0 / 30.0),
        ));
    }
    app.insert_resource(ClearColor(Color::srgb(0.13, 0.14, 0.17)))
        .insert_resource(bevy_hand::ui::PanelShown(options.panel))
        .insert_resource(options)
        .add_plugins(DefaultPlugins.set(WindowPlugin {
            primary_window: Some(Window {
                title: "bevy_hand".into(),
                resolution: WindowResolution::new(1280, 800),
                ..default()
            }),
            ..default()
        }))
        .add_plugins((
            EguiPlugin::default(),
            HandPlugin::default(),
            HandPanelPlugin,
            HandDebugPlugin,
        ))
        .add_systems(Startup, setup)
        .add_systems(Update, (orbit_camera, toggle_panel, screenshot, record))
        .run();
}

/// Spherical coordinates of the camera about a focus point (m, rad).
#[derive(Component)]
struct Orbit {
    focus: Vec3,
    distance: f32,
    yaw: f32,
    pitch: f32,
}

impl Orbit {
    fn transform(&self) -> Transform {
        let dir = Vec3::new(
            self.yaw.sin() * self.pitch.cos(),
            self.pitch.sin(),
            self.yaw.cos() * self.pitch.cos(),
        );
        Transform::from_translation(self.focus + dir * self.distance)
            .looking_at(self.focus, Vec3::Y)
    }
}

fn setup(
    mut commands: Commands,
    options: Res<Options>,
    mut gizmos: ResMut<bevy_hand::debug::HandGizmos>,
    mut view: ResMut<HandView>,
    mut object: ResMut<bevy_hand::ui::PanelObject>,
    mut settings: ResMut<HandSettings>,
    mut poses: ResMut<bevy_hand::ui::PanelPoses>,
) {
    if let Some(shape) = options.object {
        *object = bevy_hand::ui::PanelObject::new(shape, options.object_at);
        object.scale = options.object_scale.clamp(0.5, 3.0);
    }
    settings.tissue_reaction = options.reaction;
    gizmos.tissue_wireframe = options.wireframe;
    view.skin = options.skin;
    view.tissue = options.tissue;
    view.bones = options.bones;
    view.skin_opacity = options.skin_opacity;
    // Hand upright, palm towards the camera: hand +X (fingers) → world +Y, hand +Y (dorsal) →
    // world −Z. For a right hand the thumb is then on the viewer's right.
    let rotation = Quat::from_mat3(&Mat3::from_cols(Vec3::Y, Vec3::NEG_Z, Vec3::NEG_X));
    let mut forces = TendonForces::default();
    if options.record.is_some() {
        // The sequence starts at rest; `record` moves to the preset or pose when it starts.
        forces.target = Preset::Rest.forces();
    } else if let Some(p) = options.preset {
        forces.target = p.forces();
        forces.transition = options.transition.max(0.0);
    } else if options.scenario.is_none() {
        // A played scenario starts from zero forces, as the runner does.
        forces.target = Preset::Rest.forces();
    }
    let mut pose = options.pose.clone();
    if let Some(wrist) = options.wrist {
        match &mut pose {
            Some((_, targets)) => targets.angles.wrist = wrist.map(Some),
            // The wrist's least-effort forces beside the preset's.
            None => {
                forces.wrist = bevy_hand::skeleton::wrist_forces_for_targets(
                    &HandModel::generic(),
                    &wrist.map(Some),
                    &[0.0; 2],
                    None,
                )
                .forces
            }
        }
    }
    let hand = commands
        .spawn((
            Hand::default(),
            HandTissue {
                config: bevy_hand::tissue::TissueConfig {
                    material: bevy_hand::tissue::TissueMaterial {
                        // A played scenario gets the runner's tissue, without septa.
                        septum_stiffness: if options.scenario.is_some() {
                            0.0
                        } else {
                            options.septum
                        },
                        ..default()
                    },
                    ..default()
                },
            },
            HandSkin {
                config: SkinConfig {
                    triangles: options.triangles,
                    ..default()
                },
            },
            forces,
            Transform::from_rotation(rotation),
        ))
        .id();
    if let Some((name, targets)) = pose
        && options.record.is_none()
    {
        commands.entity(hand).insert(targets);
        poses.selected = Some(name);
    }

    let orbit = Orbit {
        // Left of the hand's centre, so the hand sits right of the panel; centred without it.
        focus: Vec3::new(if options.panel { 0.035 } else { 0.0 }, 0.09, 0.0),
        distance: options.distance,
        yaw: options.yaw,
        pitch: options.pitch,
    };
    commands.spawn((Camera3d::default(), orbit.transform(), orbit));
    commands.spawn((
        DirectionalLight {
            illuminance: 9000.0,
            shadow_maps_enabled: true,
            ..default()
        },
        Transform::from_xyz(0.4, 0.8, 1.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.spawn((
        PointLight {
            intensity: 4000.0,
            range: 3.0,
            color: Color::srgb(0.8, 0.85, 1.0),
            ..default()
        },
        Transform::from_xyz(-0.4, 0.3, -0.3),
    ));
    commands.insert_resource(GlobalAmbientLight {
        brightness: 250.0,
        ..default()
    });
}

fn orbit_camera(
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    egui_input: Res<EguiWantsInput>,
    object: Res<bevy_hand::ui::PanelObject>,
    mut camera: Query<(&mut Orbit, &mut Transform)>,
) {
    // Over the panel, or dragging the panel's object: the mouse is not the camera's.
    if egui_input.wants_any_pointer_input() || object.is_dragging() {
        return;
    }
    for (mut orbit, mut transform) in &mut camera {
        if buttons.pressed(MouseButton::Left) {
            orbit.yaw -= motion.delta.x * 0.006;
            orbit.pitch = (orbit.pitch + motion.delta.y * 0.006).clamp(-1.5, 1.5);
        }
        orbit.distance = (orbit.distance * (1.0 - 0.1 * scroll.delta.y)).clamp(0.1, 2.0);
        *transform = orbit.transform();
    }
}

fn screenshot(
    mut commands: Commands,
    options: Res<Options>,
    skins: Query<(), With<Skin>>,
    mut frame: Local<u32>,
    mut exit: MessageWriter<AppExit>,
) {
    let Some(path) = &options.screenshot else {
        return;
    };
    if !count_frame_with_skin(&options, &skins, &mut frame) {
        return;
    }
    if *frame == options.frames {
        commands
            .spawn(Screenshot::primary_window())
            .observe(save_to_disk(path.clone()));
    }
    if *frame == options.frames + 20 {
        exit.write(AppExit::Success);
    }
}

/// Counts this frame in `frame` once the skin (built in the background) is there, or at once
/// without a skin; `false` while it is still being built.
fn count_frame_with_skin(
    options: &Options,
    skins: &Query<(), With<Skin>>,
    frame: &mut u32,
) -> bool {
    if options.skin && skins.is_empty() {
        return false;
    }
    *frame += 1;
    true
}

/// `H` shows or hides the panel.
fn toggle_panel(keys: Res<ButtonInput<KeyCode>>, mut shown: ResMut<bevy_hand::ui::PanelShown>) {
    if keys.just_pressed(KeyCode::KeyH) {
        shown.0 = !shown.0;
    }
}

/// `--record DIR`: once the skin is up and `--frames` have passed, moves the hand to the
/// preset or pose asked for (over `--transition`) and saves every `--record-every`-th of the
/// next frames, `--record-frames` in all; then exits.
fn record(
    mut commands: Commands,
    options: Res<Options>,
    skins: Query<(), With<Skin>>,
    mut hands: Query<(Entity, &mut TendonForces), With<Hand>>,
    mut frame: Local<u32>,
    mut exit: MessageWriter<AppExit>,
) {
    let Some(dir) = &options.record else {
        return;
    };
    if !count_frame_with_skin(&options, &skins, &mut frame) {
        return;
    }
    if *frame == options.frames {
        if let Err(e) = std::fs::create_dir_all(dir) {
            eprintln!("--record {dir}: {e}");
            exit.write(AppExit::error());
            return;
        }
        for (hand, mut forces) in &mut hands {
            if let Some((_, targets)) = &options.pose {
                let mut targets = targets.clone();
                targets.transition = options.transition.max(0.0);
                commands.entity(hand).insert(targets);
            } else if let Some(p) = options.preset {
                *forces = TendonForces::preset(p).with_transition(options.transition.max(0.0));
            }
        }
    }
    let every = options.record_every;
    let Some(since) = frame.checked_sub(options.frames) else {
        return;
    };
    if since % every == 0 && since / every < options.record_frames {
        let path = format!("{dir}/frame_{:03}.png", since / every);
        commands
            .spawn(Screenshot::primary_window())
            .observe(save_to_disk(path));
    }
    if since == options.record_frames * every + 20 {
        exit.write(AppExit::Success);
    }
}
