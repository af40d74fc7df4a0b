//! Checks a [`HandModel`] and says exactly which field is wrong.

use thiserror::Error;

use super::model::{FixedBoneShape, HandModel, JointLimits};
use super::names::{Digit, JointKind};

/// A problem with a [`HandModel`]. Each variant names the field (a path such as
/// `digits[1] (index).dofs[2] (PIP).limits`) and the offending value.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ModelError {
    /// A number is NaN or infinite.
    #[error("{field}: must be finite, got {value}")]
    NonFinite {
        /// Path of the field.
        field: String,
        /// The value.
        value: f64,
    },
    /// A hand measurement outside the sizes the crate simulates (m): see [`HAND_LENGTH_RANGE`]
    /// and [`HAND_BREADTH_RANGE`].
    #[error("{field} = {value} m: must be between {min} and {max} m")]
    SizeOutOfRange {
        /// Path of the field.
        field: String,
        /// The value (m).
        value: f64,
        /// Smallest size allowed (m).
        min: f64,
        /// Largest size allowed (m).
        max: f64,
    },
    /// A length or radius is zero or negative (m).
    #[error("{field}: must be a positive length in m, got {value}")]
    NonPositiveLength {
        /// Path of the field.
        field: String,
        /// The value (m).
        value: f64,
    },
    /// A tendon's maximum force is zero, negative or not finite (N).
    #[error("{field}: must be a force > 0 N, got {value}")]
    NonPositiveForce {
        /// Path of the field.
        field: String,
        /// The value (N).
        value: f64,
    },
    /// A mass is negative (kg).
    #[error("{field}: must be a mass ≥ 0 kg, got {value}")]
    NegativeMass {
        /// Path of the field.
        field: String,
        /// The value (kg).
        value: f64,
    },
    /// A stiffness is zero or negative (N·m/rad).
    #[error("{field}: stiffness must be > 0 N·m/rad, got {value}")]
    NonPositiveStiffness {
        /// Path of the field.
        field: String,
        /// The value (N·m/rad).
        value: f64,
    },
    /// `min > max`.
    #[error("{field}: inverted limits, min {min} rad > max {max} rad")]
    InvertedLimits {
        /// Path of the field.
        field: String,
        /// Lower limit (rad).
        min: f64,
        /// Upper limit (rad).
        max: f64,
    },
    /// A limit lies outside [−π, π].
    #[error("{field}: limit {value} rad lies outside [-π, π]")]
    LimitOutOfRange {
        /// Path of the field.
        field: String,
        /// The value (rad).
        value: f64,
    },
    /// The rest angle lies outside the limits.
    #[error("{field}: rest angle {value} rad lies outside the limits [{min}, {max}] rad")]
    RestOutsideLimits {
        /// Path of the field.
        field: String,
        /// Rest angle (rad).
        value: f64,
        /// Lower limit (rad).
        min: f64,
        /// Upper limit (rad).
        max: f64,
    },
    /// A DOF's axis leans past square to the bone's length.
    #[error("{field}: axis tilt {value} rad lies outside [-π/2, π/2]")]
    TiltOutOfRange {
        /// Path of the field.
        field: String,
        /// The tilt (rad).
        value: f64,
    },
    /// A digit is missing, duplicated or out of order.
    #[error("digits[{index}]: expected the {expected:?} here, found {found}")]
    MissingDigit {
        /// Position in `digits`.
        index: usize,
        /// The digit that belongs there.
        expected: Digit,
        /// What was there.
        found: String,
    },
    /// A list has the wrong number of entries, or an index points past its list.
    #[error("{field}: {problem}")]
    BadStructure {
        /// Path of the field.
        field: String,
        /// What is wrong.
        problem: String,
    },
    /// A direction is zero, or the dorsal direction is parallel to the axis.
    #[error("{field}: degenerate direction {value:?}")]
    DegenerateDirection {
        /// Path of the field.
        field: String,
        /// The vector.
        value: [f64; 3],
    },
}

pub(super) fn finite(field: impl Fn() -> String, value: f64) -> Result<(), ModelError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::NonFinite {
            field: field(),
            value,
        })
    }
}

pub(super) fn positive_length(field: impl Fn() -> String, value: f64) -> Result<(), ModelError> {
    finite(&field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ModelError::NonPositiveLength {
            field: field(),
            value,
        })
    }
}

pub(super) fn vector(field: impl Fn() -> String, v: [f64; 3]) -> Result<(), ModelError> {
    for (c, &x) in v.iter().enumerate() {
        finite(|| format!("{}[{c}]", field()), x)?;
    }
    Ok(())
}

pub(super) fn limits(field: impl Fn() -> String, l: &JointLimits) -> Result<(), ModelError> {
    finite(|| format!("{}.min", field()), l.min)?;
    finite(|| format!("{}.max", field()), l.max)?;
    for v in [l.min, l.max] {
        if v.abs() > std::f64::consts::PI {
            return Err(ModelError::LimitOutOfRange {
                field: field(),
                value: v,
            });
        }
    }
    if l.min > l.max {
        return Err(ModelError::InvertedLimits {
            field: field(),
            min: l.min,
            max: l.max,
        });
    }
    Ok(())
}

/// A DOF's range and passive spring: ordered limits within [−π, π], a stiffness > 0
/// (N·m/rad) and a rest angle inside the limits (rad); `field` is the DOF's path.
pub(super) fn joint_spring(
    field: &str,
    l: &JointLimits,
    stiffness: f64,
    rest_angle: f64,
) -> Result<(), ModelError> {
    limits(|| format!("{field}.limits"), l)?;
    finite(|| format!("{field}.stiffness"), stiffness)?;
    if stiffness <= 0.0 {
        return Err(ModelError::NonPositiveStiffness {
            field: format!("{field}.stiffness"),
            value: stiffness,
        });
    }
    finite(|| format!("{field}.rest_angle"), rest_angle)?;
    if rest_angle < l.min || rest_angle > l.max {
        return Err(ModelError::RestOutsideLimits {
            field: format!("{field}.rest_angle"),
            value: rest_angle,
            min: l.min,
            max: l.max,
        });
    }
    Ok(())
}

/// A DOF's axis tilt: finite and within ±π/2 (past it the axis would point back along the
/// bone and the DOF's sense flip).
fn axis_tilt(field: &str, tilt: f64) -> Result<(), ModelError> {
    finite(|| field.to_string(), tilt)?;
    if tilt.abs() > std::f64::consts::FRAC_PI_2 {
        return Err(ModelError::TiltOutOfRange {
            field: field.to_string(),
            value: tilt,
        });
    }
    Ok(())
}

fn direction(field: impl Fn() -> String, v: [f64; 3]) -> Result<glam::DVec3, ModelError> {
    vector(&field, v)?;
    let d = glam::DVec3::from_array(v);
    if d.length() < 1e-9 {
        return Err(ModelError::DegenerateDirection {
            field: field(),
            value: v,
        });
    }
    Ok(d.normalize())
}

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
            super::wrist::forearm_share(|| format!("{p}.forearm_share"), bone.forearm_share)?;
        }
        if let Some(wrist) = &self.wrist {
            wrist.validate()?;
        }
        hand_size("hand_length", self.hand_length(), HAND_LENGTH_RANGE)?;
        hand_size("hand_breadth", self.hand_breadth(), HAND_BREADTH_RANGE)
    }
}

/// Hand lengths the crate simulates (m, [`HandModel::hand_length`]): from a toddler's (about
/// 0.09 m) to well past the largest adult's (about 0.23 m). Outside it a hand's tissue and skin,
/// built at resolutions set in metres, would be degenerate or would not fit in memory.
pub const HAND_LENGTH_RANGE: std::ops::RangeInclusive<f64> = 0.05..=0.40;

/// Hand breadths the crate simulates (m, [`HandModel::hand_breadth`]), for the same reason as
/// [`HAND_LENGTH_RANGE`].
pub const HAND_BREADTH_RANGE: std::ops::RangeInclusive<f64> = 0.02..=0.20;

/// `value` (m) within `range`, or an error naming `field`.
pub(crate) fn hand_size(
    field: &str,
    value: f64,
    range: std::ops::RangeInclusive<f64>,
) -> Result<(), ModelError> {
    if !value.is_finite() {
        return Err(ModelError::NonFinite {
            field: field.into(),
            value,
        });
    }
    if range.contains(&value) {
        Ok(())
    } else {
        Err(ModelError::SizeOutOfRange {
            field: field.into(),
            value,
            min: *range.start(),
            max: *range.end(),
        })
    }
}
