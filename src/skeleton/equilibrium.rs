//! Quasi-static equilibrium of the digits (paper §2.3).
//!
//! For each digit the joint angles `a` minimise
//!
//! ```text
//! E(a) = ½ Σᵢ kᵢ (aᵢ − restᵢ)²  −  Σₜ fₜ eₜ(a)  −  Σₛ mₛ g·cₛ(a)  +  E_c(a)
//! ```
//!
//! within the box `lo ≤ a ≤ hi`, where `eₜ(a) = Σᵢ ∫₀^aᵢ rₜᵢ(θ) dθ` is the excursion of tendon `t`
//! (so `∂eₜ/∂aᵢ = rₜᵢ(aᵢ)`, the moment arm), and the last term is the optional gravity
//! potential of the segment masses. `E_c` is the optional contact load of the digit's tissue,
//! linearised about the angles it was measured at ([`DigitLoad`]). The minimiser is found by
//! Bertsekas' projected Newton method, which identifies the active bounds exactly. At the solution the KKT conditions
//! hold: `∇E = μ_lo − μ_hi`, `μ ≥ 0`, and a multiplier is non-zero only on its bound. The
//! multipliers are the torques (N·m) the joint limits carry.
//!
//! Each digit is a problem of at most 4 unknowns, solved with stack-allocated nalgebra
//! matrices: no allocation per step.

use glam::DVec3;
use nalgebra::{SMatrix, SVector};

use crate::anatomy::{Digit, DigitModel, HandModel, TendonKind};

use super::contact_load::DigitLoad;
use super::kinematics::{MAX_DOFS, digit_angles, digit_kinematics};
use super::tables::{AngleTable, ForceTable};

type Vec4 = SVector<f64, MAX_DOFS>;
type Mat4 = SMatrix<f64, MAX_DOFS, MAX_DOFS>;

/// How the equilibrium is solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverOptions {
    /// Convergence tolerance on the projected gradient, expressed as an angle (rad): the
    /// solver stops when every KKT residual is below `tolerance × k` (N·m), `k` the smallest
    /// joint stiffness, or with a contact load the stiffest DOF's.
    pub tolerance: f64,
    /// Most Newton iterations per digit.
    pub max_iterations: u32,
    /// Gravitational acceleration in the (right-hand) hand frame (m/s²), or `None` to leave
    /// gravity out, as the paper does.
    pub gravity: Option<DVec3>,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 50,
            gravity: None,
        }
    }
}

/// The equilibrium of one digit, in model DOF order.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DigitSolution {
    /// Joint angles (rad).
    pub angles: [f64; MAX_DOFS],
    /// KKT multiplier of the lower limit (N·m, ≥ 0): the torque the limit pushes back with.
    pub lower_multiplier: [f64; MAX_DOFS],
    /// KKT multiplier of the upper limit (N·m, ≥ 0).
    pub upper_multiplier: [f64; MAX_DOFS],
    /// Net torque the tendons (and gravity) apply at each DOF at the solution (N·m).
    pub drive_torque: [f64; MAX_DOFS],
    /// Torque the tissue's contacts apply at each DOF at the solution (N·m), from the
    /// linearised load; zero without one.
    pub contact_torque: [f64; MAX_DOFS],
    /// Newton iterations used.
    pub iterations: u32,
    /// Largest KKT residual at the solution (N·m): stationarity on free DOFs, and a
    /// multiplier of the wrong sign on bound ones.
    pub kkt_residual: f64,
    /// Whether the tolerance was met.
    pub converged: bool,
}

/// The equilibrium of a whole hand, in tables indexed by digit and DOF kind.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HandSolution {
    /// Joint angles (rad).
    pub angles: AngleTable,
    /// Signed limit torque (N·m): `μ_lo − μ_hi`, positive when the lower limit holds the joint.
    pub limit_torque: AngleTable,
    /// Net tendon (and gravity) torque at each DOF (N·m).
    pub drive_torque: AngleTable,
    /// Torque of the tissue's contacts at each DOF (N·m), zero where nothing touches.
    pub contact_torque: AngleTable,
    /// Newton iterations, summed over digits.
    pub iterations: u32,
    /// Largest KKT residual over all digits (N·m).
    pub kkt_residual: f64,
    /// Whether every digit converged.
    pub converged: bool,
}

/// The energy of one digit and its derivatives, for fixed tendon forces.
struct DigitEnergy<'a> {
    model: &'a DigitModel,
    forces: [f64; TendonKind::COUNT],
    gravity: Option<DVec3>,
    load: Option<&'a DigitLoad>,
    n: usize,
}

impl DigitEnergy<'_> {
    fn value(&self, a: &Vec4) -> f64 {
        let mut e = 0.0;
        for (j, dof) in self.model.dofs.iter().enumerate().take(self.n) {
            let d = a[j] - dof.rest_angle;
            e += 0.5 * dof.stiffness * d * d;
        }
        for t in &self.model.tendons {
            let f = self.forces[t.kind.index()];
            for (j, arm) in t.moment_arms.iter().enumerate().take(self.n) {
                e -= f * arm.excursion(a[j]);
            }
        }
        if let Some(g) = self.gravity {
            let k = digit_kinematics(self.model, &to_array(a));
            for (s, seg) in self
                .model
                .phalanges
                .iter()
                .enumerate()
                .take(k.bone_count - 1)
            {
                let centre = k.bones[1 + s].transform_point(DVec3::X * (0.5 * seg.length));
                e -= seg.mass * g.dot(centre);
            }
        }
        if let Some(load) = self.load {
            let arr = to_array(a);
            let tau = load.torque_at(&arr);
            // E_c = −τ₀·d + ½ dᵀKd = −½ (τ₀ + τ(a))·d with d = a − a₀.
            for j in 0..self.n {
                e -= 0.5 * (load.torque[j] + tau[j]) * (arr[j] - load.at[j]);
            }
            e += load.barrier_energy(&arr);
        }
        e
    }

    /// The contact torque at `a` (N·m), zero without a load.
    fn contact_torque(&self, a: &Vec4) -> Vec4 {
        match self.load {
            Some(load) => {
                let arr = to_array(a);
                let mut tau = load.torque_at(&arr);
                load.add_barrier_terms(&arr, &mut tau, &mut [[0.0; MAX_DOFS]; MAX_DOFS]);
                Vec4::from_fn(|j, _| if j < self.n { tau[j] } else { 0.0 })
            }
            None => Vec4::zeros(),
        }
    }

    /// Net drive torque τ(a) = Σₜ fₜ rₜ(a) + gravity torque, so ∇E = k(a − rest) − τ.
    fn drive_torque(&self, a: &Vec4) -> Vec4 {
        let mut tau = Vec4::zeros();
        for t in &self.model.tendons {
            let f = self.forces[t.kind.index()];
            for (j, arm) in t.moment_arms.iter().enumerate().take(self.n) {
                tau[j] += f * arm.at(a[j]);
            }
        }
        if let Some(g) = self.gravity {
            tau += self.gravity_torque(a, g);
        }
        tau
    }

    /// −∂U/∂aⱼ for U = −Σ mₛ g·cₛ: the torque of gravity about each DOF axis (N·m).
    fn gravity_torque(&self, a: &Vec4, g: DVec3) -> Vec4 {
        let k = digit_kinematics(self.model, &to_array(a));
        let mut tau = Vec4::zeros();
        for (j, dof) in self.model.dofs.iter().enumerate().take(self.n) {
            let mut moment = DVec3::ZERO;
            for (s, seg) in self
                .model
                .phalanges
                .iter()
                .enumerate()
                .take(k.bone_count - 1)
            {
                if s < dof.segment {
                    continue;
                }
                let centre = k.bones[1 + s].transform_point(DVec3::X * (0.5 * seg.length));
                moment += (centre - k.pivots[j]).cross(g * seg.mass);
            }
            tau[j] = k.axes[j].dot(moment);
        }
        tau
    }

    fn gradient(&self, a: &Vec4) -> Vec4 {
        let mut g = -self.drive_torque(a) - self.contact_torque(a);
        for (j, dof) in self.model.dofs.iter().enumerate().take(self.n) {
            g[j] += dof.stiffness * (a[j] - dof.rest_angle);
        }
        g
    }

    fn hessian(&self, a: &Vec4) -> Mat4 {
        let mut h = Mat4::identity();
        for (j, dof) in self.model.dofs.iter().enumerate().take(self.n) {
            h[(j, j)] = dof.stiffness;
        }
        for t in &self.model.tendons {
            let f = self.forces[t.kind.index()];
            for (j, arm) in t.moment_arms.iter().enumerate().take(self.n) {
                h[(j, j)] -= f * arm.r1;
            }
        }
        if let Some(load) = self.load {
            let mut k = load.stiffness;
            load.add_barrier_terms(&to_array(a), &mut [0.0; MAX_DOFS], &mut k);
            for i in 0..self.n {
                for j in 0..self.n {
                    h[(i, j)] += k[i][j];
                }
            }
        }
        if let Some(g) = self.gravity {
            // The gravity Hessian by central differences of the analytic torque: 2n cheap
            // kinematics evaluations, and only when gravity is on.
            let step = 1e-6;
            for j in 0..self.n {
                let mut ap = *a;
                let mut am = *a;
                ap[j] += step;
                am[j] -= step;
                let col =
                    (self.gravity_torque(&am, g) - self.gravity_torque(&ap, g)) / (2.0 * step);
                for i in 0..self.n {
                    h[(i, j)] += col[i];
                }
            }
            h = 0.5 * (h + h.transpose());
        }
        h
    }
}

/// The torque the tendons must apply about each DOF for the digit to stand at `angles` (rad)
/// (N·m): the joint springs' pull less gravity's and the contact load's push, i.e. the
/// energy's gradient without tendon forces.
pub(super) fn required_drive(
    model: &DigitModel,
    load: Option<&DigitLoad>,
    gravity: Option<DVec3>,
    angles: &[f64; MAX_DOFS],
) -> [f64; MAX_DOFS] {
    let energy = DigitEnergy {
        model,
        forces: [0.0; TendonKind::COUNT],
        gravity,
        load: load.filter(|l| !l.is_empty()),
        n: model.dofs.len().min(MAX_DOFS),
    };
    to_array(&energy.gradient(&Vec4::from_fn(|j, _| angles[j])))
}

fn to_array(a: &Vec4) -> [f64; MAX_DOFS] {
    [a[0], a[1], a[2], a[3]]
}

/// Largest KKT residual (N·m) at `a` with gradient `g`.
fn kkt_residual(model: &DigitModel, n: usize, a: &Vec4, g: &Vec4) -> f64 {
    let mut r: f64 = 0.0;
    for (j, dof) in model.dofs.iter().enumerate().take(n) {
        let at_lo = a[j] <= dof.limits.min;
        let at_hi = a[j] >= dof.limits.max;
        let v = if at_lo && at_hi {
            0.0
        } else if at_lo {
            (-g[j]).max(0.0)
        } else if at_hi {
            g[j].max(0.0)
        } else {
            g[j].abs()
        };
        r = r.max(v);
    }
    r
}

/// Solves one digit from the warm start `start` (rad, model DOF order; clamped into the
/// limits). Warm-starting from the previous step's angles makes the solver follow the
/// physical branch when angle-dependent moment arms make the energy non-convex.
pub fn solve_digit(
    model: &DigitModel,
    forces: &[f64; TendonKind::COUNT],
    start: &[f64; MAX_DOFS],
    options: &SolverOptions,
) -> DigitSolution {
    solve_loaded_digit(model, forces, None, start, options)
}

/// [`solve_digit`] with the contact load `load` of the digit's tissue in the energy.
pub fn solve_loaded_digit(
    model: &DigitModel,
    forces: &[f64; TendonKind::COUNT],
    load: Option<&DigitLoad>,
    start: &[f64; MAX_DOFS],
    options: &SolverOptions,
) -> DigitSolution {
    let n = model.dofs.len().min(MAX_DOFS);
    let energy = DigitEnergy {
        model,
        forces: *forces,
        gravity: options.gravity,
        load: load.filter(|l| !l.is_empty()),
        n,
    };
    let lo = Vec4::from_fn(|j, _| model.dofs.get(j).map_or(0.0, |d| d.limits.min));
    let hi = Vec4::from_fn(|j, _| model.dofs.get(j).map_or(0.0, |d| d.limits.max));
    let project = |v: Vec4| Vec4::from_fn(|j, _| v[j].clamp(lo[j], hi[j]));
    let k_min = model
        .dofs
        .iter()
        .map(|d| d.stiffness)
        .fold(f64::INFINITY, f64::min);
    let mut a = project(Vec4::from_fn(|j, _| {
        if start[j].is_finite() { start[j] } else { 0.0 }
    }));
    // A contact load stiffens the digit by up to 10³ × its joints; the residual is taken
    // against the stiffest DOF so the tolerance stays an angle.
    let k_scale = match energy.load {
        Some(_) => energy
            .hessian(&a)
            .diagonal()
            .iter()
            .take(n)
            .fold(k_min, |m, &h| m.max(h)),
        None => k_min,
    };
    let tol = options.tolerance * if k_scale.is_finite() { k_scale } else { 1.0 };
    let mut g = energy.gradient(&a);
    let mut residual = kkt_residual(model, n, &a, &g);
    let mut iterations = 0;
    while residual > tol && iterations < options.max_iterations {
        iterations += 1;
        let h = energy.hessian(&a);
        // Bertsekas' ε-active set: bounds within ε that the gradient pushes into.
        let scaled = Vec4::from_fn(|j, _| {
            a[j] - project(a - g.component_div(&h.diagonal().map(|x| x.abs().max(1e-12))))[j]
        });
        let eps = scaled.amax().min(1e-3);
        let active = |j: usize| {
            j >= n || (a[j] <= lo[j] + eps && g[j] > 0.0) || (a[j] >= hi[j] - eps && g[j] < 0.0)
        };
        // Reduced Newton system on the free DOFs; active ones are decoupled.
        let mut hr = Mat4::identity();
        let mut gr = Vec4::zeros();
        for i in 0..n {
            if active(i) {
                continue;
            }
            gr[i] = g[i];
            for j in 0..n {
                if !active(j) {
                    hr[(i, j)] = h[(i, j)];
                }
            }
        }
        let mut shift = 0.0;
        let step_free = loop {
            let shifted = hr + Mat4::identity() * shift;
            if let Some(chol) = shifted.cholesky() {
                break -chol.solve(&gr);
            }
            // Not positive definite (moment arms that grow with angle, or gravity):
            // shift towards steepest descent until it is.
            shift = if shift == 0.0 {
                k_min.max(1e-9) * 1e-3
            } else {
                shift * 10.0
            };
        };
        let mut d = step_free;
        for j in 0..n {
            if active(j) {
                d[j] = -g[j] / h[(j, j)].abs().max(k_min);
            }
        }
        let e0 = energy.value(&a);
        // Near the solution the decrease falls below the energy's rounding (a stiff contact
        // load makes it so at 1e-10 rad): a step within it is as good as any.
        let rounding = match energy.load {
            Some(_) => 1e-13 * e0.abs().max(1e-9),
            None => 0.0,
        };
        let mut alpha = 1.0;
        let mut accepted = None;
        while alpha > 1e-12 {
            let trial = project(a + d * alpha);
            let decrease = g.dot(&(trial - a));
            if energy.value(&trial) <= e0 + 1e-4 * decrease + rounding {
                accepted = Some(trial);
                break;
            }
            alpha *= 0.5;
        }
        match accepted {
            Some(trial) => a = trial,
            None => break,
        }
        g = energy.gradient(&a);
        residual = kkt_residual(model, n, &a, &g);
    }

    let tau = energy.drive_torque(&a);
    let contact = energy.contact_torque(&a);
    let mut solution = DigitSolution {
        iterations,
        kkt_residual: residual,
        converged: residual <= tol,
        ..Default::default()
    };
    for j in 0..n {
        solution.angles[j] = a[j];
        solution.drive_torque[j] = tau[j];
        solution.contact_torque[j] = contact[j];
        if a[j] <= lo[j] {
            solution.lower_multiplier[j] = g[j].max(0.0);
        } else if a[j] >= hi[j] {
            solution.upper_multiplier[j] = (-g[j]).max(0.0);
        }
    }
    solution
}

/// Solves every digit of a hand. `warm` holds the previous angles (rad); `gravity` in
/// `options` is given in the hand frame of *this* hand and is mirrored for a left hand.
pub fn solve_hand(
    model: &HandModel,
    forces: &ForceTable,
    warm: &AngleTable,
    options: &SolverOptions,
) -> HandSolution {
    solve_loaded_hand(model, forces, &[], warm, options)
}

/// [`solve_hand`] with each digit's contact load, indexed by [`Digit::index`] (missing
/// entries are no load).
pub fn solve_loaded_hand(
    model: &HandModel,
    forces: &ForceTable,
    loads: &[DigitLoad],
    warm: &AngleTable,
    options: &SolverOptions,
) -> HandSolution {
    let mut opts = *options;
    opts.gravity = opts.gravity.map(|g| model.side.mirror(g));
    let mut out = HandSolution {
        converged: true,
        ..Default::default()
    };
    for (d, digit) in model.digits.iter().zip(Digit::ALL) {
        let row = digit.index();
        let s = solve_loaded_digit(
            d,
            &forces[row],
            loads.get(row),
            &digit_angles(d, warm),
            &opts,
        );
        for (j, dof) in d.dofs.iter().enumerate().take(MAX_DOFS) {
            let k = dof.kind.index();
            out.angles[row][k] = s.angles[j];
            out.limit_torque[row][k] = s.lower_multiplier[j] - s.upper_multiplier[j];
            out.drive_torque[row][k] = s.drive_torque[j];
            out.contact_torque[row][k] = s.contact_torque[j];
        }
        out.iterations += s.iterations;
        out.kkt_residual = out.kkt_residual.max(s.kkt_residual);
        out.converged &= s.converged;
    }
    out
}
