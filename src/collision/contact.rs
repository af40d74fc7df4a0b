//! Contacts: the nodes found inside another surface this pass, and the resting contacts that
//! persist from step to step.

use glam::DVec3;

use crate::skeleton::BonePose;

use super::Collision;
use super::friction::Friction;

/// Marks a surface node with no resting contact.
pub(crate) const NO_CONTACT: u32 = u32::MAX;

/// A node that rested on another mesh stays in contact while it lies within this distance
/// (m) of its contact plane, on either side, and it presses on that mesh.
/// Without the memory a node left exactly on the surface by the projection is free at the
/// next step, its compressed springs drive it back in and the projection pushes it out again:
/// the contact chatters and a held fist never comes to rest. Further out the bones have
/// parted; further in the other mesh has moved into the node, a fresh penetration for
/// detection to resolve (holding such nodes let them sink into dents).
pub const CONTACT_MARGIN: f64 = 0.1e-3;

/// A pinned contact is let go, and a sliding one moves its plane's anchor along with the
/// node, once the other mesh has slid this far (m) under it: the plane is only valid near
/// the point where it was found.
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
    /// of that surface the node is anchored to (m) and its outward unit normal.
    pub plane: Vec<(DVec3, DVec3)>,
    /// Per node in contact, whether static friction holds it to its anchor.
    pub stick: Vec<bool>,
    /// Per node in contact, how far the other surface had slid under it from its anchor at
    /// the last check (m).
    pub slip: Vec<f64>,
}

impl RestingContacts {
    pub fn new(nodes: usize) -> Self {
        Self {
            with: vec![NO_CONTACT; nodes],
            plane: vec![(DVec3::ZERO, DVec3::ZERO); nodes],
            stick: vec![true; nodes],
            slip: vec![0.0; nodes],
        }
    }

    pub fn len(&self) -> usize {
        self.with.len()
    }

    /// One check of node `i`'s Coulomb friction, with `force` the force its contact took
    /// last (N) and `slide` how far the other surface has moved under it from its anchor (m,
    /// tangent to the plane), both in the frame of the plane. A sticking contact whose force
    /// left the friction cone slides; a sliding one sticks again once the slide stops growing.
    /// A sticking node keeps its anchor (it follows that point of the other surface); a
    /// sliding one carries it along every [`CONTACT_SLIP`]. Returns the kinetic friction on
    /// the node (N, plane frame), zero when it sticks.
    pub fn friction_step(
        &mut self,
        i: usize,
        friction: Friction,
        force: DVec3,
        slide: DVec3,
    ) -> DVec3 {
        let n = self.plane[i].1;
        let slip = slide.length();
        let mut friction_force = DVec3::ZERO;
        let mut anchor_here = false;
        if self.stick[i] {
            if !friction.holds(force, n) {
                // Just unstuck: kinetic friction resists where static friction did.
                self.stick[i] = false;
                friction_force = friction.kinetic(force.dot(n), -(force - n * force.dot(n)));
                anchor_here = true;
            }
        } else if slip <= self.slip[i] {
            // The other surface stopped sliding under the node: static friction again.
            self.stick[i] = true;
            anchor_here = true;
        } else {
            friction_force = friction.kinetic(force.dot(n), slide);
            anchor_here = slip > CONTACT_SLIP;
        }
        self.slip[i] = slip;
        if anchor_here {
            self.plane[i].0 += slide;
            self.slip[i] = 0.0;
        }
        friction_force
    }

    /// Node `i` now rests on surface `other` at `point` with outward `normal` (both in the
    /// other surface's bone frame), sticking.
    pub fn start(&mut self, i: usize, other: usize, point: DVec3, normal: DVec3) {
        self.with[i] = other as u32;
        self.plane[i] = (point, normal);
        self.stick[i] = true;
        self.slip[i] = 0.0;
    }
}

/// Whether a resting contact still holds, and how, in the node's own bone frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hold {
    /// The paper's rule: the node stays where it is this step, in all three coordinates.
    Pinned,
    /// The node stays on the other surface this step.
    Held {
        /// The other surface's outward unit normal.
        normal: DVec3,
        /// Where the node must go (m): the point of the other surface it sticks to, or a
        /// point of the contact plane when it slides.
        anchor: DVec3,
        /// Static friction holds it to `anchor`.
        stick: bool,
        /// Kinetic friction on it when it slides (N).
        friction: DVec3,
    },
    /// The contact let go: the node is free and its mesh must wake.
    Released,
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
