//! An engine-neutral triangle mesh: positions, normals and indices.

use glam::{DVec3, Vec3};

use super::surface::{mirror_points_z, reverse_winding, vertex_normals};

/// A triangle mesh in some local frame. Positions in m, normals unit length; triangles wind
/// counter-clockwise seen from outside.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshData {
    /// Vertex positions (m).
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals.
    pub normals: Vec<[f32; 3]>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
}

impl MeshData {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Recomputes smooth normals as the area-weighted mean of the adjacent face normals.
    pub fn recompute_normals(&mut self) {
        let mut normals = vec![DVec3::ZERO; self.positions.len()];
        let positions = &self.positions;
        vertex_normals(
            self.indices.as_chunks::<3>().0.iter().copied(),
            |i| Vec3::from_array(positions[i]).as_dvec3(),
            DVec3::X,
            &mut normals,
        );
        self.normals = normals.iter().map(|n| n.as_vec3().to_array()).collect();
    }

    /// The mirror image through the local XY plane (z → −z), with the winding reversed so
    /// the triangles still face outwards.
    pub fn mirrored_z(&self) -> Self {
        let mut m = self.clone();
        mirror_points_z(m.positions.iter_mut().chain(m.normals.iter_mut()));
        reverse_winding(m.indices.as_chunks_mut::<3>().0);
        m
    }

    /// Signed volume enclosed (m³), positive for a closed, outward-wound mesh:
    /// V = (1/6) Σ a·(b × c).
    pub fn signed_volume(&self) -> f64 {
        self.indices
            .chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]]
                    .map(|i| glam::DVec3::from_array(self.positions[i as usize].map(f64::from)));
                a.dot(b.cross(c))
            })
            .sum::<f64>()
            / 6.0
    }
}
