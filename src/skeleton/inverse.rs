//! Joint angles in, tendon forces out: the least-effort tendon forces, each between zero and
//! its muscle's maximum, whose
//! equilibrium stands at target joint angles (animation, motion capture and hand tracking
//! give angles, not forces).
//!
//! At a target `a*` inside the limits the digit is in equilibrium when its tendons supply the
//! torque its joint springs, gravity and contact load ask for there (`required_drive`):
//! `R(a*) f = b(a*)`, with `Rⱼₜ = rₜⱼ(a*ⱼ)` the moment arms. A target at a limit only needs the
//! tendons to push into it (`≥` or `≤` instead of `=`); a target past a limit is taken at the
//! limit. The forces solve the bound-constrained convex quadratic
//!
//! ```text
//! min_f  ρ Σⱼ ((R f − b)ⱼ / kⱼ)²  +  Σₜ (fₜ / Fₜ)²     subject to  0 ≤ f ≤ F_max,
//! ```
//!
//! where dividing by the joint stiffness `kⱼ` makes each residual an angle (rad), `Fₜ` is the
//! tendon's maximum force ([`TendonModel::max_force`](crate::anatomy::TendonModel), 1 N where
//! a model gives none) so the effort is Σ(f/F_max)², the squared activations (Crowninshield &
//! Brand 1981 use a power of the muscle stress f/PCSA, which F_max is proportional to), and
//! `ρ` makes a residual of 1e-5 rad cost as much as 1 % of a maximum force: where a target
//! is reachable the forces reach it to far less than that and are the least effort among those
//! that do; where it is not, they come as near as the tendons can and the residual says how
//! far off. No tendon is asked more than its `max_force` (a tendon without one has no cap):
//! a target inside an object, whose contact stiffness the load carries, would otherwise be
//! paid for with any force at all (361 N of FPL for a pinch posed 1 mm into a cube). Untargeted DOFs are left to the equilibrium. Each digit is a problem of at most
//! ten unknowns, solved by a primal active-set method with both bounds on stack-allocated
//! matrices: exact in finitely many steps, no allocation.

use bevy_reflect::Reflect;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::anatomy::{Digit, DigitModel, DofKind, HandModel, WristDof};

use super::contact_load::DigitLoad;
use super::equilibrium::{SolverOptions, required_drive};
use super::kinematics::MAX_DOFS;
use super::least_effort::{T, TorqueRows, VecT, least_effort, target_row};
use super::tables::WristAngles;
use super::tables::{AngleTable, ForceTable};

/// Target joint angles (rad), per digit and DOF kind; `None` leaves a DOF to the
/// equilibrium. In an App, the [`JointTargets`](crate::plugin::JointTargets) component holds
/// one. Targets past a joint's limits are taken at the limit (and reported in the
/// residual).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, Reflect)]
pub struct TargetAngles {
    /// `[digit.index()][dof.index()]`: the target angle (rad), or `None`.
    pub angles: [[Option<f64>; DofKind::COUNT]; Digit::COUNT],
    /// The wrist's targets (rad), indexed by [`WristDof::index`]; reached by
    /// [`wrist_forces_for_targets`](super::wrist_forces_for_targets).
    #[serde(default)]
    pub wrist: [Option<f64>; WristDof::COUNT],
}

/// A target that is not a number, or a transition that is not a duration.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum TargetError {
    /// A grip force is NaN, infinite or negative.
    #[error("grip: must be finite and ≥ 0 N, got {value} N")]
    BadGrip {
        /// The value (N).
        value: f64,
    },
    /// A transition duration is NaN, infinite or negative.
    #[error("joint target transition: must be finite and ≥ 0 s, got {value} s")]
    BadDuration {
        /// The value (s).
        value: f64,
    },
    /// A wrist target is NaN or infinite.
    #[error("joint target {dof:?}: must be finite, got {value} rad")]
    WristNonFinite {
        /// The DOF.
        dof: WristDof,
        /// The value (rad).
        value: f64,
    },
    /// A target angle is NaN or infinite.
    #[error("joint target {digit:?} {dof:?}: must be finite, got {value} rad")]
    NonFinite {
        /// The digit.
        digit: Digit,
        /// The DOF.
        dof: DofKind,
        /// The value (rad).
        value: f64,
    },
}

impl TargetAngles {
    /// Every DOF of `model` targeted at `angles` (rad).
    pub fn all(model: &HandModel, angles: &AngleTable) -> Self {
        let mut targets = Self::default();
        for (digit, d) in model.digits.iter().zip(Digit::ALL) {
            for dof in &digit.dofs {
                targets.angles[d.index()][dof.kind.index()] =
                    Some(angles[d.index()][dof.kind.index()]);
            }
        }
        targets
    }

    /// Sets one DOF's target (rad), or clears it with `None`.
    pub fn set(&mut self, digit: Digit, dof: DofKind, angle: Option<f64>) -> &mut Self {
        self.angles[digit.index()][dof.index()] = angle;
        self
    }

    /// The target of one DOF (rad), if any.
    pub fn get(&self, digit: Digit, dof: DofKind) -> Option<f64> {
        self.angles[digit.index()][dof.index()]
    }

    /// Sets one wrist DOF's target (rad), or clears it with `None`.
    pub fn set_wrist(&mut self, dof: WristDof, angle: Option<f64>) -> &mut Self {
        self.wrist[dof.index()] = angle;
        self
    }

    /// The largest distance (rad) between the wrist's `angles` and its targets.
    pub fn wrist_residual(&self, angles: &WristAngles) -> f64 {
        self.wrist
            .iter()
            .zip(angles)
            .filter_map(|(t, a)| t.map(|t| (a - t).abs()))
            .fold(0.0, f64::max)
    }

    /// A non-finite target is an error naming the digit, the DOF and the value.
    pub fn validate(&self) -> Result<(), TargetError> {
        for (d, row) in Digit::ALL.iter().zip(&self.angles) {
            for (k, a) in DofKind::ALL.iter().zip(row) {
                if let Some(value) = *a
                    && !value.is_finite()
                {
                    return Err(TargetError::NonFinite {
                        digit: *d,
                        dof: *k,
                        value,
                    });
                }
            }
        }
        for (dof, a) in WristDof::ALL.iter().zip(&self.wrist) {
            if let Some(value) = *a
                && !value.is_finite()
            {
                return Err(TargetError::WristNonFinite { dof: *dof, value });
            }
        }
        Ok(())
    }

    /// The largest distance (rad) between `angles` and the targets, over the targeted DOFs.
    pub fn residual(&self, angles: &AngleTable) -> f64 {
        let mut worst: f64 = 0.0;
        for (row, got) in self.angles.iter().zip(angles) {
            for (t, a) in row.iter().zip(got) {
                if let Some(t) = t {
                    worst = worst.max((a - t).abs());
                }
            }
        }
        worst
    }
}

/// A linear move of the joint targets from where the joints stood to new targets over a
/// duration: the joint-angle twin of [`ForceTransition`](super::ForceTransition).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TargetTransition {
    from: TargetAngles,
    to: TargetAngles,
    current: TargetAngles,
    /// Length of the move (s).
    duration: f64,
    /// Time into it (s).
    elapsed: f64,
}

impl TargetTransition {
    /// A move from the digits' `angles` and the wrist's `wrist` (rad) to `to` over `duration`
    /// (s; 0 is at once). A non-finite target or a duration that is not finite and ≥ 0 is an
    /// error naming it.
    pub fn new(
        angles: &AngleTable,
        wrist: &WristAngles,
        to: TargetAngles,
        duration: f64,
    ) -> Result<Self, TargetError> {
        to.validate()?;
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(TargetError::BadDuration { value: duration });
        }
        let mut from = to;
        for (row, now) in from.angles.iter_mut().zip(angles) {
            for (slot, a) in row.iter_mut().zip(now) {
                if slot.is_some() {
                    *slot = Some(*a);
                }
            }
        }
        for (slot, a) in from.wrist.iter_mut().zip(wrist) {
            if slot.is_some() {
                *slot = Some(*a);
            }
        }
        let mut transition = Self {
            from,
            to,
            current: from,
            duration,
            elapsed: 0.0,
        };
        transition.advance(0.0);
        Ok(transition)
    }

    /// Advances by `dt` (s) and returns the targets to hold now.
    pub fn advance(&mut self, dt: f64) -> &TargetAngles {
        self.elapsed = (self.elapsed + dt.max(0.0)).min(self.duration);
        let s = if self.duration > 0.0 {
            self.elapsed / self.duration
        } else {
            1.0
        };
        for ((now, a), b) in self
            .current
            .angles
            .iter_mut()
            .flatten()
            .chain(&mut self.current.wrist)
            .zip(self.from.angles.iter().flatten().chain(&self.from.wrist))
            .zip(self.to.angles.iter().flatten().chain(&self.to.wrist))
        {
            if let (Some(x), Some(y)) = (a, b) {
                *now = Some(x + (y - x) * s);
            }
        }
        &self.current
    }

    /// `true` once the targets held are the ones the move ends at.
    pub fn is_settled(&self) -> bool {
        self.elapsed >= self.duration
    }

    /// The targets held now (rad).
    pub fn current(&self) -> &TargetAngles {
        &self.current
    }

    /// Where the move ends (rad).
    pub fn target(&self) -> &TargetAngles {
        &self.to
    }
}

/// The inverse's forces for a hand.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TargetForces {
    /// Tendon forces (N, ≥ 0), indexed like a [`ForceTable`].
    pub forces: ForceTable,
    /// The largest residual the forces leave at a targeted DOF, predicted at the targets
    /// (rad): about 1e-5 rad or less where the targets are reachable.
    pub predicted_residual: f64,
    /// Active-set steps, summed over digits.
    pub steps: usize,
}

/// The least-effort non-negative forces (N) whose equilibrium stands at `targets`, for every
/// digit of `model`, with each digit's contact load `loads` (indexed by [`Digit::index`],
/// missing entries are none) and gravity from `options` (in this hand's frame, mirrored for a
/// left hand as [`solve_loaded_hand`](super::solve_loaded_hand) does). Untargeted DOFs are
/// taken at `current` (rad). Digits without a target get zero forces.
pub fn forces_for_targets(
    model: &HandModel,
    targets: &TargetAngles,
    loads: &[DigitLoad],
    current: &AngleTable,
    options: &SolverOptions,
) -> TargetForces {
    let gravity = options.gravity.map(|g| model.side.mirror(g));
    let mut out = TargetForces::default();
    for (digit, d) in model.digits.iter().zip(Digit::ALL) {
        let row = d.index();
        let (forces, residual, steps) = digit_forces(
            digit,
            &targets.angles[row],
            loads.get(row),
            &current[row],
            gravity,
        );
        out.forces[row] = forces;
        out.predicted_residual = out.predicted_residual.max(residual);
        out.steps += steps;
    }
    out
}

/// One digit's forces, predicted residual (rad) and active-set steps.
fn digit_forces(
    digit: &DigitModel,
    targets: &[Option<f64>; DofKind::COUNT],
    load: Option<&DigitLoad>,
    current: &[f64; DofKind::COUNT],
    gravity: Option<glam::DVec3>,
) -> ([f64; T], f64, usize) {
    let n = digit.dofs.len().min(MAX_DOFS);
    let mut angles = [0.0; MAX_DOFS];
    for (a, dof) in angles.iter_mut().zip(&digit.dofs) {
        *a = current[dof.kind.index()];
    }
    let mut rows = [None; MAX_DOFS];
    for (j, dof) in digit.dofs.iter().enumerate().take(n) {
        let Some(target) = targets[dof.kind.index()] else {
            continue;
        };
        let (a, row) = target_row(target, &dof.limits);
        angles[j] = a;
        rows[j] = Some(row);
    }
    if rows.iter().all(Option::is_none) {
        return ([0.0; T], 0.0, 0);
    }
    let need = required_drive(digit, load, gravity, &angles);
    // Moment arms at the targets, scaled by 1/k so each row's residual is an angle (rad).
    let mut arms = [[0.0; T]; MAX_DOFS];
    let mut scaled_need = [0.0; MAX_DOFS];
    for (j, dof) in digit.dofs.iter().enumerate().take(n) {
        let w = 1.0 / dof.stiffness.max(1e-12);
        scaled_need[j] = w * need[j];
        for tendon in &digit.tendons {
            if let Some(arm) = tendon.moment_arms.get(j) {
                arms[j][tendon.kind.index()] = w * arm.at(angles[j]);
            }
        }
    }
    let has = |t: usize| digit.tendons.iter().any(|x| x.kind.index() == t);
    // Effort weights 1/F_max² (1/N²), and F_max as the most a tendon may be asked (none
    // without one).
    let mut effort = [1.0; T];
    let mut upper = VecT::repeat(f64::INFINITY);
    for tendon in &digit.tendons {
        let f_max = tendon.max_force.unwrap_or(1.0);
        effort[tendon.kind.index()] = 1.0 / (f_max * f_max);
        if let Some(cap) = tendon.max_force {
            upper[tendon.kind.index()] = cap;
        }
    }
    least_effort(
        &TorqueRows {
            arms: &arms,
            need: &scaled_need,
            rows: &rows,
            n,
        },
        &effort,
        &upper,
        &has,
    )
}
