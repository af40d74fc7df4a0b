//! Soft tissue in the app: the `HandTissue` opt-in, `SoftTissue` child entities, the tissue
//! stage and the in-place mesh upload.

use bevy::mesh::{Mesh, Mesh3d};
use bevy::platform::time::Instant;
use bevy::prelude::*;
use glam::DVec3;

use crate::skeleton::pose_of;
use crate::tissue::TissueConfig;

use super::mesh::{to_bevy_mesh, write_vertices};
use super::rig::{HandRig, bone_name, pose_to_transform};
use super::stats::{HandStats, HandTimings};

/// Put this on a [`Hand`](super::Hand) to give it soft tissue: a pulp on every phalanx of the
/// enabled digits and a palm pad (paper §3). Without it the hand solves only the skeleton.
/// A config that does not validate is reported as a
/// [`HandInputError`](super::HandInputError) and the old tissue is kept.
#[derive(Component, Clone, Debug, Default, PartialEq, Reflect)]
#[reflect(Component)]
pub struct HandTissue {
    /// Which parts carry tissue, the resolution and the material.
    pub config: TissueConfig,
}

/// One soft-tissue mesh: a child of the hand whose `Transform` follows its bone (so hiding
/// the bones leaves it shown) and whose mesh vertices are the tissue's surface nodes in that
/// bone's frame. Named after its bone: "index distal pulp", "palm pad".
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Reflect)]
#[reflect(Component)]
pub struct SoftTissue {
    /// The hand entity.
    pub hand: Entity,
    /// Index of the mesh in the hand's tissue.
    pub part: usize,
}

/// What the hand's tissue was built from, and its entities. Internal.
#[derive(Component)]
pub(crate) struct TissueBuild {
    pub config: TissueConfig,
    /// The [`HandRig::generation`] it was built for.
    pub generation: u64,
    /// One entity per part, with its mesh where the app has `Assets<Mesh>`.
    pub entities: Vec<(Entity, Option<Handle<Mesh>>)>,
    /// Part pairs in contact after the last step, for the contact messages.
    pub touching: Vec<(usize, usize)>,
}

/// Builds (or rebuilds) the tissue of hands whose rig or tissue config changed.
pub(crate) fn build_tissue(world: &mut World) {
    let mut todo = Vec::new();
    let mut q = world.query::<(Entity, &HandRig, &HandTissue, Option<&TissueBuild>)>();
    for (hand, rig, tissue, built) in q.iter(world) {
        if built.is_none_or(|b| b.config != tissue.config || b.generation != rig.generation) {
            todo.push((hand, tissue.config.clone(), rig.generation));
        }
    }
    for (hand, config, generation) in todo {
        let result = world
            .get_mut::<HandRig>(hand)
            .map(|mut rig| rig.sim.set_tissue(Some(&config)));
        if let Some(Err(e)) = result {
            warn!("hand {hand}: rejected tissue: {e}; keeping the old tissue");
            world.write_message(super::error::HandInputError {
                hand,
                error: e.into(),
            });
            // Keep the old tissue, and do not retry this config every frame.
            if let Some(mut b) = world.get_mut::<TissueBuild>(hand) {
                b.config = config;
                b.generation = generation;
            }
            continue;
        }
        if let Some(old) = world.entity_mut(hand).take::<TissueBuild>() {
            for (e, _) in old.entities {
                world.despawn(e);
            }
        }
        let entities = spawn_tissue_entities(world, hand);
        world.entity_mut(hand).insert(TissueBuild {
            config,
            generation,
            entities,
            touching: Vec::new(),
        });
    }
}

fn spawn_tissue_entities(world: &mut World, hand: Entity) -> Vec<(Entity, Option<Handle<Mesh>>)> {
    let rig = world.get::<HandRig>(hand).expect("built above");
    let palm = rig.palm;
    let Some(tissue) = &rig.sim.tissue else {
        return Vec::new();
    };
    let parts: Vec<(Mesh, Transform, String)> = tissue
        .parts
        .iter()
        .map(|p| {
            let pose = pose_of(&rig.sim.poses, p.bone);
            let name = match p.id {
                Some(id) => format!(
                    "{} pulp",
                    bone_name(&rig.sim.model, id).replace(" phalanx", "")
                ),
                None => "palm pad".to_string(),
            };
            (
                to_bevy_mesh(&p.mesh.surface_mesh_data()),
                pose_to_transform(&pose),
                name,
            )
        })
        .collect();
    let triangles = tissue.parts.iter().map(|p| p.mesh.triangles.len()).sum();
    if let Some(mut stats) = world.get_mut::<HandStats>(hand) {
        stats.tissue_triangles = triangles;
    }
    parts
        .into_iter()
        .enumerate()
        .map(|(i, (mesh, transform, name))| {
            spawn_tissue_entity(
                world,
                SoftTissue { hand, part: i },
                mesh,
                transform,
                name,
                palm,
            )
        })
        .collect()
}

/// Spawns the [`SoftTissue`] entity of one part under `palm`, with its mesh where the app has
/// `Assets<Mesh>` (and the tissue material with rendering).
pub(crate) fn spawn_tissue_entity(
    world: &mut World,
    tissue: SoftTissue,
    mesh: Mesh,
    transform: Transform,
    name: String,
    palm: Entity,
) -> (Entity, Option<Handle<Mesh>>) {
    let handle = world
        .get_resource_mut::<Assets<Mesh>>()
        .map(|mut assets| assets.add(mesh));
    let mut e = world.spawn((tissue, Name::new(name), transform, ChildOf(palm)));
    if let Some(h) = &handle {
        e.insert(Mesh3d(h.clone()));
    }
    let id = e.id();
    #[cfg(feature = "render")]
    super::render::attach_tissue_material(world, id);
    (id, handle)
}

/// Stage 3, after the step: each tissue entity takes its bone's pose.
pub(crate) fn place_tissue(
    hands: Query<(&HandRig, &TissueBuild)>,
    mut transforms: Query<&mut Transform, With<SoftTissue>>,
) {
    for (rig, built) in &hands {
        let Some(tissue) = &rig.sim.tissue else {
            continue;
        };
        for ((entity, _), part) in built.entities.iter().zip(&tissue.parts) {
            if let Ok(mut t) = transforms.get_mut(*entity) {
                t.set_if_neq(pose_to_transform(&pose_of(&rig.sim.poses, part.bone)));
            }
        }
    }
}

/// Mesh upload: writes the tissue surface positions and normals into their meshes in place.
pub(crate) fn upload_tissue_meshes(
    mut hands: Query<(&HandRig, &TissueBuild, &mut HandTimings)>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut normals: Local<Vec<DVec3>>,
) {
    for (rig, built, mut timings) in &mut hands {
        let start = Instant::now();
        let Some(tissue) = &rig.sim.tissue else {
            continue;
        };
        for ((_, handle), part) in built.entities.iter().zip(&tissue.parts) {
            let Some(mut mesh) = handle.as_ref().and_then(|h| meshes.get_mut(h)) else {
                continue;
            };
            let m = &part.mesh;
            m.surface_normals(&mut normals);
            write_vertices(
                &mut mesh,
                m.positions[..m.surface_count]
                    .iter()
                    .map(|p| p.as_vec3().to_array()),
                normals.iter().map(|n| n.as_vec3().to_array()),
            );
        }
        timings.upload_us = start.elapsed().as_secs_f64() * 1e6;
    }
}

/// The surface node positions (m, bone frame, as `f32`) of one tissue mesh, as the upload
/// writes them: for tests and tools that read the simulation.
pub fn tissue_surface_positions(world: &World, tissue: SoftTissue) -> Vec<[f32; 3]> {
    world
        .get::<HandRig>(tissue.hand)
        .and_then(|r| r.sim.tissue.as_ref())
        .and_then(|t| t.parts.get(tissue.part))
        .map(|p| {
            p.mesh.positions[..p.mesh.surface_count]
                .iter()
                .map(|v| v.as_vec3().to_array())
                .collect()
        })
        .unwrap_or_default()
}
