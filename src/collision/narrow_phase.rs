//! Detection: which surface nodes lie inside another surface's prisms (paper §3.3). The broad
//! phase is a box test between surfaces in the hand frame; the narrow phase asks the other
//! surface's prism tree, in its bone frame, for each node.

use crate::skeleton::BonePose;

use super::Collision;
use super::contact::Contact;

/// Depth (m) below which a node on another surface counts as touching, not penetrating.
const TOUCHING: f64 = 1e-9;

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
    /// Finds every surface node inside another surface at `poses`, from the hand-frame nodes
    /// of the last [`sync`](super::ContactSurface::sync); the contacts are kept for
    /// [`resolve`](Collision::resolve).
    pub fn detect(&mut self, poses: &[BonePose]) -> Detection {
        self.contacts.clear();
        self.boxes.clear();
        self.boxes
            .extend(self.surfaces.iter().map(|s| s.world_box(&s.pose(poses))));
        let mut found = Detection::default();
        let count = self.surfaces.len();
        for b in 0..count {
            let pb = self.surfaces[b].pose(poses);
            let bb = self.boxes[b];
            let inv = pb.rotation.inverse();
            for a in 0..count {
                if a == b {
                    continue;
                }
                let ba = self.boxes[a];
                if ba.0.cmpgt(bb.1).any() || bb.0.cmpgt(ba.1).any() {
                    continue;
                }
                if a < b {
                    found.pairs += 1;
                }
                // Nodes of a inside the prisms of b, tested in b's frame.
                let (surface_a, surface_b) = (&self.surfaces[a], &self.surfaces[b]);
                for (i, &w) in surface_a.world.iter().enumerate() {
                    let local = inv * (w - pb.translation);
                    // A node on the surface (within 1 nm) touches but does not penetrate.
                    if let Some((depth, _)) = surface_b.layer.penetration(local)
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
        found.contacts = self.contacts.len();
        found
    }
}
