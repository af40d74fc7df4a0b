//! Spring forces, their Jacobian–vector products and the stiffest-mode estimate.

use glam::DVec3;

use super::mesh::{TissueMesh, enclosed_volume};
use super::volume::volume_gradient;

/// Adds the spring and damping forces and the forces from outside (N) at `x`, `v` into `f`
/// (which is zeroed first).
pub fn spring_forces(mesh: &TissueMesh, x: &[DVec3], v: &[DVec3], f: &mut [DVec3]) {
    forces(mesh, x, Some(v), f);
}

/// The springs' elastic forces alone (N) at `x`, into `f` (zeroed first): what a node at rest
/// must be held against, without the damping of its motion or the forces from outside
/// ([`TissueMesh::node_forces`]).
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
    add_pressure_forces(mesh, x, f);
    if mesh.body_acceleration != DVec3::ZERO {
        for (f, m) in f.iter_mut().zip(&mesh.masses) {
            *f += mesh.body_acceleration * *m;
        }
    }
    // Forces from outside move the nodes but are not the springs' push: what a node presses
    // another body with is its springs' force alone, or a push passed across would echo back.
    if v.is_some() {
        for (f, outside) in f.iter_mut().zip(&mesh.node_forces) {
            *f += *outside;
        }
    }
    if mesh.septum_stiffness > 0.0 {
        for ((f, x), rest) in f.iter_mut().zip(x).zip(&mesh.rest) {
            *f -= (*x - *rest) * mesh.septum_stiffness;
        }
    }
}

/// Adds the tissue pressure's force p·∂V/∂xᵢ on every outer-surface node (N), with
/// p = −κ·(V − V₀) ([`TissueMesh::volume_stiffness`]); nothing when κ = 0.
fn add_pressure_forces(mesh: &TissueMesh, x: &[DVec3], f: &mut [DVec3]) {
    if mesh.volume_stiffness <= 0.0 {
        return;
    }
    let volume = enclosed_volume(x, &mesh.triangles);
    let p = -mesh.volume_stiffness * (volume - mesh.rest_volume);
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| x[i as usize]);
        // ∂V/∂xᵢ = (1/6) Σ over triangles (i, j, k) of xⱼ × xₖ.
        f[t[0] as usize] += b.cross(c) * (p / 6.0);
        f[t[1] as usize] += c.cross(a) * (p / 6.0);
        f[t[2] as usize] += a.cross(b) * (p / 6.0);
    }
}

/// ∂V/∂xᵢ of the outer surface at the mesh's positions (m², one per surface node), into
/// `out`: the direction of the volume's stiffness in the implicit solve. Empty when the mesh
/// has no volume stiffness.
pub fn pressure_gradient(mesh: &TissueMesh, out: &mut Vec<DVec3>) {
    if mesh.volume_stiffness > 0.0 {
        volume_gradient(mesh, out);
    } else {
        out.clear();
    }
}

/// Adds `scale`·κ·g·(g·dx) to `out`: the volume stiffness κ·g·gᵀ (rank one, g = ∂V/∂x from
/// [`pressure_gradient`], zero past the surface nodes) times `dx`. Nothing when `gradient`
/// is empty.
pub fn add_pressure_product(
    mesh: &TissueMesh,
    gradient: &[DVec3],
    scale: f64,
    dx: &[DVec3],
    out: &mut [DVec3],
) {
    if gradient.is_empty() {
        return;
    }
    let along: f64 = gradient.iter().zip(dx).map(|(g, d)| g.dot(*d)).sum();
    let k = scale * mesh.volume_stiffness * along;
    for (o, g) in out.iter_mut().zip(gradient) {
        *o += *g * k;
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
    if mesh.septum_stiffness > 0.0 {
        let k = mesh.septum_stiffness * k_scale;
        for (o, d) in out.iter_mut().zip(dx) {
            *o += *d * k;
        }
    }
}

/// Gershgorin bounds on the free nodes: `(ω²_max, γ_max)` with
/// ω² ≤ 2·maxᵢ Σⱼ kᵢⱼ / mᵢ (1/s²) and γ ≤ 2·maxᵢ Σⱼ cᵢⱼ / mᵢ (1/s), plus the volume
/// stiffness's one mode, κ·Σᵢ |∂V/∂xᵢ|² / mᵢ (the eigenvalues of a sum of positive
/// semi-definite matrices are at most the sum of the largest of each).
pub fn stiffest_mode(mesh: &TissueMesh, scratch: &mut Vec<(f64, f64, DVec3)>) -> (f64, f64) {
    scratch.clear();
    scratch.resize(mesh.node_count(), (0.0, 0.0, DVec3::ZERO));
    for s in &mesh.springs {
        for i in [s.a as usize, s.b as usize] {
            scratch[i].0 += s.stiffness;
            scratch[i].1 += s.damping;
        }
    }
    let pressure = mesh.volume_stiffness > 0.0;
    if pressure {
        let x = &mesh.positions;
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| x[i as usize]);
            scratch[t[0] as usize].2 += b.cross(c) / 6.0;
            scratch[t[1] as usize].2 += c.cross(a) / 6.0;
            scratch[t[2] as usize].2 += a.cross(b) / 6.0;
        }
    }
    let mut w2: f64 = 0.0;
    let mut g: f64 = 0.0;
    let mut volume_mode = 0.0;
    for (i, &(k, c, gradient)) in scratch.iter().enumerate() {
        if mesh.attached[i] || mesh.masses[i] <= 0.0 {
            continue;
        }
        w2 = w2.max((2.0 * k + mesh.septum_stiffness) / mesh.masses[i]);
        g = g.max(2.0 * c / mesh.masses[i]);
        volume_mode += gradient.length_squared() / mesh.masses[i];
    }
    (w2 + mesh.volume_stiffness * volume_mode, g)
}
