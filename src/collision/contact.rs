//! The nodes found inside another surface this pass, and whether the resting contacts that
//! persist from step to step still hold.

use glam::DVec3;

use crate::skeleton::BonePose;

use crate::contact::{CONTACT_MARGIN, CONTACT_SLIP, Hold, NO_CONTACT};

use super::Collision;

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

impl Collision {
    /// The surface node `i` of surface `a` rests on, if any; a contact with a surface that is
    /// gone (the surfaces were truncated) is dropped.
    fn resting_on(&mut self, a: usize, i: usize) -> Option<usize> {
        let b = self.surfaces[a].resting.with[i];
        if b == NO_CONTACT {
            return None;
        }
        if b as usize >= self.surfaces.len() {
            self.surfaces[a].resting.with[i] = NO_CONTACT;
            return None;
        }
        Some(b as usize)
    }

    /// Keeps the resting contacts of surface `a` while they still hold, by the paper's rule:
    /// the node lies within [`CONTACT_MARGIN`] of its contact plane and within
    /// [`CONTACT_SLIP`] of where it was put on it, and, for an awake mesh (`springs` given:
    /// the spring forces on its nodes, N, bone frame), its springs press it towards the other
    /// surface. Calls `verdict` for every node with a resting contact: [`Hold::Pinned`] or
    /// [`Hold::Released`].
    pub fn hold_pinned(
        &mut self,
        a: usize,
        poses: &[BonePose],
        springs: Option<&[DVec3]>,
        mut verdict: impl FnMut(usize, Hold),
    ) {
        let rotation = self.surfaces[a].pose(poses).rotation;
        for i in 0..self.surfaces[a].resting.len() {
            let Some(b) = self.resting_on(a, i) else {
                continue;
            };
            let other_pose = self.surfaces[b].pose(poses);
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
                springs.is_none_or(|f| (rotation * f[i]).dot(other_pose.rotation * n) <= 0.0);
            if touching && pressed {
                verdict(i, Hold::Pinned);
            } else {
                self.surfaces[a].resting.with[i] = NO_CONTACT;
                verdict(i, Hold::Released);
            }
        }
    }

    /// Keeps the resting contacts of surface `a` while they still hold, with Coulomb friction.
    /// A contact lets go when the node has left its contact plane by more than
    /// [`CONTACT_MARGIN`] or its constraint pulled (`forces`: the force each node's contact
    /// took in its mesh's last integration, N, bone frame). A sticking contact whose force
    /// left the friction cone slides; a sliding one sticks again once the other surface stops
    /// sliding under it. The plane's anchor moves with the node once it has slid
    /// [`CONTACT_SLIP`] from it: the plane is only valid near the point where it was found.
    /// Calls `verdict` for every node with a resting contact.
    pub fn hold_frictional(
        &mut self,
        a: usize,
        poses: &[BonePose],
        forces: &[DVec3],
        mut verdict: impl FnMut(usize, Hold),
    ) {
        let own = self.surfaces[a].pose(poses);
        let own_inverse = own.rotation.inverse();
        for i in 0..self.surfaces[a].resting.len() {
            let Some(b) = self.resting_on(a, i) else {
                continue;
            };
            let other = &self.surfaces[b];
            let other_pose = other.pose(poses);
            let friction = self.surfaces[a].friction.combine(other.friction);
            let inverse = other_pose.rotation.inverse();
            let local = inverse * (self.surfaces[a].world[i] - other_pose.translation);
            let surface = &mut self.surfaces[a];
            let (point, n) = surface.resting.plane[i];
            // The plane rides on the other bone: the gap opens as the bones part.
            let offset = local - point;
            let gap = offset.dot(n);
            // The force in the other surface's frame: it pulls if it points into that surface.
            let force = inverse * (own.rotation * forces.get(i).copied().unwrap_or_default());
            if gap.abs() > CONTACT_MARGIN || force.dot(n) < 0.0 {
                surface.resting.with[i] = NO_CONTACT;
                verdict(i, Hold::Released);
                continue;
            }
            let friction_force =
                surface
                    .resting
                    .friction_step(i, friction, force, offset - n * gap);
            let resting = &surface.resting;
            let anchor_world = other_pose.translation + other_pose.rotation * resting.plane[i].0;
            verdict(
                i,
                Hold::Held {
                    normal: own_inverse * (other_pose.rotation * n),
                    anchor: own_inverse * (anchor_world - own.translation),
                    stick: resting.stick[i],
                    friction: own_inverse * (other_pose.rotation * friction_force),
                },
            );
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
