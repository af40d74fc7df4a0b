//! Forward kinematics: joint angles to bone poses in the hand frame (paper §2.2).
//!
//! Each joint connects a phalanx to the bone before it and turns about a point fixed in that
//! bone. A bone's local frame has its origin at its proximal joint centre, +X along the bone
//! towards the fingertip and +Y dorsal.

use glam::{DQuat, DVec3};

use crate::anatomy::{
    Digit, DigitModel, DofAxis, DofModel, FixedBoneModel, HandModel, JointKind, MetacarpalModel,
    Side,
};

use super::tables::AngleTable;
use super::tables::WristAngles;
use crate::anatomy::WristModel;

/// Most DOFs a digit may have.
pub const MAX_DOFS: usize = 4;
/// Most phalanxes a digit may have.
pub const MAX_PHALANGES: usize = 3;

/// A rigid placement of a bone in the hand frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BonePose {
    /// Orientation of the bone's local frame.
    pub rotation: DQuat,
    /// Position of the bone's local origin (m).
    pub translation: DVec3,
}

/// The pose of `bone` in `poses`, or the hand frame itself (identity) for `None` (the palm)
/// or an index past the end.
pub fn pose_of(poses: &[BonePose], bone: Option<usize>) -> BonePose {
    bone.and_then(|b| poses.get(b).copied()).unwrap_or_default()
}

impl Default for BonePose {
    fn default() -> Self {
        Self {
            rotation: DQuat::IDENTITY,
            translation: DVec3::ZERO,
        }
    }
}

impl BonePose {
    /// The angle (rad, in [0, π]) of the shortest turn from this pose's rotation to
    /// `other`'s. A unit quaternion and its negation are the same rotation, and the two
    /// poses' may come with opposite signs (an engine's body rotation does): read off the
    /// quaternion as it is, a turn of 0.001 rad became one of 2π − 0.001.
    pub fn turn_to(&self, other: &BonePose) -> f64 {
        let q = self.rotation.inverse() * other.rotation;
        2.0 * q.xyz().length().atan2(q.w.abs())
    }

    /// A point given in the bone's frame (m), in the hand frame (m).
    pub fn transform_point(&self, p: DVec3) -> DVec3 {
        self.translation + self.rotation * p
    }

    /// The inverse placement: maps points of the frame this pose is given in (m) to points
    /// of the bone's frame (m).
    pub fn inverse(&self) -> Self {
        let rotation = self.rotation.inverse();
        Self {
            rotation,
            translation: -(rotation * self.translation),
        }
    }

    /// The placement of `child`, given in this pose's frame, in the frame this pose is given
    /// in.
    pub fn then(&self, child: &BonePose) -> Self {
        Self {
            rotation: self.rotation * child.rotation,
            translation: self.transform_point(child.translation),
        }
    }

    /// The mirror image through the hand's XY plane (a right-hand pose to a left-hand one).
    /// For a rotation R this is S·R·S with S = diag(1, 1, −1), itself a rotation.
    pub fn mirrored(&self) -> Self {
        let q = self.rotation;
        Self {
            rotation: DQuat::from_xyzw(-q.x, -q.y, q.z, q.w),
            translation: DVec3::new(self.translation.x, self.translation.y, -self.translation.z),
        }
    }

    /// Mirrored when `side` is [`Side::Left`].
    pub fn for_side(&self, side: Side) -> Self {
        match side {
            Side::Right => *self,
            Side::Left => self.mirrored(),
        }
    }
}

/// The rotation whose local X is `axis` and whose local Y is `dorsal` made orthogonal to it.
pub fn frame_rotation(axis: DVec3, dorsal: DVec3) -> DQuat {
    let x = axis.normalize();
    let y = (dorsal - x * x.dot(dorsal)).normalize();
    let z = x.cross(y);
    DQuat::from_mat3(&glam::DMat3::from_cols(x, y, z))
}

/// The pose of a digit's metacarpal with its CMC angles at 0 (the only pose of a fixed
/// metacarpal); its head is the MCP joint centre.
pub fn metacarpal_pose(mc: &MetacarpalModel) -> BonePose {
    BonePose {
        rotation: frame_rotation(DVec3::from_array(mc.axis), DVec3::from_array(mc.dorsal)),
        translation: DVec3::from_array(mc.base),
    }
}

/// The fixed pose of a carpal, radius or ulna.
pub fn fixed_bone_pose(bone: &FixedBoneModel) -> BonePose {
    let axis = DVec3::from_array(bone.axis).normalize();
    // Any dorsal vector not parallel to the axis will do; prefer +Y.
    let up = if axis.y.abs() < 0.9 {
        DVec3::Y
    } else {
        DVec3::Z
    };
    BonePose {
        rotation: frame_rotation(axis, up),
        translation: DVec3::from_array(bone.position),
    }
}

/// The local axis a DOF turns about; a positive angle turns the bone the anatomical way.
pub fn local_axis(axis: DofAxis) -> DVec3 {
    match axis {
        // Rz(−a): +X turns towards −Y (palmar).
        DofAxis::Flexion => DVec3::NEG_Z,
        // Ry(−a): +X turns towards +Z (ulnar, for a right hand).
        DofAxis::Abduction => DVec3::NEG_Y,
        // Ry(a): +X turns towards −Z, which the thumb's layout points away from the palm.
        DofAxis::PalmarAbduction => DVec3::Y,
    }
}

/// The local axis `dof` turns about: its kind's [`local_axis`] leaned by its
/// [`axis_tilt`](crate::anatomy::DofModel::axis_tilt) towards the bone's length (+X).
pub fn dof_local_axis(dof: &DofModel) -> DVec3 {
    let (sin, cos) = dof.axis_tilt.sin_cos();
    local_axis(dof.kind.axis()) * cos + DVec3::X * sin
}

/// Poses and joint geometry of one digit, in the right-hand frame.
#[derive(Clone, Copy, Debug, Default)]
pub struct DigitKinematics {
    /// `bones[0]` is the metacarpal, `bones[1 + s]` the phalanx `s`.
    pub bones: [BonePose; 1 + MAX_PHALANGES],
    /// Number of valid entries in `bones`.
    pub bone_count: usize,
    /// Centre of rotation of each DOF, in model DOF order (m).
    pub pivots: [DVec3; MAX_DOFS],
    /// Unit axis of each DOF in the hand frame; a positive angle turns about it.
    pub axes: [DVec3; MAX_DOFS],
    /// The fingertip: the distal end of the last phalanx (m).
    pub tip: DVec3,
}

/// Forward kinematics of a digit. `angles[j]` (rad) belongs to `model.dofs[j]`. At an MCP,
/// abduction is applied before flexion, so flexion turns about the abducted axis. At the
/// thumb's CMC, flexion turns first and palmar abduction about the flexed axis, as the
/// saddle's flexion axis lies in the trapezium and its abduction axis in the metacarpal
/// (Hollister et al. 1992).
pub fn digit_kinematics(model: &DigitModel, angles: &[f64; MAX_DOFS]) -> DigitKinematics {
    let mut k = DigitKinematics::default();
    let base = metacarpal_pose(&model.metacarpal);
    let mut rotation = base.rotation;
    for pass in [DofAxis::Flexion, DofAxis::PalmarAbduction] {
        for (j, dof) in model.dofs.iter().enumerate().take(MAX_DOFS) {
            if dof.kind.joint() != JointKind::Cmc || dof.kind.axis() != pass {
                continue;
            }
            let local = dof_local_axis(dof);
            k.pivots[j] = base.translation;
            k.axes[j] = rotation * local;
            rotation *= DQuat::from_axis_angle(local, angles[j]);
        }
    }
    k.bones[0] = BonePose {
        rotation,
        translation: base.translation,
    };
    let mut joint = k.bones[0].transform_point(DVec3::X * model.metacarpal.length);
    let count = model.phalanges.len().min(MAX_PHALANGES);
    for (s, segment) in model.phalanges.iter().take(count).enumerate() {
        for pass in [DofAxis::Abduction, DofAxis::Flexion] {
            for (j, dof) in model.dofs.iter().enumerate().take(MAX_DOFS) {
                if dof.kind.joint() != JointKind::Phalangeal
                    || dof.segment != s
                    || dof.kind.axis() != pass
                {
                    continue;
                }
                let local = dof_local_axis(dof);
                k.pivots[j] = joint;
                k.axes[j] = rotation * local;
                rotation *= DQuat::from_axis_angle(local, angles[j]);
            }
        }
        k.bones[1 + s] = BonePose {
            rotation,
            translation: joint,
        };
        joint += rotation * (DVec3::X * segment.length);
    }
    k.bone_count = 1 + count;
    k.tip = joint;
    k
}

/// What one bone of a hand is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, bevy_reflect::Reflect)]
pub enum BoneId {
    /// `HandModel::fixed_bones[i]`.
    Fixed(usize),
    /// The metacarpal of a digit.
    Metacarpal(Digit),
    /// Phalanx `s` (0 = proximal) of a digit.
    Phalanx(Digit, usize),
}

/// The order of the bones of a hand: the fixed bones, then for each digit its metacarpal and
/// phalanxes. [`pose_hand`] writes poses in this order.
pub fn bone_layout(model: &HandModel) -> Vec<BoneId> {
    let mut ids: Vec<BoneId> = (0..model.fixed_bones.len()).map(BoneId::Fixed).collect();
    for d in &model.digits {
        ids.push(BoneId::Metacarpal(d.digit));
        for s in 0..d.phalanges.len().min(MAX_PHALANGES) {
            ids.push(BoneId::Phalanx(d.digit, s));
        }
    }
    ids
}

/// The angles of one digit in model DOF order (rad), read from a table indexed by DOF kind.
pub fn digit_angles(model: &DigitModel, table: &AngleTable) -> [f64; MAX_DOFS] {
    let mut a = [0.0; MAX_DOFS];
    for (j, dof) in model.dofs.iter().enumerate().take(MAX_DOFS) {
        a[j] = table[model.digit.index()][dof.kind.index()];
    }
    a
}

/// Poses of every bone (hand frame, m), in [`bone_layout`] order, mirrored for a left hand,
/// with the wrist straight. `out` must hold at least [`HandModel::bone_count`] entries; extra
/// entries are untouched.
pub fn pose_hand(model: &HandModel, angles: &AngleTable, out: &mut [BonePose]) {
    pose_hand_at(model, angles, &[0.0; 2], out);
}

/// [`pose_hand`] at wrist angles `wrist` (rad): the fixed bones with a
/// [`forearm_share`](crate::anatomy::FixedBoneModel::forearm_share) stay behind with the
/// forearm by that share of the wrist's turn.
pub fn pose_hand_at(
    model: &HandModel,
    angles: &AngleTable,
    wrist: &WristAngles,
    out: &mut [BonePose],
) {
    let mut i = 0;
    for bone in &model.fixed_bones {
        if let Some(slot) = out.get_mut(i) {
            let pose = fixed_bone_pose(bone);
            *slot = forearm_bone_pose(model.wrist.as_ref(), bone.forearm_share, wrist, pose)
                .for_side(model.side);
        }
        i += 1;
    }
    for d in &model.digits {
        let k = digit_kinematics(d, &digit_angles(d, angles));
        for pose in &k.bones[..k.bone_count] {
            if let Some(slot) = out.get_mut(i) {
                *slot = pose.for_side(model.side);
            }
            i += 1;
        }
    }
}

/// The rotation of the hand relative to the forearm at `angles` (rad), right-hand frame:
/// deviation about the hand's dorsal axis, then flexion about the forearm's Z.
pub fn wrist_rotation(angles: &WristAngles) -> DQuat {
    // Rz(−a) turns +X palmar; Ry(−a) turns +X towards +Z (ulnar).
    DQuat::from_axis_angle(DVec3::NEG_Z, angles[0])
        * DQuat::from_axis_angle(DVec3::NEG_Y, angles[1])
}

/// The pose (hand frame) of a fixed bone that stays behind with the forearm by `share` of
/// the wrist's turn: its forearm pose carried back into the hand frame by that share of the
/// angles. Right-hand frame.
pub(super) fn forearm_bone_pose(
    wrist: Option<&WristModel>,
    share: f64,
    angles: &WristAngles,
    pose: BonePose,
) -> BonePose {
    // At a straight wrist the pose is the fixed one, bit for bit.
    let Some(wrist) = wrist.filter(|_| share > 0.0 && *angles != [0.0; 2]) else {
        return pose;
    };
    let centre = DVec3::from_array(wrist.centre);
    // In the forearm frame the bone takes (1 − share) of the angles; the hand frame is the
    // whole rotation back from there.
    let kept = 1.0 - share;
    let back =
        wrist_rotation(angles).inverse() * wrist_rotation(&[angles[0] * kept, angles[1] * kept]);
    BonePose {
        rotation: back * pose.rotation,
        translation: centre + back * (pose.translation - centre),
    }
}

/// The box (m) of `grown` and the eight corners of the box `lo`–`hi` placed at `pose`.
pub fn posed_box(lo: DVec3, hi: DVec3, pose: &BonePose, grown: (DVec3, DVec3)) -> (DVec3, DVec3) {
    let (mut a, mut b) = grown;
    for k in 0..8 {
        let c = DVec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        );
        let w = pose.transform_point(c);
        a = a.min(w);
        b = b.max(w);
    }
    (a, b)
}
