//! Free soft balls in the scene ([`SoftBall`]): a mass-spring ball simulated in one hand's
//! tissue (the core's free soft body), so the hand's pulps, its bones and every scene object
//! (avian's colliders too) squeeze it, and it falls under [`HandSettings::gravity`](super::HandSettings::gravity).
//!
//! Its nodes live in the hand frame, so when the hand moves they are moved back by the
//! hand's motion (`hold_soft_balls_in_the_world`): a ball the hand does not touch stays
//! where it is in the world. Its velocities are turned with the frame; the frame's own
//! velocity is not subtracted, so a ball the hand jerks away from keeps its velocity in the
//! hand frame for that step (m/s, small against a fall).

use bevy::ecs::system::SystemState;
use bevy::prelude::*;
use glam::{DQuat, DVec3};

use crate::tissue::{SoftBodySpec, TissueMaterial};

use super::mesh::to_bevy_mesh;
use super::rig::HandRig;
use super::tissue::{SoftTissue, TissueBuild, spawn_tissue_entity};

/// A soft ball to simulate with `hand`'s tissue. Spawn it as a root entity: its
/// `Transform`'s translation is where it starts (m, world), and from then on it is written
/// each step with the ball's centre of mass. Its mesh is a [`SoftTissue`] child of the
/// hand's palm. A spec that does not validate is a [`HandInputError`](super::HandInputError)
/// naming the field, and the ball is left out; despawning the entity (or removing this)
/// removes the ball. The hand needs [`HandTissue`](super::HandTissue).
#[derive(Component, Clone, Debug, PartialEq, Reflect)]
#[reflect(Component)]
pub struct SoftBall {
    /// The hand whose tissue simulates it.
    pub hand: Entity,
    /// Radius (m).
    pub radius: f64,
    /// Its material (`septum_stiffness` must be 0).
    pub material: TissueMaterial,
    /// Latitude rings between the poles of each shell (≥ 3).
    pub rings: usize,
    /// Nodes around each ring (≥ 3).
    pub segments: usize,
}

impl SoftBall {
    /// A ball of `radius` (m) in `hand`'s tissue, of the tissue's default material, 10 rings
    /// of 14 nodes.
    pub fn new(hand: Entity, radius: f64) -> Self {
        let spec = SoftBodySpec::default();
        Self {
            hand,
            radius,
            material: spec.material,
            rings: spec.rings,
            segments: spec.segments,
        }
    }
}

/// Where a [`SoftBall`] is simulated: its part in the hand's tissue (its mesh entity carries
/// a [`SoftBallMesh`] back to it). Internal.
#[derive(Component, Clone, Copy, Debug)]
pub(crate) struct SoftBallPart {
    pub part: usize,
}

/// A [`SoftBall`] whose spec was rejected: not retried until it changes. Internal.
#[derive(Component)]
pub(crate) struct SoftBallRejected(SoftBall);

/// The hand frame (world) the soft balls' nodes were last put in. Internal.
#[derive(Component, Clone, Copy)]
pub(crate) struct SoftBallFrame(GlobalTransform);

/// Adds each new [`SoftBall`] to its hand's tissue and spawns its mesh; re-adds balls whose
/// tissue was rebuilt (a rebuild has no free bodies).
pub(crate) fn add_soft_balls(world: &mut World) {
    let mut todo = Vec::new();
    let mut balls = world.query::<(
        Entity,
        &SoftBall,
        &Transform,
        Option<&SoftBallPart>,
        Option<&SoftBallRejected>,
    )>();
    for (entity, ball, transform, part, rejected) in balls.iter(world) {
        if rejected.is_some_and(|r| r.0 == *ball) {
            continue;
        }
        let lost = part.is_some_and(|p| {
            world
                .get::<HandRig>(ball.hand)
                .and_then(|r| r.sim.tissue.as_ref())
                .and_then(|t| t.parts.get(p.part))
                .is_none_or(|p| !p.free)
        });
        if part.is_none() || lost {
            todo.push((entity, ball.clone(), transform.translation));
        }
    }
    for (entity, ball, at) in todo {
        add_one(world, entity, &ball, at);
    }
}

fn add_one(world: &mut World, entity: Entity, ball: &SoftBall, at: Vec3) {
    let hand = ball.hand;
    let Some(forearm) = world.get::<GlobalTransform>(hand).copied() else {
        return;
    };
    let Some(mut rig) = world.get_mut::<HandRig>(hand) else {
        return;
    };
    let frame = rig.hand_frame(&forearm);
    let palm = rig.palm;
    let centre = frame.affine().inverse().transform_point3(at).as_dvec3();
    let spec = SoftBodySpec {
        centre,
        radius: ball.radius,
        material: ball.material,
        rings: ball.rings,
        segments: ball.segments,
    };
    let Some(tissue) = rig.sim.tissue.as_mut() else {
        return;
    };
    let part = match tissue.add_soft_body(&spec) {
        Ok(k) => k,
        Err(e) => {
            warn!("soft ball {entity}: {e}; left out");
            world.write_message(super::error::HandInputError {
                hand,
                error: e.into(),
            });
            world
                .entity_mut(entity)
                .insert(SoftBallRejected(ball.clone()));
            return;
        }
    };
    let mesh = to_bevy_mesh(&tissue.parts[part].mesh.surface_mesh_data());
    let (mesh_entity, handle) = spawn_tissue_entity(
        world,
        SoftTissue { hand, part },
        mesh,
        Transform::IDENTITY,
        "soft ball".into(),
        palm,
    );
    if let Some(mut built) = world.get_mut::<TissueBuild>(hand) {
        // The build's entities run parallel to the tissue's parts.
        built.entities.truncate(part);
        built.entities.push((mesh_entity, handle));
    }
    if world.get::<SoftBallFrame>(hand).is_none() {
        world.entity_mut(hand).insert(SoftBallFrame(frame));
    }
    world.entity_mut(mesh_entity).insert(SoftBallMesh(entity));
    world.entity_mut(entity).insert(SoftBallPart { part });
    world.entity_mut(entity).remove::<SoftBallRejected>();
}

/// On a soft ball's mesh entity: the ball entity it draws, so a despawned ball's mesh is
/// found without scanning the scene. Internal.
#[derive(Component, Clone, Copy)]
pub(crate) struct SoftBallMesh(Entity);

/// Removes the balls whose [`SoftBall`] went (despawned or removed) from their hand's
/// tissue, with their meshes; the balls after them move down one part. Reads the removals
/// only: nothing to do, no query and no allocation.
pub(crate) fn remove_soft_balls(
    world: &mut World,
    removed: &mut SystemState<RemovedComponents<SoftBall>>,
) {
    let Ok(mut removals) = removed.get_mut(world) else {
        return;
    };
    let mut gone: Vec<Entity> = removals.read().collect();
    // A ball re-inserted since (a changed spec) is still a ball.
    gone.retain(|&ball| world.get::<SoftBall>(ball).is_none());
    if gone.is_empty() {
        return;
    }
    let mut meshes = world.query::<(Entity, &SoftBallMesh, &SoftTissue)>();
    let mut parts: Vec<(Entity, Entity, SoftTissue)> = meshes
        .iter(world)
        .filter(|(_, ball, _)| gone.contains(&ball.0))
        .map(|(mesh, ball, tissue)| (mesh, ball.0, *tissue))
        .collect();
    // Highest part first, so the indices still to remove stay valid.
    parts.sort_by_key(|(_, _, t)| std::cmp::Reverse(t.part));
    for (mesh, ball, tissue) in parts {
        remove_part(world, tissue.hand, tissue.part);
        if world.get_entity(mesh).is_ok() {
            world.despawn(mesh);
        }
        if let Ok(mut ball) = world.get_entity_mut(ball) {
            ball.remove::<SoftBallPart>();
        }
    }
}

/// Removes soft body `part` from `hand`'s tissue and its build, and moves the parts after it
/// down one index in the tissue entities and the balls.
fn remove_part(world: &mut World, hand: Entity, part: usize) {
    let removed = world
        .get_mut::<HandRig>(hand)
        .and_then(|mut r| r.sim.tissue.as_mut().map(|t| t.remove_soft_body(part)))
        .unwrap_or(false);
    if !removed {
        return;
    }
    if let Some(mut built) = world.get_mut::<TissueBuild>(hand)
        && part < built.entities.len()
    {
        built.entities.remove(part);
    }
    let mut meshes = world.query::<&mut SoftTissue>();
    for mut t in meshes.iter_mut(world) {
        if t.hand == hand && t.part > part {
            t.part -= 1;
        }
    }
    let mut balls = world.query::<(&SoftBall, &mut SoftBallPart)>();
    for (ball, mut p) in balls.iter_mut(world) {
        if ball.hand == hand && p.part > part {
            p.part -= 1;
        }
    }
}

/// Before the tissue step: moves every hand's free soft bodies back by the hand frame's
/// motion since the last step, so they stay put in the world.
pub(crate) fn hold_soft_balls_in_the_world(
    mut hands: Query<(&mut HandRig, &GlobalTransform, &mut SoftBallFrame)>,
) {
    for (mut rig, forearm, mut last) in &mut hands {
        let now = rig.hand_frame(forearm);
        if now == last.0 {
            continue;
        }
        // From the old hand frame to the new one: new⁻¹ · old.
        let change = now.affine().inverse() * last.0.affine();
        last.0 = now;
        let (_, rotation, translation) = change.to_scale_rotation_translation();
        let (rotation, translation) = (rotation.as_dquat(), translation.as_dvec3());
        let Some(tissue) = rig.sim.tissue.as_mut() else {
            continue;
        };
        for part in tissue.parts.iter_mut().filter(|p| p.free) {
            move_nodes(&mut part.mesh.positions, rotation, translation);
            for v in &mut part.mesh.velocities {
                *v = rotation * *v;
            }
            part.sleeping = false;
        }
    }
}

fn move_nodes(nodes: &mut [DVec3], rotation: DQuat, translation: DVec3) {
    for p in nodes {
        *p = rotation * *p + translation;
    }
}

/// After the tissue step: each ball's `Transform` takes its centre of mass (world) and its
/// hand's gravity stays the world's.
pub(crate) fn place_soft_balls(
    hands: Query<(&HandRig, &GlobalTransform)>,
    mut balls: Query<(&SoftBall, &SoftBallPart, &mut Transform)>,
) {
    for (ball, part, mut transform) in &mut balls {
        let Ok((rig, forearm)) = hands.get(ball.hand) else {
            continue;
        };
        let Some(centre) = rig
            .sim
            .tissue
            .as_ref()
            .and_then(|t| t.part_centre(part.part))
        else {
            continue;
        };
        let world = rig.hand_frame(forearm).transform_point(centre.as_vec3());
        if world.is_finite() {
            transform.translation = world;
        }
    }
}
