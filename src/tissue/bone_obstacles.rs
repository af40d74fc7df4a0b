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

use parry3d::shape::SharedShape;

use crate::anatomy::{FixedBoneShape, HandModel};
use crate::collision::{BONE_CLEARANCE, ContactObject};
use crate::skeleton::{BoneId, BonePose};

use super::system::TissueSystem;

/// Where a node resting on bone obstacle `j` records it: `BONE_OBJECT + j`, far above any
/// scene object's index.
pub(crate) const BONE_OBJECT: u32 = 1 << 24;

/// One capsule per bone of `model`, with its index in `layout`: a metacarpal, phalanx, radius
/// or ulna along its X from its base to its length; a carpal along its X semi-axis, capped by
/// the smaller of the others; radius the bone's plus [`BONE_CLEARANCE`].
pub(crate) fn bone_capsules(model: &HandModel, layout: &[BoneId]) -> Vec<(usize, ContactObject)> {
    let mut out = Vec::new();
    for (index, id) in layout.iter().enumerate() {
        let digit = |d| model.digits.iter().find(|m| m.digit == d);
        // The capsule's axis ends along X (m) and its radius (m), before the clearance.
        let size = match *id {
            BoneId::Metacarpal(d) => {
                digit(d).map(|m| (0.0, m.metacarpal.length, m.metacarpal.radius))
            }
            BoneId::Phalanx(d, s) => digit(d)
                .and_then(|m| m.phalanges.get(s))
                .map(|p| (0.0, p.length, p.radius)),
            BoneId::Fixed(i) => model.fixed_bones.get(i).map(|b| match b.shape {
                // A carpal: its X semi-axis capped by the smaller of the other two.
                FixedBoneShape::Ellipsoid { radii } => {
                    let r = radii[1].min(radii[2]);
                    let half = (radii[0] - r).max(0.0);
                    (-half, half, r)
                }
                FixedBoneShape::Long { length, radius } => (0.0, length, radius),
            }),
        };
        let Some((from, to, radius)) = size else {
            continue;
        };
        let shape = SharedShape::capsule(
            [from as f32, 0.0, 0.0].into(),
            [to as f32, 0.0, 0.0].into(),
            (radius + BONE_CLEARANCE) as f32,
        );
        if let Ok(capsule) = ContactObject::new(shape, BonePose::default()) {
            out.push((index, capsule));
        }
    }
    out
}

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
