//! Errors about user input, sent as Bevy messages.

use bevy::prelude::*;
use thiserror::Error;

use crate::anatomy::ModelError;
use crate::skeleton::{ForceError, TargetError};
use crate::skin::SkinError;
use crate::tissue::TissueError;

/// Something a user gave a hand was rejected; the hand kept its last good state.
/// Read these with `MessageReader<HandInputError>`; each is also logged as a warning.
#[derive(Message, Clone, Debug, PartialEq)]
pub struct HandInputError {
    /// The hand entity.
    pub hand: Entity,
    /// What was wrong.
    pub error: HandError,
}

/// The kinds of rejected input.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum HandError {
    /// Bad tendon forces or transition duration.
    #[error(transparent)]
    Force(#[from] ForceError),
    /// A joint target that is not a number.
    #[error(transparent)]
    Target(#[from] TargetError),
    /// A hand model that does not validate.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A tissue material or mesh that cannot be simulated.
    #[error(transparent)]
    Tissue(#[from] TissueError),
    /// A skin setting that cannot be built.
    #[error(transparent)]
    Skin(#[from] SkinError),
    /// A grasp that cannot be made (a bad force).
    #[error(transparent)]
    Grasp(#[from] crate::simulation::GraspError),
}
