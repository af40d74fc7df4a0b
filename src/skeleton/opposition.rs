//! Thumb opposition: the joint angles that bring the thumb's pad onto a fingertip's pad
//! (Kapandji's opposition test), for posing tip pinches and for checking that a hand model's
//! thumb can oppose.
//!
//! A small bounded Levenberg–Marquardt over the thumb's and the finger's DOFs, on numeric
//! derivatives of the forward kinematics: six residuals (the contacts' gap, and their normals
//! facing), at most eight angles, and four more unknowns when the contacts may roll over the
//! pulps ([`OppositionGoal::roll`]: a flat face pressed on a round pulp touches it where the
//! pulp's normal is the face's, not at the pad's centre). Hand-written because the problem is
//! this small and bounded; no crate we use solves box-constrained least squares.

use glam::{DMat3, DQuat, DVec3};
use nalgebra::{SMatrix, SVector};

use crate::anatomy::{Digit, DigitModel, HandModel};

use super::contact_load::DigitLoad;
use super::equilibrium::SolverOptions;
use super::inverse::{TargetAngles, TargetError, TargetForces, forces_for_targets};
use super::kinematics::{BonePose, MAX_DOFS, digit_angles, digit_kinematics};
use super::tables::AngleTable;

// The pulps' ellipsoids, in their phalanx's length and radius: the tissue's shapes
// (`tissue::shapes`) are built from these, so a pad here is where the tissue's is.
/// Where the distal pulp's centre, and so the pad, sits along its phalanx, as a fraction of
/// its length from its base.
pub(crate) const PAD_ALONG: f64 = 0.52;
/// How far palmar of the bone's axis a pulp's centre is, in bone radii.
pub(crate) const PULP_CENTRE: f64 = 0.9;
/// A pulp's palmar half-height, in bone radii.
pub(crate) const PULP_HALF_HEIGHT: f64 = 1.2;
/// A pulp's half-width: how far to the side of the bone's axis its flank is, in bone radii.
pub(crate) const SIDE_DEPTH: f64 = 1.35;
/// The distal pulp's half-length, in phalanx lengths.
pub(crate) const PULP_HALF_LENGTH: f64 = 0.55;
/// Weight of the pads' facing (m per unit of |n_thumb + n_finger|): a 1 rad turn away
/// costs as much as a 5 mm gap.
const FACING_WEIGHT: f64 = 5e-3;
/// Most Levenberg–Marquardt iterations per start.
const ITERATIONS: usize = 200;

/// Where on a finger the thumb's pad presses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OppositionSite {
    /// The fingertip's pad (a tip pinch; Kapandji's test).
    Pad,
    /// The radial side of the middle phalanx (a lateral, "key" pinch).
    RadialSide,
}

/// The pad of a digit's distal phalanx at `angles` (rad, model DOF order), in the
/// right-hand frame: its surface point (m) and its outward normal (unit, palmar).
pub fn pad(model: &DigitModel, angles: &[f64; MAX_DOFS]) -> (DVec3, DVec3) {
    site(model, angles, OppositionSite::Pad)
}

/// The point of a digit's distal pulp (m, right-hand frame) whose outward normal leans from
/// the pad's by `roll` (rad): `roll[0]` towards the fingertip (negative towards the DIP),
/// `roll[1]` towards the bone's +Z side (ulnar on a right finger); and that normal (unit). The
/// pulp is the tissue's ellipsoid (`tissue` shapes): centre 0.52 of the phalanx's length out
/// and 0.9 radii palmar, half-axes 0.55 lengths, 1.2 and 1.35 radii. A flat face pressed on a
/// round pulp touches it where the pulp's normal is the face's: this is that point. With
/// `roll` zero it is [`pad`].
pub fn pulp_point(model: &DigitModel, angles: &[f64; MAX_DOFS], roll: [f64; 2]) -> (DVec3, DVec3) {
    let k = digit_kinematics(model, angles);
    let s = site_segment(model, OppositionSite::Pad);
    let (bone, seg) = (k.bones[1 + s], &model.phalanges[s]);
    let (local, normal) = pulp_local(seg.length, seg.radius, roll);
    (bone.transform_point(local), bone.rotation * normal)
}

/// [`pulp_point`] in the phalanx's frame.
fn pulp_local(length: f64, radius: f64, roll: [f64; 2]) -> (DVec3, DVec3) {
    let centre = DVec3::new(PAD_ALONG * length, -PULP_CENTRE * radius, 0.0);
    let radii = DVec3::new(
        PULP_HALF_LENGTH * length,
        PULP_HALF_HEIGHT * radius,
        SIDE_DEPTH * radius,
    );
    let normal = DVec3::new(roll[0].tan(), -1.0, roll[1].tan()).normalize();
    // On an ellipsoid of half-axes D the point with outward normal n is D²n / |Dn|.
    let point = centre + radii * radii * normal / (radii * normal).length();
    (point, normal)
}

/// The phalanx (index into [`DigitModel::phalanges`]) a site lies on: the distal one for the
/// pad, the middle one (or the proximal, for a digit without one) for the radial side.
pub fn site_segment(model: &DigitModel, site: OppositionSite) -> usize {
    let last = model.phalanges.len().saturating_sub(1);
    match site {
        OppositionSite::Pad => last,
        OppositionSite::RadialSide => 1.min(last),
    }
}

/// A site's surface point (m) and outward normal (unit) at `angles` (rad), right-hand frame.
/// The radial side of a digit without a middle phalanx is its proximal one's.
pub fn site(model: &DigitModel, angles: &[f64; MAX_DOFS], site: OppositionSite) -> (DVec3, DVec3) {
    let k = digit_kinematics(model, angles);
    let s = site_segment(model, site);
    let (bone, seg) = (k.bones[1 + s], &model.phalanges[s]);
    let (local, normal) = match site {
        // The distal pulp's palmar pole.
        OppositionSite::Pad => pulp_local(seg.length, seg.radius, [0.0; 2]),
        // The middle pulp's radial flank: its centre 0.9 radii palmar, 1.35 radii wide.
        OppositionSite::RadialSide => (
            DVec3::new(
                0.5 * seg.length,
                -PULP_CENTRE * seg.radius,
                -SIDE_DEPTH * seg.radius,
            ),
            DVec3::NEG_Z,
        ),
    };
    (bone.transform_point(local), bone.rotation * normal)
}

/// The result of [`opposition`] and [`opposition_at`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Opposition {
    /// Every digit's angles (rad): the thumb's and the finger's found, the others 0.
    pub angles: AngleTable,
    /// Distance between the thumb's pad point and the finger's site point (m).
    pub gap: f64,
    /// How far the thumb's pad point is from where it was asked to be: the gap asked for
    /// along the site's normal (m).
    pub miss: f64,
    /// The thumb's contact point on its pulp (m, right-hand frame): the pad's centre unless
    /// the contacts roll.
    pub thumb_point: DVec3,
    /// The finger's site point (m, right-hand frame), rolled over its pulp as the thumb's.
    pub finger_point: DVec3,
    /// The finger site's outward normal there (unit, right-hand frame).
    pub finger_normal: DVec3,
    /// The thumb pulp's outward normal at its contact (unit, right-hand frame).
    pub thumb_normal: DVec3,
    /// The finger opposed.
    pub finger: Digit,
    /// Where on it.
    pub site: OppositionSite,
    /// Angle between the thumb contact's normal and the reverse of the finger's (rad): 0 when
    /// they face squarely.
    pub facing: f64,
    /// Where on its pulp the thumb's contact is: [`pulp_point`]'s roll (rad), zero at the
    /// pad's centre.
    pub thumb_roll: [f64; 2],
    /// The same for the finger's contact (zero for a site other than the pad).
    pub finger_roll: [f64; 2],
}

/// The unknowns: the thumb's angles, the finger's, then the thumb's and the finger's rolls
/// over their pulps ([`pulp_point`]).
const N: usize = 2 * MAX_DOFS + 4;
/// Where the thumb's two roll angles start among the unknowns; the finger's follow.
const ROLLS: usize = 2 * MAX_DOFS;
type Vars = SVector<f64, N>;
type Residual = SVector<f64, { 6 + N }>;

/// The thumb and `finger` angles, inside their limits, that bring the two pads together and
/// facing each other, or as near as the limits allow. `None` if the model has no thumb, the
/// digit is the thumb, or the model lacks it.
pub fn opposition(model: &HandModel, finger: Digit) -> Option<Opposition> {
    opposition_at(model, &OppositionGoal::pad(finger))
}

/// What [`opposition_at`] looks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OppositionGoal {
    /// The finger the thumb opposes.
    pub finger: Digit,
    /// Where on it.
    pub site: OppositionSite,
    /// How far out from the site, along its normal, the thumb's pad should be (m): the
    /// thickness of what is pinched.
    pub gap: f64,
    /// A pose to stay near (rad), weighed as 1 mm of miss per rad: the search has eight
    /// unknowns for six conditions, and this picks, say, a pinch with the index half bent
    /// rather than curled into the palm. `None` keeps no preference.
    pub prefer: Option<AngleTable>,
    /// How far (rad) the contacts may roll over the distal pulps from the pads' centres,
    /// towards the tip or the DIP and to either side, each of the two angles of
    /// [`pulp_point`] within ±this: a pinched face touches a round pulp where the pulp's
    /// normal is its own, which need not be the pad's centre. 0 keeps both contacts on the
    /// pads' centres; more than 1.4 rad (80°) counts as 1.4. Only a [`OppositionSite::Pad`]
    /// site rolls; the thumb's pad always may. A negative or non-finite roll finds nothing.
    pub roll: f64,
}

impl OppositionGoal {
    /// The thumb pad on `finger`'s pad, touching, no preference: Kapandji's test.
    pub fn pad(finger: Digit) -> Self {
        Self {
            finger,
            site: OppositionSite::Pad,
            gap: 0.0,
            prefer: None,
            roll: 0.0,
        }
    }
}

/// How far a pinch's contacts may roll over the distal pulps (rad, 50°), for
/// [`OppositionGoal::roll`]: over the pulp's palmar half, short of its flanks and its end,
/// where the pulp is thin over the bone. The generic hand's tip pinch of a 20 mm cube needs
/// it: its pads' centres cannot face at that gap (27° apart at best), while the index's pulp
/// 43° round on its radial side and the thumb's near its centre do.
pub const PINCH_ROLL: f64 = 0.87;

/// Weight of the preferred pose (m per rad).
const PREFER_WEIGHT: f64 = 1e-3;

/// The thumb and finger angles that put the thumb's pad `goal.gap` (m) out from a site of
/// the finger along its normal, facing it: the pose of a pinch of an object that thick.
/// `None` as for [`opposition`], or for a gap that is negative or not finite.
pub fn opposition_at(model: &HandModel, goal: &OppositionGoal) -> Option<Opposition> {
    let OppositionGoal {
        finger,
        site: at,
        gap,
        prefer,
        roll,
    } = *goal;
    if !(gap.is_finite() && gap >= 0.0 && roll.is_finite() && roll >= 0.0) {
        return None;
    }
    // Within a right angle: the contact stays on the pulp's palmar half.
    let roll = roll.min(1.4);
    let thumb = model.digits.iter().find(|d| d.digit == Digit::Thumb)?;
    let other = model.digits.iter().find(|d| d.digit == finger)?;
    if finger == Digit::Thumb {
        return None;
    }
    let (nt, nf) = (
        thumb.dofs.len().min(MAX_DOFS),
        other.dofs.len().min(MAX_DOFS),
    );
    let mut lo = Vars::zeros();
    let mut hi = Vars::zeros();
    for (j, d) in thumb.dofs.iter().take(nt).enumerate() {
        (lo[j], hi[j]) = (d.limits.min, d.limits.max);
    }
    for (j, d) in other.dofs.iter().take(nf).enumerate() {
        (lo[MAX_DOFS + j], hi[MAX_DOFS + j]) = (d.limits.min, d.limits.max);
    }
    let finger_rolls = if at == OppositionSite::Pad { roll } else { 0.0 };
    for (j, r) in [roll, roll, finger_rolls, finger_rolls]
        .into_iter()
        .enumerate()
    {
        (lo[ROLLS + j], hi[ROLLS + j]) = (-r, r);
    }
    let mut preferred = Vars::zeros();
    let weight = if prefer.is_some() { PREFER_WEIGHT } else { 0.0 };
    if let Some(table) = &prefer {
        for (j, d) in thumb.dofs.iter().take(nt).enumerate() {
            preferred[j] = table[Digit::Thumb.index()][d.kind.index()];
        }
        for (j, d) in other.dofs.iter().take(nf).enumerate() {
            preferred[MAX_DOFS + j] = table[finger.index()][d.kind.index()];
        }
    }
    // The two contacts at the unknowns `x`: each digit's point and normal.
    let contacts = |x: &Vars| {
        let split = |offset: usize| std::array::from_fn(|j| x[offset + j]);
        let thumb_contact = pulp_point(thumb, &split(0), [x[ROLLS], x[ROLLS + 1]]);
        let finger_contact = if at == OppositionSite::Pad {
            pulp_point(other, &split(MAX_DOFS), [x[ROLLS + 2], x[ROLLS + 3]])
        } else {
            site(other, &split(MAX_DOFS), at)
        };
        (thumb_contact, finger_contact)
    };
    let residual = |x: &Vars| -> Residual {
        let ((pt, n_t), (pf, n_f)) = contacts(x);
        let off = pt - (pf + n_f * gap);
        let face = (n_t + n_f) * FACING_WEIGHT;
        let mut r = Residual::zeros();
        r.fixed_rows_mut::<3>(0)
            .copy_from(&nalgebra::Vector3::new(off.x, off.y, off.z));
        r.fixed_rows_mut::<3>(3)
            .copy_from(&nalgebra::Vector3::new(face.x, face.y, face.z));
        r.fixed_rows_mut::<N>(6)
            .copy_from(&((x - preferred) * weight));
        r
    };
    let mut best: Option<(f64, Vars)> = None;
    // Starts: the flat hand, the middle of every range, and the thumb and finger each
    // three-quarters flexed; the best end wins.
    let mut starts = [0.0, 0.5, 0.75]
        .map(|s| {
            let mut x = lo + (hi - lo) * s;
            // Every start has the contacts on the pads' centres.
            x.fixed_rows_mut::<4>(ROLLS).fill(0.0);
            x
        })
        .to_vec();
    if prefer.is_some() {
        starts.push(preferred);
    }
    for start in starts {
        let x = least_squares(&residual, start.sup(&lo).inf(&hi), &lo, &hi);
        let cost = residual(&x).norm_squared();
        if best.is_none_or(|(c, _)| cost < c) {
            best = Some((cost, x));
        }
    }
    let (_, x) = best?;
    let mut angles = AngleTable::default();
    for (j, d) in thumb.dofs.iter().take(nt).enumerate() {
        angles[Digit::Thumb.index()][d.kind.index()] = x[j];
    }
    for (j, d) in other.dofs.iter().take(nf).enumerate() {
        angles[finger.index()][d.kind.index()] = x[MAX_DOFS + j];
    }
    let ((pt, n_t), (pf, n_f)) = contacts(&x);
    Some(Opposition {
        thumb_roll: [x[ROLLS], x[ROLLS + 1]],
        finger_roll: [x[ROLLS + 2], x[ROLLS + 3]],
        angles,
        gap: pt.distance(pf),
        miss: pt.distance(pf + n_f * gap),
        thumb_point: pt,
        finger_point: pf,
        finger_normal: n_f,
        thumb_normal: n_t,
        finger,
        site: at,
        facing: n_t.angle_between(-n_f),
    })
}

/// Bounded Levenberg–Marquardt from `x`: each step solves (JᵀJ + λ·diag(JᵀJ) + λ·ε) δ = −Jᵀr
/// with central-difference J, clips to the bounds, and keeps the step only if the cost falls.
fn least_squares(residual: &impl Fn(&Vars) -> Residual, mut x: Vars, lo: &Vars, hi: &Vars) -> Vars {
    let mut r = residual(&x);
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    for _ in 0..ITERATIONS {
        let mut jac = SMatrix::<f64, { 6 + N }, N>::zeros();
        for j in 0..N {
            if hi[j] <= lo[j] {
                continue; // an unused slot: its range is empty
            }
            let h = 1e-6;
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            jac.set_column(j, &((residual(&xp) - residual(&xm)) / (2.0 * h)));
        }
        let jtj = jac.transpose() * jac;
        let g = jac.transpose() * r;
        let mut improved = false;
        for _ in 0..10 {
            let mut a = jtj;
            for j in 0..N {
                a[(j, j)] += lambda * (jtj[(j, j)] + 1e-9);
            }
            let Some(step) = a.cholesky().map(|c| c.solve(&(-g))) else {
                lambda *= 10.0;
                continue;
            };
            let trial = (x + step).sup(lo).inf(hi);
            let rt = residual(&trial);
            let ct = rt.norm_squared();
            if ct < cost {
                (x, r, cost) = (trial, rt, ct);
                lambda = (lambda * 0.3).max(1e-12);
                improved = true;
                break;
            }
            lambda *= 10.0;
        }
        if !improved || cost < 1e-16 {
            break;
        }
    }
    x
}

impl Opposition {
    /// A frame for what is pinched (right-hand frame): its origin midway between the two pad
    /// points, its X along the finger site's normal (towards the thumb), its Y along the
    /// thumb's distal phalanx as it lies over the site (towards the thumb's tip). A box of
    /// half-extent `gap / 2` along X placed in it has one face on each pad; moved along +Y
    /// it clears the thumb's IP joint.
    pub fn between(&self, model: &HandModel) -> BonePose {
        let x = self.finger_normal;
        let along = model
            .digits
            .iter()
            .find(|d| d.digit == Digit::Thumb)
            .map(|d| {
                let k = digit_kinematics(d, &digit_angles(d, &self.angles));
                k.bones[k.bone_count - 1].rotation * DVec3::X
            })
            .unwrap_or(DVec3::Y);
        let y = (along - x * x.dot(along))
            .try_normalize()
            .unwrap_or_else(|| x.any_orthonormal_vector());
        BonePose {
            rotation: DQuat::from_mat3(&DMat3::from_cols(x, y, x.cross(y))),
            translation: 0.5 * (self.thumb_point + self.finger_point),
        }
    }

    /// The least-effort tendon forces that hold this pose while the thumb's pad and the
    /// finger's site each press `grip` (N) along their normals on something between them:
    /// the inverse ([`forces_for_targets`]) with the object's push back on each digit as its
    /// load (Jᵀf). Driven by these forces, a digit stops on the object and presses it with
    /// about `grip`, where joint targets in the object would push on until the pulp gave.
    pub fn grip_forces(
        &self,
        model: &HandModel,
        grip: f64,
        options: &SolverOptions,
    ) -> Result<TargetForces, TargetError> {
        if !(grip.is_finite() && grip >= 0.0) {
            return Err(TargetError::BadGrip { value: grip });
        }
        let mut targets = TargetAngles::default();
        let mut loads = vec![DigitLoad::default(); model.digits.len()];
        for (digit, at, point, normal) in [
            (
                Digit::Thumb,
                OppositionSite::Pad,
                self.thumb_point,
                self.thumb_normal,
            ),
            (
                self.finger,
                self.site,
                self.finger_point,
                self.finger_normal,
            ),
        ] {
            let Some(d) = model.digits.iter().find(|d| d.digit == digit) else {
                continue;
            };
            let angles = digit_angles(d, &self.angles);
            let mut segments = [usize::MAX; MAX_DOFS];
            for (slot, dof) in segments.iter_mut().zip(&d.dofs) {
                *slot = dof.segment;
                targets.set(
                    digit,
                    dof.kind,
                    Some(self.angles[digit.index()][dof.kind.index()]),
                );
            }
            let Some(load) = loads.get_mut(digit.index()) else {
                continue;
            };
            load.at = angles;
            // Only the joints proximal to the site's phalanx carry its push (a radial-side
            // pinch puts none on the DIP).
            load.add_point_force(
                &digit_kinematics(d, &angles),
                &segments,
                (site_segment(d, at), None),
                point,
                -normal * grip,
                0.0,
            );
        }
        Ok(forces_for_targets(
            model,
            &targets,
            &loads,
            &self.angles,
            options,
        ))
    }
}
