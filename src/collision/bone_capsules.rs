//! The bones as rigid capsules, for the free soft bodies that have no attached nodes to keep
//! them out of the hand (the tissue's bone obstacles).

use parry3d::shape::SharedShape;

use crate::anatomy::{FixedBoneShape, HandModel};
use crate::skeleton::{BoneId, BonePose};

use crate::contact::{BONE_CLEARANCE, ContactObject};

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
