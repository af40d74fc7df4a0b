//! Thumb opposition: the joint angles that bring the thumb's pad onto a fingertip's pad
//! (Kapandji's opposition test), for posing tip pinches and for checking that a hand model's
//! thumb can oppose.
//!
//! A small bounded Levenberg–Marquardt over the thumb's and the finger's DOFs, on numeric
//! derivatives of the forward kinematics: six residuals (the pads' gap, and their normals
//! facing), at most eight unknowns. Hand-written because the problem is this small and
//! bounded; no crate we use solves box-constrained least squares.

use glam::DVec3;
use nalgebra::{SMatrix, SVector};

use crate::anatomy::{Digit, DigitModel, HandModel};

use super::kinematics::{MAX_DOFS, digit_kinematics};
use super::tables::AngleTable;

/// Where the pad sits on the distal phalanx, as a fraction of its length from its base: the
/// distal pulp's centre (`tissue` shapes).
const PAD_ALONG: f64 = 0.52;
/// How far below the bone's axis the pad's surface is, in bone radii: the distal pulp's
/// palmar surface (its centre 0.9 radii down, its half-height 1.2 radii).
const PAD_DEPTH: f64 = 2.1;
/// Weight of the pads' facing (m per unit of |n_thumb + n_finger|): a 1 rad turn away
/// costs as much as a 5 mm gap.
const FACING_WEIGHT: f64 = 5e-3;
/// Most Levenberg–Marquardt iterations per start.
const ITERATIONS: usize = 200;

/// The pad of a digit's distal phalanx at `angles` (rad, model DOF order), in the
/// right-hand frame: its surface point (m) and its outward normal (unit, palmar).
pub fn pad(model: &DigitModel, angles: &[f64; MAX_DOFS]) -> (DVec3, DVec3) {
    let k = digit_kinematics(model, angles);
    let last = k.bone_count - 1;
    let bone = k.bones[last];
    let seg = &model.phalanges[last - 1];
    let point = bone.transform_point(DVec3::new(
        PAD_ALONG * seg.length,
        -PAD_DEPTH * seg.radius,
        0.0,
    ));
    (point, bone.rotation * DVec3::NEG_Y)
}

/// The result of [`opposition`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Opposition {
    /// Every digit's angles (rad): the thumb's and the finger's found, the others 0.
    pub angles: AngleTable,
    /// Distance between the two pad points (m).
    pub gap: f64,
    /// Angle between the thumb pad's normal and the reverse of the finger pad's (rad): 0 when
    /// the pads face squarely.
    pub facing: f64,
}

const N: usize = 2 * MAX_DOFS;
type Vars = SVector<f64, N>;
type Residual = SVector<f64, 6>;

/// The thumb and `finger` angles, inside their limits, that bring the two pads together and
/// facing each other, or as near as the limits allow. `None` if the model has no thumb, the
/// digit is the thumb, or the model lacks it.
pub fn opposition(model: &HandModel, finger: Digit) -> Option<Opposition> {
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
    let residual = |x: &Vars| -> Residual {
        let split = |offset: usize| std::array::from_fn(|j| x[offset + j]);
        let (pt, n_t) = pad(thumb, &split(0));
        let (pf, n_f) = pad(other, &split(MAX_DOFS));
        let gap = pt - pf;
        let face = (n_t + n_f) * FACING_WEIGHT;
        Residual::new(gap.x, gap.y, gap.z, face.x, face.y, face.z)
    };
    let mut best: Option<(f64, Vars)> = None;
    // Starts: the flat hand, the middle of every range, and the thumb and finger each
    // three-quarters flexed; the best end wins.
    let starts = [0.0, 0.5, 0.75].map(|s| lo + (hi - lo) * s);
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
    let (pf, n_f) = pad(other, &split(MAX_DOFS));
    Some(Opposition {
        angles,
        gap: pt.distance(pf),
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
        let mut jac = SMatrix::<f64, 6, N>::zeros();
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
