#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod anatomy;
pub mod collision;
pub mod geometry;
pub mod plugin;
pub mod simulation;
pub mod skeleton;
pub mod skin;
pub mod tissue;

/// The types most users need.
pub mod prelude {
    pub use crate::anatomy::{Digit, DofKind, HandModel, Side, TendonKind};
    pub use crate::plugin::{
        Hand, HandDrive, HandInputError, HandModelAsset, HandModelHandle, HandPlugin, HandSettings,
        HandSkin, HandStats, HandSystems, HandTimings, HandTissue, JointAngles, Phalanx, Skin,
        SoftTissue, TendonForces,
    };
    pub use crate::skeleton::Preset;
    pub use crate::skin::SkinConfig;
    pub use crate::tissue::{Integrator, TissueConfig};
}
#[cfg(feature = "debug")]
pub mod debug;
#[cfg(feature = "egui")]
pub mod ui;
