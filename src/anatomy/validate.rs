//! [`HandModel::validate`]: every field of a hand model checked, the first problem named.

use super::checks::{
    HAND_BREADTH_RANGE, HAND_LENGTH_RANGE, ModelError, axis_tilt, direction, finite, forearm_share,
    hand_size, joint_spring, positive_length, vector,
};
use super::model::{FixedBoneShape, HandModel};
use super::names::{Digit, JointKind};

impl HandModel {
    /// Checks every field. The first problem found is returned.
    pub fn validate(&self) -> Result<(), ModelError> {
        if self.digits.len() != Digit::COUNT {
            return Err(ModelError::BadStructure {
                field: "digits".into(),
                problem: format!(
                    "expected 5 digits (thumb, index, middle, ring, little), found {}",
                    self.digits.len()
                ),
            });
        }
        for (i, (d, expected)) in self.digits.iter().zip(Digit::ALL).enumerate() {
            if d.digit != expected {
                return Err(ModelError::MissingDigit {
                    index: i,
                    expected,
                    found: format!("{:?}", d.digit),
                });
            }
            let p = format!("digits[{i}] ({})", d.digit.name());
            let mc = &d.metacarpal;
            vector(|| format!("{p}.metacarpal.base"), mc.base)?;
            let axis = direction(|| format!("{p}.metacarpal.axis"), mc.axis)?;
            let dorsal = direction(|| format!("{p}.metacarpal.dorsal"), mc.dorsal)?;
            if (dorsal - axis * axis.dot(dorsal)).length() < 1e-6 {
                return Err(ModelError::DegenerateDirection {
                    field: format!("{p}.metacarpal.dorsal (parallel to axis)"),
                    value: mc.dorsal,
                });
            }
            positive_length(|| format!("{p}.metacarpal.length"), mc.length)?;
            positive_length(|| format!("{p}.metacarpal.radius"), mc.radius)?;
            if d.phalanges.is_empty() {
                return Err(ModelError::BadStructure {
                    field: format!("{p}.phalanges"),
                    problem: "a digit needs at least one phalanx".into(),
                });
            }
            for (s, seg) in d.phalanges.iter().enumerate() {
                positive_length(|| format!("{p}.phalanges[{s}].length"), seg.length)?;
                positive_length(|| format!("{p}.phalanges[{s}].radius"), seg.radius)?;
                finite(|| format!("{p}.phalanges[{s}].mass"), seg.mass)?;
                if seg.mass < 0.0 {
                    return Err(ModelError::NegativeMass {
                        field: format!("{p}.phalanges[{s}].mass"),
                        value: seg.mass,
                    });
                }
            }
            if d.dofs.len() > crate::skeleton::MAX_DOFS {
                return Err(ModelError::BadStructure {
                    field: format!("{p}.dofs"),
                    problem: format!(
                        "at most {} DOFs per digit, found {}",
                        crate::skeleton::MAX_DOFS,
                        d.dofs.len()
                    ),
                });
            }
            for (j, dof) in d.dofs.iter().enumerate() {
                let f = || format!("{p}.dofs[{j}] ({})", dof.kind.name());
                if d.dofs[..j].iter().any(|o| o.kind == dof.kind) {
                    return Err(ModelError::BadStructure {
                        field: f(),
                        problem: "this DOF kind appears twice".into(),
                    });
                }
                if dof.segment >= d.phalanges.len() {
                    return Err(ModelError::BadStructure {
                        field: format!("{}.segment", f()),
                        problem: format!(
                            "segment {} does not exist ({} phalanges)",
                            dof.segment,
                            d.phalanges.len()
                        ),
                    });
                }
                if dof.kind.joint() == JointKind::Cmc && dof.segment != 0 {
                    return Err(ModelError::BadStructure {
                        field: format!("{}.segment", f()),
                        problem: format!(
                            "a CMC DOF turns the metacarpal and carries every phalanx: its \
                             segment must be 0, got {}",
                            dof.segment
                        ),
                    });
                }
                joint_spring(&f(), &dof.limits, dof.stiffness, dof.rest_angle)?;
                axis_tilt(&format!("{}.axis_tilt", f()), dof.axis_tilt)?;
            }
            for (t, tendon) in d.tendons.iter().enumerate() {
                let f = || format!("{p}.tendons[{t}] ({})", tendon.kind.name());
                if d.tendons[..t].iter().any(|o| o.kind == tendon.kind) {
                    return Err(ModelError::BadStructure {
                        field: f(),
                        problem: "this tendon appears twice".into(),
                    });
                }
                if tendon.moment_arms.len() != d.dofs.len() {
                    return Err(ModelError::BadStructure {
                        field: format!("{}.moment_arms", f()),
                        problem: format!(
                            "expected one moment arm per DOF ({}), found {}",
                            d.dofs.len(),
                            tendon.moment_arms.len()
                        ),
                    });
                }
                for (j, arm) in tendon.moment_arms.iter().enumerate() {
                    finite(|| format!("{}.moment_arms[{j}].r0", f()), arm.r0)?;
                    finite(|| format!("{}.moment_arms[{j}].r1", f()), arm.r1)?;
                }
                if let Some(value) = tendon.max_force
                    && !(value.is_finite() && value > 0.0)
                {
                    return Err(ModelError::NonPositiveForce {
                        field: format!("{}.max_force", f()),
                        value,
                    });
                }
            }
        }
        for (b, bone) in self.fixed_bones.iter().enumerate() {
            let p = format!("fixed_bones[{b}] ({})", bone.name);
            vector(|| format!("{p}.position"), bone.position)?;
            direction(|| format!("{p}.axis"), bone.axis)?;
            match &bone.shape {
                FixedBoneShape::Ellipsoid { radii } => {
                    for (c, &r) in radii.iter().enumerate() {
                        positive_length(|| format!("{p}.shape.radii[{c}]"), r)?;
                    }
                }
                FixedBoneShape::Long { length, radius } => {
                    positive_length(|| format!("{p}.shape.length"), *length)?;
                    positive_length(|| format!("{p}.shape.radius"), *radius)?;
                }
            }
            forearm_share(|| format!("{p}.forearm_share"), bone.forearm_share)?;
        }
        if let Some(wrist) = &self.wrist {
            wrist.validate()?;
        }
        hand_size("hand_length", self.hand_length(), HAND_LENGTH_RANGE)?;
        hand_size("hand_breadth", self.hand_breadth(), HAND_BREADTH_RANGE)
    }
}
