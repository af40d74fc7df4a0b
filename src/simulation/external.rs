//! Forces on the bones from outside the hand: what another hand's tissue pushes on this
//! one's, or an engine's body does. The contact reaction stage adds them to the digits' loads
//! beside the tissue's own contacts, so the next equilibrium balances them.

use glam::DVec3;

use crate::skeleton::BoneId;

use super::HandSimulation;
use super::reaction::BoneReaction;

/// A force on one phalanx of the hand, applied at every contact reaction stage until it is
/// replaced ([`HandSimulation::set_external_loads`]). Forces on the metacarpals and the palm
/// go to the root, which does not move: they change no joint. The loads act through the
/// contact reaction, so only on a hand with tissue and its [`reaction`](super::HandOptions::reaction)
/// on; the point does not follow the bone (set it afresh as the bone moves).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLoad {
    /// The bone it acts on.
    pub bone: BoneId,
    /// Where it acts (m, hand frame).
    pub point: DVec3,
    /// The force (N, hand frame).
    pub force: DVec3,
    /// How fast it grows along itself as the bone moves into it (N/m, ≥ 0): the equilibrium
    /// takes it as the load's stiffness, which keeps a stiff contact from overshooting.
    pub stiffness: f64,
}

/// A [`PointLoad`] the simulation refuses, naming the field and its value.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum LoadError {
    /// A point or force component that is not finite.
    #[error("external load {index}: {field} = {value} is not finite")]
    NotFinite {
        /// The load's place in the list.
        index: usize,
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A stiffness that is negative or not finite (N/m).
    #[error("external load {index}: stiffness = {value} N/m must be finite and ≥ 0")]
    Stiffness {
        /// The load's place in the list.
        index: usize,
        /// Its value.
        value: f64,
    },
}

impl PointLoad {
    /// Checks every field; `index` names the load in the error.
    fn validate(&self, index: usize) -> Result<(), LoadError> {
        let fields = [
            ("point.x", self.point.x),
            ("point.y", self.point.y),
            ("point.z", self.point.z),
            ("force.x", self.force.x),
            ("force.y", self.force.y),
            ("force.z", self.force.z),
        ];
        for (field, value) in fields {
            if !value.is_finite() {
                return Err(LoadError::NotFinite {
                    index,
                    field,
                    value,
                });
            }
        }
        if !(self.stiffness.is_finite() && self.stiffness >= 0.0) {
            return Err(LoadError::Stiffness {
                index,
                value: self.stiffness,
            });
        }
        Ok(())
    }
}

impl HandSimulation {
    /// Replaces the forces from outside the hand the contact reaction stage adds to the
    /// digits' loads. A load with a non-finite field or a negative stiffness is an error
    /// naming it, and the loads stay as they were.
    pub fn set_external_loads(&mut self, loads: &[PointLoad]) -> Result<(), LoadError> {
        for (index, load) in loads.iter().enumerate() {
            load.validate(index)?;
        }
        if self.coupling.external != loads {
            self.coupling.external.clear();
            self.coupling.external.extend_from_slice(loads);
            self.coupling.external_changed = true;
        }
        Ok(())
    }

    /// The forces from outside the hand ([`set_external_loads`](Self::set_external_loads)).
    pub fn external_loads(&self) -> &[PointLoad] {
        &self.coupling.external
    }

    /// The external loads on phalanges as reactions on their digits (right-hand frame).
    pub(super) fn push_external_reactions(&mut self) {
        for load in &self.coupling.external {
            let BoneId::Phalanx(digit, segment) = load.bone else {
                continue;
            };
            let Some(d) = self.model.digits.iter().position(|m| m.digit == digit) else {
                continue;
            };
            self.coupling.bone_reactions.push(BoneReaction {
                digit: d,
                segment,
                point: self.model.side.mirror(load.point),
                force: self.model.side.mirror(load.force),
                stiffness: load.stiffness,
            });
        }
    }
}
