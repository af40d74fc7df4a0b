//! What a hand is: digits, bones, joints, degrees of freedom, tendons, limits, moment arms and
//! stiffness. Plain data, no ECS.
//!
//! ```
//! use bevy_hand::anatomy::{Digit, HandModel, Side};
//!
//! // The generic adult right hand, fitted to a hand 17 cm long and 8 cm broad (m), and its
//! // mirror image.
//! let right = HandModel::generic().scaled(0.17, 0.08).unwrap();
//! let left = right.mirrored();
//! assert_eq!(left.side, Side::Left);
//! assert!(right.validate().is_ok());
//! # let _ = Digit::Index;
//! ```
//!
//! | item | what |
//! |---|---|
//! | [`HandModel`] | a whole hand; [`HandModel::generic`], [`HandModel::scaled`], [`HandModel::from_ron`] |
//! | [`DigitModel`] | a metacarpal and its phalanxes, DOFs and tendons |
//! | [`DofModel`] | one rotational DOF: limits (rad), stiffness (N·m/rad) |
//! | [`TendonModel`] | one tendon's moment arms (m) about each DOF |
//! | [`WristModel`] | the wrist: 2 DOFs, its five muscles, the hand's mass beyond it |
//! | [`ModelError`] | a validation failure naming the field and value |

mod checks;
mod generic;
mod joint;
mod model;
mod names;
mod ron_io;
mod scale;
mod validate;
mod wrist;

pub use checks::{HAND_BREADTH_RANGE, HAND_LENGTH_RANGE, ModelError};
pub use generic::TISSUE_DENSITY;
pub use model::{
    DigitModel, DofModel, FixedBoneModel, FixedBoneShape, HandModel, JointLimits, MetacarpalModel,
    MomentArm, SegmentModel, TendonModel,
};
pub use names::{Digit, DofAxis, DofKind, JointKind, Side, TendonKind, WristDof, WristTendon};
pub use ron_io::HandModelReadError;
pub use wrist::{WristDofModel, WristModel, WristTendonModel};
