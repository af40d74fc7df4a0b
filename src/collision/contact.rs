//! Contacts: the nodes found inside another surface this pass, and the resting contacts that
//! persist from step to step.

use glam::DVec3;

use crate::skeleton::BonePose;

use super::Collision;

/// Marks a surface node with no resting contact.
pub(crate) const NO_CONTACT: u32 = u32::MAX;

/// A node that rested on another mesh stays in contact while it lies within this distance
/// (m) of its contact plane, on either side, and its springs press it towards that mesh.
/// Without the memory a node left exactly on the surface by the projection is free at the
/// next step, its compressed springs drive it back in and the projection pushes it out again:
/// the contact chatters and a held fist never comes to rest. Further out the bones have
/// parted; further in the other mesh has moved into the node, a fresh penetration for
/// detection to resolve (holding such nodes let them sink into dents).
pub const CONTACT_MARGIN: f64 = 0.1e-3;

/// A resting contact is let go once the other mesh has slid this far (m) along the contact
/// plane past the node: the plane is only valid near the point where it was found.
pub const CONTACT_SLIP: f64 = 0.1e-3;

/// A surface node found inside another surface.
#[derive(Clone, Copy, Debug)]
pub struct Contact {
    /// The surface the node belongs to.
    pub surface: usize,
    /// The node.
    pub node: usize,
    /// The surface it is inside.
    pub other: usize,
    /// Hand-frame position (m).
    pub position: DVec3,
    /// The node's own outward normal, hand frame.
    pub normal: DVec3,
}

/// What each node of one surface rests on between steps.
pub(crate) struct RestingContacts {
    /// Per node, the surface it rests against, or [`NO_CONTACT`].
    pub with: Vec<u32>,
    /// Per node in contact, the contact plane in the other surface's bone frame: the point
    /// the node was projected to (m) and the other surface's outward unit normal.
    pub plane: Vec<(DVec3, DVec3)>,
}

impl RestingContacts {
    pub fn new(nodes: usize) -> Self {
        Self {
            with: vec![NO_CONTACT; nodes],
            plane: vec![(DVec3::ZERO, DVec3::ZERO); nodes],
        }
    }

    pub fn len(&self) -> usize {
        self.with.len()
    }
}

/// Whether a resting contact still holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hold {
    /// The node stays on its contact plane this step: pin it.
    Held,
    /// The contact let go: the node is free and its mesh must wake.
    Released,
}

impl Collision {
    /// Keeps the resting contacts of surface `a` while they still hold: the node lies within
    /// [`CONTACT_MARGIN`] of its contact plane and within [`CONTACT_SLIP`] of where it was put
    /// on it, and, for an awake mesh (`forces` given: the spring forces on its nodes, N, bone
    /// frame), its springs press it towards the other surface. Calls `verdict` for every
    /// node with a resting contact. Held contacts stick in all three coordinates (the
    /// paper's pinning).
    pub fn hold(
        &mut self,
        a: usize,
        poses: &[BonePose],
        forces: Option<&[DVec3]>,
        mut verdict: impl FnMut(usize, Hold),
    ) {
        let rotation = self.surfaces[a].pose(poses).rotation;
        for i in 0..self.surfaces[a].resting.len() {
            let b = self.surfaces[a].resting.with[i];
            if b == NO_CONTACT {
                continue;
            }
            if b as usize >= self.surfaces.len() {
                self.surfaces[a].resting.with[i] = NO_CONTACT;
                continue;
            }
            let other_pose = self.surfaces[b as usize].pose(poses);
            let surface = &self.surfaces[a];
            let (point, n) = surface.resting.plane[i];
            let local = other_pose.rotation.inverse() * (surface.world[i] - other_pose.translation);
            // The plane rides on the other bone: the gap opens as the bones part, and the
            // plane stops being the other surface as it slides away.
            let offset = local - point;
            let gap = offset.dot(n);
            let touching =
                gap.abs() <= CONTACT_MARGIN && (offset - n * gap).length() <= CONTACT_SLIP;
            let pressed =
                forces.is_none_or(|f| (rotation * f[i]).dot(other_pose.rotation * n) <= 0.0);
            if touching && pressed {
                verdict(i, Hold::Held);
            } else {
                self.surfaces[a].resting.with[i] = NO_CONTACT;
                verdict(i, Hold::Released);
            }
        }
    }
}

impl Collision {
    /// The surface pairs `(a, b)`, `a < b`, in contact after the last step: a node of one
    /// rests on the other. Sorted.
    pub fn touching_pairs(&self) -> &[(usize, usize)] {
        &self.touching
    }

    /// Recomputes [`touching_pairs`](Self::touching_pairs) from the resting contacts.
    pub fn update_touching(&mut self) {
        self.touching.clear();
        for (a, surface) in self.surfaces.iter().enumerate() {
            for &b in &surface.resting.with {
                if b == NO_CONTACT || b as usize >= self.surfaces.len() {
                    continue;
                }
                let pair = (a.min(b as usize), a.max(b as usize));
                if !self.touching.contains(&pair) {
                    self.touching.push(pair);
                }
            }
        }
        self.touching.sort_unstable();
    }
}
