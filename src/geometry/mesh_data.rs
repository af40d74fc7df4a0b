//! An engine-neutral triangle mesh: positions, normals and indices.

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
        let mut acc = vec![glam::Vec3::ZERO; self.positions.len()];
        for tri in self.indices.chunks_exact(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
            let pa = glam::Vec3::from_array(self.positions[a]);
            let pb = glam::Vec3::from_array(self.positions[b]);
            let pc = glam::Vec3::from_array(self.positions[c]);
            // The cross product's length is twice the area: area weighting for free.
            let n = (pb - pa).cross(pc - pa);
            acc[a] += n;
            acc[b] += n;
            acc[c] += n;
        }
        self.normals = acc
            .into_iter()
            .map(|n| n.try_normalize().unwrap_or(glam::Vec3::X).to_array())
            .collect();
    }

    /// The mirror image through the local XY plane (z → −z), with the winding reversed so
    /// the triangles still face outwards.
    pub fn mirrored_z(&self) -> Self {
        let flip = |v: &[f32; 3]| [v[0], v[1], -v[2]];
        let mut indices = self.indices.clone();
        for tri in indices.chunks_exact_mut(3) {
            tri.swap(1, 2);
        }
        Self {
            positions: self.positions.iter().map(flip).collect(),
            normals: self.normals.iter().map(flip).collect(),
            indices,
        }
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
