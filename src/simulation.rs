//! A whole hand stepped without an ECS: force transition, equilibrium, forward kinematics and
//! (optionally) soft tissue, in the plugin's order. For tools, benchmarks and tests that drive
//! the core directly.

use crate::anatomy::HandModel;
use crate::skeleton::{
    AngleTable, BonePose, ForceTransition, HandSolution, SolverOptions, bone_layout, pose_hand,
    solve_hand,
};
use crate::tissue::{TissueConfig, TissueStepOptions, TissueStepStats, TissueSystem};

/// One hand's state between steps.
pub struct HandSimulation {
    /// The anatomy.
    pub model: HandModel,
    /// The tendon-force transition; retarget it to change the forces.
    pub drive: ForceTransition,
    /// Joint angles of the last step (rad).
    pub angles: AngleTable,
    /// Bone poses of the last step (hand frame).
    pub poses: Vec<BonePose>,
    /// Bone poses of the step before.
    pub previous: Vec<BonePose>,
    /// Soft tissue, if the hand has any.
    pub tissue: Option<TissueSystem>,
    /// Equilibrium solver settings.
    pub solver: SolverOptions,
}

impl HandSimulation {
    /// A hand at rest (zero forces, flat), with tissue built from `tissue` if given.
    pub fn new(model: HandModel, tissue: Option<&TissueConfig>) -> Self {
        let layout = bone_layout(&model);
        let tissue = tissue.map(|c| TissueSystem::for_hand(&model, &layout, c));
        let mut poses = vec![BonePose::default(); layout.len()];
        pose_hand(&model, &AngleTable::default(), &mut poses);
        Self {
            previous: poses.clone(),
            poses,
            model,
            drive: ForceTransition::default(),
            angles: AngleTable::default(),
            tissue,
            solver: SolverOptions::default(),
        }
    }

    /// Advances by `dt` (s): samples the forces, solves the equilibrium warm-started from the
    /// last angles, places the bones, then steps the tissue (zero stats without tissue).
    pub fn step(
        &mut self,
        dt: f64,
        options: &TissueStepOptions,
    ) -> (HandSolution, TissueStepStats) {
        let solution = solve_hand(
            &self.model,
            self.drive.advance(dt),
            &self.angles,
            &self.solver,
        );
        self.angles = solution.angles;
        self.previous.clone_from(&self.poses);
        pose_hand(&self.model, &self.angles, &mut self.poses);
        let stats = self
            .tissue
            .as_mut()
            .map(|t| t.step(&self.previous, &self.poses, dt, options))
            .unwrap_or_default();
        (solution, stats)
    }
}
