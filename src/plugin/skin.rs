//! The skin in the app: the `HandSkin` opt-in, the `Skin` child entity, the skin stage and
//! its in-place mesh upload.

use std::sync::Arc;
use std::time::Instant;

use bevy::mesh::{Mesh, Mesh3d};
use bevy::prelude::*;

use crate::anatomy::HandModel;
use crate::geometry::MeshData;
use crate::skin::{SkinConfig, SkinError, SkinSurface, SkinTemplate};

use super::error::HandInputError;
use super::mesh::{to_bevy_mesh, write_vertices};
use super::rig::HandRig;
use super::stats::{HandStats, HandTimings};
use super::tissue::TissueState;

/// Put this on a [`Hand`](super::Hand) to give it a skin: one closed surface over the bones
/// and the soft tissue (paper §4). A hand without it pays nothing for skin.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct HandSkin {
    /// Triangle budget and offset over the tissue.
    pub config: SkinConfig,
}

/// The skin of a hand: a child of the hand whose mesh is the deformed skin in the hand frame.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Reflect)]
#[reflect(Component)]
pub struct Skin {
    /// The hand entity.
    pub hand: Entity,
    /// Triangles of the skin mesh.
    pub triangles: usize,
}

/// The deformed skin of a hand. Internal.
#[derive(Component)]
pub(crate) struct SkinState {
    pub surface: SkinSurface,
    pub config: SkinConfig,
    /// The [`HandRig::generation`] it was built for.
    pub generation: u64,
    /// The skin entity.
    pub entity: Entity,
}

/// Rest skins already built, shared by hands with the same model and setting: building one
/// takes about a second, deforming it microseconds.
#[derive(Resource, Default)]
pub(crate) struct SkinTemplates {
    built: Vec<(HandModel, SkinConfig, Arc<SkinTemplate>)>,
}

impl SkinTemplates {
    fn get(
        &mut self,
        model: &HandModel,
        config: &SkinConfig,
    ) -> Result<Arc<SkinTemplate>, SkinError> {
        if let Some((_, _, t)) = self
            .built
            .iter()
            .find(|(m, c, _)| m == model && c == config)
        {
            return Ok(Arc::clone(t));
        }
        let t = Arc::new(SkinTemplate::build(model, config)?);
        self.built.push((model.clone(), *config, Arc::clone(&t)));
        Ok(t)
    }
}

fn mesh_data(surface: &SkinSurface) -> MeshData {
    MeshData {
        positions: surface.positions.clone(),
        normals: surface.normals.clone(),
        indices: surface.template.indices.clone(),
    }
}

/// Builds (or rebuilds) the skin of hands whose rig or skin setting changed. A setting that
/// cannot be built is reported as a [`HandInputError`] and the old skin is kept.
pub(crate) fn build_skin(world: &mut World) {
    let mut todo = Vec::new();
    let mut q = world.query::<(Entity, &HandRig, &HandSkin, Option<&SkinState>)>();
    for (hand, rig, skin, state) in q.iter(world) {
        if state.is_none_or(|s| s.config != skin.config || s.generation != rig.generation) {
            todo.push(hand);
        }
    }
    for hand in todo {
        let (model, generation, config) = {
            let e = world.entity(hand);
            let rig = e.get::<HandRig>().unwrap();
            (
                rig.model.clone(),
                rig.generation,
                e.get::<HandSkin>().unwrap().config,
            )
        };
        let template = world
            .get_resource_or_insert_with(SkinTemplates::default)
            .get(&model, &config);
        let template = match template {
            Ok(t) => t,
            Err(e) => {
                world.write_message(HandInputError {
                    hand,
                    error: super::error::HandError::Skin(e),
                });
                // Keep the old skin, but do not try this setting again every frame.
                if let Some(mut s) = world.get_mut::<SkinState>(hand) {
                    s.config = config;
                    s.generation = generation;
                }
                continue;
            }
        };
        if let Some(old) = world.get::<SkinState>(hand).map(|s| s.entity) {
            world.despawn(old);
        }
        let mut surface = template.instance();
        if let Some(tissue) = world.get::<TissueState>(hand) {
            surface.bind_tissue(&tissue.system);
        }
        let mesh = world
            .get_resource_mut::<Assets<Mesh>>()
            .map(|mut assets| assets.add(to_bevy_mesh(&mesh_data(&surface))));
        let mut e = world.spawn((
            Skin {
                hand,
                triangles: surface.triangle_count(),
            },
            Name::new("skin"),
            Transform::IDENTITY,
            ChildOf(hand),
        ));
        if let Some(mesh) = mesh {
            e.insert(Mesh3d(mesh));
        }
        let entity = e.id();
        #[cfg(feature = "render")]
        super::render::attach_skin_material(world, entity);
        world.entity_mut(hand).insert(SkinState {
            surface,
            config,
            generation,
            entity,
        });
    }
}

/// Stage 6: places the skin over the bones and the deformed tissue.
pub(crate) fn update_skin(
    mut timings: ResMut<HandTimings>,
    mut hands: Query<(
        &HandRig,
        &mut SkinState,
        Option<&TissueState>,
        &mut HandStats,
    )>,
) {
    let start = Instant::now();
    for (rig, mut state, tissue, mut stats) in &mut hands {
        let tissue = tissue.map(|t| &t.system);
        if let Some(t) = tissue
            && !state.surface.is_bound_to(t)
        {
            // The tissue was rebuilt (new resolution or parts): anchor to the new meshes.
            state.surface.bind_tissue(t);
        }
        state.surface.update(&rig.poses, tissue);
        stats.skin_triangles = state.surface.triangle_count();
    }
    timings.skin_us = start.elapsed().as_secs_f64() * 1e6;
}

/// Stage 7: writes the skin positions and normals into its mesh in place.
pub(crate) fn upload_skin_meshes(
    hands: Query<&SkinState>,
    skins: Query<(&Skin, &Mesh3d)>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut timings: ResMut<HandTimings>,
) {
    let start = Instant::now();
    for (skin, handle) in &skins {
        let Ok(state) = hands.get(skin.hand) else {
            continue;
        };
        if let Some(mut mesh) = meshes.get_mut(&handle.0) {
            write_vertices(
                &mut mesh,
                state.surface.positions.iter().copied(),
                state.surface.normals.iter().copied(),
            );
        }
    }
    timings.skin_upload_us = start.elapsed().as_secs_f64() * 1e6;
}

/// The deformed skin vertex positions (m, hand frame, as `f32`) of a hand, as the upload
/// writes them, and its triangle indices: for tests and tools that read the simulation.
pub fn skin_surface(world: &World, hand: Entity) -> Option<(&[[f32; 3]], &[u32])> {
    world.get::<SkinState>(hand).map(|s| {
        (
            s.surface.positions.as_slice(),
            s.surface.template.indices.as_slice(),
        )
    })
}
