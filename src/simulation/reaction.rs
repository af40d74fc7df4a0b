//! The tissue's reaction on the joints: the forces the contacts put on each digit's pulps,
//! gathered into the [`DigitLoad`] its next equilibrium solves with.
//!
//! Each contact node's force is its quasi-static one, −(elastic spring force at the node):
//! what holds the deformed pulp where it is. The constraint forces of the integration would
//! also carry the node's inertia, impulses of up to 168 N when a pin jumps mid-motion (issue
//! 12's note), which the quasi-static skeleton must not feel; at rest the two are equal.
//!
//! The stiffness of each contact along its force is twice its secant stiffness
//! `|f| / |x − x_rest|` (the tissue stiffens as it is pressed, so the tangent exceeds the
//! secant), capped by the sum of the node's spring stiffnesses (the stiffest it can be).

use std::ops::Range;

use glam::DVec3;

use crate::anatomy::HandModel;
use crate::skeleton::{
    AngleTable, BoneId, BonePose, DigitKinematics, DigitLoad, MAX_DOFS, digit_angles,
    digit_kinematics, pose_of,
};
use crate::tissue::{TissueSystem, elastic_forces};

/// How much stiffer than its secant a contact is taken to be.
const SECANT_SAFETY: f64 = 2.0;

pub use crate::contact::BONE_CLEARANCE;

/// How far from an object a bone gets a barrier (m, beyond the clearance): farther than a
/// finger moves in a step, so the barrier is there before the bone arrives.
const BARRIER_WINDOW: f64 = 0.015;

/// Where along each phalanx the barriers sample its axis (fractions of its length).
const BARRIER_SAMPLES: [f64; 4] = [0.2, 0.45, 0.7, 0.95];

/// Reused buffers of [`gather_contact_loads`].
#[derive(Default)]
pub struct ReactionScratch {
    forces: Vec<DVec3>,
    node_stiffness: Vec<f64>,
    /// Per digit, its kinematics at the load's angles and the phalanx each DOF turns.
    digits: Vec<DigitFrame>,
}

/// One digit's joint geometry at the angles its load is measured at.
#[derive(Clone, Copy)]
struct DigitFrame {
    kinematics: DigitKinematics,
    /// `DofModel::segment` of each DOF.
    segments: [usize; MAX_DOFS],
    dofs: usize,
}

impl DigitFrame {
    fn segments(&self) -> &[usize] {
        &self.segments[..self.dofs]
    }
}

/// Which of a tissue system's parts are one hand's, and where they are: the hand's whole
/// tissue at its own poses ([`TissueView::whole`]), or its slot in a system of several hands
/// ([`crate::tissue::TissueSystem::for_hands`]).
#[derive(Clone, Debug)]
pub struct TissueView<'a> {
    /// The poses the system's parts ride on (its pose list, in its frame).
    pub poses: &'a [BonePose],
    /// The hand's parts.
    pub parts: Range<usize>,
    /// The system's frame in the hand's frame (maps system points to hand points), or `None`
    /// where they are the same.
    pub to_hand: Option<BonePose>,
}

impl<'a> TissueView<'a> {
    /// All of `tissue`, at `poses` in the hand's own frame.
    pub fn whole(tissue: &TissueSystem, poses: &'a [BonePose]) -> Self {
        Self {
            poses,
            parts: 0..tissue.parts.len(),
            to_hand: None,
        }
    }
}

/// Gathers the contact load of every digit of `model` from its parts of `tissue` (`view`) at
/// joint angles `angles` (rad) into `out` (indexed by `Digit::index`, resized). A contact
/// between one of its parts and another hand's gives it its own side only: the other hand
/// gathers the opposite force.
pub fn gather_contact_loads(
    model: &HandModel,
    tissue: &TissueSystem,
    view: &TissueView,
    angles: &AngleTable,
    scratch: &mut ReactionScratch,
    out: &mut Vec<DigitLoad>,
) {
    out.clear();
    out.resize(model.digits.len(), DigitLoad::default());
    scratch.digits.clear();
    for (digit, load) in model.digits.iter().zip(out.iter_mut()) {
        load.at = digit_angles(digit, angles);
        let mut segments = [usize::MAX; MAX_DOFS];
        for (slot, dof) in segments.iter_mut().zip(&digit.dofs) {
            *slot = dof.segment;
        }
        scratch.digits.push(DigitFrame {
            kinematics: digit_kinematics(digit, &load.at),
            segments,
            dofs: digit.dofs.len().min(MAX_DOFS),
        });
    }
    gather_barriers(model, tissue, view.to_hand, &scratch.digits, out);
    let phalanx = |q: usize| match tissue.parts.get(q).and_then(|p| p.id) {
        Some(BoneId::Phalanx(d, s)) if view.parts.contains(&q) => Some((d.index(), s)),
        _ => None,
    };
    let to_hand = |p: DVec3| view.to_hand.map_or(p, |h| h.transform_point(p));
    let turn_to_hand = |v: DVec3| view.to_hand.map_or(v, |h| h.rotation * v);
    for (p, part) in tissue.parts.iter().enumerate() {
        if !part.constraints.iter().any(|c| c.is_contact()) {
            continue;
        }
        let Some(surface) = tissue.collision.surfaces.get(p) else {
            continue;
        };
        // Another hand's part matters only where it rests on one of this hand's.
        if !view.parts.contains(&p)
            && !(0..part.constraints.len()).any(|i| {
                surface
                    .resting_surface(i)
                    .is_some_and(|q| view.parts.contains(&q))
            })
        {
            continue;
        }
        let pose = pose_of(view.poses, part.bone);
        let mesh = &part.mesh;
        scratch.forces.resize(mesh.node_count(), DVec3::ZERO);
        elastic_forces(mesh, &mesh.positions, &mut scratch.forces);
        scratch.node_stiffness.clear();
        scratch.node_stiffness.resize(mesh.node_count(), 0.0);
        for s in &mesh.springs {
            scratch.node_stiffness[s.a as usize] += s.stiffness;
            scratch.node_stiffness[s.b as usize] += s.stiffness;
        }
        let this = phalanx(p);
        for (i, c) in part.constraints.iter().enumerate() {
            if !c.is_contact() {
                continue;
            }
            // A node held on another mesh pushes that mesh back (a pinned contact is held on
            // one side only); a node on an object pushes nothing of the hand.
            let other = surface.resting_surface(i).and_then(phalanx);
            if this.is_none() && other.is_none() {
                continue;
            }
            let reaction = -scratch.forces[i];
            let dent = mesh.positions[i].distance(mesh.rest[i]);
            let secant = if dent > 0.0 {
                reaction.length() / dent
            } else {
                f64::INFINITY
            };
            let stiffness = (SECANT_SAFETY * secant).min(scratch.node_stiffness[i]);
            let point = model
                .side
                .mirror(to_hand(pose.transform_point(mesh.positions[i])));
            let force = model.side.mirror(turn_to_hand(pose.rotation * reaction));
            let frames = &scratch.digits;
            let mut add = |(d, s): (usize, usize), reacting: Option<usize>, force: DVec3| {
                let (Some(frame), Some(load)) = (frames.get(d), out.get_mut(d)) else {
                    return;
                };
                load.add_point_force(
                    &frame.kinematics,
                    frame.segments(),
                    (s, reacting),
                    point,
                    force,
                    stiffness,
                );
            };
            match (this, other) {
                (Some(a), Some(b)) if a.0 == b.0 => add(a, Some(b.1), force),
                (a, b) => {
                    if let Some(a) = a {
                        add(a, None, force);
                    }
                    if let Some(b) = b {
                        add(b, None, -force);
                    }
                }
            }
        }
    }
}

/// A force on a bone the tissue's own contacts do not carry (right-hand frame): the
/// reaction of its friction on an object, or a load from outside the hand.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoneReaction {
    /// The digit (its place in the model's digits).
    pub digit: usize,
    /// The phalanx (0 = proximal).
    pub segment: usize,
    /// Where it acts (m).
    pub point: DVec3,
    /// The force on the bone (N).
    pub force: DVec3,
    /// How it grows along itself as the bone moves into it (N/m).
    pub stiffness: f64,
}

/// Adds to each digit's load in `loads` the forces `reactions` on its bones, at the angles
/// the loads were just gathered at by [`gather_contact_loads`]: the reactions of the bones'
/// friction on the objects (the object pulls the bone as the bone holds it), and the loads
/// from outside the hand.
pub(crate) fn add_bone_reactions(
    scratch: &ReactionScratch,
    reactions: &[BoneReaction],
    loads: &mut [DigitLoad],
) {
    for r in reactions {
        let (Some(frame), Some(load)) = (scratch.digits.get(r.digit), loads.get_mut(r.digit))
        else {
            continue;
        };
        load.add_point_force(
            &frame.kinematics,
            frame.segments(),
            (r.segment, None),
            r.point,
            r.force,
            r.stiffness,
        );
    }
}

/// The barriers of `loads` taken again with the objects where they are now (each moved to the
/// pose it reaches at the end of the coming step), about the same angles: the contact torques
/// must be measured after a tissue step, but the bones need not stop where an object was a
/// step ago. Nothing when there are no objects or no loads were gathered.
pub(crate) fn refresh_barriers(
    model: &HandModel,
    tissue: &TissueSystem,
    scratch: &ReactionScratch,
    loads: &mut [DigitLoad],
) {
    if tissue.objects().is_empty() || scratch.digits.len() != loads.len() {
        return;
    }
    for load in loads.iter_mut() {
        load.clear_barriers();
    }
    gather_barriers(model, tissue, None, &scratch.digits, loads);
}

/// The rigid objects near each phalanx's axis, as barriers (see [`DigitLoad::add_barrier`]).
fn gather_barriers(
    model: &HandModel,
    tissue: &TissueSystem,
    to_hand: Option<BonePose>,
    frames: &[DigitFrame],
    out: &mut [DigitLoad],
) {
    if tissue.objects().is_empty() {
        return;
    }
    for ((digit, load), frame) in model.digits.iter().zip(out.iter_mut()).zip(frames) {
        let kinematics = &frame.kinematics;
        let segments = frame.segments();
        for (s, phalanx) in digit
            .phalanges
            .iter()
            .enumerate()
            .take(kinematics.bone_count - 1)
        {
            let keep = phalanx.radius + BONE_CLEARANCE;
            for (sample, f) in BARRIER_SAMPLES.into_iter().enumerate() {
                let point =
                    kinematics.bones[1 + s].transform_point(DVec3::X * (f * phalanx.length));
                let in_hand = model.side.mirror(point);
                for (k, object) in tissue.objects().iter().enumerate() {
                    // The object where the hand sees it: in a world, carried into the hand's
                    // frame.
                    let pose = to_hand.map_or(object.pose(), |h| h.then(&object.pose()));
                    let Some(touch) = object.touch(&pose, in_hand, keep + BARRIER_WINDOW, None)
                    else {
                        continue;
                    };
                    load.add_barrier(
                        kinematics,
                        segments,
                        (s, sample, k),
                        point,
                        (
                            model.side.mirror(touch.point),
                            model.side.mirror(touch.normal),
                        ),
                        touch.distance - keep,
                    );
                }
            }
        }
    }
}
