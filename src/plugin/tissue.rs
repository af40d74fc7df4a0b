//! Soft tissue in the app: the `HandTissue` opt-in, `SoftTissue` child entities, the tissue
//! step and the in-place mesh upload.

use std::time::Instant;

use bevy::asset::RenderAssetUsages;
use bevy::mesh::{Indices, Mesh, Mesh3d, PrimitiveTopology};
use bevy::prelude::*;
use glam::DVec3;

use crate::skeleton::bone_layout;
use crate::tissue::{TissueConfig, TissueStepOptions, TissueSystem};

use super::mesh::write_vertices;
use super::rig::HandRig;
use super::settings::HandSettings;
use super::stats::{HandStats, HandTimings};

/// Put this on a [`Hand`](super::Hand) to give it soft tissue: a pulp on every phalanx of the
/// enabled digits and a palm pad (paper §3). Without it the hand solves only the skeleton.
#[derive(Component, Clone, Debug, Default)]
pub struct HandTissue {
    /// Which parts carry tissue, the resolution and the material.
    pub config: TissueConfig,
}

/// One soft-tissue mesh: a child of its bone (or of the hand, for the palm), whose mesh
/// vertices are the tissue's surface nodes in that bone's frame.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Reflect)]
#[reflect(Component)]
pub struct SoftTissue {
    /// The hand entity.
    pub hand: Entity,
    /// Index of the mesh in the hand's tissue.
    pub part: usize,
}

/// The simulated tissue of a hand. Internal.
#[derive(Component)]
pub(crate) struct TissueState {
    pub system: TissueSystem,
    pub config: TissueConfig,
    /// The [`HandRig::generation`] it was built for.
    pub generation: u64,
}

fn surface_mesh(part: &crate::tissue::TissuePart) -> Mesh {
    let m = &part.mesh;
    let n = m.surface_count;
    let positions: Vec<[f32; 3]> = m.positions[..n]
        .iter()
        .map(|p| p.as_vec3().to_array())
        .collect();
    let mut normals = Vec::new();
    m.surface_normals(&mut normals);
    let normals: Vec<[f32; 3]> = normals.iter().map(|v| v.as_vec3().to_array()).collect();
    let indices: Vec<u32> = m.triangles.iter().flatten().copied().collect();
    Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
    .with_inserted_indices(Indices::U32(indices))
}

/// Builds (or rebuilds) the tissue of hands whose rig or tissue config changed.
pub(crate) fn build_tissue(world: &mut World) {
    let mut todo = Vec::new();
    let mut q = world.query::<(Entity, &HandRig, &HandTissue, Option<&TissueState>)>();
    for (hand, rig, tissue, state) in q.iter(world) {
        let stale =
            state.is_none_or(|s| s.config != tissue.config || s.generation != rig.generation);
        if stale {
            todo.push(hand);
        }
    }
    for hand in todo {
        let (model, bones, generation, config) = {
            let e = world.entity(hand);
            let rig = e.get::<HandRig>().unwrap();
            (
                rig.model.clone(),
                rig.bones.clone(),
                rig.generation,
                e.get::<HandTissue>().unwrap().config.clone(),
            )
        };
        if let Err(e) = config.material.validate() {
            world.write_message(super::error::HandInputError {
                hand,
                error: e.into(),
            });
            // Keep the old tissue, and do not retry this config every frame.
            if let Some(mut s) = world.get_mut::<TissueState>(hand) {
                s.config = config;
                s.generation = generation;
            }
            continue;
        }
        // Despawn the old tissue entities of this hand.
        let old: Vec<Entity> = world
            .query::<(Entity, &SoftTissue)>()
            .iter(world)
            .filter(|(_, t)| t.hand == hand)
            .map(|(e, _)| e)
            .collect();
        for e in old {
            world.despawn(e);
        }
        let system = TissueSystem::for_hand(&model, &bone_layout(&model), &config);
        let meshes: Option<Vec<Handle<Mesh>>> =
            world.get_resource_mut::<Assets<Mesh>>().map(|mut assets| {
                system
                    .parts
                    .iter()
                    .map(|p| assets.add(surface_mesh(p)))
                    .collect()
            });
        for (i, part) in system.parts.iter().enumerate() {
            let parent = part
                .bone
                .and_then(|b| bones.get(b).copied())
                .unwrap_or(hand);
            let mut e = world.spawn((
                SoftTissue { hand, part: i },
                Name::new(format!("soft tissue {i}")),
                Transform::IDENTITY,
                ChildOf(parent),
            ));
            if let Some(meshes) = &meshes {
                e.insert(Mesh3d(meshes[i].clone()));
            }
            #[cfg(feature = "render")]
            {
                let id = e.id();
                super::render::attach_tissue_material(world, id);
            }
        }
        let triangles = system.parts.iter().map(|p| p.mesh.triangles.len()).sum();
        if let Some(mut stats) = world.get_mut::<HandStats>(hand) {
            stats.tissue_triangles = triangles;
        }
        world.entity_mut(hand).insert(TissueState {
            system,
            config,
            generation,
        });
    }
}

/// Stages 4–5: collision, deformation and incompressibility of every hand's tissue. They are
/// one system because collision substeps interleave with the integration; their times are
/// reported separately.
pub(crate) fn step_tissue(
    time: Res<Time>,
    settings: Res<HandSettings>,
    mut timings: ResMut<HandTimings>,
    mut hands: Query<(&HandRig, &mut TissueState, &mut HandStats)>,
) {
    let dt = time.delta_secs_f64();
    let options = TissueStepOptions {
        integrator: settings.integrator,
        substeps: settings.tissue_substeps,
        ..default()
    };
    let (mut collision, mut deformation) = (0.0, 0.0);
    for (rig, mut state, mut stats) in &mut hands {
        if dt <= 0.0 {
            continue;
        }
        let s = state
            .system
            .step(&rig.previous_poses, &rig.poses, dt, &options);
        collision += s.collision_us;
        deformation += s.deformation_us;
        stats.tissue = s;
    }
    timings.collision_us = collision;
    timings.deformation_us = deformation;
}

/// Stage 7: writes the tissue surface positions and normals into their meshes in place.
pub(crate) fn upload_tissue_meshes(
    hands: Query<&TissueState>,
    tissue: Query<(&SoftTissue, &Mesh3d)>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut normals: Local<Vec<DVec3>>,
    mut timings: ResMut<HandTimings>,
) {
    let start = Instant::now();
    for (t, handle) in &tissue {
        let Ok(state) = hands.get(t.hand) else {
            continue;
        };
        let Some(part) = state.system.parts.get(t.part) else {
            continue;
        };
        let Some(mut mesh) = meshes.get_mut(&handle.0) else {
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

/// The surface node positions (m, bone frame, as `f32`) of one tissue mesh, as the upload
/// writes them: for tests and tools that read the simulation.
pub fn tissue_surface_positions(world: &World, tissue: SoftTissue) -> Vec<[f32; 3]> {
    world
        .get::<TissueState>(tissue.hand)
        .and_then(|s| s.system.parts.get(tissue.part))
        .map(|p| {
            p.mesh.positions[..p.mesh.surface_count]
                .iter()
                .map(|v| v.as_vec3().to_array())
                .collect()
        })
        .unwrap_or_default()
}
