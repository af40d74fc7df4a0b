//! The wrist: two DOFs between the forearm and the hand, turned by the five prime wrist
//! movers, and the share of its turn each fixed bone stays behind with the forearm.

use bevy_reflect::Reflect;
use serde::{Deserialize, Serialize};

use super::checks::{ModelError, finite, joint_spring, vector};
use super::joint::{JointLimits, MomentArm};
use super::names::{WristDof, WristTendon};

/// One wrist DOF and its passive spring.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Reflect)]
#[serde(deny_unknown_fields)]
pub struct WristDofModel {
    /// Range of motion (rad).
    pub limits: JointLimits,
    /// Rotational spring stiffness (N·m/rad).
    pub stiffness: f64,
    /// Angle (rad) at which the spring exerts no torque.
    #[serde(default)]
    pub rest_angle: f64,
}

/// One wrist tendon: its moment arm about flexion and about ulnar deviation, and its maximum
/// force.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Reflect)]
#[serde(deny_unknown_fields)]
pub struct WristTendonModel {
    /// Which muscle.
    pub kind: WristTendon,
    /// Moment arm about [`WristDof::Flexion`] and [`WristDof::Deviation`], in that order
    /// (m, m/rad); positive drives the DOF towards positive angles (flexion, ulnar).
    pub moment_arms: [MomentArm; WristDof::COUNT],
    /// The most its muscle pulls with (N); the inverse spends effort as Σ (f / F_max)².
    pub max_force: f64,
}

/// The wrist. The hand turns about `centre` relative to the forearm: deviation about the
/// hand's dorsal axis (+Y), then flexion about the forearm's radio-ulnar axis (Z), so the
/// palm frame in the forearm frame is `p ↦ c + R_flex · R_dev · (p − c)`. Without a wrist
/// (`HandModel::wrist` `None`) the hand frame is the forearm frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Reflect)]
#[serde(deny_unknown_fields)]
pub struct WristModel {
    /// Centre of rotation in the hand frame (m), in the head of the capitate.
    pub centre: [f64; 3],
    /// Flexion / extension.
    pub flexion: WristDofModel,
    /// Ulnar / radial deviation.
    pub deviation: WristDofModel,
    /// The muscles that cross it.
    pub tendons: Vec<WristTendonModel>,
    /// Mass of the hand beyond the wrist (kg), for the gravity term.
    pub hand_mass: f64,
    /// The hand's centre of mass in the hand frame (m).
    pub centre_of_mass: [f64; 3],
}

impl WristModel {
    /// The model of one DOF.
    pub fn dof(&self, dof: WristDof) -> &WristDofModel {
        match dof {
            WristDof::Flexion => &self.flexion,
            WristDof::Deviation => &self.deviation,
        }
    }

    /// Checks every field; the error names it (`wrist.flexion.limits`).
    pub fn validate(&self) -> Result<(), ModelError> {
        vector(|| "wrist.centre".into(), self.centre)?;
        vector(|| "wrist.centre_of_mass".into(), self.centre_of_mass)?;
        finite(|| "wrist.hand_mass".into(), self.hand_mass)?;
        if self.hand_mass < 0.0 {
            return Err(ModelError::NegativeMass {
                field: "wrist.hand_mass".into(),
                value: self.hand_mass,
            });
        }
        for (name, dof) in [("flexion", &self.flexion), ("deviation", &self.deviation)] {
            joint_spring(
                &format!("wrist.{name}"),
                &dof.limits,
                dof.stiffness,
                dof.rest_angle,
            )?;
        }
        for (t, tendon) in self.tendons.iter().enumerate() {
            let f = || format!("wrist.tendons[{t}] ({})", tendon.kind.name());
            if self.tendons[..t].iter().any(|o| o.kind == tendon.kind) {
                return Err(ModelError::BadStructure {
                    field: f(),
                    problem: "this tendon appears twice".into(),
                });
            }
            for (j, arm) in tendon.moment_arms.iter().enumerate() {
                finite(|| format!("{}.moment_arms[{j}].r0", f()), arm.r0)?;
                finite(|| format!("{}.moment_arms[{j}].r1", f()), arm.r1)?;
            }
            if !(tendon.max_force.is_finite() && tendon.max_force > 0.0) {
                return Err(ModelError::NonPositiveForce {
                    field: format!("{}.max_force", f()),
                    value: tendon.max_force,
                });
            }
        }
        Ok(())
    }
}
