//! Fixed-size per-digit tables of tendon forces and joint angles, and force validation.

use thiserror::Error;

use crate::anatomy::{Digit, DofKind, TendonKind, WristDof, WristTendon};

/// Tendon forces (N), indexed `[digit.index()][tendon.index()]`. Slots for tendons a digit
/// does not have are ignored.
pub type ForceTable = [[f64; TendonKind::COUNT]; Digit::COUNT];

/// Joint angles (rad) or per-DOF torques (N·m), indexed `[digit.index()][dof.index()]`.
/// Slots for DOFs a digit does not have stay 0.
pub type AngleTable = [[f64; DofKind::COUNT]; Digit::COUNT];

/// Why a set of tendon forces was rejected. Tendons only pull.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum ForceError {
    /// A force is NaN or infinite.
    #[error("tendon force {digit:?} {tendon:?}: must be finite, got {value} N")]
    NonFinite {
        /// The digit.
        digit: Digit,
        /// The tendon.
        tendon: TendonKind,
        /// The value (N).
        value: f64,
    },
    /// A force is negative: tendons only pull.
    #[error("tendon force {digit:?} {tendon:?}: tendons only pull, got {value} N (< 0)")]
    Negative {
        /// The digit.
        digit: Digit,
        /// The tendon.
        tendon: TendonKind,
        /// The value (N).
        value: f64,
    },
    /// A wrist tendon's force is NaN or infinite.
    #[error("wrist tendon force {tendon:?}: must be finite, got {value} N")]
    WristNonFinite {
        /// The tendon.
        tendon: WristTendon,
        /// The value (N).
        value: f64,
    },
    /// A wrist tendon's force is negative.
    #[error("wrist tendon force {tendon:?}: tendons only pull, got {value} N (< 0)")]
    WristNegative {
        /// The tendon.
        tendon: WristTendon,
        /// The value (N).
        value: f64,
    },
    /// A transition duration is NaN, infinite or negative.
    #[error("transition duration: must be finite and ≥ 0 s, got {value} s")]
    BadDuration {
        /// The value (s).
        value: f64,
    },
}

/// Checks that every force is finite and ≥ 0 N.
pub fn validate_forces(forces: &ForceTable) -> Result<(), ForceError> {
    for digit in Digit::ALL {
        for tendon in TendonKind::ALL {
            let value = forces[digit.index()][tendon.index()];
            if !value.is_finite() {
                return Err(ForceError::NonFinite {
                    digit,
                    tendon,
                    value,
                });
            }
            if value < 0.0 {
                return Err(ForceError::Negative {
                    digit,
                    tendon,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// `a + s·(b − a)` entry by entry, for `s` in [0, 1].
pub fn lerp_forces(a: &ForceTable, b: &ForceTable, s: f64) -> ForceTable {
    let mut out = *a;
    for (row_out, row_b) in out.iter_mut().zip(b) {
        for (x, y) in row_out.iter_mut().zip(row_b) {
            *x += s * (y - *x);
        }
    }
    out
}

/// Wrist angles (rad) or torques (N·m), indexed by [`WristDof::index`]: flexion, then ulnar
/// deviation.
pub type WristAngles = [f64; WristDof::COUNT];

/// Wrist tendon forces (N), indexed by [`WristTendon::index`].
pub type WristForces = [f64; WristTendon::COUNT];
