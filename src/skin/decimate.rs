//! Quadric-error edge collapse (Garland & Heckbert 1997) that keeps a closed mesh a closed
//! 2-manifold of the same genus.
//!
//! An edge collapses only if it passes the link condition (the two end vertices share
//! exactly the two neighbours opposite the edge), so no collapse can pinch the surface or
//! make an edge with three triangles, and only if no surrounding triangle flips or becomes a
//! sliver. Written here rather than taken from a crate: the mesh simplifiers available
//! (meshopt's among them) do not promise that the result stays manifold, which the skin needs.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use glam::{DMat3, DVec3};

use super::polygonize::TriMesh;

/// A symmetric 4×4 quadric: the sum of squared distances to a set of planes.
#[derive(Clone, Copy, Debug, Default)]
struct Quadric {
    a: DMat3,
    b: DVec3,
    c: f64,
    /// Total weight (area, m²) of the planes.
    area: f64,
}

impl Quadric {
    fn plane(n: DVec3, d: f64, weight: f64) -> Self {
        Self {
            a: DMat3::from_cols(n * n.x, n * n.y, n * n.z) * weight,
            b: n * d * weight,
            c: d * d * weight,
            area: weight,
        }
    }

    fn add(&self, o: &Self) -> Self {
        Self {
            a: self.a + o.a,
            b: self.b + o.b,
            c: self.c + o.c,
            area: self.area + o.area,
        }
    }

    fn error(&self, p: DVec3) -> f64 {
        p.dot(self.a * p) + 2.0 * self.b.dot(p) + self.c
    }
}

#[derive(Clone, Copy, Debug)]
struct Candidate {
    cost: f64,
    a: u32,
    b: u32,
    stamp: (u32, u32),
    target: DVec3,
}

impl PartialEq for Candidate {
    fn eq(&self, other: &Self) -> bool {
        self.cost == other.cost
    }
}
impl Eq for Candidate {}
impl PartialOrd for Candidate {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Candidate {
    fn cmp(&self, other: &Self) -> Ordering {
        // A min-heap on cost, ties broken by vertex ids so the result is deterministic.
        other
            .cost
            .total_cmp(&self.cost)
            .then_with(|| (other.a, other.b).cmp(&(self.a, self.b)))
    }
}

/// How much a collapse may turn or thin the triangles around it.
#[derive(Clone, Copy, Debug)]
struct Limits {
    /// Least cosine between a triangle's normal before and after.
    min_normal_dot: f64,
    /// Least quality of a triangle after, unless it was already worse.
    min_quality: f64,
}

/// Rounds of collapses, each with looser limits: a collapse refused early is tried again
/// once its neighbourhood has changed.
const ROUNDS: [Limits; 4] = [
    Limits {
        min_normal_dot: 0.6,
        min_quality: 0.2,
    },
    Limits {
        min_normal_dot: 0.6,
        min_quality: 0.15,
    },
    Limits {
        min_normal_dot: 0.5,
        min_quality: 0.1,
    },
    Limits {
        min_normal_dot: 0.4,
        min_quality: 0.08,
    },
];

/// Weight of the squared edge length in the collapse cost, against the mean squared distance
/// to the original planes: it evens out the triangle sizes, which a skin that bends at every
/// joint needs more than the fewest triangles for a given error.
/// Edge-length caps of the rounds, as multiples of the budget's mean edge length.
const CAPS: [f64; 10] = [0.3, 0.45, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.25, 1.5];

/// Most rounds; rounds past [`CAPS`] have no cap and the loosest limits.
const MAX_ROUNDS: usize = 30;

const LENGTH_WEIGHT: f64 = 1.0;

struct Decimator {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    alive: Vec<bool>,
    vertex_triangles: Vec<Vec<u32>>,
    quadrics: Vec<Quadric>,
    stamps: Vec<u32>,
    heap: BinaryHeap<Candidate>,
}

fn normal(p: [DVec3; 3]) -> DVec3 {
    (p[1] - p[0]).cross(p[2] - p[0])
}

/// Smallest angle-like quality: 4√3·area / Σ edge² (1 for equilateral, 0 for a sliver).
fn quality(p: [DVec3; 3]) -> f64 {
    let area2 = normal(p).length();
    let e = (p[1] - p[0]).length_squared()
        + (p[2] - p[1]).length_squared()
        + (p[0] - p[2]).length_squared();
    if e <= 0.0 {
        return 0.0;
    }
    2.0 * 3f64.sqrt() * area2 / e
}

impl Decimator {
    fn new(mesh: &TriMesh) -> Self {
        let n = mesh.positions.len();
        let mut vertex_triangles = vec![Vec::new(); n];
        let mut quadrics = vec![Quadric::default(); n];
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let p = tri.map(|v| mesh.positions[v as usize]);
            let nrm = normal(p);
            let area = 0.5 * nrm.length();
            let unit = nrm.normalize_or_zero();
            let q = Quadric::plane(unit, -unit.dot(p[0]), area);
            for &v in tri {
                vertex_triangles[v as usize].push(t as u32);
                quadrics[v as usize] = quadrics[v as usize].add(&q);
            }
        }
        Self {
            positions: mesh.positions.clone(),
            triangles: mesh.triangles.clone(),
            alive: vec![true; mesh.triangles.len()],
            vertex_triangles,
            quadrics,
            stamps: vec![0; n],
            heap: BinaryHeap::new(),
        }
    }

    fn neighbours(&self, v: u32, out: &mut Vec<u32>) {
        out.clear();
        for &t in &self.vertex_triangles[v as usize] {
            for &w in &self.triangles[t as usize] {
                if w != v && !out.contains(&w) {
                    out.push(w);
                }
            }
        }
    }

    fn push(&mut self, a: u32, b: u32) {
        let (a, b) = (a.min(b), a.max(b));
        let q = self.quadrics[a as usize].add(&self.quadrics[b as usize]);
        let (pa, pb) = (self.positions[a as usize], self.positions[b as usize]);
        let mid = 0.5 * (pa + pb);
        let mut target = mid;
        let trace = q.a.x_axis.x + q.a.y_axis.y + q.a.z_axis.z;
        // Solve for the optimum only when the quadric is well conditioned (not flat or a ridge).
        if q.a.determinant().abs() > 1e-6 * trace.powi(3) {
            let p = q.a.inverse() * -q.b;
            // The optimum of a near-flat region can lie far away: keep it near the edge.
            if p.is_finite() && p.distance(mid) <= pa.distance(pb) {
                target = p;
            }
        }
        for candidate in [pa, pb] {
            if q.error(candidate) < q.error(target) {
                target = candidate;
            }
        }
        let mean_square = q.error(target).max(0.0) / q.area.max(1e-30);
        self.heap.push(Candidate {
            cost: mean_square + LENGTH_WEIGHT * pa.distance_squared(pb),
            a,
            b,
            stamp: (self.stamps[a as usize], self.stamps[b as usize]),
            target,
        });
    }

    /// Whether collapsing `a`–`b` to `target` keeps the mesh manifold and well shaped.
    fn allowed(
        &self,
        a: u32,
        b: u32,
        target: DVec3,
        na: &[u32],
        nb: &[u32],
        limits: Limits,
    ) -> bool {
        let shared: Vec<u32> = na.iter().copied().filter(|v| nb.contains(v)).collect();
        let edge_triangles = self.vertex_triangles[a as usize]
            .iter()
            .filter(|&&t| self.triangles[t as usize].contains(&b))
            .count();
        if shared.len() != 2 || edge_triangles != 2 {
            return false;
        }
        // A collapse that leaves fewer than four vertices around would close a tetrahedron.
        if na.len() + nb.len() < 7 {
            return false;
        }
        // Marching tetrahedra leaves near-zero-area triangles where the surface passes close
        // to a grid point; they have no usable normal, so they are judged against the star's.
        let mut star = DVec3::ZERO;
        for &v in &[a, b] {
            for &t in &self.vertex_triangles[v as usize] {
                star += normal(self.triangles[t as usize].map(|w| self.positions[w as usize]));
            }
        }
        let star = star.normalize_or_zero();
        // Quality is judged over the whole star: a collapse may not make its worst triangle
        // worse than the star's worst already is, unless the result is good enough anyway.
        let (mut worst_before, mut worst_after) = (f64::INFINITY, f64::INFINITY);
        for &v in &[a, b] {
            for &t in &self.vertex_triangles[v as usize] {
                let tri = self.triangles[t as usize];
                if tri.contains(&a) && tri.contains(&b) {
                    continue;
                }
                let before = tri.map(|w| self.positions[w as usize]);
                let after = tri.map(|w| {
                    if w == a || w == b {
                        target
                    } else {
                        self.positions[w as usize]
                    }
                });
                let (n0, n1) = (normal(before), normal(after));
                let reference = if quality(before) > 0.05 {
                    n0.normalize_or_zero()
                } else {
                    star
                };
                if reference.dot(n1.normalize_or_zero()) < limits.min_normal_dot {
                    return false;
                }
                worst_before = worst_before.min(quality(before));
                worst_after = worst_after.min(quality(after));
            }
        }
        if worst_after < limits.min_quality && worst_after < worst_before {
            return false;
        }
        true
    }

    fn collapse(&mut self, a: u32, b: u32, target: DVec3) -> usize {
        let mut removed = 0;
        let tb = std::mem::take(&mut self.vertex_triangles[b as usize]);
        for &t in &tb {
            let tri = &mut self.triangles[t as usize];
            if tri.contains(&a) {
                self.alive[t as usize] = false;
                removed += 1;
            } else {
                for w in tri.iter_mut() {
                    if *w == b {
                        *w = a;
                    }
                }
                self.vertex_triangles[a as usize].push(t);
            }
        }
        let alive = &self.alive;
        // Drop the dead triangles from every vertex that listed them.
        for &t in &tb {
            if !alive[t as usize] {
                for &w in &self.triangles[t as usize] {
                    if w != b {
                        self.vertex_triangles[w as usize].retain(|&x| x != t);
                    }
                }
            }
        }
        self.positions[a as usize] = target;
        self.quadrics[a as usize] = self.quadrics[a as usize].add(&self.quadrics[b as usize]);
        self.stamps[a as usize] += 1;
        self.stamps[b as usize] += 1;
        removed
    }
}

/// Collapses edges of the closed manifold `mesh` until it has at most `target` triangles (or
/// no edge may collapse). The result is closed, manifold and of the same genus.
///
/// `project` maps a collapse's target onto the true surface (the implicit one the mesh came
/// from), so that simplification neither shrinks the surface nor leaves it faceted inward.
pub fn decimate(mesh: &TriMesh, target: usize, project: impl Fn(DVec3) -> DVec3) -> TriMesh {
    let mut d = Decimator::new(mesh);
    let mut count = mesh.triangles.len();
    let (mut na, mut nb) = (Vec::new(), Vec::new());
    // Collapse in rounds with a growing cap on the edge length, so the mesh coarsens evenly
    // towards the edge length of the budget instead of emptying the flat palm first; the
    // limits on turning and thinning loosen as the cap grows.
    let area: f64 = mesh
        .triangles
        .iter()
        .map(|t| 0.5 * normal(t.map(|v| mesh.positions[v as usize])).length())
        .sum();
    let goal = (4.0 * area / (3f64.sqrt() * target.max(1) as f64)).sqrt();
    let mut last = usize::MAX;
    for round in 0..MAX_ROUNDS {
        let cap = goal * CAPS.get(round).copied().unwrap_or(f64::INFINITY);
        let limits = ROUNDS[(round * ROUNDS.len() / CAPS.len()).min(ROUNDS.len() - 1)];
        // Stop at the budget, or when a whole uncapped round changed nothing.
        if count <= target || (round > CAPS.len() && count == last) {
            break;
        }
        last = count;
        d.heap.clear();
        for t in 0..d.triangles.len() {
            if !d.alive[t] {
                continue;
            }
            let tri = d.triangles[t];
            for (a, b) in [(tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])] {
                if a < b {
                    d.push(a, b);
                }
            }
        }
        while count > target {
            let Some(c) = d.heap.pop() else {
                break;
            };
            if d.stamps[c.a as usize] != c.stamp.0 || d.stamps[c.b as usize] != c.stamp.1 {
                continue;
            }
            if d.positions[c.a as usize].distance(d.positions[c.b as usize]) > cap {
                continue;
            }
            d.neighbours(c.a, &mut na);
            d.neighbours(c.b, &mut nb);
            let onto = project(c.target);
            let onto = if onto.is_finite() { onto } else { c.target };
            if !d.allowed(c.a, c.b, onto, &na, &nb, limits) {
                continue;
            }
            count -= d.collapse(c.a, c.b, onto);
            d.neighbours(c.a, &mut na);
            for &w in &na.clone() {
                d.push(c.a, w);
            }
        }
    }
    let mut out = TriMesh {
        positions: d.positions,
        triangles: d
            .triangles
            .iter()
            .zip(&d.alive)
            .filter(|(_, alive)| **alive)
            .map(|(t, _)| *t)
            .collect(),
    };
    out.compact();
    out
}
