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
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::anatomy::{Digit, DigitModel, DofKind, HandModel, Side, TendonKind, WristDof};

use super::contact_load::DigitLoad;
use super::equilibrium::{SolverOptions, required_drive};
use super::kinematics::MAX_DOFS;
use super::tables::{AngleTable, ForceTable};
use super::wrist::WristAngles;

/// Tendon slots of one chain's problem.
pub(super) const T: usize = TendonKind::COUNT;
pub(super) type VecT = SVector<f64, T>;
type MatT = SMatrix<f64, T, T>;

/// How much a squared angle residual (rad²) costs against a squared activation: 1e-5 rad of
/// residual weighs as much as 1 % of a maximum force.
const RESIDUAL_WEIGHT: f64 = 1e6;

/// Most active-set changes per solve (each frees or fixes one tendon).
const MAX_ACTIVE_SET_STEPS: usize = 64;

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

/// How a targeted DOF constrains the tendon torque.
#[derive(Clone, Copy, PartialEq)]
pub(super) enum Row {
    /// Inside the limits: the torque must balance exactly.
    Equal,
    /// At the upper limit: the tendons may push further into it.
    AtLeast,
    /// At the lower limit.
    AtMost,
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
    let gravity = options.gravity.map(|g| match model.side {
        Side::Right => g,
        Side::Left => glam::DVec3::new(g.x, g.y, -g.z),
    });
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

/// A target taken into the limits (rad), and how it constrains the torque there.
pub(super) fn target_row(target: f64, limits: &crate::anatomy::JointLimits) -> (f64, Row) {
    let (lo, hi) = (limits.min, limits.max);
    let a = target.clamp(lo, hi);
    let row = if a >= hi {
        Row::AtLeast
    } else if a <= lo {
        Row::AtMost
    } else {
        Row::Equal
    };
    (a, row)
}

/// The targeted rows of one joint chain, scaled so each residual is an angle (rad).
pub(super) struct TorqueRows<'a> {
    /// Moment arms at the targets over the stiffness, per DOF and tendon slot (m·rad/(N·m)).
    pub arms: &'a [[f64; T]; MAX_DOFS],
    /// The torque each DOF asks of the tendons, over its stiffness (rad).
    pub need: &'a [f64; MAX_DOFS],
    /// How each DOF constrains the torque; `None` is untargeted.
    pub rows: &'a [Option<Row>; MAX_DOFS],
    /// Number of DOFs.
    pub n: usize,
}

/// The least-effort forces (N) for `rows`, each tendon slot `t` with `has(t)` weighted by
/// `effort[t]` (1/N²) and held in `[0, upper[t]]`; returns them, the largest residual
/// (rad) and the active-set steps. The one-sided rows count only while violated: decide
/// which, solve, repeat.
pub(super) fn least_effort(
    rows: &TorqueRows,
    effort: &[f64; T],
    upper: &VecT,
    has: &impl Fn(usize) -> bool,
) -> ([f64; T], f64, usize) {
    let TorqueRows {
        arms,
        need: scaled_need,
        rows,
        n,
    } = *rows;
    let mut counted = [false; MAX_DOFS];
    for j in 0..n {
        counted[j] = rows[j] == Some(Row::Equal);
    }
    let mut f = VecT::zeros();
    let mut steps = 0;
    for _ in 0..=MAX_DOFS {
        let (h, c) = normal_equations(arms, scaled_need, &counted, (n, effort), has);
        let (solved, s) = bounded_quadratic(&h, &c, upper, has);
        f = solved;
        steps += s;
        let mut changed = false;
        for j in 0..n {
            let violation = row_residual(&arms[j], scaled_need[j], &f);
            let want = match rows[j] {
                Some(Row::Equal) => true,
                // Tendons short of the push the limit needs: the joint leaves the limit.
                Some(Row::AtLeast) => violation < 0.0 || counted[j] && violation <= 0.0,
                Some(Row::AtMost) => violation > 0.0 || counted[j] && violation >= 0.0,
                None => false,
            };
            if want != counted[j] {
                counted[j] = want;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let mut residual: f64 = 0.0;
    for j in 0..n {
        let r = row_residual(&arms[j], scaled_need[j], &f);
        let off = match rows[j] {
            Some(Row::Equal) => r.abs(),
            Some(Row::AtLeast) => (-r).max(0.0),
            Some(Row::AtMost) => r.max(0.0),
            None => 0.0,
        };
        residual = residual.max(off);
    }
    let mut forces = [0.0; T];
    for (t, out) in forces.iter_mut().enumerate() {
        *out = if has(t) { f[t].max(0.0) } else { 0.0 };
    }
    (forces, residual, steps)
}

/// (R f − b)ⱼ for one scaled row (rad).
fn row_residual(arms: &[f64; T], need: f64, f: &VecT) -> f64 {
    arms.iter().zip(f.iter()).map(|(a, x)| a * x).sum::<f64>() - need
}

/// `H = ρ RᵀR + diag(effort)` and `c = ρ Rᵀb` over the counted rows; tendons the digit lacks
/// are decoupled (no drive, so they stay at zero).
fn normal_equations(
    arms: &[[f64; T]; MAX_DOFS],
    need: &[f64; MAX_DOFS],
    counted: &[bool; MAX_DOFS],
    (n, effort): (usize, &[f64; T]),
    has: &impl Fn(usize) -> bool,
) -> (MatT, VecT) {
    let mut h = MatT::from_diagonal(&VecT::from_column_slice(effort));
    let mut c = VecT::zeros();
    for j in (0..n).filter(|&j| counted[j]) {
        for s in (0..T).filter(|&s| has(s)) {
            c[s] += RESIDUAL_WEIGHT * arms[j][s] * need[j];
            for t in (0..T).filter(|&t| has(t)) {
                h[(s, t)] += RESIDUAL_WEIGHT * arms[j][s] * arms[j][t];
            }
        }
    }
    (h, c)
}

/// Where a tendon's force stands in the active-set method.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Bound {
    /// Slack at zero: tendons only pull.
    Zero,
    /// Between its bounds.
    Free,
    /// At its muscle's maximum force.
    Max,
}

/// Minimises `½ fᵀHf − cᵀf` subject to `0 ≤ f ≤ upper` (H symmetric positive definite) by
/// the primal active-set method: start at zero, solve on the free tendons with the bound ones
/// held at their bounds, step back to the first bound a free force would cross, free the
/// bound tendon whose multiplier is most negative. Returns the minimiser and the number of
/// steps.
fn bounded_quadratic(
    h: &MatT,
    c: &VecT,
    upper: &VecT,
    has: &impl Fn(usize) -> bool,
) -> (VecT, usize) {
    let mut f = VecT::zeros();
    let mut state = [Bound::Zero; T];
    let mut steps = 0;
    while steps < MAX_ACTIVE_SET_STEPS {
        steps += 1;
        // Stationary point on the free set, the bound forces where they are.
        let mut hr = MatT::identity();
        let mut cr = VecT::zeros();
        for s in (0..T).filter(|&s| state[s] == Bound::Free) {
            cr[s] = c[s];
            for t in 0..T {
                match state[t] {
                    Bound::Free => hr[(s, t)] = h[(s, t)],
                    Bound::Max => cr[s] -= h[(s, t)] * upper[t],
                    Bound::Zero => {}
                }
            }
        }
        let Some(chol) = hr.cholesky() else {
            break;
        };
        let mut target = chol.solve(&cr);
        for t in (0..T).filter(|&t| state[t] != Bound::Free) {
            target[t] = f[t];
        }
        // Walk from f towards it until a free force would leave [0, upper].
        let mut alpha: f64 = 1.0;
        let mut blocking = None;
        for s in (0..T).filter(|&s| state[s] == Bound::Free) {
            if target[s] < 0.0 {
                let reach = f[s] / (f[s] - target[s]);
                if reach < alpha {
                    alpha = reach;
                    blocking = Some((s, Bound::Zero));
                }
            } else if target[s] > upper[s] {
                let reach = (upper[s] - f[s]) / (target[s] - f[s]);
                if reach < alpha {
                    alpha = reach;
                    blocking = Some((s, Bound::Max));
                }
            }
        }
        f += (target - f) * alpha;
        if let Some((s, bound)) = blocking {
            f[s] = if bound == Bound::Zero { 0.0 } else { upper[s] };
            state[s] = bound;
            continue;
        }
        // At the free set's optimum: a bound tendon whose gradient points inside frees.
        let gradient = h * f - c;
        let tolerance = |t: usize| 1e-12 * (1.0 + c[t].abs());
        let entering = (0..T)
            .filter(|&t| has(t))
            .filter_map(|t| match state[t] {
                Bound::Zero if gradient[t] < -tolerance(t) => Some((t, -gradient[t])),
                Bound::Max if gradient[t] > tolerance(t) => Some((t, gradient[t])),
                _ => None,
            })
            .max_by(|a, b| a.1.total_cmp(&b.1));
        match entering {
            Some((t, _)) => state[t] = Bound::Free,
            None => break,
        }
    }
    (f, steps)
}
