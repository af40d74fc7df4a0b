//! Resting contacts: what each surface node rests on between steps, its contact plane, and
//! the Coulomb step that decides whether it sticks or slides; how a resting contact holds.

use glam::DVec3;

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

/// What a surface node rests on among the rigid obstacles: a scene object, or, for a free
/// soft body, one of the bones' capsules.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Obstacle {
    /// A scene object: its index among the tissue's objects.
    Object(usize),
    /// A bone's capsule: its index among the bone obstacles.
    Bone(usize),
}

/// What each node of one surface rests on between steps: another surface (`K = u32`, the
/// surface's index, or [`NO_CONTACT`]) or an obstacle (`K = Option<Obstacle>`).
pub(crate) struct RestingContacts<K = u32> {
    /// Per node, what it rests against.
    pub with: Vec<K>,
    /// Per node in contact, the contact plane in the other surface's bone frame: the point
    /// of that surface the node is anchored to (m) and its outward unit normal.
    pub plane: Vec<(DVec3, DVec3)>,
    /// Per node in contact, whether static friction holds it to its anchor.
    pub stick: Vec<bool>,
    /// Per node in contact, how far the other surface had slid under it from its anchor at
    /// the last check (m).
    pub slip: Vec<f64>,
}

impl RestingContacts<u32> {
    /// No node of `nodes` resting on any surface.
    pub fn new(nodes: usize) -> Self {
        Self::none(nodes, NO_CONTACT)
    }
}

impl RestingContacts<Option<Obstacle>> {
    /// No node of `nodes` resting on any obstacle.
    pub fn obstacles(nodes: usize) -> Self {
        Self::none(nodes, None)
    }
}

impl<K: Copy> RestingContacts<K> {
    /// Every node of `nodes` resting on `nothing`.
    fn none(nodes: usize, nothing: K) -> Self {
        Self {
            with: vec![nothing; nodes],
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

    /// Node `i` now rests on `other` at `point` with outward `normal` (both in the other
    /// surface's or obstacle's frame), sticking.
    pub fn start(&mut self, i: usize, other: K, point: DVec3, normal: DVec3) {
        self.with[i] = other;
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
