//! Bone poses between two steps: each bone's pose relative to its parent interpolated, so a
//! joint turns about its centre and the bones that share it never part or overlap in between.

use glam::DQuat;

use super::kinematics::{BoneId, BonePose};

/// The index of `id`'s parent bone in `layout`: a phalanx hangs from the bone before it in
/// its digit, a metacarpal and a fixed bone from the hand frame.
pub fn parent_index(layout: &[BoneId], id: BoneId) -> Option<usize> {
    let parent = match id {
        BoneId::Phalanx(d, 0) => BoneId::Metacarpal(d),
        BoneId::Phalanx(d, s) => BoneId::Phalanx(d, s - 1),
        _ => return None,
    };
    layout.iter().position(|&b| b == parent)
}

/// The pose a fraction `s` of the way from `a` to `b`: rotation by slerp, offset linearly.
fn slerp_pose(a: &BonePose, b: &BonePose, s: f64) -> BonePose {
    BonePose {
        rotation: DQuat::slerp(a.rotation, b.rotation, s),
        translation: a.translation.lerp(b.translation, s),
    }
}

/// The bone poses at fraction `t` of a step from `previous` to `poses`, into `out`. With
/// `by_joint` each bone's pose relative to its parent is interpolated (rotation by slerp,
/// offset linearly), so a joint turns about its centre and two bones that share a joint
/// never part or overlap in between, however far the joint swings; without it each
/// bone's hand-frame pose is.
pub fn interpolate_poses(
    parents: &[Option<usize>],
    previous: &[BonePose],
    poses: &[BonePose],
    t: f64,
    by_joint: bool,
    out: &mut Vec<BonePose>,
) {
    out.clear();
    for (k, end) in poses.iter().enumerate() {
        let Some(begin) = previous.get(k) else {
            out.push(*end);
            continue;
        };
        let parent = parents.get(k).copied().flatten().filter(|_| by_joint);
        let pose = match parent {
            Some(p) if p < k && p < previous.len() => {
                let local = |parent: &BonePose, child: &BonePose| {
                    let inv = parent.rotation.inverse();
                    BonePose {
                        rotation: inv * child.rotation,
                        translation: inv * (child.translation - parent.translation),
                    }
                };
                let l = slerp_pose(&local(&previous[p], begin), &local(&poses[p], end), t);
                let parent = out[p];
                BonePose {
                    rotation: parent.rotation * l.rotation,
                    translation: parent.translation + parent.rotation * l.translation,
                }
            }
            _ => slerp_pose(begin, end, t),
        };
        out.push(pose);
    }
}
