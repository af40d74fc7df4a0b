//! Resolution by projection onto a separating plane (paper §3.3).

use glam::DVec3;

use crate::skeleton::BonePose;

use super::Collision;
use super::contact::Contact;

/// A node moved less than this (m) by a contact projection does not wake its mesh.
const WAKE_DISTANCE: f64 = 1e-7;

/// Where resolution puts one node: the caller moves it there, stops it and holds it on the
/// other surface (sticking) for the rest of the step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// The surface.
    pub surface: usize,
    /// The node.
    pub node: usize,
    /// Its new position in its bone frame (m).
    pub local: DVec3,
    /// The other surface's outward unit normal there, in the node's bone frame.
    pub normal: DVec3,
    /// The projection moved it far enough to wake its mesh.
    pub wakes: bool,
}

impl Collision {
    /// Projects the contacts of the last [`detect`](Collision::detect) onto the separating
    /// plane of their surface pair: through the barycentre of the penetrating nodes of both
    /// surfaces, perpendicular to their mean normal (paper §3.3), so the contact flattens on
    /// that plane. A node the plane leaves inside the other surface (it bulges past the plane
    /// between its nodes) goes onto that surface instead. Each node becomes a resting contact
    /// on that plane; the moves are in [`projections`](Collision::projections), in order.
    pub fn resolve(&mut self, poses: &[BonePose]) {
        let contacts = std::mem::take(&mut self.contacts);
        self.projections.clear();
        let key = |c: &Contact| (c.surface.min(c.other), c.surface.max(c.other));
        let mut done = 0;
        while done < contacts.len() {
            // Contacts are grouped by pair in order of first appearance.
            let pair = key(&contacts[done]);
            let mut centre = DVec3::ZERO;
            let mut normal = DVec3::ZERO;
            let mut n = 0;
            for c in contacts.iter().filter(|c| key(c) == pair) {
                centre += c.position;
                normal += if c.surface == pair.0 {
                    c.normal
                } else {
                    -c.normal
                };
                n += 1;
            }
            centre /= n as f64;
            let normal = normal.normalize_or_zero();
            for c in contacts.iter().filter(|c| key(c) == pair) {
                self.project(c, centre, normal, pair.0, poses);
            }
            // Move the handled pair's contacts out of the way.
            done += 1;
            while done < contacts.len() && handled(&contacts, done, pair, key) {
                done += 1;
            }
        }
        self.contacts = contacts;
    }

    /// Projects one contact of the pair whose first surface is `first` onto the plane through
    /// `centre` with unit `normal` (pointing from `first` to the other).
    fn project(
        &mut self,
        c: &Contact,
        centre: DVec3,
        normal: DVec3,
        first: usize,
        poses: &[BonePose],
    ) {
        // The first surface lies on the −normal side of the plane, the other on the +normal
        // side.
        let s = (c.position - centre).dot(normal);
        let wrong_side = if c.surface == first { s > 0.0 } else { s < 0.0 };
        let mut target = if wrong_side {
            c.position - normal * s
        } else {
            c.position
        };
        let other_pose = self.surfaces[c.other].pose(poses);
        let inverse = other_pose.rotation.inverse();
        let facing = inverse * c.normal;
        // Out along the normal of the prism it is deepest in; where the layer is sheared (a
        // dent beside a joint) that can land it in the next prism, so repeat a few times.
        for _ in 0..self.push_out_tries.max(1) {
            let local = inverse * (target - other_pose.translation);
            match self.surfaces[c.other].layer.penetration(local, facing) {
                Some((depth, other_normal)) if depth > 0.0 => {
                    target += other_pose.rotation * other_normal * depth;
                }
                _ => break,
            }
        }
        // The other surface's outward normal here: the plane normal, oriented away from it.
        let outward = if c.surface == first { -normal } else { normal };
        let surface = &mut self.surfaces[c.surface];
        let pose = surface.pose(poses);
        surface.resting.start(
            c.node,
            c.other as u32,
            inverse * (target - other_pose.translation),
            inverse * outward,
        );
        let wakes = target.distance(surface.world[c.node]) > WAKE_DISTANCE;
        surface.world[c.node] = target;
        self.projections.push(Projection {
            surface: c.surface,
            node: c.node,
            local: pose.rotation.inverse() * (target - pose.translation),
            normal: pose.rotation.inverse() * outward,
            wakes,
        });
    }

    /// Where the last [`resolve`](Collision::resolve) moved nodes, in the order it moved them.
    pub fn projections(&self) -> &[Projection] {
        &self.projections
    }
}

/// A pair is handled if it is the current one or appeared before `index`.
fn handled(
    contacts: &[Contact],
    index: usize,
    pair: (usize, usize),
    key: impl Fn(&Contact) -> (usize, usize),
) -> bool {
    let k = key(&contacts[index]);
    k == pair || contacts[..index].iter().any(|c| key(c) == k)
}
