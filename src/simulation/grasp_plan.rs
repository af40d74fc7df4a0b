//! Where a grasp puts its object, and the pinches' plan. A hook holds a bar in the pocket
//! its curled fingers make ([`hook_placement`]). A tip or lateral pinch is posed for the
//! object's thickness by the opposition search ([`opposition_at`]) rather than taken from the pose library, and presses
//! through the forces that make the two contacts push each other ([`Opposition::grip_forces`]).
//!
//! A library pose is one hand's pinch of one thickness, and a flexor press drives the pads
//! along the fingers' arcs, not towards each other: a 20 mm cube pinched that way slides off
//! the pads as the hand moves. The plan faces the contacts across the object's thickness, on
//! the rolled pulps for a tip pinch (the generic thumb's pad cannot face the index's at 20 mm,
//! 27° apart at best, while the index's pulp 43° round on its radial side and the thumb's near
//! its centre do), and says where the object's centre sits in the hand
//! ([`GraspControl::placement`](super::GraspControl::placement)).

use glam::{DMat3, DQuat, DVec3};

use crate::anatomy::{Digit, HandModel};
use crate::skeleton::{
    AngleTable, BonePose, ForceTable, Opposition, OppositionGoal, OppositionSite, PINCH_ROLL,
    PULP_CENTRE, PULP_HALF_HEIGHT, SolverOptions, TargetAngles, digit_angles, digit_kinematics,
    opposition_at,
};

use super::grasp_kind::GraspKind;

/// How much wider than the object the pinch opens before it closes (m).
pub const PINCH_OPENING: f64 = 0.03;
/// The push of each pinching contact per unit of closure past the pose (N): the press's
/// forces are the opposition's grip forces at this grip, extrapolated along the closure.
pub const PINCH_GRIP: f64 = 2.0;
/// How far, at least, the object's centre sits from the contacts' midpoint, away from the
/// web of the thumb (m): a small object centred on the midpoint would meet the thumb's IP
/// joint.
pub const PINCH_SHIFT: f64 = 0.006;
/// How far inside a long object's edge the pinch holds it (m): a card is pinched by its
/// edge, the rest of it clear of the hand.
pub const PINCH_BITE: f64 = 0.012;
/// The most the planned contacts may miss the object's faces for the plan to stand (m).
const PINCH_MISS: f64 = 0.5e-3;
/// The most the planned contacts' normals may be from facing for the plan to stand (rad,
/// 10°): further apart, both push the object the same way and it squeezes out.
const PINCH_FACING: f64 = 0.175;

/// A pinch planned for one thickness.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PinchPlan {
    /// The pose: the thumb and index as planned, the other digits as the library's.
    pub pose: TargetAngles,
    /// The pre-shape: the thumb and index planned for a [`PINCH_OPENING`] wider object.
    pub open: TargetAngles,
    /// The tendon forces of the pose pressing [`PINCH_GRIP`] on each contact (N).
    pub press: ForceTable,
    /// Where the pinched object sits in the model's right-hand frame: X along the finger
    /// contact's normal (towards the thumb), the object's thickness; Y away from the web of
    /// the thumb in the pinched plane, its length; Z its width.
    pub placement: BonePose,
}

/// The plan of `kind` (a tip or lateral pinch; `None` for any other type) of a box of
/// `size` (m, its full extents; the smallest is its thickness) by a hand of `model`, staying
/// near `library` (the type's library pose, rad), its forces found under `solver`. `None` too when the thumb and index cannot face across that thickness: the
/// contacts miss its faces by more than 0.5 mm or lean more than 10° from facing.
pub(crate) fn plan_pinch(
    model: &HandModel,
    kind: GraspKind,
    size: DVec3,
    library: &TargetAngles,
    solver: &SolverOptions,
) -> Option<PinchPlan> {
    let thickness = size.min_element();
    let length = size.max_element();
    let (site, roll) = match kind {
        GraspKind::TipPinch => (OppositionSite::Pad, PINCH_ROLL),
        GraspKind::LateralPinch => (OppositionSite::RadialSide, 0.0),
        _ => return None,
    };
    let mut prefer = AngleTable::default();
    for digit in [Digit::Thumb, Digit::Index] {
        for dof in &model.digit(digit).dofs {
            prefer[digit.index()][dof.kind.index()] = library.get(digit, dof.kind).unwrap_or(0.0);
        }
    }
    let goal = |gap: f64, prefer: AngleTable| OppositionGoal {
        finger: Digit::Index,
        site,
        gap,
        prefer: Some(prefer),
        roll,
    };
    let found = opposition_at(model, &goal(thickness, prefer))?;
    if found.miss > PINCH_MISS || found.facing > PINCH_FACING {
        return None;
    }
    let opened = opposition_at(model, &goal(thickness + PINCH_OPENING, found.angles))?;
    let with = |angles: &AngleTable| {
        let mut t = *library;
        for digit in [Digit::Thumb, Digit::Index] {
            for dof in &model.digit(digit).dofs {
                t.set(
                    digit,
                    dof.kind,
                    Some(angles[digit.index()][dof.kind.index()]),
                );
            }
        }
        t
    };
    let press = found.grip_forces(model, PINCH_GRIP, solver).ok()?.forces;
    let placement = place(model, &found, length);
    Some(PinchPlan {
        pose: with(&found.angles),
        open: with(&opened.angles),
        press,
        placement,
    })
}

/// Where a box `length` (m) long sits in `pinch`: its thickness across the contacts, its
/// length away from the web of the thumb (the midpoint of the thumb's and the index's MCP
/// joints), its edge [`PINCH_BITE`] beyond the contacts, its centre at least
/// [`PINCH_SHIFT`] from their midpoint.
fn place(model: &HandModel, pinch: &Opposition, length: f64) -> BonePose {
    let mcp = |digit: Digit| {
        let d = model.digit(digit);
        digit_kinematics(d, &digit_angles(d, &pinch.angles)).bones[1].translation
    };
    let web = 0.5 * (mcp(Digit::Thumb) + mcp(Digit::Index));
    let x = pinch.finger_normal;
    let mid = 0.5 * (pinch.thumb_point + pinch.finger_point);
    let away = mid - web;
    let y = (away - x * x.dot(away))
        .try_normalize()
        .unwrap_or_else(|| x.any_orthonormal_vector());
    BonePose {
        rotation: DQuat::from_mat3(&DMat3::from_cols(x, y, x.cross(y))),
        translation: mid + y * (0.5 * length - PINCH_BITE).max(PINCH_SHIFT),
    }
}

/// Where a hook of `pose` (rad) holds a bar of box `size` (m; its thickness the smallest
/// extent, its length the largest) in the right-hand frame: through the pockets of the curled
/// fingers ([`pocket`]), its length along the line from the index's pocket to the little finger's, its
/// centre their mean. X along the fingers, Y the bar's length, as the pinches' placements have
/// it. `None` for a model with no finger of three phalanges.
pub(crate) fn hook_placement(
    model: &HandModel,
    pose: &TargetAngles,
    size: DVec3,
) -> Option<BonePose> {
    let radius = 0.5 * size.min_element();
    let pockets: Vec<(DVec3, DVec3)> = [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little]
        .into_iter()
        .filter_map(|digit| pocket(model, digit, pose, radius))
        .collect();
    let (first, last) = (pockets.first()?, pockets.last()?);
    let centre = pockets.iter().map(|p| p.0).sum::<DVec3>() / pockets.len() as f64;
    let along = pockets.iter().map(|p| p.1).sum::<DVec3>().normalize();
    let y = if pockets.len() > 1 {
        (last.0 - first.0).normalize()
    } else {
        along.any_orthonormal_vector()
    };
    let x = (along - y * y.dot(along)).try_normalize()?;
    Some(BonePose {
        rotation: DQuat::from_mat3(&DMat3::from_cols(x, y, x.cross(y))),
        translation: centre,
    })
}

/// The centre of a bar of `radius` (m) in `digit`'s hook pocket at `pose` (rad) and the
/// proximal phalanx's direction; `None` for a digit without three phalanges. The bar lies in
/// the crook of the middle and distal phalanges, touching both one's palmar tissue, unless
/// that puts it into the proximal phalanx's: then it touches the proximal and middle ones.
fn pocket(
    model: &HandModel,
    digit: Digit,
    pose: &TargetAngles,
    radius: f64,
) -> Option<(DVec3, DVec3)> {
    let d = model.digits.iter().find(|d| d.digit == digit)?;
    if d.phalanges.len() < 3 {
        return None;
    }
    let mut angles = AngleTable::default();
    for dof in &d.dofs {
        angles[digit.index()][dof.kind.index()] = pose.get(digit, dof.kind).unwrap_or(0.0);
    }
    let k = digit_kinematics(d, &digit_angles(d, &angles));
    let bones = [k.bones[1], k.bones[2], k.bones[3]];
    // How far from a phalanx's axis the bar's centre is when it touches its palmar tissue:
    // the pulp's centre and half-height (radii), and the bar's radius.
    let h = |s: usize| (PULP_CENTRE + PULP_HALF_HEIGHT) * d.phalanges[s].radius + radius;
    let palmar = |s: usize| bones[s].rotation * DVec3::NEG_Y;
    let crook = tangent(&bones[1], bones[2].translation, palmar(2), h(1), h(2))?;
    let clear_of_proximal = (crook - bones[0].translation).dot(palmar(0)) >= h(0);
    let centre = if clear_of_proximal {
        crook
    } else {
        tangent(&bones[0], bones[1].translation, palmar(1), h(0), h(1))?
    };
    Some((centre, bones[0].rotation * DVec3::X))
}

/// The point at `h_first` (m) palmar of the phalanx `first` and `h_next` (m) along `next`'s
/// palmar normal from `joint`, the joint between them (on both axes), in the plane of the
/// two: the centre of a bar touching both phalanges' tissue.
fn tangent(
    first: &BonePose,
    joint: DVec3,
    next: DVec3,
    h_first: f64,
    h_next: f64,
) -> Option<DVec3> {
    let along = first.rotation * DVec3::X;
    let down = first.rotation * DVec3::NEG_Y;
    // c = joint + a·along + b·down, with (c − joint)·down = h_first and
    // (c − joint)·next = h_next.
    let (ad, bd, an, bn) = (
        along.dot(down),
        down.dot(down),
        along.dot(next),
        down.dot(next),
    );
    let det = ad * bn - bd * an;
    if det.abs() < 1e-9 {
        return None;
    }
    let a = (h_first * bn - bd * h_next) / det;
    let b = (ad * h_next - an * h_first) / det;
    Some(joint + along * a + down * b)
}
