//! The data that describes a hand: digits, bones, joints, DOFs, tendons, limits and stiffness.
//!
//! Geometry is always authored as a **right** hand in the hand frame (+X towards the
//! fingertips, +Y dorsal, +Z towards the little finger). [`HandModel::side`] set to
//! [`Side::Left`] mirrors the result through the XY plane.

use bevy_reflect::Reflect;
use serde::{Deserialize, Serialize};

pub use super::joint::{JointLimits, MomentArm};
use super::names::{Digit, DofKind, Side, TendonKind};
use super::wrist::WristModel;

/// One rotational degree of freedom with its passive spring.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Reflect)]
#[serde(deny_unknown_fields)]
pub struct DofModel {
    /// Which DOF this is; it fixes the axis of rotation.
    pub kind: DofKind,
    /// Index into [`DigitModel::phalanges`] of the phalanx this DOF turns, about that
    /// phalanx's proximal joint. A CMC DOF turns the metacarpal about its base and so every
    /// phalanx: its segment is 0.
    pub segment: usize,
    /// Range of motion (rad).
    pub limits: JointLimits,
    /// Rotational spring stiffness (N·m/rad), the tendons' feedback (paper §2.3).
    pub stiffness: f64,
    /// Angle (rad) at which the spring exerts no torque.
    #[serde(default)]
    pub rest_angle: f64,
    /// How far the axis leans from square to the bone towards the bone's length (rad,
    /// within ±π/2; 0 = square). A leaning hinge turns the bone about its own length as it
    /// bends, as the thumb's oblique CMC, MCP and IP axes pronate it while it flexes
    /// (Hollister et al. 1992, 1995).
    #[serde(default)]
    pub axis_tilt: f64,
}

/// One tendon and its moment arm about each DOF of its digit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Reflect)]
#[serde(deny_unknown_fields)]
pub struct TendonModel {
    /// Which tendon.
    pub kind: TendonKind,
    /// One moment arm per entry of [`DigitModel::dofs`], in the same order (m, m/rad).
    pub moment_arms: Vec<MomentArm>,
    /// The most its muscle pulls with (N). The inverse
    /// ([`forces_for_targets`](crate::skeleton::forces_for_targets)) spends effort as
    /// Σ (f / F_max)² and never asks more than this; a tendon without one weighs as one of
    /// 1 N and has no cap, so a model without any is Σ f², unbounded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_force: Option<f64>,
}

/// A phalanx: a movable bone of a digit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Reflect)]
#[serde(deny_unknown_fields)]
pub struct SegmentModel {
    /// Joint centre to joint centre (m).
    pub length: f64,
    /// Mid-shaft bone radius (m); the heads are wider.
    pub radius: f64,
    /// Mass of the segment with its soft tissue (kg), used only by the gravity term.
    pub mass: f64,
}

/// The metacarpal of a digit, which also sets the digit's base frame: fixed, unless the digit
/// has CMC DOFs (the thumb), which turn it about its base from this pose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Reflect)]
#[serde(deny_unknown_fields)]
pub struct MetacarpalModel {
    /// Position of the metacarpal base (carpometacarpal joint) in the hand frame (m).
    pub base: [f64; 3],
    /// Direction from base to head; need not be normalised.
    pub axis: [f64; 3],
    /// Approximate dorsal direction of the digit; it is made orthogonal to `axis`. Flexion
    /// moves the digit away from it.
    pub dorsal: [f64; 3],
    /// Base to head, which is the MCP joint centre (m).
    pub length: f64,
    /// Mid-shaft bone radius (m).
    pub radius: f64,
}

/// One digit: a fixed metacarpal and a serial chain of phalanxes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Reflect)]
#[serde(deny_unknown_fields)]
pub struct DigitModel {
    /// Which digit.
    pub digit: Digit,
    /// The fixed metacarpal.
    pub metacarpal: MetacarpalModel,
    /// Phalanxes from proximal to distal.
    pub phalanges: Vec<SegmentModel>,
    /// The degrees of freedom. At one joint, abduction turns before flexion, so the flexion
    /// axis follows the abducted finger (paper Fig. 2).
    pub dofs: Vec<DofModel>,
    /// The tendons acting on the digit.
    pub tendons: Vec<TendonModel>,
}

impl DigitModel {
    /// Index into [`DigitModel::dofs`] of a DOF kind, if the digit has it.
    pub fn dof_index(&self, kind: DofKind) -> Option<usize> {
        self.dofs.iter().position(|d| d.kind == kind)
    }

    /// Index into [`DigitModel::tendons`] of a tendon kind, if the digit has it.
    pub fn tendon_index(&self, kind: TendonKind) -> Option<usize> {
        self.tendons.iter().position(|t| t.kind == kind)
    }
}

/// The shape of a bone that does not move.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Reflect)]
pub enum FixedBoneShape {
    /// A compact bone (the carpals), with semi-axes along its local X, Y and Z (m).
    Ellipsoid {
        /// Semi-axes (m).
        radii: [f64; 3],
    },
    /// A long bone (radius, ulna) running `length` along its axis (m), mid-shaft radius (m).
    Long {
        /// Length (m).
        length: f64,
        /// Mid-shaft radius (m).
        radius: f64,
    },
}

/// A bone that is drawn but not simulated: a carpal, or the distal radius or ulna.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Reflect)]
#[serde(deny_unknown_fields)]
pub struct FixedBoneModel {
    /// Anatomical name.
    pub name: String,
    /// Position in the hand frame (m): the centre of an ellipsoid, the proximal end of a
    /// long bone.
    pub position: [f64; 3],
    /// Direction of the bone's local X axis; need not be normalised.
    pub axis: [f64; 3],
    /// Its shape.
    pub shape: FixedBoneShape,
    /// How much of the wrist's turn the bone stays behind with the forearm, in [0, 1]: 0 (the
    /// default) moves it with the hand, 1 keeps it on the forearm (the radius and ulna), ½
    /// turns it by half the wrist's angles (the proximal carpal row: the radiocarpal and the
    /// midcarpal joints share the motion about evenly, Sarrafian et al. 1977).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub forearm_share: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// A complete hand: five digits in the order of [`Digit::ALL`], and the fixed bones.
///
/// Build one with [`HandModel::generic`], load one from RON with [`HandModel::from_ron`], or
/// fit one to a person with [`HandModel::scaled`]. Check it with [`HandModel::validate`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Reflect)]
#[serde(deny_unknown_fields)]
pub struct HandModel {
    /// Right or left. Geometry is authored as a right hand and mirrored for a left one.
    #[serde(default)]
    pub side: Side,
    /// The digits, thumb first.
    pub digits: Vec<DigitModel>,
    /// The carpals and the distal radius and ulna.
    pub fixed_bones: Vec<FixedBoneModel>,
    /// The wrist the hand hangs from the forearm by, if modelled; without one the hand frame
    /// is the forearm's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wrist: Option<WristModel>,
}

impl HandModel {
    /// The model of one digit. Panics only if the model was never validated and lacks it.
    pub fn digit(&self, digit: Digit) -> &DigitModel {
        &self.digits[digit.index()]
    }

    /// The same hand on the other side.
    pub fn mirrored(&self) -> Self {
        let mut m = self.clone();
        m.side = match self.side {
            Side::Right => Side::Left,
            Side::Left => Side::Right,
        };
        m
    }

    /// The same model with `side` set.
    pub fn with_side(mut self, side: Side) -> Self {
        self.side = side;
        self
    }

    /// Number of bones: the phalanxes, the metacarpals and the fixed bones (29 for a full hand).
    pub fn bone_count(&self) -> usize {
        self.fixed_bones.len()
            + self
                .digits
                .iter()
                .map(|d| 1 + d.phalanges.len())
                .sum::<usize>()
    }

    /// Total number of DOFs.
    pub fn dof_count(&self) -> usize {
        self.digits.iter().map(|d| d.dofs.len()).sum()
    }
}
