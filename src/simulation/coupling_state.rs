//! The state the staggered tissue–skeleton coupling keeps between steps, apart from the hand's
//! own state, options and outputs.

use crate::anatomy::Digit;
use crate::skeleton::{DigitLoad, MAX_DOFS};

use super::external::PointLoad;
use super::reaction::{BoneReaction, ReactionScratch};
use super::relaxation::CouplingRelaxation;
use super::rest::DigitRest;

/// The coupling's state and buffers.
#[derive(Default)]
pub(super) struct Coupling {
    /// The tissue's contact torque the last equilibrium balanced, per digit in DOF order
    /// (N·m), to measure the residual against.
    pub balanced: Vec<[f64; MAX_DOFS]>,
    /// The loads the tissue measured after the last tissue stage, before relaxation.
    pub measured: Vec<DigitLoad>,
    /// Each digit's relaxation ([`relaxation`](super::relaxation)).
    pub relaxation: Vec<CouplingRelaxation>,
    /// Each digit's rest state ([`rest`](super::rest)).
    pub rest: [DigitRest; Digit::COUNT],
    /// The bones' friction on the objects this step, as reactions on the digits, then the
    /// external loads.
    pub bone_reactions: Vec<BoneReaction>,
    /// Forces on the bones from outside the hand ([`PointLoad`]), hand frame.
    pub external: Vec<PointLoad>,
    /// The external loads changed since the last reaction stage measured them.
    pub external_changed: bool,
    /// Buffers of the load gathering.
    pub scratch: ReactionScratch,
}
