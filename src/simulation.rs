//! A whole hand stepped without an ECS: force transition, equilibrium, forward kinematics and
//! (optionally) soft tissue and skin, in the plugin's order. For tools, benchmarks and tests that drive
//! the core directly.

use crate::anatomy::HandModel;
use crate::skeleton::{
    AngleTable, BonePose, ForceTransition, HandSolution, SolverOptions, bone_layout, pose_hand,
    solve_hand,
};
use crate::skin::{SkinConfig, SkinError, SkinSurface, SkinTemplate};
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
    /// The skin, if the hand has one.
    pub skin: Option<SkinSurface>,
    /// Microseconds the last step spent on the drive, equilibrium and forward kinematics.
    pub last_equilibrium_us: f64,
    /// Microseconds the last step spent placing the skin.
    pub last_skin_us: f64,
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
            skin: None,
            last_equilibrium_us: 0.0,
            last_skin_us: 0.0,
            solver: SolverOptions::default(),
        }
    }

    /// Gives the hand a skin built for `config`, anchored over its tissue if it has any.
    pub fn with_skin(mut self, config: &SkinConfig) -> Result<Self, SkinError> {
        let template = std::sync::Arc::new(SkinTemplate::build(&self.model, config)?);
        let mut skin = template.instance();
        if let Some(t) = &self.tissue {
            skin.bind_tissue(t);
        }
        skin.update(&self.poses, self.tissue.as_ref());
        self.skin = Some(skin);
        Ok(self)
    }

    /// Advances by `dt` (s): samples the forces, solves the equilibrium warm-started from the
    /// last angles, places the bones, steps the tissue (zero stats without tissue), then
    /// places the skin. A `dt` that is not finite and positive changes nothing.
    pub fn step(
        &mut self,
        dt: f64,
        options: &TissueStepOptions,
    ) -> (HandSolution, TissueStepStats) {
        if !(dt.is_finite() && dt > 0.0) {
            // Not a step: keep the state exactly as it is.
            let solution = HandSolution {
                angles: self.angles,
                ..Default::default()
            };
            return (solution, TissueStepStats::default());
        }
        let start = std::time::Instant::now();
        let solution = solve_hand(
            &self.model,
            self.drive.advance(dt),
            &self.angles,
            &self.solver,
        );
        self.angles = solution.angles;
        self.previous.clone_from(&self.poses);
        pose_hand(&self.model, &self.angles, &mut self.poses);
        self.last_equilibrium_us = start.elapsed().as_secs_f64() * 1e6;
        let stats = self
            .tissue
            .as_mut()
            .map(|t| t.step(&self.previous, &self.poses, dt, options))
            .unwrap_or_default();
        if let Some(skin) = &mut self.skin {
            let start = std::time::Instant::now();
            skin.update(&self.poses, self.tissue.as_ref());
            self.last_skin_us = start.elapsed().as_secs_f64() * 1e6;
        }
        (solution, stats)
    }
}
