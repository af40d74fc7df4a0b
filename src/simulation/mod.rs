//! One hand stepped without an ECS: the only code that steps a hand. Tests, benchmarks, the
//! scenario runner and the Bevy plugin all call it; the plugin holds one per hand and calls the
//! stage methods from its [`HandSystems`](crate::plugin::HandSystems) sets.
//!
//! [`HandSimulation::step`] is the pipeline, in the paper's order:
//!
//! 1. [`drive`](HandSimulation::drive): sample the tendon-force transition (§2.3);
//! 2. [`equilibrium`](HandSimulation::equilibrium): solve the joint angles within their limits,
//!    then place the bones by forward kinematics (§2.2);
//! 3. [`tissue`](HandSimulation::tissue): follow, collision, deformation and incompressibility
//!    of the soft tissue, substepped together (§3);
//! 4. [`contact_reaction`](HandSimulation::contact_reaction): the contacts' reaction on the
//!    joints, gathered for the next equilibrium ([`reaction`]);
//! 5. [`skin`](HandSimulation::skin): place the skin over the bones and the deformed tissue (§4).
//!
//! ```
//! use bevy_hand::anatomy::{Digit, DofKind, HandModel};
//! use bevy_hand::simulation::HandSimulation;
//! use bevy_hand::skeleton::Preset;
//! use bevy_hand::tissue::{TissueConfig, TissueStepOptions};
//!
//! // A hand with soft tissue closing into a fist over 0.3 s, stepped at δ = 10 ms.
//! let mut sim = HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()));
//! sim.drive.retarget(&Preset::Fist.forces(), 0.3).unwrap();
//! for _ in 0..40 {
//!     let (solution, stats) = sim.step(0.01, &TissueStepOptions::default());
//!     assert!(solution.converged && stats.max_penetration_after <= 5e-5);
//! }
//! assert!(sim.angles[Digit::Index.index()][DofKind::Pip.index()] > 1.0);
//! ```

mod coupling;
mod coupling_state;
mod external;
mod grasp;
mod grasp_kind;
mod grasp_plan;
mod options;
pub mod reaction;
mod relaxation;
mod report;
mod rest;
mod timings;
mod world;
mod world_skin;

pub use external::{LoadError, PointLoad};
pub use grasp::{
    CLOSURE_GAIN, FREE_CLOSING_RATE, GraspControl, GraspError, GraspPhase, HOLD_SHARE, LOST_TIME,
    MAX_CLOSURE, OPEN_SHARE, PRESS_FORCE, TOUCH_FORCE,
};
pub use grasp_kind::GraspKind;
pub use grasp_plan::{PINCH_BITE, PINCH_GRIP, PINCH_OPENING, PINCH_SHIFT};
pub use options::HandOptions;
pub use report::StepReport;
pub use rest::{REST_BOX, REST_STEPS, STILL_ANGLE, WAKE_ANGLE};
pub use timings::StageTimings;
pub use world::{HandWorld, WorldError};

use std::sync::Arc;

use bevy_platform::time::Instant;

use glam::DVec3;

use crate::anatomy::HandModel;
use crate::skeleton::{
    AngleTable, BonePose, DigitLoad, ForceTable, ForceTransition, HandSolution, SolverOptions,
    TargetAngles, TargetError, TargetTransition, WristSolution, WristTargetForces, bone_layout,
    digit_angles, forces_for_targets, palm_pose, pose_hand, pose_hand_at, solve_loaded_hand,
    solve_wrist, wrist_forces_for_targets,
};
use crate::skin::{SkinConfig, SkinError, SkinSurface, SkinTemplate};
use crate::tissue::{TissueConfig, TissueError, TissueStepOptions, TissueStepStats, TissueSystem};
use coupling_state::Coupling;
use reaction::refresh_barriers;
use rest::settle_digits;
use timings::micros_since;

/// One hand: its state between steps, the options its step is asked for
/// ([`HandSimulation::options`]), what its last step found ([`HandSimulation::report`]), and
/// the coupling's scratch, private.
pub struct HandSimulation {
    /// The anatomy.
    pub model: HandModel,
    /// The tendon-force transition; retarget it to change the forces.
    pub drive: ForceTransition,
    /// Joint angles of the last step (rad).
    pub angles: AngleTable,
    /// The wrist's equilibrium of the last step (zero without a wrist).
    pub wrist: WristSolution,
    /// The palm frame in the forearm frame at the last step's wrist angles: maps hand-frame
    /// points (m) to forearm-frame points (m). The identity without a wrist.
    pub palm: BonePose,
    /// Bone poses of the last step (hand frame).
    pub poses: Vec<BonePose>,
    /// Bone poses of the step before.
    pub previous: Vec<BonePose>,
    /// Soft tissue, if the hand has any.
    pub tissue: Option<TissueSystem>,
    /// The skin, if the hand has one.
    pub skin: Option<SkinSurface>,
    /// Each digit's contact load, gathered after the last tissue stage for the next
    /// equilibrium (indexed by `Digit::index`); empty when the reaction is off or the hand
    /// has no tissue.
    pub loads: Vec<DigitLoad>,
    /// Joint targets the drive stage turns into tendon forces, if set.
    targets: Option<TargetTransition>,
    /// What the step is asked to do: the solver, the free bodies' gravity, the reaction.
    pub options: HandOptions,
    /// What the last step found: stage costs, residuals, the targets' forces.
    pub report: StepReport,
    /// The staggered tissue–skeleton coupling's own state and buffers.
    coupling: Coupling,
}

/// `true` for a step length the simulation can take: finite and positive (s).
pub fn is_step(dt: f64) -> bool {
    dt.is_finite() && dt > 0.0
}

impl HandSimulation {
    /// A hand at rest (zero forces, flat), with tissue built from `tissue` if given. The
    /// config is taken as it is; [`HandSimulation::set_tissue`] validates it first.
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
            wrist: WristSolution::default(),
            palm: BonePose::default(),
            tissue,
            skin: None,
            loads: Vec::new(),
            targets: None,
            options: HandOptions::default(),
            report: StepReport::default(),
            coupling: Coupling::default(),
        }
    }

    /// A hand of `model` already in `angles` (rad), with the forces `drive` applies: what the
    /// plugin keeps when a model is replaced mid-motion.
    pub fn posed(model: HandModel, angles: AngleTable, drive: ForceTransition) -> Self {
        let mut sim = Self::new(model, None);
        sim.angles = angles;
        pose_hand(&sim.model, &angles, &mut sim.poses);
        sim.previous.clone_from(&sim.poses);
        sim.drive = drive;
        sim
    }

    /// Gives the hand a skin built for `config`, anchored over its tissue if it has any.
    pub fn with_skin(mut self, config: &SkinConfig) -> Result<Self, SkinError> {
        let template = Arc::new(SkinTemplate::build(&self.model, config)?);
        self.set_skin(Some(template.instance()));
        Ok(self)
    }

    /// Replaces the tissue with one built from `config` (or removes it with `None`). A config
    /// that does not validate is an error naming the field, and the old tissue is kept. The
    /// skin, if any, is anchored over the new tissue.
    pub fn set_tissue(&mut self, config: Option<&TissueConfig>) -> Result<(), TissueError> {
        self.tissue = match config {
            Some(c) => {
                c.validate()?;
                Some(TissueSystem::for_hand(
                    &self.model,
                    &bone_layout(&self.model),
                    c,
                ))
            }
            None => None,
        };
        if let Some(skin) = &mut self.skin {
            match &self.tissue {
                Some(t) => skin.bind_tissue(t),
                None => skin.unbind_tissue(),
            }
        }
        Ok(())
    }

    /// Replaces the skin (or removes it with `None`), anchored over the tissue and placed at
    /// the current pose.
    pub fn set_skin(&mut self, skin: Option<SkinSurface>) {
        self.skin = skin;
        if let Some(skin) = &mut self.skin {
            if let Some(t) = &self.tissue {
                skin.bind_tissue(t);
            }
            skin.update(&self.poses, self.tissue.as_ref());
        }
    }

    /// Advances by `dt` (s): [`drive`](Self::drive), [`equilibrium`](Self::equilibrium),
    /// [`tissue`](Self::tissue) (zero stats without tissue),
    /// [`contact_reaction`](Self::contact_reaction), then [`skin`](Self::skin). A `dt` that is
    /// not finite and positive changes nothing.
    pub fn step(
        &mut self,
        dt: f64,
        options: &TissueStepOptions,
    ) -> (HandSolution, TissueStepStats) {
        if !is_step(dt) {
            // Not a step: keep the state exactly as it is.
            let solution = HandSolution {
                angles: self.angles,
                ..Default::default()
            };
            return (solution, TissueStepStats::default());
        }
        self.drive(dt);
        let solution = self.equilibrium();
        let stats = self.tissue(dt, options);
        self.contact_reaction();
        self.skin();
        (solution, stats)
    }

    /// Sets joint targets (rad) for the drive stage to reach, or clears them with `None` (the
    /// forces then stay where the targets left them). A non-finite target is an error naming
    /// it, and the targets before are kept.
    pub fn set_targets(&mut self, targets: Option<TargetAngles>) -> Result<(), TargetError> {
        match targets {
            Some(t) => self.move_to_targets(t, 0.0),
            None => {
                self.targets = None;
                Ok(())
            }
        }
    }

    /// Moves the joint targets linearly from the angles now to `targets` (rad) over
    /// `duration` (s). A non-finite target or a bad duration is an error naming it, and the
    /// targets before are kept.
    pub fn move_to_targets(
        &mut self,
        targets: TargetAngles,
        duration: f64,
    ) -> Result<(), TargetError> {
        self.targets = Some(TargetTransition::new(
            &self.angles,
            &self.wrist.angles,
            targets,
            duration,
        )?);
        Ok(())
    }

    /// Where the joint targets are going (rad), if set.
    pub fn targets(&self) -> Option<&TargetAngles> {
        self.targets.as_ref().map(TargetTransition::target)
    }

    /// The solver settings for the digits: gravity turned from the forearm frame into the
    /// hand frame by the last wrist angles.
    pub fn digit_solver(&self) -> SolverOptions {
        SolverOptions {
            gravity: self
                .options
                .solver
                .gravity
                .map(|g| self.palm.rotation.inverse() * g),
            ..self.options.solver
        }
    }

    /// Stage 1: advances the force transition by `dt` (s) and returns the forces to apply (N).
    /// With [`targets`](Self::set_targets) set, the forces are instead the least-effort ones
    /// whose equilibrium stands at the targets, with the contact load and gravity
    /// ([`forces_for_targets`], and [`wrist_forces_for_targets`] for the wrist; with no wrist
    /// DOF targeted the wrist keeps the forces it had).
    pub fn drive(&mut self, dt: f64) -> &ForceTable {
        let start = Instant::now();
        self.drive.advance(dt);
        let solver = self.digit_solver();
        if let Some(transition) = &mut self.targets {
            let targets = transition.advance(dt);
            self.report.target_forces =
                forces_for_targets(&self.model, targets, &self.loads, &self.angles, &solver);
            let wrist = if targets.wrist.iter().any(Option::is_some) {
                self.report.wrist_target_forces = wrist_forces_for_targets(
                    &self.model,
                    &targets.wrist,
                    &self.wrist.angles,
                    self.options.solver.gravity,
                );
                self.report.wrist_target_forces.forces
            } else {
                self.report.wrist_target_forces = WristTargetForces::default();
                *self.drive.wrist()
            };
            self.drive =
                ForceTransition::settled_with_wrist(self.report.target_forces.forces, wrist);
        }
        self.report.timings.drive_us = micros_since(start);
        self.drive.current()
    }

    /// Stage 2: solves the equilibrium for the applied forces, warm-started from the last
    /// angles, and places the bones; the poses before become [`previous`](Self::previous).
    pub fn equilibrium(&mut self) -> HandSolution {
        let start = Instant::now();
        // The wrist first: the digits' gravity is turned by it.
        self.wrist = solve_wrist(
            &self.model,
            self.drive.wrist(),
            self.options.solver.gravity,
            &self.wrist.angles,
            self.options.solver.tolerance,
        );
        self.palm = palm_pose(&self.model, &self.wrist.angles);
        let solver = self.digit_solver();
        if !self.options.reaction {
            self.loads.clear();
        } else if let Some(tissue) = &self.tissue {
            refresh_barriers(&self.model, tissue, &self.coupling.scratch, &mut self.loads);
        }
        let mut solution = solve_loaded_hand(
            &self.model,
            self.drive.current(),
            &self.loads,
            &self.angles,
            &solver,
        );
        solution.kkt_residual = solution.kkt_residual.max(self.wrist.kkt_residual);
        if self.options.reaction {
            let still = self.drive.is_settled()
                && self
                    .targets
                    .as_ref()
                    .is_none_or(TargetTransition::is_settled)
                && !self.tissue.as_ref().is_some_and(|t| t.objects_changed);
            settle_digits(
                &mut solution.angles,
                &self.angles,
                &self.loads,
                still,
                &mut self.coupling.rest,
            );
        }
        // The tissue's part of the contact torque (the barriers' is exact, not measured).
        self.coupling.balanced.clear();
        for (digit, load) in self.model.digits.iter().zip(&self.loads) {
            self.coupling
                .balanced
                .push(load.torque_at(&digit_angles(digit, &solution.angles)));
        }
        self.angles = solution.angles;
        self.report.target_residual = self.targets.as_ref().map_or(0.0, |t| {
            let targets = t.current();
            targets
                .residual(&self.angles)
                .max(targets.wrist_residual(&self.wrist.angles))
        });
        self.previous.clone_from(&self.poses);
        pose_hand_at(
            &self.model,
            &self.angles,
            &self.wrist.angles,
            &mut self.poses,
        );
        self.report.timings.equilibrium_us = micros_since(start);
        solution
    }

    /// Stage 3: steps the soft tissue by `dt` (s) from the previous bone poses to the current
    /// ones: follow, collision and deformation, substepped together. Zero stats for a hand
    /// without tissue.
    pub fn tissue(&mut self, dt: f64, options: &TissueStepOptions) -> TissueStepStats {
        let substeps = self.begin_tissue(dt, options);
        for s in 1..=substeps {
            self.collision_substep(s);
            self.deformation_substep(s);
        }
        self.end_tissue()
    }

    /// The tissue stage in its parts, as the plugin's substep schedule runs it: plans the
    /// step of `dt` (s) and returns its collision substeps, each to be run by
    /// [`collision_substep`](Self::collision_substep) then
    /// [`deformation_substep`](Self::deformation_substep), before
    /// [`end_tissue`](Self::end_tissue). Zero without tissue or when the tissue is at rest.
    pub fn begin_tissue(&mut self, dt: f64, options: &TissueStepOptions) -> u32 {
        // Free soft bodies fall in the hand frame under their own gravity, else the one the
        // digits feel.
        let gravity = match self.options.free_body_gravity {
            Some(g) => self.palm.rotation.inverse() * g,
            None => self.digit_solver().gravity.unwrap_or(DVec3::ZERO),
        };
        let Some(tissue) = &mut self.tissue else {
            return 0;
        };
        tissue.set_soft_body_gravity(gravity);
        tissue.begin_step(&self.previous, &self.poses, dt, options)
    }

    /// Collision at substep `s` of the tissue stage ([`TissueSystem::collision_substep`]).
    pub fn collision_substep(&mut self, s: u32) {
        if let Some(tissue) = &mut self.tissue {
            tissue.collision_substep(s, &self.previous, &self.poses);
        }
    }

    /// Deformation at substep `s` of the tissue stage, after its collision
    /// ([`TissueSystem::deformation_substep`]).
    pub fn deformation_substep(&mut self, s: u32) {
        if let Some(tissue) = &mut self.tissue {
            tissue.deformation_substep(s);
        }
    }

    /// Ends the tissue stage ([`TissueSystem::end_step`]): its statistics, zero without
    /// tissue.
    pub fn end_tissue(&mut self) -> TissueStepStats {
        let stats = self
            .tissue
            .as_mut()
            .map(|t| t.end_step(&self.previous, &self.poses))
            .unwrap_or_default();
        self.report.timings.collision_us = stats.collision_us;
        self.report.timings.deformation_us = stats.deformation_us;
        stats
    }

    /// Stage 5: places the skin over the bones and the deformed tissue, re-anchoring it if the
    /// tissue was replaced.
    pub fn skin(&mut self) {
        let Some(skin) = &mut self.skin else {
            self.report.timings.skin_us = 0.0;
            return;
        };
        let start = Instant::now();
        if let Some(t) = &self.tissue
            && !skin.is_bound_to(t)
        {
            skin.bind_tissue(t);
        }
        skin.update(&self.poses, self.tissue.as_ref());
        self.report.timings.skin_us = micros_since(start);
    }
}
