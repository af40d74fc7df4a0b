//! Helpers every triangle surface of the crate shares: tissue, skin and bones.

use glam::DVec3;

/// Area-weighted vertex normals of a triangle surface: each vertex sums the cross products
/// (twice the areas) of its triangles, then the sum is normalised; a vertex with no area
/// around it gets `fallback`. `position(i)` gives vertex `i`; `out` has one entry per vertex.
pub fn vertex_normals(
    triangles: impl IntoIterator<Item = [u32; 3]>,
    position: impl Fn(usize) -> DVec3,
    fallback: DVec3,
    out: &mut [DVec3],
) {
    out.fill(DVec3::ZERO);
    for t in triangles {
        let [a, b, c] = t.map(|i| i as usize);
        let (pa, pb, pc) = (position(a), position(b), position(c));
        let n = (pb - pa).cross(pc - pa);
        out[a] += n;
        out[b] += n;
        out[c] += n;
    }
    for n in out.iter_mut() {
        *n = n.normalize_or(fallback);
    }
}

/// A point or direction that can be mirrored through the local XY plane.
pub trait MirrorZ {
    /// z → −z.
    fn mirror_z(&mut self);
}

impl MirrorZ for DVec3 {
    fn mirror_z(&mut self) {
        self.z = -self.z;
    }
}

impl MirrorZ for [f32; 3] {
    fn mirror_z(&mut self) {
        self[2] = -self[2];
    }
}

/// Mirrors points (or normals) through the local XY plane (z → −z): a left hand from a
/// right one. Pair it with [`reverse_winding`] on the triangles.
pub fn mirror_points_z<'a, P: MirrorZ + 'a>(points: impl IntoIterator<Item = &'a mut P>) {
    for p in points {
        p.mirror_z();
    }
}

/// Reverses the winding of triangles, so a mirrored surface still faces outwards.
pub fn reverse_winding<'a>(triangles: impl IntoIterator<Item = &'a mut [u32; 3]>) {
    for t in triangles {
        t.swap(1, 2);
    }
}
