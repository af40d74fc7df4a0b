//! The two-layer prisms of paper §3.3 and the point-in-prism test.

use glam::DVec3;

/// A prism between a surface triangle (`top`) and the same triangle offset inwards (`bottom`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prism {
    /// Outer-surface triangle, counter-clockwise from outside (m).
    pub top: [DVec3; 3],
    /// Inner-layer triangle (m).
    pub bottom: [DVec3; 3],
}

/// Barycentric test of `p` against the tetrahedron `t`; degenerate (flat) tetrahedra contain
/// nothing, inverted ones are handled by the sign of their volume.
fn in_tetrahedron(p: DVec3, t: [DVec3; 4]) -> bool {
    let vol = |a: DVec3, b: DVec3, c: DVec3, d: DVec3| (b - a).dot((c - a).cross(d - a));
    let total = vol(t[0], t[1], t[2], t[3]);
    let scale = (t[1] - t[0])
        .length_squared()
        .max((t[2] - t[0]).length_squared())
        .max((t[3] - t[0]).length_squared());
    // scale^1.5, without `powf` (a tenth of a collision pass's time in profiles).
    if total.abs() <= 1e-12 * scale * scale.sqrt() {
        return false;
    }
    let b = [
        vol(p, t[1], t[2], t[3]) / total,
        vol(t[0], p, t[2], t[3]) / total,
        vol(t[0], t[1], p, t[3]) / total,
        vol(t[0], t[1], t[2], p) / total,
    ];
    b.iter().all(|&x| x >= -1e-12)
}

impl Prism {
    /// Whether `p` lies inside the prism, split into three tetrahedra so the side faces may
    /// be non-planar. Degenerate prisms contain nothing.
    pub fn contains(&self, p: DVec3) -> bool {
        let [t0, t1, t2] = self.top;
        let [b0, b1, b2] = self.bottom;
        in_tetrahedron(p, [t0, t1, t2, b0])
            || in_tetrahedron(p, [t1, t2, b0, b1])
            || in_tetrahedron(p, [t2, b0, b1, b2])
    }

    /// Unit outward normal of the top triangle, or zero for a degenerate one.
    pub fn normal(&self) -> DVec3 {
        let [a, b, c] = self.top;
        (b - a).cross(c - a).normalize_or_zero()
    }

    /// How far `p` lies below the top triangle's plane (m); positive inside.
    pub fn depth(&self, p: DVec3) -> f64 {
        (self.top[0] - p).dot(self.normal())
    }

    /// Corners of the axis-aligned box around the prism (m).
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let mut lo = self.top[0];
        let mut hi = self.top[0];
        for p in self.top.iter().chain(&self.bottom) {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        (lo, hi)
    }
}
