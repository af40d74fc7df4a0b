//! What a hand's step is asked to do: the settings a user sets, apart from its state.

use glam::DVec3;

use crate::skeleton::SolverOptions;

/// The options of a [`HandSimulation`](super::HandSimulation)'s step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandOptions {
    /// Equilibrium solver settings. Their gravity is given in the forearm frame (the frame
    /// the hand hangs from, the hand frame at a straight wrist); the digits get it turned
    /// into the hand frame by the wrist.
    pub solver: SolverOptions,
    /// The gravity free soft bodies fall under (m/s², forearm frame), if given; without it
    /// they take the solver's (none when the digits' weight is off).
    pub free_body_gravity: Option<DVec3>,
    /// Whether the tissue's contact forces act on the joints and rigid objects stop the bones
    /// (the paper's future work). On by default; off, the step is the paper's (the bones go
    /// where the tendons put them and the tissue gives way).
    pub reaction: bool,
}

impl Default for HandOptions {
    fn default() -> Self {
        Self {
            solver: SolverOptions::default(),
            free_body_gravity: None,
            reaction: true,
        }
    }
}
