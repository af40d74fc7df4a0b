//! One deformable surface as collision sees it: its prism layer in its bone frame, its nodes
//! in the hand frame this substep, and the contacts it rests on from step to step.

use glam::DVec3;

use crate::geometry::vertex_normals;
use crate::skeleton::{BonePose, pose_of, posed_box};

use super::layer::CollisionLayer;
use crate::contact::Friction;
use crate::contact::{NO_CONTACT, Obstacle, RestingContacts};

/// The collision state of one surface.
pub struct ContactSurface {
    /// The bone it rides on ([`crate::skeleton::bone_layout`] index), `None` for the hand
    /// frame itself (the palm).
    pub bone: Option<usize>,
    /// Its prisms and their tree, in the bone frame.
    pub layer: CollisionLayer,
    /// Unit vertex normals in the bone frame, from `layer_positions`.
    normals: Vec<DVec3>,
    /// Surface positions (bone frame, m) the normals and the layer were last computed from.
    pub(crate) layer_positions: Vec<DVec3>,
    /// Node positions this substep (hand frame, m).
    pub(crate) world: Vec<DVec3>,
    /// Node normals this substep (hand frame).
    pub(crate) world_normals: Vec<DVec3>,
    /// What each node rests on between steps.
    pub(crate) resting: RestingContacts,
    /// Its Coulomb friction.
    pub friction: Friction,
    /// What each node rests on among the scene's objects: `with` is an object index, the
    /// plane its anchor and normal in the object's frame.
    pub(crate) on_objects: RestingContacts<Option<Obstacle>>,
}

/// Smallest distance from a surface node to the node under it (m): `positions[i]` against
/// `positions[i + surface]`, the inner shell.
fn half_thickness(rest: &[DVec3], surface: usize) -> f64 {
    (0..surface)
        .map(|i| rest[i].distance(rest[i + surface]))
        .fold(f64::INFINITY, f64::min)
}

impl ContactSurface {
    /// The collision surface of a two-shell mesh riding on `bone`: `rest` holds the outer
    /// shell's `surface` nodes then the inner shell's (m, bone frame); `triangles` wind the
    /// outer shell outwards.
    pub fn new(
        bone: Option<usize>,
        positions: &[DVec3],
        rest: &[DVec3],
        surface: usize,
        triangles: &[[u32; 3]],
    ) -> Self {
        let mut normals = vec![DVec3::ZERO; surface];
        vertex_normals(
            triangles.iter().copied(),
            |i| positions[i],
            DVec3::ZERO,
            &mut normals,
        );
        // The layer must stay inside the mesh: a fraction of the shell gap at its thinnest.
        let thickness = 0.25 * half_thickness(rest, surface);
        let layer = CollisionLayer::new(&positions[..surface], triangles, &normals, thickness);
        Self {
            bone,
            layer,
            normals,
            layer_positions: positions[..surface].to_vec(),
            world: Vec::new(),
            world_normals: Vec::new(),
            resting: RestingContacts::new(surface),
            friction: Friction::default(),
            on_objects: RestingContacts::obstacles(surface),
        }
    }

    /// The surface's bone pose in `poses`.
    pub fn pose(&self, poses: &[BonePose]) -> BonePose {
        pose_of(poses, self.bone)
    }

    /// Takes the surface nodes' bone-frame `positions` (m) for this substep: refreshes the
    /// layer if they moved in the bone frame and places them in the hand frame.
    pub fn sync(&mut self, positions: &[DVec3], triangles: &[[u32; 3]], poses: &[BonePose]) {
        let pose = self.pose(poses);
        // The layer lives in the bone frame: a mesh that did not deform (asleep, or held
        // still) keeps its normals and tree, however its bone moved.
        if self.layer_positions[..] != positions[..] {
            self.normals.resize(positions.len(), DVec3::ZERO);
            vertex_normals(
                triangles.iter().copied(),
                |i| positions[i],
                DVec3::ZERO,
                &mut self.normals,
            );
            self.layer.update(positions, triangles, &self.normals);
            self.layer_positions.clear();
            self.layer_positions.extend_from_slice(positions);
        }
        if self.resting.len() != positions.len() {
            // A mesh replaced through the public field starts with no contact memory.
            self.resting = RestingContacts::new(positions.len());
            self.on_objects = RestingContacts::obstacles(positions.len());
        }
        self.world.clear();
        self.world_normals.clear();
        self.world
            .extend(positions.iter().map(|&p| pose.transform_point(p)));
        self.world_normals
            .extend(self.normals.iter().map(|&v| pose.rotation * v));
    }

    /// The scene object node `i` rests on, if any ([`crate::tissue::TissueSystem::objects`]
    /// index).
    pub fn resting_object(&self, i: usize) -> Option<usize> {
        match self.on_objects.with.get(i).copied().flatten() {
            Some(Obstacle::Object(k)) => Some(k),
            _ => None,
        }
    }

    /// The obstacle node `i` rests on, if any: a scene object, or for a free soft body a
    /// bone's capsule.
    pub fn resting_obstacle(&self, i: usize) -> Option<Obstacle> {
        self.on_objects.with.get(i).copied().flatten()
    }

    /// The surface node `i` rests on, if any (index into [`crate::collision::Collision`]'s
    /// surfaces, the tissue part of the same index).
    pub fn resting_surface(&self, i: usize) -> Option<usize> {
        self.resting
            .with
            .get(i)
            .filter(|&&k| k != NO_CONTACT)
            .map(|&k| k as usize)
    }

    /// Whether any node rests on another surface.
    pub fn has_resting_contacts(&self) -> bool {
        self.resting.with.iter().any(|&c| c != NO_CONTACT)
    }

    /// Hand-frame box of the surface's prisms at `pose` (m).
    pub fn world_box(&self, pose: &BonePose) -> (DVec3, DVec3) {
        let (lo, hi) = self.layer.bounds;
        posed_box(lo, hi, pose, (DVec3::INFINITY, DVec3::NEG_INFINITY))
    }
}
