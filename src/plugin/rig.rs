//! Building the bone entities of a hand from its model, and rebuilding them when it changes.

use bevy::prelude::*;

use crate::anatomy::HandModel;
use crate::simulation::HandSimulation;
use crate::skeleton::{BoneId, BonePose, bone_layout};

use super::components::{Bone, Hand, HandDrive, JointAngles, Palm, Phalanx};
use super::error::{HandError, HandInputError};

/// The core simulation of one hand (the validated model, its state, tissue and skin) and its
/// bone entities. Internal: the stage systems call its stage methods.
#[derive(Component)]
pub(crate) struct HandRig {
    pub sim: HandSimulation,
    /// The [`Palm`] entity the bones, tissue and skin hang from.
    pub palm: Entity,
    pub bones: Vec<Entity>,
    /// Changes whenever the bones are respawned, so dependent parts rebuild.
    pub generation: u64,
    /// The hand's `JointTargets` were rejected and have not changed since: not retried.
    pub targets_rejected: bool,
    /// Collision substeps of the tissue step under way (zero outside one, or at rest).
    pub substeps: u32,
}

impl HandRig {
    pub fn model(&self) -> &HandModel {
        &self.sim.model
    }

    /// The hand frame in the world: the hand entity's transform (the forearm frame) turned by
    /// the wrist. Computed rather than read from the palm entity, whose `GlobalTransform` is
    /// propagated only after the step.
    pub fn hand_frame(&self, forearm: &GlobalTransform) -> GlobalTransform {
        forearm.mul_transform(pose_to_transform(&self.sim.palm))
    }
}

pub(crate) fn pose_to_transform(pose: &BonePose) -> Transform {
    Transform {
        translation: pose.translation.as_vec3(),
        rotation: pose.rotation.as_quat().normalize(),
        scale: Vec3::ONE,
    }
}

pub(crate) fn bone_name(model: &HandModel, id: BoneId) -> String {
    match id {
        BoneId::Fixed(i) => model.fixed_bones[i].name.clone(),
        BoneId::Metacarpal(d) => format!("{} metacarpal", d.name()),
        BoneId::Phalanx(d, s) => {
            let n = model.digit(d).phalanges.len();
            let which = match (s, n) {
                (0, _) => "proximal",
                (s, n) if s + 1 == n => "distal",
                _ => "middle",
            };
            format!("{} {which} phalanx", d.name())
        }
    }
}

/// Spawns (or respawns) the bones of `hand` from its `Hand::model`. An invalid model is
/// reported and, if the hand already had a good one, `Hand::model` is restored to it.
pub(crate) fn rebuild_rig(world: &mut World, hand: Entity) {
    let Some(model) = world.get::<Hand>(hand).map(|h| h.model.clone()) else {
        return;
    };
    if let Err(error) = model.validate() {
        warn!("hand {hand}: rejected model: {error}; keeping the last good model");
        world.write_message(HandInputError {
            hand,
            error: HandError::Model(error),
        });
        let good = world.get::<HandRig>(hand).map(|r| r.model().clone());
        if let (Some(good), Some(mut h)) = (good, world.get_mut::<Hand>(hand)) {
            h.model = good;
        }
        return;
    }
    if world
        .get::<HandRig>(hand)
        .is_some_and(|r| *r.model() == model)
    {
        return;
    }
    let generation = world.get::<HandRig>(hand).map_or(0, |r| r.generation + 1);
    let mut palm = None;
    if let Some(old) = world.entity_mut(hand).take::<HandRig>() {
        for bone in old.bones {
            world.despawn(bone);
        }
        palm = Some(old.palm).filter(|&p| world.get_entity(p).is_ok());
    }
    let palm = palm.unwrap_or_else(|| {
        world
            .spawn((
                Palm { hand },
                Name::new("palm"),
                Transform::IDENTITY,
                ChildOf(hand),
            ))
            .id()
    });
    let layout = bone_layout(&model);
    let angles = world
        .get::<JointAngles>(hand)
        .map(|a| a.angles)
        .unwrap_or_default();
    let drive = world
        .get::<HandDrive>(hand)
        .map(|d| d.transition.clone())
        .unwrap_or_default();
    // The new model starts where the hand is, with the forces it applies.
    let sim = HandSimulation::posed(model, angles, drive);
    let (model, poses) = (&sim.model, &sim.poses);
    let bones: Vec<Entity> = layout
        .iter()
        .enumerate()
        .map(|(index, &id)| {
            let mut e = world.spawn((
                Bone { hand, index, id },
                Name::new(bone_name(model, id)),
                pose_to_transform(&poses[index]),
                ChildOf(palm),
            ));
            if let Some(p) = Phalanx::from_bone(id) {
                e.insert(p);
            }
            e.id()
        })
        .collect();
    #[cfg(feature = "render")]
    super::render::attach_bone_meshes(world, (hand, palm), &sim.model, &bones);
    world.entity_mut(hand).insert(HandRig {
        sim,
        palm,
        bones,
        generation,
        targets_rejected: false,
        substeps: 0,
    });
}

/// Observer: a `Hand` was inserted (spawned or replaced).
pub(crate) fn on_hand_inserted(insert: On<Insert, Hand>, mut commands: Commands) {
    let hand = insert.entity;
    commands.queue(move |world: &mut World| rebuild_rig(world, hand));
}

/// A `Hand` was mutated in place: rebuild if its model differs from the simulated one.
pub(crate) fn rebuild_changed_hands(
    hands: Query<(Entity, &Hand, Option<&HandRig>), Changed<Hand>>,
    mut commands: Commands,
) {
    for (hand, h, rig) in &hands {
        if rig.is_some_and(|r| *r.model() != h.model) {
            commands.queue(move |world: &mut World| rebuild_rig(world, hand));
        }
    }
}
