//! A joint's range of motion and a tendon's moment arm about it: the two quantities every
//! DOF model, the digits' and the wrist's, is made of.

use bevy_reflect::Reflect;
use serde::{Deserialize, Serialize};

/// The range of motion of one DOF.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Reflect)]
#[serde(deny_unknown_fields)]
pub struct JointLimits {
    /// Lowest angle (rad). Negative values are hyperextension.
    pub min: f64,
    /// Highest angle (rad).
    pub max: f64,
}

impl JointLimits {
    /// Limits from degrees.
    pub fn degrees(min: f64, max: f64) -> Self {
        Self {
            min: min.to_radians(),
            max: max.to_radians(),
        }
    }

    /// Clamps an angle (rad) into the range.
    pub fn clamp(&self, angle: f64) -> f64 {
        angle.clamp(self.min, self.max)
    }
}

/// The moment arm of a tendon about one DOF, `r(a) = r0 + r1·a`.
///
/// A positive arm means that pulling the tendon drives the DOF towards positive angles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, Reflect)]
#[serde(deny_unknown_fields)]
pub struct MomentArm {
    /// Moment arm at angle 0 (m).
    pub r0: f64,
    /// Change of the moment arm with the joint angle (m/rad).
    #[serde(default)]
    pub r1: f64,
}

impl MomentArm {
    /// A constant moment arm (m), the paper's linear tendon map.
    pub const fn constant(r0: f64) -> Self {
        Self { r0, r1: 0.0 }
    }

    /// The moment arm (m) at angle `a` (rad).
    pub fn at(&self, a: f64) -> f64 {
        self.r0 + self.r1 * a
    }

    /// Tendon excursion (m) produced by turning the DOF from 0 to `a` (rad): ∫₀ᵃ r(θ) dθ.
    pub fn excursion(&self, a: f64) -> f64 {
        self.r0 * a + 0.5 * self.r1 * a * a
    }
}
