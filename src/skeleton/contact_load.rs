//! External loads on a digit from its tissue's contacts (the paper's "tissue reaction on the
//! joints"): the contact forces on a digit's pulps, carried to its bones, as torques about its
//! joint axes (Jᵀf), with a stiffness that says how they change as the joints turn.
//!
//! The tissue is stepped after the equilibrium, so the equilibrium of a step sees the contacts
//! of the step before. A lagged torque alone would make the coupling a fixed-point iteration
//! whose gain is the contact stiffness over the joint stiffness: the pulps are 10–100× stiffer
//! at the fingertip's lever arm than the joints, so it would diverge. The load is therefore
//! linearised about the angles it was measured at, `τ(a) = τ₀ − K (a − a₀)`, which adds the
//! convex energy `−τ₀·(a − a₀) + ½ (a − a₀)ᵀ K (a − a₀)` to the digit's (see `equilibrium`).
//! `K` only sets how fast the step-to-step iteration converges, not where it ends: at a fixed
//! point `a = a₀` and the tendons, the joint stiffness, the limits and the measured contact
//! torque balance exactly.

use glam::DVec3;

use super::kinematics::{DigitKinematics, MAX_DOFS};

/// Most rigid-object barriers one digit keeps (the nearest).
pub const MAX_BARRIERS: usize = 12;

/// Stiffness of a bone barrier (N/m): 10 N, more than a finger's tendons push one phalanx
/// with, overlaps it by 1 mm.
pub const BARRIER_STIFFNESS: f64 = 1e4;

/// A rigid object near a phalanx, linearised: the gap between the bone and the object's
/// surface, less the tissue that must stay between them, and how the gap changes as the
/// joints turn. The bone may not close it: a penalty `½ k min(0, gap + row·(a − a₀))²`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Barrier {
    /// Gap at `a₀` (m); negative when already closed.
    pub gap: f64,
    /// ∂gap/∂aⱼ (m/rad): the object's normal dotted with the point's velocity per DOF.
    pub row: [f64; MAX_DOFS],
    /// The object (index in the tissue's objects).
    pub object: usize,
    /// The bone's point (m), right-hand frame.
    pub point: DVec3,
    /// The object's outward unit normal at the point, right-hand frame.
    pub normal: DVec3,
    /// The object's surface point nearest the bone's point (m), right-hand frame: where the
    /// push goes through and its friction sticks.
    pub surface: DVec3,
    /// The phalanx the point is on (0 = proximal).
    pub segment: usize,
    /// Which of the phalanx's sample points it is.
    pub sample: usize,
}

/// One barrier's push on its object at some angles (right-hand frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BarrierPush {
    /// The object (index in the tissue's objects).
    pub object: usize,
    /// The push on the object (N): `−push · normal`.
    pub force: DVec3,
    /// Its magnitude (N, ≥ 0).
    pub push: f64,
    /// The bone's point (m).
    pub point: DVec3,
    /// The object's surface point under it (m).
    pub surface: DVec3,
    /// The object's outward unit normal (right-hand frame).
    pub normal: DVec3,
    /// The phalanx (0 = proximal) and its sample.
    pub site: (usize, usize),
}

impl Barrier {
    /// The penalty's overlap at `angles` (m, ≥ 0) given the load's `at`.
    fn overlap(&self, angles: &[f64; MAX_DOFS], at: &[f64; MAX_DOFS]) -> f64 {
        let mut gap = self.gap;
        for ((r, a), a0) in self.row.iter().zip(angles).zip(at) {
            gap += r * (a - a0);
        }
        (-gap).max(0.0)
    }
}

/// The contact load on one digit, in model DOF order, measured at the angles [`at`](Self::at).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DigitLoad {
    /// Torque the contacts apply about each DOF axis at `at` (N·m).
    pub torque: [f64; MAX_DOFS],
    /// How the torque falls as the joints turn into the contacts: `K = Σ kᵢ (Jᵢᵀnᵢ)(nᵢᵀJᵢ)`
    /// (N·m/rad), symmetric positive semi-definite.
    pub stiffness: [[f64; MAX_DOFS]; MAX_DOFS],
    /// The joint angles the load was measured at (rad).
    pub at: [f64; MAX_DOFS],
    /// Net contact force on the digit (N, right-hand frame).
    pub force: DVec3,
    /// Nodes in contact that contributed.
    pub contacts: usize,
    /// Rigid objects near the digit's bones, nearest first: the bones stop at them however
    /// soft the tissue between is.
    pub barriers: [Barrier; MAX_BARRIERS],
    /// Valid entries of `barriers`.
    pub barrier_count: usize,
}

impl DigitLoad {
    /// `true` when no contact pushes the digit and no object is near it: no contact, torque or
    /// stiffness (a relaxed load keeps some after its contacts end) and no barrier.
    pub fn is_empty(&self) -> bool {
        self.contacts == 0
            && self.barrier_count == 0
            && self.torque == [0.0; MAX_DOFS]
            && self.stiffness == [[0.0; MAX_DOFS]; MAX_DOFS]
    }

    /// Drops every barrier, keeping the measured contact torque and stiffness.
    pub fn clear_barriers(&mut self) {
        self.barrier_count = 0;
    }

    /// Adds a barrier: the point `point` (m), sample `sample` of phalanx `segment`, must stay
    /// `gap` (m) or more off object `object` along its outward normal `normal` at `surface`,
    /// the object's surface point nearest it (right-hand frame of `kinematics`). Only the
    /// nearest [`MAX_BARRIERS`] are kept.
    #[allow(clippy::too_many_arguments)]
    pub fn add_barrier(
        &mut self,
        kinematics: &DigitKinematics,
        segments: &[usize],
        (segment, sample, object): (usize, usize, usize),
        point: DVec3,
        (surface, normal): (DVec3, DVec3),
        gap: f64,
    ) {
        if !(point.is_finite() && normal.is_finite() && surface.is_finite() && gap.is_finite()) {
            return;
        }
        let mut barrier = Barrier {
            gap,
            object,
            point,
            normal,
            surface,
            segment,
            sample,
            ..Default::default()
        };
        for (j, &s) in segments.iter().enumerate().take(MAX_DOFS) {
            if s <= segment {
                let lever = point - kinematics.pivots[j];
                barrier.row[j] = kinematics.axes[j].cross(lever).dot(normal);
            }
        }
        let slot = if self.barrier_count < MAX_BARRIERS {
            self.barrier_count += 1;
            self.barrier_count - 1
        } else {
            let (far, worst) = self
                .barriers
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.gap.total_cmp(&b.1.gap))
                .map(|(i, b)| (i, b.gap))
                .unwrap_or((0, f64::NEG_INFINITY));
            if gap >= worst {
                return;
            }
            far
        };
        self.barriers[slot] = barrier;
    }

    /// Each barrier's push on its object at `angles` (rad). Zero force where the bone is
    /// clear.
    pub fn barrier_forces(
        &self,
        angles: &[f64; MAX_DOFS],
    ) -> impl Iterator<Item = BarrierPush> + '_ {
        let angles = *angles;
        self.barriers[..self.barrier_count].iter().map(move |b| {
            let push = BARRIER_STIFFNESS * b.overlap(&angles, &self.at);
            BarrierPush {
                object: b.object,
                force: -push * b.normal,
                push,
                point: b.point,
                surface: b.surface,
                normal: b.normal,
                site: (b.segment, b.sample),
            }
        })
    }

    /// The barriers' penalty energy at `angles` (J).
    pub fn barrier_energy(&self, angles: &[f64; MAX_DOFS]) -> f64 {
        self.barriers[..self.barrier_count]
            .iter()
            .map(|b| 0.5 * BARRIER_STIFFNESS * b.overlap(angles, &self.at).powi(2))
            .sum()
    }

    /// The torque the barriers push the joints back with at `angles` (N·m), and their
    /// stiffness there (N·m/rad), added into `torque` and `stiffness`.
    pub fn add_barrier_terms(
        &self,
        angles: &[f64; MAX_DOFS],
        torque: &mut [f64; MAX_DOFS],
        stiffness: &mut [[f64; MAX_DOFS]; MAX_DOFS],
    ) {
        for b in &self.barriers[..self.barrier_count] {
            let overlap = b.overlap(angles, &self.at);
            if overlap <= 0.0 {
                continue;
            }
            for ((t, row), rj) in torque.iter_mut().zip(stiffness.iter_mut()).zip(b.row) {
                *t += BARRIER_STIFFNESS * overlap * rj;
                for (cell, rk) in row.iter_mut().zip(b.row) {
                    *cell += BARRIER_STIFFNESS * rj * rk;
                }
            }
        }
    }

    /// Adds a force `force` (N) applied at `point` (m) on phalanx `segment`, both in the
    /// right-hand frame of `kinematics`; `stiffness` (N/m ≥ 0) is how the force grows along
    /// its own direction as the point moves into it. `segments[j]` is the phalanx DOF `j`
    /// turns (`DofModel::segment`). `reacting` is the phalanx of the same digit the contact
    /// pushes back on, if any: its −`force` at the same point cancels this one on the joints
    /// before both, so only the joints between the two feel the pair, and only their relative
    /// motion changes the force.
    pub fn add_point_force(
        &mut self,
        kinematics: &DigitKinematics,
        segments: &[usize],
        (segment, reacting): (usize, Option<usize>),
        point: DVec3,
        force: DVec3,
        stiffness: f64,
    ) {
        if !(point.is_finite() && force.is_finite() && stiffness.is_finite()) {
            return;
        }
        // Jⱼ = axisⱼ × (p − pivotⱼ): the point's velocity per unit rate of DOF j, on each of
        // the two phalanxes; their difference moves the contact.
        let mut jn = [0.0; MAX_DOFS];
        let normal = force.normalize_or_zero();
        for (j, &s) in segments.iter().enumerate().take(MAX_DOFS) {
            let sign = f64::from(u8::from(s <= segment))
                - f64::from(u8::from(reacting.is_some_and(|r| s <= r)));
            if sign == 0.0 {
                continue;
            }
            let lever = point - kinematics.pivots[j];
            let axis = kinematics.axes[j];
            self.torque[j] += sign * axis.dot(lever.cross(force));
            jn[j] = sign * axis.cross(lever).dot(normal);
        }
        let k = stiffness.max(0.0);
        for (row, a) in self.stiffness.iter_mut().zip(jn) {
            for (cell, b) in row.iter_mut().zip(jn) {
                *cell += k * a * b;
            }
        }
        self.force += force;
        self.contacts += 1;
    }

    /// Moves this load, the one the last equilibrium balanced, toward `measured`, the one the
    /// tissue measured after it: torque and stiffness become `weight · measured + (1 − weight)
    /// · self`, about the measured angles; the contact count, the net force and the barriers
    /// are the measured ones.
    pub fn relax_toward(&mut self, measured: &DigitLoad, weight: f64) {
        let keep = 1.0 - weight;
        for (t, m) in self.torque.iter_mut().zip(measured.torque) {
            *t = weight * m + keep * *t;
        }
        for (row, m_row) in self.stiffness.iter_mut().zip(measured.stiffness) {
            for (k, m) in row.iter_mut().zip(m_row) {
                *k = weight * m + keep * *k;
            }
        }
        let (torque, stiffness) = (self.torque, self.stiffness);
        *self = DigitLoad {
            torque,
            stiffness,
            ..*measured
        };
    }

    /// The linearised torque at `angles` (rad): `τ₀ − K (a − a₀)` (N·m).
    pub fn torque_at(&self, angles: &[f64; MAX_DOFS]) -> [f64; MAX_DOFS] {
        let mut tau = self.torque;
        for (t, row) in tau.iter_mut().zip(&self.stiffness) {
            for ((k, a), a0) in row.iter().zip(angles).zip(&self.at) {
                *t -= k * (a - a0);
            }
        }
        tau
    }
}
