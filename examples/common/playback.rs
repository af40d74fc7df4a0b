//! The viewer's `--scenario FILE`: plays a scenario file of the runner (`simulate`) on the
//! hand, on the hands' clock: its keyframes (forces, presets, library poses) at their times,
//! its objects spawned in the hand frame and moved along their paths.

use bevy::prelude::*;
use bevy_hand::contact::Friction;
use bevy_hand::prelude::*;
use bevy_hand::skeleton::PoseLibrary;

use super::scenario::{Keyframe, Scenario, ShapeSpec};

/// A scenario being played.
#[derive(Resource)]
pub struct Playback {
    scenario: Scenario,
    keyframes: Vec<Keyframe>,
    library: PoseLibrary,
    next: usize,
    /// Simulated time since the start (s).
    time: f64,
    objects: Vec<Entity>,
}

impl Playback {
    /// Reads and checks `path`; the pose library is read if a keyframe names a pose.
    pub fn read(path: &str) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
        let scenario: Scenario = ron::from_str(&text).map_err(|e| format!("{path}:{e}"))?;
        if scenario.second_hand.is_some() {
            return Err(format!(
                "{path}: second_hand: the viewer plays one hand; `examples/two_hands \
                 --scenario {path}` draws both, `examples/simulate` measures them"
            ));
        }
        for (k, object) in scenario.objects.iter().enumerate() {
            object.validate(k).map_err(|e| format!("{path}: {e}"))?;
        }
        let mut keyframes = scenario.keyframes.clone();
        if let Some(random) = &scenario.random {
            keyframes.extend(
                random
                    .keyframes(&bevy_hand::anatomy::HandModel::generic(), scenario.duration)
                    .map_err(|e| format!("{path}: {e}"))?,
            );
        }
        keyframes.sort_by(|a, b| a.time.total_cmp(&b.time));
        let library = if keyframes.iter().any(|k| k.pose.is_some()) {
            let file = "assets/poses/library.poses.ron";
            let text = std::fs::read_to_string(file).map_err(|e| format!("{file}: {e}"))?;
            PoseLibrary::from_ron(&text).map_err(|e| format!("{file}: {e}"))?
        } else {
            PoseLibrary::default()
        };
        Ok(Self {
            scenario,
            keyframes,
            library,
            next: 0,
            time: 0.0,
            objects: Vec::new(),
        })
    }

    /// Whether the scenario turns the tissue's reaction on.
    pub fn reaction(&self) -> bool {
        self.scenario.settings.reaction
    }

    /// Spawns the scenario's objects as children of `hand` (hand frame, m), drawn in a
    /// translucent blue.
    pub fn spawn_objects(
        &mut self,
        commands: &mut Commands,
        hand: Entity,
        meshes: &mut Assets<Mesh>,
        materials: &mut Assets<StandardMaterial>,
    ) {
        let material = materials.add(StandardMaterial {
            base_color: Color::srgba(0.35, 0.55, 0.9, 0.75),
            alpha_mode: AlphaMode::Blend,
            ..default()
        });
        for spec in &self.scenario.objects {
            let (x, y, z) = spec.rotation;
            let turn = Vec3::new(x as f32, y as f32, z as f32);
            let rotation = Quat::from_scaled_axis(turn);
            let mut object = HandObject::new(spec.shape.shape());
            if let Some((stat, kinetic)) = spec.friction {
                object.friction = Friction {
                    static_coefficient: stat,
                    dynamic_coefficient: kinetic,
                };
            }
            let id = commands
                .spawn((
                    object,
                    Transform::from_translation(spec.centre(0.0).as_vec3()).with_rotation(rotation),
                    ChildOf(hand),
                ))
                .id();
            if let Some(mesh) = shape_mesh(spec.shape) {
                commands
                    .entity(id)
                    .insert((Mesh3d(meshes.add(mesh)), MeshMaterial3d(material.clone())));
            }
            self.objects.push(id);
        }
    }
}

/// Spawns the scenario's objects on every hand and takes its reaction setting.
pub fn start_scenario(
    mut commands: Commands,
    mut playback: ResMut<Playback>,
    mut settings: ResMut<HandSettings>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    hands: Query<Entity, With<Hand>>,
) {
    settings.tissue_reaction &= playback.reaction();
    for hand in &hands {
        playback.spawn_objects(&mut commands, hand, &mut meshes, &mut materials);
    }
}

/// Applies the keyframes that are due and moves the objects, once per hand step.
pub fn play_scenario(
    time: Res<Time>,
    mut playback: ResMut<Playback>,
    mut commands: Commands,
    mut hands: Query<(Entity, &mut TendonForces), With<Hand>>,
    mut transforms: Query<&mut Transform>,
) {
    let playback = &mut *playback;
    playback.time += time.delta_secs_f64();
    while let Some(key) = playback.keyframes.get(playback.next) {
        if key.time > playback.time {
            break;
        }
        for (hand, mut forces) in &mut hands {
            let transition = key.transition.max(0.0);
            let pose = key
                .pose
                .as_deref()
                .and_then(|name| playback.library.get(name));
            if let Some(angles) = pose.and_then(|p| p.targets().ok()) {
                commands
                    .entity(hand)
                    .insert(JointTargets { angles, transition });
                continue;
            }
            let table = match (&key.forces, key.preset) {
                (Some(f), _) => f.table(),
                (None, Some(p)) => p.forces(),
                (None, None) => continue,
            };
            commands.entity(hand).remove::<JointTargets>();
            forces.target = table;
            if let Some(wrist) = key.wrist_forces() {
                forces.wrist = wrist;
            }
            forces.transition = transition;
        }
        playback.next += 1;
    }
    for (spec, &entity) in playback.scenario.objects.iter().zip(&playback.objects) {
        if let Ok(mut t) = transforms.get_mut(entity) {
            t.translation = spec.centre(playback.time).as_vec3();
        }
    }
}

/// A mesh of a scenario shape (m); none for a half-space.
fn shape_mesh(shape: ShapeSpec) -> Option<Mesh> {
    let f = |v: f64| v as f32;
    Some(match shape {
        ShapeSpec::Ball(r) => Sphere::new(f(r)).mesh().ico(4).ok()?,
        ShapeSpec::Cuboid(x, y, z) => Cuboid::new(f(2.0 * x), f(2.0 * y), f(2.0 * z)).into(),
        ShapeSpec::Capsule(h, r) => Capsule3d::new(f(r), f(2.0 * h)).into(),
        ShapeSpec::Cylinder(h, r) => Cylinder::new(f(r), f(2.0 * h)).into(),
        ShapeSpec::HalfSpace(..) => return None,
    })
}
