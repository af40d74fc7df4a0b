//! Time integrators for the mass-spring meshes (paper §3.4), and the stable substep.

// Kernels index several parallel arrays by node; ranges read clearer than zipped iterators.
#![allow(clippy::needless_range_loop)]

use glam::DVec3;

use super::constraint::NodeConstraint;
use super::mesh::TissueMesh;
use super::springs::{
    SpringFrame, add_pressure_product, pressure_gradient, spring_forces, spring_frames,
    stiffness_damping_product,
};

/// How the tissue springs are integrated.
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    Hash,
    serde::Serialize,
    serde::Deserialize,
    bevy_reflect::Reflect,
)]
pub enum Integrator {
    /// The paper's predictor-corrector, read plainly: predict with an explicit Euler step,
    /// evaluate the spring forces at the prediction, then take a second Euler step from the
    /// current state with those predicted forces (v' = v + h·a(x̃, ṽ), x' = x + h·v'). First
    /// order, strongly damping.
    PaperPredictorCorrector,
    /// Symplectic (semi-implicit) Euler: v' = v + h·a(x, v), x' = x + h·v'. First order,
    /// no numerical damping of the undamped oscillator.
    SymplecticEuler,
    /// Classical fourth-order Runge–Kutta on (x, v).
    Rk4,
    /// Linearised backward Euler (Baraff & Witkin 1998) solved by conjugate gradients:
    /// unconditionally stable, first order, damps high frequencies. The default: in a fist at
    /// the default resolution it is the fastest scheme that keeps every contact and volume
    /// bound (`cargo run --release --example tissue_timing`).
    #[default]
    ImplicitEuler,
}

impl Integrator {
    /// Every integrator, in menu order.
    pub const ALL: [Integrator; 4] = [
        Integrator::PaperPredictorCorrector,
        Integrator::SymplecticEuler,
        Integrator::Rk4,
        Integrator::ImplicitEuler,
    ];

    /// Display name.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::PaperPredictorCorrector => "paper predictor-corrector",
            Integrator::SymplecticEuler => "symplectic Euler",
            Integrator::Rk4 => "RK4",
            Integrator::ImplicitEuler => "implicit Euler (CG)",
        }
    }

    /// Order of accuracy in the step h.
    pub fn order(self) -> u32 {
        match self {
            Integrator::Rk4 => 4,
            _ => 1,
        }
    }

    /// Largest stable step (s) for the test equation x'' = −ω²x − γx' with `omega2` = ω²
    /// (1/s²) and `gamma` = γ (1/s), with a 10 % margin; infinite for the implicit scheme.
    pub fn stable_step(self, omega2: f64, gamma: f64) -> f64 {
        if omega2 <= 0.0 && gamma <= 0.0 {
            return f64::INFINITY;
        }
        let omega = omega2.max(0.0).sqrt();
        // Symplectic Euler is stable for h·γ < 2 and h²ω² < 4 − 2hγ.
        let symplectic = if omega2 > 0.0 {
            (-gamma + (gamma * gamma + 4.0 * omega2).sqrt()) / omega2
        } else {
            2.0 / gamma
        };
        0.9 * match self {
            // The corrector re-evaluates at an Euler prediction; half the symplectic limit was
            // verified stable by the hard-case tests.
            Integrator::PaperPredictorCorrector => 0.5 * symplectic,
            Integrator::SymplecticEuler => symplectic,
            // RK4 reaches 2.83/ω on the imaginary axis and 2.78/γ on the real one.
            Integrator::Rk4 => 2.6 / (omega + gamma),
            Integrator::ImplicitEuler => return f64::INFINITY,
        }
    }
}

/// Scratch buffers reused by every substep: no allocation per step once warm.
#[derive(Clone, Debug, Default)]
pub struct IntegratorWorkspace {
    f: Vec<DVec3>,
    x1: Vec<DVec3>,
    v1: Vec<DVec3>,
    kx: [Vec<DVec3>; 4],
    kv: [Vec<DVec3>; 4],
    r: Vec<DVec3>,
    p: Vec<DVec3>,
    ap: Vec<DVec3>,
    dv: Vec<DVec3>,
    b: Vec<DVec3>,
    frames: Vec<SpringFrame>,
    /// ∂V/∂x at the state the implicit solve is linearised about (empty without pressure).
    volume_gradient: Vec<DVec3>,
    /// Conjugate-gradient iterations used by the last implicit substep.
    pub cg_iterations: u32,
}

fn resize(v: &mut Vec<DVec3>, n: usize) {
    v.clear();
    v.resize(n, DVec3::ZERO);
}

/// Acceleration (m/s²) from forces (N), filtered to each node's free directions, with the
/// kinetic friction of sliding contacts added.
fn accel(mesh: &TissueMesh, constraints: &[NodeConstraint], f: &mut [DVec3]) {
    for (i, a) in f.iter_mut().enumerate() {
        let c = &constraints[i];
        *a = if mesh.masses[i] <= 0.0 {
            DVec3::ZERO
        } else {
            c.filter((*a + c.applied_force()) / mesh.masses[i])
        };
    }
}

/// The force (N) each contact constraint exerted over an explicit step of `h` (s) that took
/// node velocities from `v0` to the mesh's: m·Δv/h less the spring force `f` at the start.
/// Zero on nodes not in contact.
fn explicit_contact_forces(
    mesh: &TissueMesh,
    constraints: &[NodeConstraint],
    v0: &[DVec3],
    f: &[DVec3],
    h: f64,
    forces: &mut [DVec3],
) {
    for i in 0..forces.len() {
        forces[i] = if constraints[i].is_contact() {
            (mesh.velocities[i] - v0[i]) * (mesh.masses[i] / h) - f[i]
        } else {
            DVec3::ZERO
        };
    }
}

/// Advances `mesh` by `h` (s) under `constraints`: a fixed node keeps its position, a contact
/// node reaches its anchor (sticking) or its contact plane (sliding). Writes into `forces`
/// the force (N, bone frame) each contact constraint took, reaction plus friction, zero
/// elsewhere.
pub fn substep(
    mesh: &mut TissueMesh,
    constraints: &[NodeConstraint],
    integrator: Integrator,
    h: f64,
    ws: &mut IntegratorWorkspace,
    forces: &mut [DVec3],
) {
    let n = mesh.node_count();
    resize(&mut ws.f, n);
    if integrator == Integrator::ImplicitEuler {
        implicit(mesh, constraints, h, ws, forces);
        return;
    }
    // The start state, for the constraint forces; RK4 evaluates the springs itself, so it
    // needs them here only to report contact forces.
    let contacts = constraints.iter().any(NodeConstraint::is_contact);
    let readout = contacts || integrator != Integrator::Rk4;
    if readout {
        resize(&mut ws.v1, n);
        ws.v1.copy_from_slice(&mesh.velocities);
        resize(&mut ws.b, n);
        spring_forces(mesh, &mesh.positions, &mesh.velocities, &mut ws.b);
    }
    match integrator {
        Integrator::SymplecticEuler => {
            ws.f.copy_from_slice(&ws.b);
            accel(mesh, constraints, &mut ws.f);
            for i in 0..n {
                mesh.velocities[i] += ws.f[i] * h;
            }
        }
        Integrator::PaperPredictorCorrector => {
            ws.f.copy_from_slice(&ws.b);
            accel(mesh, constraints, &mut ws.f);
            resize(&mut ws.x1, n);
            let mut predicted = std::mem::take(&mut ws.dv);
            resize(&mut predicted, n);
            for i in 0..n {
                ws.x1[i] = mesh.positions[i] + mesh.velocities[i] * h;
                predicted[i] = mesh.velocities[i] + ws.f[i] * h;
            }
            spring_forces(mesh, &ws.x1, &predicted, &mut ws.f);
            ws.dv = predicted;
            accel(mesh, constraints, &mut ws.f);
            for i in 0..n {
                mesh.velocities[i] += ws.f[i] * h;
            }
        }
        _ => rk4(mesh, constraints, h, ws),
    }
    if integrator != Integrator::Rk4 {
        for i in 0..n {
            let v = constraints[i].constrain_velocity(mesh.positions[i], mesh.velocities[i], h);
            mesh.velocities[i] = v;
            mesh.positions[i] += v * h;
        }
    }
    if contacts {
        explicit_contact_forces(mesh, constraints, &ws.v1, &ws.b, h, forces);
    } else {
        forces.fill(DVec3::ZERO);
    }
}

fn rk4(
    mesh: &mut TissueMesh,
    constraints: &[NodeConstraint],
    h: f64,
    ws: &mut IntegratorWorkspace,
) {
    let n = mesh.node_count();
    resize(&mut ws.x1, n);
    resize(&mut ws.r, n);
    for k in 0..4 {
        resize(&mut ws.kx[k], n);
        resize(&mut ws.kv[k], n);
    }
    let scale = [0.0, 0.5, 0.5, 1.0];
    for stage in 0..4 {
        for i in 0..n {
            let (dx, dv) = if stage == 0 {
                (DVec3::ZERO, DVec3::ZERO)
            } else {
                (ws.kx[stage - 1][i], ws.kv[stage - 1][i])
            };
            ws.x1[i] = mesh.positions[i] + dx * (h * scale[stage]);
            // `r` holds the stage velocities.
            ws.r[i] = mesh.velocities[i] + dv * (h * scale[stage]);
        }
        spring_forces(mesh, &ws.x1, &ws.r, &mut ws.f);
        accel(mesh, constraints, &mut ws.f);
        for i in 0..n {
            // A constrained node moves as its constraint prescribes at every stage.
            ws.kx[stage][i] = constraints[i].constrain_velocity(mesh.positions[i], ws.r[i], h);
            ws.kv[stage][i] = ws.f[i];
        }
    }
    for i in 0..n {
        let k = |a: &[Vec<DVec3>; 4]| (a[0][i] + a[1][i] * 2.0 + a[2][i] * 2.0 + a[3][i]) / 6.0;
        let v = mesh.velocities[i] + k(&ws.kv) * h;
        // From the start position: the constrained part is the prescribed velocity.
        mesh.velocities[i] = constraints[i].constrain_velocity(mesh.positions[i], v, h);
        mesh.positions[i] += k(&ws.kx) * h;
    }
}

/// `out = (M + h·C + h²·K)·x`, the implicit system's matrix, at the state of `frames`.
fn system_product(
    mesh: &TissueMesh,
    (frames, volume_gradient): (&[SpringFrame], &[DVec3]),
    h: f64,
    x: &[DVec3],
    out: &mut [DVec3],
) {
    stiffness_damping_product(mesh, frames, h * h, h, x, out);
    add_pressure_product(mesh, volume_gradient, h * h, x, out);
    for i in 0..out.len() {
        out[i] += x[i] * mesh.masses[i];
    }
}

/// Linearised backward Euler with the constraints enforced inside the solve: Baraff &
/// Witkin's modified conjugate gradient, which starts from the prescribed velocity change of
/// the constrained nodes and filters the residual and every search direction to the free
/// directions. The constraint forces are the residual of the unfiltered system.
fn implicit(
    mesh: &mut TissueMesh,
    constraints: &[NodeConstraint],
    h: f64,
    ws: &mut IntegratorWorkspace,
    forces: &mut [DVec3],
) {
    let n = mesh.node_count();
    for v in [
        &mut ws.r, &mut ws.p, &mut ws.ap, &mut ws.dv, &mut ws.x1, &mut ws.b,
    ] {
        resize(v, n);
    }
    // b = h·f(x, v) − h²·K·v, the spring part of the right-hand side.
    spring_forces(mesh, &mesh.positions, &mesh.velocities, &mut ws.f);
    spring_frames(mesh, &mesh.positions, &mut ws.frames);
    pressure_gradient(mesh, &mut ws.volume_gradient);
    stiffness_damping_product(mesh, &ws.frames, h * h, 0.0, &mesh.velocities, &mut ws.x1);
    add_pressure_product(
        mesh,
        &ws.volume_gradient,
        h * h,
        &mesh.velocities,
        &mut ws.x1,
    );
    let mut prescribed = false;
    for i in 0..n {
        ws.b[i] = ws.f[i] * h - ws.x1[i];
        let c = &constraints[i];
        ws.dv[i] =
            c.constrain_velocity(mesh.positions[i], mesh.velocities[i], h) - mesh.velocities[i];
        prescribed |= ws.dv[i] != DVec3::ZERO;
    }
    // r = S·(b + h·f_friction − A·Δv₀).
    if prescribed {
        system_product(
            mesh,
            (&ws.frames, &ws.volume_gradient),
            h,
            &ws.dv,
            &mut ws.ap,
        );
    } else {
        ws.ap.fill(DVec3::ZERO);
    }
    for i in 0..n {
        let c = &constraints[i];
        ws.r[i] = c.filter(ws.b[i] + c.applied_force() * h - ws.ap[i]);
    }
    ws.p.copy_from_slice(&ws.r);
    let dot = |a: &[DVec3], b: &[DVec3]| a.iter().zip(b).map(|(x, y)| x.dot(*y)).sum::<f64>();
    let mut rr = dot(&ws.r, &ws.r);
    // Relative residual 1e-6: the linearisation error of one Newton step is larger anyway.
    let tol = rr * 1e-12;
    ws.cg_iterations = 0;
    while rr > tol && rr > 0.0 && ws.cg_iterations < 100 {
        ws.cg_iterations += 1;
        system_product(
            mesh,
            (&ws.frames, &ws.volume_gradient),
            h,
            &ws.p,
            &mut ws.ap,
        );
        for i in 0..n {
            ws.ap[i] = constraints[i].filter(ws.ap[i]);
        }
        let pap = dot(&ws.p, &ws.ap);
        if pap <= 0.0 {
            break;
        }
        let alpha = rr / pap;
        for i in 0..n {
            ws.dv[i] += ws.p[i] * alpha;
            ws.r[i] -= ws.ap[i] * alpha;
        }
        let rr_new = dot(&ws.r, &ws.r);
        let beta = rr_new / rr;
        rr = rr_new;
        for i in 0..n {
            ws.p[i] = ws.r[i] + ws.p[i] * beta;
        }
    }
    let contacts = constraints.iter().any(NodeConstraint::is_contact);
    if contacts {
        // The constraint impulse is what the unfiltered system lacks: A·Δv − b.
        system_product(
            mesh,
            (&ws.frames, &ws.volume_gradient),
            h,
            &ws.dv,
            &mut ws.ap,
        );
    }
    for i in 0..n {
        forces[i] = if contacts && constraints[i].is_contact() {
            (ws.ap[i] - ws.b[i]) / h
        } else {
            DVec3::ZERO
        };
        mesh.velocities[i] += ws.dv[i];
        mesh.positions[i] += mesh.velocities[i] * h;
    }
}
