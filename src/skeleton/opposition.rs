//! Thumb opposition: the joint angles that bring the thumb's pad onto a fingertip's pad
//! (Kapandji's opposition test), for posing tip pinches and for checking that a hand model's
//! thumb can oppose.
//!
//! A small bounded Levenberg–Marquardt over the thumb's and the finger's DOFs, on numeric
//! derivatives of the forward kinematics: six residuals (the pads' gap, and their normals
//! facing), at most eight unknowns. Hand-written because the problem is this small and
//! bounded; no crate we use solves box-constrained least squares.

use glam::{DMat3, DQuat, DVec3};
use nalgebra::{SMatrix, SVector};

use crate::anatomy::{Digit, DigitModel, HandModel};

use super::contact_load::DigitLoad;
use super::equilibrium::SolverOptions;
use super::inverse::{TargetAngles, TargetError, TargetForces, forces_for_targets};
use super::kinematics::{BonePose, MAX_DOFS, digit_angles, digit_kinematics};
use super::tables::AngleTable;

/// Where the pad sits on the distal phalanx, as a fraction of its length from its base: the
/// distal pulp's centre (`tissue` shapes).
const PAD_ALONG: f64 = 0.52;
/// How far below the bone's axis the pad's surface is, in bone radii: the distal pulp's
/// palmar surface (its centre 0.9 radii down, its half-height 1.2 radii).
const PAD_DEPTH: f64 = 2.1;
/// How far to the side of the bone's axis a finger pulp's flank is, in bone radii.
const SIDE_DEPTH: f64 = 1.35;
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
        OppositionSite::Pad => (
            DVec3::new(PAD_ALONG * seg.length, -PAD_DEPTH * seg.radius, 0.0),
            DVec3::NEG_Y,
        ),
        // The middle pulp's radial flank: its centre 0.9 radii palmar, 1.35 radii wide.
        OppositionSite::RadialSide => (
            DVec3::new(
                0.5 * seg.length,
                -0.9 * seg.radius,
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
    /// The thumb's pad point (m, right-hand frame).
    pub thumb_point: DVec3,
    /// The finger's site point (m, right-hand frame).
    pub finger_point: DVec3,
    /// The finger site's outward normal (unit, right-hand frame).
    pub finger_normal: DVec3,
    /// The thumb pad's outward normal (unit, right-hand frame).
    pub thumb_normal: DVec3,
    /// The finger opposed.
    pub finger: Digit,
    /// Where on it.
    pub site: OppositionSite,
    /// Angle between the thumb pad's normal and the reverse of the finger pad's (rad): 0 when
    /// the pads face squarely.
    pub facing: f64,
}

const N: usize = 2 * MAX_DOFS;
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
}

impl OppositionGoal {
    /// The thumb pad on `finger`'s pad, touching, no preference: Kapandji's test.
    pub fn pad(finger: Digit) -> Self {
        Self {
            finger,
            site: OppositionSite::Pad,
            gap: 0.0,
            prefer: None,
        }
    }
}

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
    } = *goal;
    if !(gap.is_finite() && gap >= 0.0) {
        return None;
    }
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
    let residual = |x: &Vars| -> Residual {
        let split = |offset: usize| std::array::from_fn(|j| x[offset + j]);
        let (pt, n_t) = pad(thumb, &split(0));
        let (pf, n_f) = site(other, &split(MAX_DOFS), at);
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
    let mut starts = [0.0, 0.5, 0.75].map(|s| lo + (hi - lo) * s).to_vec();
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
    let split = |offset: usize| std::array::from_fn(|j| x[offset + j]);
    let (pt, n_t) = pad(thumb, &split(0));
    let (pf, n_f) = site(other, &split(MAX_DOFS), at);
    Some(Opposition {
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
