//! The skin in the app: the `HandSkin` opt-in, the `Skin` child entity, the skin stage and
//! its in-place mesh upload. Rest skins are built off the main thread.

use std::sync::Arc;

use bevy::mesh::{Mesh, Mesh3d};
use bevy::platform::time::Instant;
use bevy::prelude::*;
use bevy::tasks::{AsyncComputeTaskPool, Task, block_on, poll_once};

use crate::anatomy::HandModel;
use crate::skin::{SkinConfig, SkinError, SkinTemplate};

use super::error::{HandError, HandInputError};
use super::mesh::{to_bevy_mesh, write_vertices};
use super::rig::HandRig;
use super::stats::{HandStats, HandTimings};

/// Put this on a [`Hand`](super::Hand) to give it a skin: one closed surface over the bones
/// and the soft tissue (paper §4). A hand without it pays nothing for skin. The rest skin is
/// built on Bevy's async compute pool (about 2 s at 2000 triangles); the hand steps and shows
/// without skin until it is ready.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Reflect)]
#[reflect(Component)]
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

/// What the hand's skin was built from, and its entity. Internal.
#[derive(Component)]
pub(crate) struct SkinBuild {
    pub config: SkinConfig,
    /// The [`HandRig::generation`] it was built for.
    pub generation: u64,
    /// The skin entity and its mesh, once built.
    pub entity: Option<(Entity, Option<Handle<Mesh>>)>,
}

type TemplateResult = Result<Arc<SkinTemplate>, SkinError>;
type TemplateTask = Task<Result<SkinTemplate, SkinError>>;

/// Rest skins built or being built, shared by hands with the same model and setting: building
/// one takes seconds, deforming it microseconds.
#[derive(Resource, Default)]
pub(crate) struct SkinTemplates {
    built: Vec<(HandModel, SkinConfig, TemplateResult)>,
    pending: Vec<(HandModel, SkinConfig, TemplateTask)>,
}

impl SkinTemplates {
    /// The template for (`model`, `config`) if it is ready; starts building it if not.
    fn get(&mut self, model: &HandModel, config: &SkinConfig) -> Option<TemplateResult> {
        if let Some((_, _, t)) = self
            .built
            .iter()
            .find(|(m, c, _)| m == model && c == config)
        {
            return Some(t.clone());
        }
        if let Err(e) = config.validate() {
            return Some(Err(e));
        }
        if !self
            .pending
            .iter()
            .any(|(m, c, _)| m == model && c == config)
        {
            let (m, c) = (model.clone(), *config);
            let task =
                AsyncComputeTaskPool::get().spawn(async move { SkinTemplate::build(&m, &c) });
            self.pending.push((model.clone(), *config, task));
        }
        None
    }

    /// Moves finished builds from `pending` to `built`.
    fn poll(&mut self) {
        let mut i = 0;
        while i < self.pending.len() {
            if let Some(result) = block_on(poll_once(&mut self.pending[i].2)) {
                let (model, config, _) = self.pending.swap_remove(i);
                self.built.push((model, config, result.map(Arc::new)));
            } else {
                i += 1;
            }
        }
    }
}

/// Builds (or rebuilds) the skin of hands whose rig or skin setting changed, once its rest
/// template is ready. A setting that cannot be built is reported as a [`HandInputError`] and
/// the old skin is kept.
pub(crate) fn build_skin(world: &mut World) {
    let mut todo = Vec::new();
    let mut stale = Vec::new();
    let mut q = world.query::<(Entity, &HandRig, &HandSkin, Option<&SkinBuild>)>();
    for (hand, rig, skin, built) in q.iter(world) {
        if built.is_none_or(|b| b.config != skin.config || b.generation != rig.generation) {
            todo.push((hand, rig.model().clone(), skin.config, rig.generation));
        }
        // A new model has new bones: the skin built for the replaced model does not fit it, so
        // it goes at once rather than stand frozen until the new one is built. (A new setting
        // keeps the current skin stepping until then.)
        if let Some(b) = built
            && b.generation != rig.generation
            && let Some((entity, _)) = &b.entity
        {
            stale.push((hand, *entity));
        }
    }
    for (hand, entity) in stale {
        world.despawn(entity);
        if let Some(mut b) = world.get_mut::<SkinBuild>(hand) {
            b.entity = None;
        }
    }
    let mut templates = world.get_resource_or_insert_with(SkinTemplates::default);
    templates.poll();
    let ready: Vec<_> = todo
        .into_iter()
        .filter_map(|(hand, model, config, generation)| {
            templates
                .get(&model, &config)
                .map(|t| (hand, config, generation, t))
        })
        .collect();
    for (hand, config, generation, template) in ready {
        let template = match template {
            Ok(t) => t,
            Err(e) => {
                warn!("hand {hand}: rejected skin: {e}; keeping the old skin");
                world.write_message(HandInputError {
                    hand,
                    error: HandError::Skin(e),
                });
                // Keep the old skin, but do not try this setting again every frame.
                match world.get_mut::<SkinBuild>(hand) {
                    Some(mut b) => {
                        b.config = config;
                        b.generation = generation;
                    }
                    None => {
                        world.entity_mut(hand).insert(SkinBuild {
                            config,
                            generation,
                            entity: None,
                        });
                    }
                }
                continue;
            }
        };
        if let Some((old, _)) = world.get::<SkinBuild>(hand).and_then(|b| b.entity.clone()) {
            world.despawn(old);
        }
        let Some(mut rig) = world.get_mut::<HandRig>(hand) else {
            continue;
        };
        rig.sim.set_skin(Some(template.instance()));
        let palm = rig.palm;
        let surface = rig.sim.skin.as_ref().expect("just set");
        let (data, triangles) = (surface.mesh_data(), surface.triangle_count());
        if let Some(mut stats) = world.get_mut::<HandStats>(hand) {
            stats.skin_triangles = triangles;
        }
        let mesh = world
            .get_resource_mut::<Assets<Mesh>>()
            .map(|mut assets| assets.add(to_bevy_mesh(&data)));
        let mut e = world.spawn((
            Skin { hand, triangles },
            Name::new("skin"),
            Transform::IDENTITY,
            ChildOf(palm),
        ));
        if let Some(mesh) = &mesh {
            e.insert(Mesh3d(mesh.clone()));
        }
        let entity = e.id();
        #[cfg(feature = "render")]
        super::render::attach_skin_material(world, entity);
        world.entity_mut(hand).insert(SkinBuild {
            config,
            generation,
            entity: Some((entity, mesh)),
        });
    }
}

/// Stage 4: places the skin over the bones and the deformed tissue, hands in parallel (see
/// [`HandSettings::parallel`](super::HandSettings::parallel)).
pub(crate) fn update_skin(
    settings: Res<super::HandSettings>,
    mut hands: Query<(&mut HandRig, &mut HandTimings), With<SkinBuild>>,
) {
    let place = |(mut rig, mut timings): (Mut<HandRig>, Mut<HandTimings>)| {
        rig.sim.skin();
        timings.skin_us = rig.sim.report.timings.skin_us;
    };
    if settings.parallel {
        hands.par_iter_mut().for_each(place);
    } else {
        hands.iter_mut().for_each(place);
    }
}

/// Mesh upload: writes the skin positions and normals into its mesh in place.
pub(crate) fn upload_skin_meshes(
    mut hands: Query<(&HandRig, &SkinBuild, &mut HandTimings)>,
    mut meshes: ResMut<Assets<Mesh>>,
) {
    for (rig, built, mut timings) in &mut hands {
        let start = Instant::now();
        let (Some(surface), Some((_, Some(handle)))) = (&rig.sim.skin, &built.entity) else {
            continue;
        };
        if let Some(mut mesh) = meshes.get_mut(handle) {
            write_vertices(
                &mut mesh,
                surface.positions.iter().copied(),
                surface.normals.iter().copied(),
            );
        }
        timings.skin_upload_us = start.elapsed().as_secs_f64() * 1e6;
    }
}

/// The deformed skin vertex positions (m, hand frame, as `f32`) of a hand, as the upload
/// writes them, and its triangle indices: for tests and tools that read the simulation.
/// `None` until the skin is built.
pub fn skin_surface(world: &World, hand: Entity) -> Option<(&[[f32; 3]], &[u32])> {
    world
        .get::<HandRig>(hand)
        .and_then(|r| r.sim.skin.as_ref())
        .map(|s| (s.positions.as_slice(), s.template.indices.as_slice()))
}
