//! Spring forces, their Jacobian–vector products and the stiffest-mode estimate.

use glam::DVec3;

use super::mesh::TissueMesh;

/// Adds the spring and damping forces (N) at `x`, `v` into `f` (which is zeroed first).
pub fn spring_forces(mesh: &TissueMesh, x: &[DVec3], v: &[DVec3], f: &mut [DVec3]) {
    forces(mesh, x, Some(v), f);
}

/// The springs' elastic forces alone (N) at `x`, into `f` (zeroed first): what a node at rest
/// must be held against, without the damping of its motion.
pub fn elastic_forces(mesh: &TissueMesh, x: &[DVec3], f: &mut [DVec3]) {
    forces(mesh, x, None, f);
}

fn forces(mesh: &TissueMesh, x: &[DVec3], v: Option<&[DVec3]>, f: &mut [DVec3]) {
    f.fill(DVec3::ZERO);
    for s in &mesh.springs {
        let (a, b) = (s.a as usize, s.b as usize);
        let d = x[b] - x[a];
        let l = d.length();
        if l < 1e-12 {
            // Coincident nodes: no direction to push along.
            continue;
        }
        let u = d / l;
        let damping = v.map_or(0.0, |v| s.damping * (v[b] - v[a]).dot(u));
        let magnitude = s.stiffness * (l - s.rest_length) + damping;
        let force = u * magnitude;
        f[a] += force;
        f[b] -= force;
    }
}

/// One spring's direction at the state a Jacobian is taken at: its unit vector and the
/// factor of its transverse stiffness, or `None` for coincident nodes.
pub type SpringFrame = Option<(DVec3, f64)>;

/// The [`SpringFrame`] of every spring of `mesh` at `x`, into `frames`: the geometry of the
/// stiffness matrix, computed once per solve instead of once per product.
pub fn spring_frames(mesh: &TissueMesh, x: &[DVec3], frames: &mut Vec<SpringFrame>) {
    frames.clear();
    frames.extend(mesh.springs.iter().map(|s| {
        let d = x[s.b as usize] - x[s.a as usize];
        let l = d.length();
        // Coincident nodes: no direction to push along.
        (l >= 1e-12).then(|| (d / l, (1.0 - s.rest_length / l).max(0.0)))
    }));
}

/// `out = (k_scale·K + c_scale·C)·dx`, where K = −∂f/∂x is the stiffness matrix made positive
/// semi-definite (the transverse term is clamped at zero for compressed springs) and
/// C = −∂f/∂v the damping matrix, at the state `frames` were taken at ([`spring_frames`]).
/// Used by the implicit integrator.
pub fn stiffness_damping_product(
    mesh: &TissueMesh,
    frames: &[SpringFrame],
    k_scale: f64,
    c_scale: f64,
    dx: &[DVec3],
    out: &mut [DVec3],
) {
    out.fill(DVec3::ZERO);
    for (s, frame) in mesh.springs.iter().zip(frames) {
        let Some((u, transverse_factor)) = *frame else {
            continue;
        };
        let (a, b) = (s.a as usize, s.b as usize);
        let rel = dx[b] - dx[a];
        let along = u * u.dot(rel);
        let transverse = transverse_factor * (rel - along);
        let y = (along + transverse) * (s.stiffness * k_scale) + along * (s.damping * c_scale);
        out[a] -= y;
        out[b] += y;
    }
}

/// Gershgorin bounds on the free nodes: `(ω²_max, γ_max)` with
/// ω² ≤ 2·maxᵢ Σⱼ kᵢⱼ / mᵢ (1/s²) and γ ≤ 2·maxᵢ Σⱼ cᵢⱼ / mᵢ (1/s).
pub fn stiffest_mode(mesh: &TissueMesh, scratch: &mut Vec<(f64, f64)>) -> (f64, f64) {
    scratch.clear();
    scratch.resize(mesh.node_count(), (0.0, 0.0));
    for s in &mesh.springs {
        for i in [s.a as usize, s.b as usize] {
            scratch[i].0 += s.stiffness;
            scratch[i].1 += s.damping;
        }
    }
    let mut w2: f64 = 0.0;
    let mut g: f64 = 0.0;
    for (i, &(k, c)) in scratch.iter().enumerate() {
        if mesh.attached[i] || mesh.masses[i] <= 0.0 {
            continue;
        }
        w2 = w2.max(2.0 * k / mesh.masses[i]);
        g = g.max(2.0 * c / mesh.masses[i]);
    }
    (w2, g)
}
