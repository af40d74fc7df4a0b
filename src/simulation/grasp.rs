//! A grasp you can ask for: a grasp type of the pose library, closed on one object until each
//! of its digits pushes the object with a target force, then held there.
//!
//! [`GraspControl`] drives the tendons digit by digit between two sets of forces found by the
//! inverse ([`forces_for_targets`]): those that stand the hand in an open pre-shape (the
//! pose's flexions at [`OPEN_SHARE`] of theirs, its spreads and the thumb's carpometacarpal
//! placing as they are) and those that stand it in the pose. A digit's closure `c` blends
//! them, `F = F_open + c (F_pose − F_open)` (each tendon ≥ 0) up to the pose (`c = 1`), and
//! past it adds [`PRESS_FORCE`] per unit to the digit's flexors. It grows while the digit
//! touches nothing, up to [`MAX_CLOSURE`], and once the digit pushes the object it follows the
//! push's error, deeper while it pushes less than its target and back while it pushes more
//! (an integral controller at [`CLOSURE_GAIN`]). A blocked digit pushes harder as its flexors pull
//! harder, a monotone answer the controller settles on; joint targets inside the object would
//! instead be chased by the inverse against a contact load that comes and goes, and the digits
//! flicker on and off it. A digit that closes all the way, or curls to its joint limits, without
//! pushing the object has missed it: the grasp fails, naming the digits. Once every digit pushes,
//! the grasp holds the digits where they stand by joint targets ([`GraspControl::hold_targets`]): a
//! carried object then moves with the hand, where under fixed forces (or a force controller) it
//! rolls in the cage of the fingers as the hand accelerates.

use glam::DVec3;

use crate::anatomy::{Digit, DofKind, HandModel, TendonKind};
use crate::skeleton::{
    AngleTable, BoneId, BonePose, ForceTable, PoseError, PoseLibrary, SolverOptions, TargetAngles,
    forces_for_targets,
};

use super::HandSimulation;
use super::grasp_kind::GraspKind;
use super::grasp_plan::{hook_placement, plan_pinch};

/// How far the pre-shape is flexed: this share of the pose's flexion.
pub const OPEN_SHARE: f64 = 0.25;
/// How far a digit closes looking for the object or pressing it: up to 1 it moves from the
/// pre-shape to the pose, beyond it its flexors pull [`PRESS_FORCE`] harder per unit.
pub const MAX_CLOSURE: f64 = 4.0;
/// The pull added to each flexor per unit of closure past the pose (N): the fingers' FDP and
/// FDS, the thumb's FPL.
pub const PRESS_FORCE: f64 = 3.0;
/// How fast a digit that touches nothing closes (closure per s; 1 is the pose).
pub const FREE_CLOSING_RATE: f64 = 2.0;
/// How fast the closure follows the force error (per s, at an error of the whole target).
pub const CLOSURE_GAIN: f64 = 3.0;
/// The push a digit that has found the object keeps while another pressing digit has not
/// (N): it waits there, rather than pushing the object away from the rest.
pub const TOUCH_FORCE: f64 = 0.2;
/// The share of its target force a digit must reach for the grasp to hold.
pub const HOLD_SHARE: f64 = 0.7;
/// How long a held object may go untouched by every pressing digit before the grasp is lost
/// (s).
pub const LOST_TIME: f64 = 0.1;

/// Where a grasp stands.
#[derive(Clone, Debug, PartialEq, bevy_reflect::Reflect)]
pub enum GraspPhase {
    /// Its digits close on the object.
    Closing,
    /// Every pressing digit pushed at least [`HOLD_SHARE`] of its target, and the digits are
    /// held where they stood then ([`GraspControl::hold_targets`]).
    Holding,
    /// These digits closed all the way, or curled to their joint limits, without pushing
    /// the object, the others having found it; or, after holding, no digit has pushed it for
    /// [`LOST_TIME`] (it is lost) and all of them are named.
    Failed(Vec<Digit>),
}

/// Why a grasp cannot be made, naming the field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GraspError {
    /// A target force is negative or not finite.
    #[error("grasp: force[{digit:?}] = {value} N must be finite and ≥ 0")]
    Force {
        /// The digit.
        digit: Digit,
        /// The value (N).
        value: f64,
    },
    /// The type's pose is not in the library.
    #[error("grasp: {0}")]
    Pose(#[from] PoseError),
    /// An object's size is negative or not finite.
    #[error("grasp: size = {value:?} m must be finite and ≥ 0")]
    Size {
        /// The value (m).
        value: [f64; 3],
    },
    /// A pinch's thumb and index cannot face each other across the object.
    #[error("grasp: {kind:?}: the thumb and index cannot face across {thickness} m")]
    Pinch {
        /// The type.
        kind: GraspKind,
        /// The object's thickness: its smallest extent (m).
        thickness: f64,
    },
}

/// One grasp under way on the object of index `object` in the hand's tissue.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspControl {
    /// The type.
    pub kind: GraspKind,
    /// The object ([`crate::tissue::TissueSystem::objects`] index).
    pub object: usize,
    /// Each digit's target push on the object (N, by [`Digit::index`]; 0 for a digit that
    /// does not press).
    pub target: [f64; Digit::COUNT],
    /// Each digit's push on the object at the last update (N).
    pub force: [f64; Digit::COUNT],
    /// Each digit's closure: 0 is the pre-shape, 1 the pose, then pressing, up to
    /// [`MAX_CLOSURE`].
    pub closure: [f64; Digit::COUNT],
    /// Where it stands.
    pub phase: GraspPhase,
    /// The digits that closed all the way without pushing the object.
    missed: [bool; Digit::COUNT],
    /// The digits that have pushed the object.
    found: [bool; Digit::COUNT],
    /// Once it holds, the targets that hold the digits where they stand.
    held: Option<TargetAngles>,
    /// How long no pressing digit has pushed the held object (s).
    untouched: f64,
    /// The open pre-shape's targets (rad).
    open: TargetAngles,
    /// The tendon forces that stand the hand in the pre-shape and in the pose (N).
    open_forces: ForceTable,
    pose_forces: ForceTable,
    /// A pinch's forces pressing [`PINCH_GRIP`](super::PINCH_GRIP) on each contact (N):
    /// past the pose its digits follow these, not a flexor press.
    press_forces: Option<ForceTable>,
    /// A pinch's placement of the object ([`GraspControl::placement`]).
    placement: Option<BonePose>,
}

impl GraspControl {
    /// A grasp of `kind` by a hand of `model` on object `object`, whose box is `size` (m, its
    /// full extents along its own axes), each pressing digit aiming at `force` (N, by
    /// [`Digit::index`]; the others' are ignored). A power grasp takes its pose from the
    /// library; a tip or lateral pinch is planned for the object's thickness, its smallest
    /// extent (`grasp_plan`: the thumb and index facing across it, pressing towards each
    /// other), and fails with [`GraspError::Pinch`] if they cannot face across it. The
    /// inverse finds the forces under `solver`'s gravity ([`HandSimulation::digit_solver`]
    /// for a hand as it stands): a hand hanging over its object closes on it as it would lying
    /// flat.
    pub fn new(
        model: &HandModel,
        kind: GraspKind,
        object: usize,
        force: [f64; Digit::COUNT],
        size: DVec3,
        solver: &SolverOptions,
    ) -> Result<Self, GraspError> {
        if !(size.is_finite() && size.min_element() >= 0.0) {
            return Err(GraspError::Size {
                value: size.to_array(),
            });
        }
        let library = PoseLibrary::builtin().targets(kind.pose_name())?;
        let mut target = [0.0; Digit::COUNT];
        for &digit in kind.digits() {
            let value = force[digit.index()];
            if !value.is_finite() || value < 0.0 {
                return Err(GraspError::Force { digit, value });
            }
            target[digit.index()] = value;
        }
        let pinch = match kind {
            GraspKind::TipPinch | GraspKind::LateralPinch => Some(
                plan_pinch(model, kind, size, &library, solver).ok_or(GraspError::Pinch {
                    kind,
                    thickness: size.min_element(),
                })?,
            ),
            _ => None,
        };
        let (pose, open) = match &pinch {
            Some(plan) => (plan.pose, plan.open),
            None => {
                let mut open = library;
                for &digit in kind.digits() {
                    for dof in FLEXIONS {
                        if let Some(a) = library.get(digit, dof) {
                            open.set(digit, dof, Some(OPEN_SHARE * a));
                        }
                    }
                }
                (library, open)
            }
        };
        let stand = |targets: &TargetAngles| {
            forces_for_targets(model, targets, &[], &AngleTable::default(), solver).forces
        };
        Ok(Self {
            kind,
            object,
            target,
            force: [0.0; Digit::COUNT],
            closure: [0.0; Digit::COUNT],
            phase: GraspPhase::Closing,
            missed: [false; Digit::COUNT],
            found: [false; Digit::COUNT],
            held: None,
            untouched: 0.0,
            open,
            open_forces: stand(&open),
            pose_forces: stand(&pose),
            press_forces: pinch.as_ref().map(|p| p.press),
            placement: match pinch {
                Some(plan) => Some(plan.placement),
                None if kind == GraspKind::Hook => hook_placement(model, &library, size),
                None => None,
            }
            .map(|p| p.for_side(model.side)),
        })
    }

    /// Where a pinch or a hook holds its object, in the hand's frame (m): the box's centre
    /// and its axes. A pinch's X runs along the pinch from the index's contact towards the
    /// thumb's (a box whose X extent is its thickness has a face on each contact), its Y away
    /// from the web of the thumb (the box's length: a card is held by its edge,
    /// [`PINCH_BITE`](super::PINCH_BITE) deep), its Z the width. A hook's bar lies in the
    /// crook of the curled fingers, touching the palmar tissue of their middle and distal
    /// phalanges, its length (Y) from the index to the little finger, X along the fingers. Put
    /// the object there, or the hand so that the object is there, for the grasp to close on
    /// it. `None` for the other types, which close round what lies in the palm.
    pub fn placement(&self) -> Option<BonePose> {
        self.placement
    }

    /// The tendon forces (N) for the closures now: each pressing digit's blend of the
    /// pre-shape's and the pose's and its press past the pose, the other digits' the pose's.
    pub fn forces(&self) -> ForceTable {
        let mut f = self.pose_forces;
        for &digit in self.kind.digits() {
            let i = digit.index();
            let c = self.closure[i];
            for (out, (open, pose)) in f[i]
                .iter_mut()
                .zip(self.open_forces[i].iter().zip(&self.pose_forces[i]))
            {
                *out = (open + c.min(1.0) * (pose - open)).max(0.0);
            }
            let past = (c - 1.0).max(0.0);
            if let Some(press) = &self.press_forces {
                // Along the opposition's grip: the two contacts pushed towards each other.
                for (out, (pose, press)) in f[i]
                    .iter_mut()
                    .zip(self.pose_forces[i].iter().zip(&press[i]))
                {
                    *out = (*out + past * (press - pose)).max(0.0);
                }
                continue;
            }
            let press = PRESS_FORCE * past;
            let flexors: &[TendonKind] = if digit == Digit::Thumb {
                &[TendonKind::Fpl]
            } else {
                &[TendonKind::Fdp, TendonKind::Fds]
            };
            for t in flexors {
                f[i][t.index()] += press;
            }
        }
        f
    }

    /// The tendon forces (N) of the open pre-shape: where the hand opens to on release.
    pub fn open_forces(&self) -> ForceTable {
        self.open_forces
    }

    /// The open pre-shape's joint targets (rad).
    pub fn open_targets(&self) -> TargetAngles {
        self.open
    }

    /// After a step of `dt` (s) of `sim`: each digit's push on the object, its closure moved
    /// on, and the phase.
    pub fn update(&mut self, sim: &HandSimulation, dt: f64) {
        let mut sums = [DVec3::ZERO; Digit::COUNT];
        if let Some(tissue) = &sim.tissue {
            for push in tissue.object_pushes() {
                if push.object != self.object {
                    continue;
                }
                let digit = match push.by {
                    Some(BoneId::Metacarpal(d) | BoneId::Phalanx(d, _)) => d,
                    _ => continue,
                };
                sums[digit.index()] += push.force;
            }
        }
        for (f, s) in self.force.iter_mut().zip(sums) {
            *f = s.length();
        }
        if !(dt.is_finite() && dt > 0.0) || matches!(self.phase, GraspPhase::Failed(_)) {
            return;
        }
        if self.held.is_some() {
            // Held by position: the closures stand; the grasp is lost once no pressing digit
            // has pushed the object for LOST_TIME (a held object's contacts can all let go
            // for a step as the hand jerks it).
            if self
                .kind
                .digits()
                .iter()
                .all(|d| self.force[d.index()] <= 0.0)
            {
                self.untouched += dt;
            } else {
                self.untouched = 0.0;
            }
            if self.untouched >= LOST_TIME - 1e-9 {
                self.phase = GraspPhase::Failed(self.kind.digits().to_vec());
            }
            return;
        }
        let mut holding = true;
        let mut searching = false;
        // Until every pressing digit has found the object, those that have press it only
        // lightly: one digit pressing its full target alone pushes a light object away from
        // the others.
        // A digit has found the object once it has pushed it (a light touch can come and go
        // from step to step).
        for &digit in self.kind.digits() {
            let i = digit.index();
            self.found[i] |= self.force[i] > 0.0;
        }
        let all_touch = self
            .kind
            .digits()
            .iter()
            .all(|d| self.found[d.index()] || self.missed[d.index()]);
        for &digit in self.kind.digits() {
            let i = digit.index();
            let force = self.force[i];
            let target = if all_touch {
                self.target[i]
            } else {
                self.target[i].min(TOUCH_FORCE)
            };
            let rate = if force <= 0.0 {
                FREE_CLOSING_RATE
            } else {
                (CLOSURE_GAIN * (target - force) / target.max(1e-3))
                    .clamp(-FREE_CLOSING_RATE, FREE_CLOSING_RATE)
            };
            if force <= 0.0 && (self.closure[i] >= MAX_CLOSURE || curled(sim, digit)) {
                self.missed[i] = true;
            }
            if !self.missed[i] {
                self.closure[i] = (self.closure[i] + rate * dt).clamp(0.0, MAX_CLOSURE);
            }
            searching |= force <= 0.0 && !self.missed[i];
            holding &= all_touch && force >= HOLD_SHARE * self.target[i];
        }
        // Failed once every digit has found the object or missed it, so the caller hears
        // every digit that missed at once (the list is made only then: no allocation a step).
        self.phase = if self.missed.contains(&true) && !searching {
            GraspPhase::Failed(
                Digit::ALL
                    .into_iter()
                    .filter(|d| self.missed[d.index()])
                    .collect(),
            )
        } else if holding {
            self.held = Some(hold_at(&sim.angles));
            GraspPhase::Holding
        } else {
            GraspPhase::Closing
        };
    }

    /// Once the grasp holds, the joint targets (rad) that hold every digit at the angles it
    /// reached: the drive then finds each step the forces that keep them there against the
    /// contact load, a grip far stiffer than fixed forces (under which digits that press an
    /// object give way together wherever their pushes do not balance on it).
    pub fn hold_targets(&self) -> Option<&TargetAngles> {
        self.held.as_ref()
    }
}

/// Targets that hold every DOF of every digit at `angles` (rad).
fn hold_at(angles: &AngleTable) -> TargetAngles {
    let mut t = TargetAngles::default();
    for digit in Digit::ALL {
        for dof in DofKind::ALL {
            t.set(digit, dof, Some(angles[digit.index()][dof.index()]));
        }
    }
    t
}

/// Whether every flexion joint of `digit` stands within 1° of its upper limit: curled as far
/// as it goes.
fn curled(sim: &HandSimulation, digit: Digit) -> bool {
    let model = sim.model.digit(digit);
    let mut flexions = model
        .dofs
        .iter()
        .filter(|dof| FLEXIONS.contains(&dof.kind))
        .peekable();
    flexions.peek().is_some()
        && flexions.all(|dof| {
            sim.angles[digit.index()][dof.kind.index()] >= dof.limits.max - 1f64.to_radians()
        })
}

/// The flexion DOFs a grasp closes; the spreads and the thumb's carpometacarpal placing stay
/// at the pose.
const FLEXIONS: [DofKind; 4] = [DofKind::McpFlexion, DofKind::Pip, DofKind::Dip, DofKind::Ip];
