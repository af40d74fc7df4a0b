//! Incompressibility (paper §3.4): translate the free surface nodes along their normals, all
//! by the same amount, back to the rest volume V₀.

// Kernels index several parallel arrays by node; ranges read clearer than zipped iterators.
#![allow(clippy::needless_range_loop)]

use glam::DVec3;

use super::mesh::TissueMesh;

/// Scratch for [`restore_volume`].
#[derive(Clone, Debug, Default)]
pub struct VolumeWorkspace {
    normals: Vec<DVec3>,
    gradient: Vec<DVec3>,
    before: Vec<DVec3>,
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
    for _ in 0..max_passes {
        let v = mesh.volume();
        if ((v - v0) / v0).abs() < tolerance {
            break;
        }
        mesh.surface_normals(&mut ws.normals);
        // ∂V/∂xᵢ = (1/6) Σ over triangles (i, j, k) of xⱼ × xₖ.
        ws.gradient.clear();
        ws.gradient.resize(mesh.surface_count, DVec3::ZERO);
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            ws.gradient[t[0] as usize] += b.cross(c) / 6.0;
            ws.gradient[t[1] as usize] += c.cross(a) / 6.0;
            ws.gradient[t[2] as usize] += a.cross(b) / 6.0;
        }
        let slope: f64 = (0..mesh.surface_count)
            .filter(|&i| movable[i])
            .map(|i| ws.gradient[i].dot(ws.normals[i]))
            .sum();
        if slope.abs() < 1e-18 {
            break;
        }
        let delta = (v0 - v) / slope;
        for i in 0..mesh.surface_count {
            if movable[i] {
                mesh.positions[i] += ws.normals[i] * delta;
            }
        }
    }
    mesh.volume_error()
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
