//! The bones as rigid obstacles for free soft bodies.
//!
//! The hand's own tissue cannot be pushed through its bones: its inner nodes are attached to
//! them. A free soft body has nothing of the kind, and the tissue–tissue contact alone lets a
//! 40 mm ball resting on the palm pad under its weight sink through the pad and fall through
//! the hand. So each bone — metacarpals, phalanges, carpals, radius and ulna —
//! is also a capsule, its radius plus the clearance the bones keep from rigid objects, that a
//! free body's nodes rest on as on a scene object (with friction), moving with the bone
//! through the step; only the capsules whose swept box meets the body's are tested. The hand's
//! own tissue does not see them, and they are not scene objects: they take no load, and the
//! object indices the plugin links to entities are untouched.

use crate::skeleton::BonePose;

use super::system::TissueSystem;

impl TissueSystem {
    /// Whether the objects stage has anything to do: scene objects, or free bodies for the
    /// bones to stop.
    pub(crate) fn touches_objects(&self) -> bool {
        !self.collision.objects.is_empty()
            || (!self.collision.bones.is_empty() && self.parts.iter().any(|p| p.free))
    }

    /// Places the bone capsules for the step from `previous` to `poses` (hand frame).
    pub(crate) fn pose_bone_obstacles(&mut self, previous: &[BonePose], poses: &[BonePose]) {
        if !self.parts.iter().any(|p| p.free) {
            return;
        }
        for (index, capsule) in &mut self.collision.bones {
            let (Some(from), Some(to)) = (previous.get(*index), poses.get(*index)) else {
                continue;
            };
            if from.translation.is_finite() && to.translation.is_finite() {
                capsule.previous = *from;
                capsule.pose = *to;
            }
        }
    }
}
