//! Incompressibility (paper §3.4): move the free surface nodes back to the rest volume V₀,
//! along ∂V/∂xᵢ weighted by 1/mᵢ (the paper translates them along their normals, all by the
//! same amount: a correction that does work on the mesh, so a crushed pulp pumped energy
//! into its springs step after step and one node circled its bone at 5 cm/s).

// Kernels index several parallel arrays by node; ranges read clearer than zipped iterators.
#![allow(clippy::needless_range_loop)]

use glam::DVec3;

use super::mesh::TissueMesh;

/// Scratch for [`restore_volume`].
#[derive(Clone, Debug, Default)]
pub struct VolumeWorkspace {
    gradient: Vec<DVec3>,
    before: Vec<DVec3>,
    /// The multipliers λ of the last [`restore_volume`]'s passes, summed (kg/m): node i
    /// moved by λ·∂V/∂xᵢ/mᵢ.
    pub(crate) shift: f64,
}

impl VolumeWorkspace {
    /// ∂V/∂xᵢ as last computed (m²).
    pub(crate) fn gradient(&self) -> &[DVec3] {
        &self.gradient
    }
}

/// Newton projections of the volume onto V₀ (always the rest volume, so error never
/// accumulates). Only surface nodes with `movable[i]` move. Stops when |V − V₀|/V₀ < `tolerance`
/// or after `max_passes`. Returns the final relative error.
pub fn restore_volume(
    mesh: &mut TissueMesh,
    movable: &[bool],
    tolerance: f64,
    max_passes: u32,
    ws: &mut VolumeWorkspace,
) -> f64 {
    let v0 = mesh.rest_volume;
    ws.shift = 0.0;
    for _ in 0..max_passes {
        let v = mesh.volume();
        if ((v - v0) / v0).abs() < tolerance {
            break;
        }
        volume_gradient(mesh, &mut ws.gradient);
        // Δxᵢ = λ·∂V/∂xᵢ/mᵢ: the nearest point of the volume constraint in the mass metric,
        // so the correction's impulse mᵢΔxᵢ/h is a pressure, p·∂V/∂xᵢ, and does no net work.
        let slope: f64 = (0..mesh.surface_count)
            .filter(|&i| movable[i])
            .map(|i| ws.gradient[i].length_squared() / mesh.masses[i])
            .sum();
        if slope < 1e-30 {
            break;
        }
        let lambda = (v0 - v) / slope;
        ws.shift += lambda;
        for i in 0..mesh.surface_count {
            if movable[i] {
                mesh.positions[i] += ws.gradient[i] * (lambda / mesh.masses[i]);
            }
        }
    }
    mesh.volume_error()
}

/// The pressure (Pa) the last [`restore_volume`] stood for, over an integration step of `h`
/// (s): its shift of the free nodes read as forces mᵢ·Δxᵢ/h² (the position-based reading of
/// a constraint, as XPBD does), which is a pressure p acting as p·∂V/∂xᵢ, p = Σλ/h². Zero
/// when the volume was not corrected. Leaves ∂V/∂xᵢ in the workspace's gradient.
pub(crate) fn projection_pressure(mesh: &TissueMesh, h: f64, ws: &mut VolumeWorkspace) -> f64 {
    if ws.shift == 0.0 || h <= 0.0 {
        return 0.0;
    }
    // The callers read ∂V/∂xᵢ at the corrected positions from the workspace.
    volume_gradient(mesh, &mut ws.gradient);
    // mᵢΔxᵢ/h² = λ·∂V/∂xᵢ/h²: the pressure is λ/h², summed over the passes.
    ws.shift / (h * h)
}

/// ∂V/∂xᵢ for every surface node: (1/6) Σ over its triangles (i, j, k) of xⱼ × xₖ, the
/// area-weighted outward normal (m²).
pub(crate) fn volume_gradient(mesh: &TissueMesh, gradient: &mut Vec<DVec3>) {
    gradient.clear();
    gradient.resize(mesh.surface_count, DVec3::ZERO);
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        gradient[t[0] as usize] += b.cross(c) / 6.0;
        gradient[t[1] as usize] += c.cross(a) / 6.0;
        gradient[t[2] as usize] += a.cross(b) / 6.0;
    }
}

/// [`restore_volume`] after an integration step of `h` (s), with the velocities corrected by
/// the projection's displacement over `h` (as RATTLE does for SHAKE): v += Δx/h. Without it
/// the springs keep the velocity that the projection cancels in position, so the free surface
/// streams at its damping-limited speed against the projection and never comes to rest.
pub fn restore_volume_and_velocity(
    mesh: &mut TissueMesh,
    movable: &[bool],
    tolerance: f64,
    max_passes: u32,
    h: f64,
    ws: &mut VolumeWorkspace,
) -> f64 {
    let n = mesh.surface_count;
    let mut before = std::mem::take(&mut ws.before);
    before.clear();
    before.extend_from_slice(&mesh.positions[..n]);
    let error = restore_volume(mesh, movable, tolerance, max_passes, ws);
    if h > 0.0 {
        for i in 0..n {
            if movable[i] {
                mesh.velocities[i] += (mesh.positions[i] - before[i]) / h;
            }
        }
    }
    ws.before = before;
    error
}
