//! The field checks a [`HandModel`](super::HandModel) is validated with, and the error that
//! names the field and the value.

use thiserror::Error;

use super::joint::JointLimits;
use super::names::Digit;

/// A problem with a [`HandModel`](super::HandModel). Each variant names the field (a path such as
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
pub(super) fn axis_tilt(field: &str, tilt: f64) -> Result<(), ModelError> {
    finite(|| field.to_string(), tilt)?;
    if tilt.abs() > std::f64::consts::FRAC_PI_2 {
        return Err(ModelError::TiltOutOfRange {
            field: field.to_string(),
            value: tilt,
        });
    }
    Ok(())
}

pub(super) fn direction(
    field: impl Fn() -> String,
    v: [f64; 3],
) -> Result<glam::DVec3, ModelError> {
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

/// Hand lengths the crate simulates (m, [`HandModel::hand_length`](super::HandModel::hand_length)): from a toddler's (about
/// 0.09 m) to well past the largest adult's (about 0.23 m). Outside it a hand's tissue and skin,
/// built at resolutions set in metres, would be degenerate or would not fit in memory.
pub const HAND_LENGTH_RANGE: std::ops::RangeInclusive<f64> = 0.05..=0.40;

/// Hand breadths the crate simulates (m, [`HandModel::hand_breadth`](super::HandModel::hand_breadth)), for the same reason as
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

/// Checks a fixed bone's forearm share: a number in [0, 1].
pub(super) fn forearm_share(field: impl Fn() -> String, share: f64) -> Result<(), ModelError> {
    finite(&field, share)?;
    if (0.0..=1.0).contains(&share) {
        Ok(())
    } else {
        Err(ModelError::BadStructure {
            field: field(),
            problem: format!("a share of the wrist's turn must lie in [0, 1], got {share}"),
        })
    }
}
