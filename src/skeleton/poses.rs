//! Named poses: joint-angle targets (degrees in the file, rad in [`TargetAngles`]) read from
//! RON (`assets/poses/library.poses.ron` is the library), for [`forces_for_targets`] and the
//! [`JointTargets`](crate::plugin::JointTargets) component.
//!
//! [`forces_for_targets`]: super::forces_for_targets

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::anatomy::{Digit, DofKind, WristDof};

use super::inverse::TargetAngles;

/// One named pose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedPose {
    /// Its name, unique in a library.
    pub name: String,
    /// Its grasp type's number in Feix et al. 2016's taxonomy, if it is one.
    #[serde(default)]
    pub feix: Option<u32>,
    /// Target angles (degrees) per digit and DOF; DOFs left out are left to the equilibrium.
    pub degrees: BTreeMap<Digit, BTreeMap<DofKind, f64>>,
    /// The wrist's target angles (degrees); left out, the wrist keeps its forces.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub wrist: BTreeMap<WristDof, f64>,
}

/// A set of named poses, as its RON file holds them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseLibrary {
    /// The poses, in the file's order.
    pub poses: Vec<NamedPose>,
}

/// Why a pose library was rejected.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum PoseError {
    /// The RON text does not parse (the message names the line and the field).
    #[error("pose library: {0}")]
    Parse(String),
    /// A wrist angle is NaN or infinite.
    #[error("pose {pose:?}: wrist {dof:?} must be finite, got {value}°")]
    WristNonFinite {
        /// The pose's name.
        pose: String,
        /// The DOF.
        dof: WristDof,
        /// The value (degrees).
        value: f64,
    },
    /// An angle is NaN or infinite.
    #[error("pose {pose:?}: {digit:?} {dof:?} must be finite, got {value}°")]
    NonFinite {
        /// The pose's name.
        pose: String,
        /// The digit.
        digit: Digit,
        /// The DOF.
        dof: DofKind,
        /// The value (degrees).
        value: f64,
    },
    /// Two poses share a name.
    #[error("pose library: the name {0:?} is used twice")]
    Duplicate(String),
    /// No pose of the library has this name.
    #[error("pose library: no pose is called {0:?}")]
    Unknown(String),
}

impl NamedPose {
    /// Its targets (rad); a non-finite angle is an error naming the pose, digit and DOF.
    pub fn targets(&self) -> Result<TargetAngles, PoseError> {
        let mut targets = TargetAngles::default();
        for (digit, dofs) in &self.degrees {
            for (dof, degrees) in dofs {
                if !degrees.is_finite() {
                    return Err(PoseError::NonFinite {
                        pose: self.name.clone(),
                        digit: *digit,
                        dof: *dof,
                        value: *degrees,
                    });
                }
                targets.set(*digit, *dof, Some(degrees.to_radians()));
            }
        }
        for (dof, degrees) in &self.wrist {
            if !degrees.is_finite() {
                return Err(PoseError::WristNonFinite {
                    pose: self.name.clone(),
                    dof: *dof,
                    value: *degrees,
                });
            }
            targets.set_wrist(*dof, Some(degrees.to_radians()));
        }
        Ok(targets)
    }
}

impl PoseLibrary {
    /// Parses and checks a library: every angle finite, every name once.
    pub fn from_ron(text: &str) -> Result<Self, PoseError> {
        let library: Self = ron::from_str(text).map_err(|e| PoseError::Parse(e.to_string()))?;
        for (i, pose) in library.poses.iter().enumerate() {
            pose.targets()?;
            if library.poses[..i].iter().any(|p| p.name == pose.name) {
                return Err(PoseError::Duplicate(pose.name.clone()));
            }
        }
        Ok(library)
    }

    /// The pose called `name`, if there is one.
    pub fn get(&self, name: &str) -> Option<&NamedPose> {
        self.poses.iter().find(|p| p.name == name)
    }

    /// The target angles (rad) of the pose called `name`; an unknown name is
    /// [`PoseError::Unknown`].
    ///
    /// ```
    /// use bevy_hand::skeleton::PoseLibrary;
    ///
    /// let pinch = PoseLibrary::builtin().targets("tip pinch").unwrap();
    /// assert!(PoseLibrary::builtin().targets("no such pose").is_err());
    /// # let _ = pinch;
    /// ```
    pub fn targets(&self, name: &str) -> Result<TargetAngles, PoseError> {
        self.get(name)
            .ok_or_else(|| PoseError::Unknown(name.to_owned()))?
            .targets()
    }

    /// The library the crate ships (`assets/poses/library.poses.ron`, compiled in): 15 poses
    /// after Feix et al. 2016's grasp taxonomy and everyday gestures, authored for the
    /// generic hand. Parsed once.
    pub fn builtin() -> &'static PoseLibrary {
        static BUILTIN: std::sync::OnceLock<PoseLibrary> = std::sync::OnceLock::new();
        BUILTIN.get_or_init(|| {
            // The file is the crate's own and checked by its tests; a broken copy gives an
            // empty library rather than a panic.
            Self::from_ron(include_str!("../../assets/poses/library.poses.ron")).unwrap_or_default()
        })
    }

    /// The library as RON text, for saving.
    pub fn to_ron(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default()).unwrap_or_default()
    }
}
