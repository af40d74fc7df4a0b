//! Detection: which surface nodes lie inside another surface's prisms (paper §3.3). The broad
//! phase is a box test between surfaces in the hand frame; the narrow phase asks the other
//! surface's prism tree, in its bone frame, for each node.

use glam::DVec3;

use crate::skeleton::BonePose;

use super::contact::Contact;
use super::{Collision, overlap};

/// Depth (m) below which a node on another surface counts as touching, not penetrating.
const TOUCHING: f64 = 1e-9;

/// Slack (m) of the box test before the tree query: far above the point-in-prism test's
/// rounding (about 1e-15 m), so skipping a node outside the box never drops a contact.
const BOX_SLACK: f64 = 1e-9;

/// What one detection pass found.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Detection {
    /// Deepest penetration of any node (m).
    pub deepest: f64,
    /// Nodes inside another surface.
    pub contacts: usize,
    /// Surface pairs whose boxes overlapped and were tested node by node.
    pub pairs: usize,
}

impl Collision {
    /// Finds every surface node inside another surface at `poses`, among the selected pairs
    /// ([`select_all`](Collision::select_all), [`select_due`](Collision::select_due)), from
    /// the hand-frame nodes of the last [`sync`](super::ContactSurface::sync); the contacts
    /// are kept for [`resolve`](Collision::resolve).
    pub fn detect(&mut self, poses: &[BonePose]) -> Detection {
        self.contacts.clear();
        self.boxes.clear();
        self.boxes
            .extend(self.surfaces.iter().map(|s| s.world_box(&s.pose(poses))));
        let mut found = Detection::default();
        if self.all_pairs {
            // Every ordered pair, in the order the contacts have always been found in: the
            // resolution sums over them, and the global schedule stays bit for bit as it was.
            let count = self.surfaces.len();
            for b in 0..count {
                for a in 0..count {
                    if a == b || !overlap(self.boxes[a], self.boxes[b]) {
                        continue;
                    }
                    if a < b {
                        found.pairs += 1;
                    }
                    self.nodes_inside(a, b, poses, &mut found);
                }
            }
            found.contacts = self.contacts.len();
            return found;
        }
        for k in 0..self.active.len() {
            let (a, b) = self.active[k];
            if !overlap(self.boxes[a], self.boxes[b]) {
                continue;
            }
            found.pairs += 1;
            self.nodes_inside(a, b, poses, &mut found);
            self.nodes_inside(b, a, poses, &mut found);
        }
        found.contacts = self.contacts.len();
        found
    }

    /// Records the nodes of surface `a` inside the prisms of surface `b`, tested in `b`'s
    /// frame.
    fn nodes_inside(&mut self, a: usize, b: usize, poses: &[BonePose], found: &mut Detection) {
        let pb = self.surfaces[b].pose(poses);
        let inv = pb.rotation.inverse();
        let (surface_a, surface_b) = (&self.surfaces[a], &self.surfaces[b]);
        // Nodes outside b's hand-frame box cannot be in its prisms: skip the tree query.
        let (lo, hi) = self.boxes[b];
        let (lo, hi) = (lo - DVec3::splat(BOX_SLACK), hi + DVec3::splat(BOX_SLACK));
        for (i, &w) in surface_a.world.iter().enumerate() {
            if w.cmplt(lo).any() || w.cmpgt(hi).any() {
                continue;
            }
            let local = inv * (w - pb.translation);
            let facing = inv * surface_a.world_normals[i];
            // A node on the surface (within 1 nm) touches but does not penetrate.
            if let Some((depth, _)) = surface_b.layer.penetration(local, facing)
                && depth > TOUCHING
            {
                found.deepest = found.deepest.max(depth);
                self.contacts.push(Contact {
                    surface: a,
                    node: i,
                    other: b,
                    position: w,
                    normal: surface_a.world_normals[i],
                });
            }
        }
    }
}
