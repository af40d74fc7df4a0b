//! The wrist: where the hand frame stands in the forearm frame, the wrist's quasi-static
//! equilibrium, and its inverse (target angles in, least-effort forces out).
//!
//! The wrist is solved on its own, before the digits: its five muscles cross it only (they
//! insert on the metacarpal bases), and the digits' tendons are taken as not crossing it (the
//! long finger flexors and extensors do; their wrist moment is left out, as the paper leaves
//! out the wrist). With constant moment arms and no gravity its equilibrium is a clamp,
//! `θ = clamp(θ₀ + A f / k)`; gravity (the hand's weight at its centre of mass) makes it a
//! small convex problem, solved by projected Newton steps on the energy.

use glam::{DQuat, DVec3};

use crate::anatomy::{HandModel, WristDof, WristModel, WristTendon};

use super::kinematics::{BonePose, MAX_DOFS, wrist_rotation};
use super::least_effort::{T, TorqueRows, VecT, least_effort, target_row};
use super::tables::{WristAngles, WristForces};

/// Most projected Newton steps of one wrist solve.
const MAX_STEPS: usize = 50;

/// The palm frame in the forearm frame: the map of hand-frame points (m) to forearm-frame
/// points (m) at wrist `angles` (rad), mirrored for a left hand. The identity for a model
/// without a wrist.
pub fn palm_pose(model: &HandModel, angles: &WristAngles) -> BonePose {
    let Some(wrist) = &model.wrist else {
        return BonePose::default();
    };
    let centre = DVec3::from_array(wrist.centre);
    let rotation = wrist_rotation(angles);
    BonePose {
        rotation,
        translation: centre - rotation * centre,
    }
    .for_side(model.side)
}

/// The wrist's equilibrium.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WristSolution {
    /// Angles (rad).
    pub angles: WristAngles,
    /// Torque each limit carries (N·m): positive when the lower limit holds, negative for the
    /// upper, 0 when free.
    pub limit_torque: WristAngles,
    /// Net tendon and gravity torque at the solution (N·m).
    pub drive_torque: WristAngles,
    /// Largest KKT residual at the solution (N·m).
    pub kkt_residual: f64,
    /// Projected Newton steps (0 without gravity: the clamp is exact).
    pub iterations: u32,
}

/// The wrist's energy terms for given forces and gravity, right-hand frame.
struct WristEnergy<'a> {
    model: &'a WristModel,
    /// Tendon torque `A f` (N·m), constant: the moment arms do not change with the angle.
    tendon_torque: WristAngles,
    /// Weight of the hand (N), forearm frame, or `None`.
    weight: Option<DVec3>,
}

impl WristEnergy<'_> {
    fn rest(&self, j: usize) -> (f64, f64) {
        let dof = self.model.dof(WristDof::ALL[j]);
        (dof.stiffness, dof.rest_angle)
    }

    /// The hand's centre of mass about the wrist centre, forearm frame (m).
    fn lever(&self, a: &WristAngles) -> DVec3 {
        let c = DVec3::from_array(self.model.centre);
        wrist_rotation(a) * (DVec3::from_array(self.model.centre_of_mass) - c)
    }

    /// Gravity's torque about each DOF (N·m): the flexion axis is the forearm's −Z, the
    /// deviation axis the hand's −Y carried by the flexion.
    fn gravity_torque(&self, a: &WristAngles) -> WristAngles {
        let Some(weight) = self.weight else {
            return [0.0; 2];
        };
        let moment = self.lever(a).cross(weight);
        let deviation_axis = DQuat::from_axis_angle(DVec3::NEG_Z, a[0]) * DVec3::NEG_Y;
        [moment.dot(DVec3::NEG_Z), moment.dot(deviation_axis)]
    }

    /// Net drive torque: tendons and gravity (N·m).
    fn drive(&self, a: &WristAngles) -> WristAngles {
        let g = self.gravity_torque(a);
        [self.tendon_torque[0] + g[0], self.tendon_torque[1] + g[1]]
    }

    fn value(&self, a: &WristAngles) -> f64 {
        let mut e = 0.0;
        for (j, &angle) in a.iter().enumerate() {
            let (k, rest) = self.rest(j);
            e += 0.5 * k * (angle - rest).powi(2) - self.tendon_torque[j] * angle;
        }
        if let Some(weight) = self.weight {
            e -= weight.dot(self.lever(a));
        }
        e
    }

    /// ∂E/∂θ = k (θ − θ₀) − drive (N·m).
    fn gradient(&self, a: &WristAngles) -> WristAngles {
        let drive = self.drive(a);
        let mut g = [0.0; 2];
        for (j, out) in g.iter_mut().enumerate() {
            let (k, rest) = self.rest(j);
            *out = k * (a[j] - rest) - drive[j];
        }
        g
    }
}

fn limits_of(model: &WristModel, j: usize) -> (f64, f64) {
    let l = model.dof(WristDof::ALL[j]).limits;
    (l.min, l.max)
}

/// Which DOFs a limit holds at `a` with gradient `g`: at a bound with the gradient pushing
/// out of the range.
fn held(model: &WristModel, a: &WristAngles, g: &WristAngles) -> [bool; 2] {
    std::array::from_fn(|j| {
        let (lo, hi) = limits_of(model, j);
        (a[j] <= lo && g[j] > 0.0) || (a[j] >= hi && g[j] < 0.0)
    })
}

fn kkt(model: &WristModel, a: &WristAngles, g: &WristAngles) -> f64 {
    let held = held(model, a, g);
    (0..2)
        .filter(|&j| !held[j])
        .map(|j| g[j].abs())
        .fold(0.0, f64::max)
}

fn tendon_torque(model: &WristModel, forces: &WristForces, a: &WristAngles) -> WristAngles {
    let mut t = [0.0; 2];
    for tendon in &model.tendons {
        let f = forces[tendon.kind.index()];
        for (j, out) in t.iter_mut().enumerate() {
            *out += tendon.moment_arms[j].at(a[j]) * f;
        }
    }
    t
}

/// The wrist's equilibrium for tendon `forces` (N), with `gravity` (m/s², in the forearm
/// frame of this hand, mirrored for a left one) or none, warm-started at `warm` (rad). The
/// zero solution for a model without a wrist. Moment arms are taken at `warm` (the generic
/// model's are constant).
pub fn solve_wrist(
    model: &HandModel,
    forces: &WristForces,
    gravity: Option<DVec3>,
    warm: &WristAngles,
    tolerance: f64,
) -> WristSolution {
    let Some(wrist) = &model.wrist else {
        return WristSolution::default();
    };
    let energy = WristEnergy {
        model: wrist,
        tendon_torque: tendon_torque(wrist, forces, warm),
        weight: gravity.map(|g| model.side.mirror(g) * wrist.hand_mass),
    };
    let clamp = |a: WristAngles| -> WristAngles {
        std::array::from_fn(|j| {
            let (lo, hi) = limits_of(wrist, j);
            a[j].clamp(lo, hi)
        })
    };
    let mut a = if energy.weight.is_none() {
        // Quadratic and separable: the clamp of the free minimum is exact.
        clamp(std::array::from_fn(|j| {
            let (k, rest) = energy.rest(j);
            rest + energy.tendon_torque[j] / k
        }))
    } else {
        clamp(*warm)
    };
    let mut iterations = 0;
    if energy.weight.is_some() {
        let scale = wrist.flexion.stiffness.min(wrist.deviation.stiffness);
        while iterations < MAX_STEPS as u32 {
            let g = energy.gradient(&a);
            if kkt(wrist, &a, &g) <= tolerance * scale {
                break;
            }
            iterations += 1;
            let step = newton_step(&energy, wrist, &a, &g);
            // Backtrack on the energy: gravity's part is not quadratic.
            let e0 = energy.value(&a);
            let mut t = 1.0;
            let mut next = clamp([a[0] + step[0], a[1] + step[1]]);
            while energy.value(&next) > e0 && t > 1e-6 {
                t *= 0.5;
                next = clamp([a[0] + t * step[0], a[1] + t * step[1]]);
            }
            if next == a {
                break;
            }
            a = next;
        }
    }
    let g = energy.gradient(&a);
    let held = held(wrist, &a, &g);
    WristSolution {
        angles: a,
        limit_torque: std::array::from_fn(|j| if held[j] { g[j] } else { 0.0 }),
        drive_torque: energy.drive(&a),
        kkt_residual: kkt(wrist, &a, &g),
        iterations,
    }
}

/// A Newton step on the DOFs no limit holds, with the Hessian by central differences of the
/// gradient (gravity's part is a few lines of cross products; its derivative is not worth
/// writing out) and the joint springs' diagonal if that is not positive definite.
fn newton_step(
    energy: &WristEnergy,
    wrist: &WristModel,
    a: &WristAngles,
    g: &WristAngles,
) -> WristAngles {
    const H: f64 = 1e-6;
    let held = held(wrist, a, g);
    let mut hessian = [[0.0; 2]; 2];
    for j in 0..2 {
        let mut up = *a;
        let mut down = *a;
        up[j] += H;
        down[j] -= H;
        let (gu, gd) = (energy.gradient(&up), energy.gradient(&down));
        for (i, row) in hessian.iter_mut().enumerate() {
            row[j] = (gu[i] - gd[i]) / (2.0 * H);
        }
    }
    let mut step = [0.0; 2];
    match held {
        [true, true] => {}
        [false, true] | [true, false] => {
            let j = if held[0] { 1 } else { 0 };
            let h = if hessian[j][j] > 0.0 {
                hessian[j][j]
            } else {
                energy.rest(j).0
            };
            step[j] = -g[j] / h;
        }
        [false, false] => {
            let sym = 0.5 * (hessian[0][1] + hessian[1][0]);
            let det = hessian[0][0] * hessian[1][1] - sym * sym;
            if hessian[0][0] > 0.0 && det > 0.0 {
                step[0] = -(hessian[1][1] * g[0] - sym * g[1]) / det;
                step[1] = -(hessian[0][0] * g[1] - sym * g[0]) / det;
            } else {
                step = std::array::from_fn(|j| -g[j] / energy.rest(j).0);
            }
        }
    }
    step
}

/// What the wrist's inverse found.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WristTargetForces {
    /// Forces (N, each in `[0, F_max]`).
    pub forces: WristForces,
    /// The largest residual the forces leave at a targeted DOF, predicted at the target
    /// (rad); a target past a limit is taken at the limit.
    pub predicted_residual: f64,
    /// Active-set steps.
    pub steps: usize,
}

/// The least-effort wrist forces (N, Σ (f/F_max)², each in `[0, F_max]`) whose equilibrium
/// stands at `targets` (rad, `None` leaves a DOF to the equilibrium, taken at `current`),
/// with `gravity` (m/s², forearm frame) or none: the digits' inverse
/// ([`forces_for_targets`](super::forces_for_targets)) on the wrist's two rows. Zero forces
/// without a wrist or without a target.
pub fn wrist_forces_for_targets(
    model: &HandModel,
    targets: &[Option<f64>; WristDof::COUNT],
    current: &WristAngles,
    gravity: Option<DVec3>,
) -> WristTargetForces {
    let Some(wrist) = &model.wrist else {
        return WristTargetForces::default();
    };
    let mut angles = *current;
    let mut rows = [None; MAX_DOFS];
    for (j, target) in targets.iter().enumerate() {
        if let Some(t) = target {
            let (a, row) = target_row(*t, &wrist.dof(WristDof::ALL[j]).limits);
            angles[j] = a;
            rows[j] = Some(row);
        }
    }
    if rows.iter().all(Option::is_none) {
        return WristTargetForces::default();
    }
    let energy = WristEnergy {
        model: wrist,
        tendon_torque: [0.0; 2],
        weight: gravity.map(|g| model.side.mirror(g) * wrist.hand_mass),
    };
    // With no tendon force the gradient is what the tendons must supply.
    let need = energy.gradient(&angles);
    let mut arms = [[0.0; T]; MAX_DOFS];
    let mut scaled_need = [0.0; MAX_DOFS];
    for j in 0..WristDof::COUNT {
        let w = 1.0 / energy.rest(j).0;
        scaled_need[j] = w * need[j];
        for tendon in &wrist.tendons {
            arms[j][tendon.kind.index()] = w * tendon.moment_arms[j].at(angles[j]);
        }
    }
    let has = |t: usize| wrist.tendons.iter().any(|x| x.kind.index() == t);
    let mut effort = [1.0; T];
    let mut upper = VecT::repeat(f64::INFINITY);
    for tendon in &wrist.tendons {
        effort[tendon.kind.index()] = 1.0 / (tendon.max_force * tendon.max_force);
        upper[tendon.kind.index()] = tendon.max_force;
    }
    let (f, residual, steps) = least_effort(
        &TorqueRows {
            arms: &arms,
            need: &scaled_need,
            rows: &rows,
            n: WristDof::COUNT,
        },
        &effort,
        &upper,
        &has,
    );
    WristTargetForces {
        forces: std::array::from_fn(|t| f[t]),
        predicted_residual: residual,
        steps,
    }
}

/// Checks wrist forces: each finite and ≥ 0 N.
pub fn validate_wrist_forces(forces: &WristForces) -> Result<(), super::ForceError> {
    for tendon in WristTendon::ALL {
        let value = forces[tendon.index()];
        if !value.is_finite() {
            return Err(super::ForceError::WristNonFinite { tendon, value });
        }
        if value < 0.0 {
            return Err(super::ForceError::WristNegative { tendon, value });
        }
    }
    Ok(())
}
