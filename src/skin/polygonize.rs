//! Marching tetrahedra: the zero set of a field on a regular grid as a closed triangle mesh.
//!
//! Each grid cube is split into six tetrahedra around its main diagonal (the Kuhn split),
//! which neighbouring cubes share face by face. The piecewise-linear zero set of a field
//! that is never exactly zero at a grid point is then a closed 2-manifold, with no case
//! table ambiguity — marching cubes cannot promise that, which is why it is not used here.

use std::collections::HashMap;

use glam::DVec3;

/// An indexed triangle mesh (m), triangles counter-clockwise seen from outside.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions (m).
    pub positions: Vec<DVec3>,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
}

/// The six tetrahedra of a cube as corner indices (bit 0 = +X, bit 1 = +Y, bit 2 = +Z).
const KUHN: [[usize; 4]; 6] = [
    [0, 1, 3, 7],
    [0, 1, 5, 7],
    [0, 2, 3, 7],
    [0, 2, 6, 7],
    [0, 4, 5, 7],
    [0, 4, 6, 7],
];

/// Polygonises `field` (negative inside) over the box `lo..hi` (m) with grid step `h` (m).
/// The field must be positive on the box's boundary for the result to be closed.
pub fn marching_tetrahedra(field: impl Fn(DVec3) -> f64, lo: DVec3, hi: DVec3, h: f64) -> TriMesh {
    let n = ((hi - lo) / h).ceil().as_uvec3() + 1;
    let (nx, ny, nz) = (n.x as usize, n.y as usize, n.z as usize);
    let point = |i: usize, j: usize, k: usize| lo + DVec3::new(i as f64, j as f64, k as f64) * h;
    let mut values = vec![0.0; nx * ny * nz];
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let v = field(point(i, j, k));
                // No grid value may be exactly zero (or NaN): that keeps the surface manifold.
                values[i + nx * (j + ny * k)] = if v == 0.0 || v.is_nan() { 1e-12 } else { v };
            }
        }
    }
    let id = |i: usize, j: usize, k: usize| i + nx * (j + ny * k);
    let mut mesh = TriMesh::default();
    let mut edge_vertex: HashMap<(usize, usize), u32> = HashMap::new();
    let mut vertex_on = |a: usize, b: usize, mesh: &mut TriMesh| -> u32 {
        let key = (a.min(b), a.max(b));
        *edge_vertex.entry(key).or_insert_with(|| {
            let pos = |g: usize| point(g % nx, (g / nx) % ny, g / (nx * ny));
            let (fa, fb) = (values[key.0], values[key.1]);
            let t = fa / (fa - fb);
            mesh.positions.push(pos(key.0).lerp(pos(key.1), t));
            (mesh.positions.len() - 1) as u32
        })
    };
    for k in 0..nz - 1 {
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                let corners: [usize; 8] = std::array::from_fn(|c| {
                    id(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))
                });
                let inside = corners.map(|c| values[c] < 0.0);
                if inside.iter().all(|&b| b) || inside.iter().all(|&b| !b) {
                    continue;
                }
                for tet in KUHN {
                    let g = tet.map(|c| corners[c]);
                    let ins: Vec<usize> = (0..4).filter(|&v| values[g[v]] < 0.0).collect();
                    let outs: Vec<usize> = (0..4).filter(|&v| values[g[v]] >= 0.0).collect();
                    let (centre_in, centre_out) = {
                        let c = |vs: &[usize]| {
                            vs.iter()
                                .map(|&v| point(g[v] % nx, (g[v] / nx) % ny, g[v] / (nx * ny)))
                                .sum::<DVec3>()
                                / vs.len().max(1) as f64
                        };
                        (c(&ins), c(&outs))
                    };
                    let outward = centre_out - centre_in;
                    let emit = |a: u32, b: u32, c: u32, mesh: &mut TriMesh| {
                        let [pa, pb, pc] = [a, b, c].map(|v| mesh.positions[v as usize]);
                        if (pb - pa).cross(pc - pa).dot(outward) >= 0.0 {
                            mesh.triangles.push([a, b, c]);
                        } else {
                            mesh.triangles.push([a, c, b]);
                        }
                    };
                    match ins.len() {
                        1 | 3 => {
                            let (lone, others) = if ins.len() == 1 {
                                (ins[0], outs)
                            } else {
                                (outs[0], ins)
                            };
                            let v: Vec<u32> = others
                                .iter()
                                .map(|&o| vertex_on(g[lone], g[o], &mut mesh))
                                .collect();
                            emit(v[0], v[1], v[2], &mut mesh);
                        }
                        2 => {
                            // A quad a0b0, a0b1, a1b1, a1b0 (in cyclic order), split in two.
                            let (a0, a1, b0, b1) = (ins[0], ins[1], outs[0], outs[1]);
                            let q0 = vertex_on(g[a0], g[b0], &mut mesh);
                            let q1 = vertex_on(g[a0], g[b1], &mut mesh);
                            let q2 = vertex_on(g[a1], g[b1], &mut mesh);
                            let q3 = vertex_on(g[a1], g[b0], &mut mesh);
                            emit(q0, q1, q2, &mut mesh);
                            emit(q0, q2, q3, &mut mesh);
                        }
                        _ => {}
                    }
                }
            }
        }
    }
    mesh
}

impl TriMesh {
    /// Keeps only the connected component with the most triangles, dropping stray islands.
    pub fn keep_largest_component(&mut self) {
        let n = self.positions.len();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn find(parent: &mut [u32], mut x: u32) -> u32 {
            while parent[x as usize] != x {
                parent[x as usize] = parent[parent[x as usize] as usize];
                x = parent[x as usize];
            }
            x
        }
        for t in &self.triangles {
            for e in [(t[0], t[1]), (t[1], t[2])] {
                let (a, b) = (find(&mut parent, e.0), find(&mut parent, e.1));
                if a != b {
                    parent[a as usize] = b;
                }
            }
        }
        let mut count = vec![0usize; n];
        for t in &self.triangles {
            count[find(&mut parent, t[0]) as usize] += 1;
        }
        let Some(best) = (0..n).max_by_key(|&i| count[i]) else {
            return;
        };
        let best = best as u32;
        let triangles: Vec<[u32; 3]> = self
            .triangles
            .iter()
            .copied()
            .filter(|t| find(&mut parent, t[0]) == best)
            .collect();
        self.triangles = triangles;
        self.compact();
    }

    /// Drops vertices no triangle uses and renumbers the rest.
    pub fn compact(&mut self) {
        let mut map = vec![u32::MAX; self.positions.len()];
        let mut positions = Vec::new();
        for t in &mut self.triangles {
            for v in t.iter_mut() {
                if map[*v as usize] == u32::MAX {
                    map[*v as usize] = positions.len() as u32;
                    positions.push(self.positions[*v as usize]);
                }
                *v = map[*v as usize];
            }
        }
        self.positions = positions;
    }

    /// Laplacian relaxation on the surface: each pass moves every vertex to the centroid of
    /// its neighbours and `project`s it back onto the true surface. It evens out the slivers
    /// that marching tetrahedra leaves, so that simplification has well-shaped triangles to
    /// work with.
    pub fn relax(&mut self, passes: usize, project: impl Fn(DVec3) -> DVec3) {
        let n = self.positions.len();
        let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); n];
        for t in &self.triangles {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                if !neighbours[a as usize].contains(&b) {
                    neighbours[a as usize].push(b);
                    neighbours[b as usize].push(a);
                }
            }
        }
        let mut next = self.positions.clone();
        for _ in 0..passes {
            for (v, nb) in neighbours.iter().enumerate() {
                if nb.is_empty() {
                    continue;
                }
                let centroid = nb
                    .iter()
                    .map(|&w| self.positions[w as usize])
                    .sum::<DVec3>()
                    / nb.len() as f64;
                let p = project(centroid);
                next[v] = if p.is_finite() { p } else { self.positions[v] };
            }
            std::mem::swap(&mut self.positions, &mut next);
        }
    }

    /// Pushes every vertex outward so that its triangles straddle the surface instead of
    /// cutting inside it: a coarse mesh through points on a convex surface lies inside it (by
    /// the sagitta, about 1 mm over a finger at 2000 triangles), which would lose volume
    /// and let the tissue underneath show through. `field` is negative inside.
    pub fn fit_outward(&mut self, field: impl Fn(DVec3) -> f64) {
        let n = self.positions.len();
        let mut depth = vec![0.0; n];
        let mut count = vec![0u32; n];
        let mut normals = vec![DVec3::ZERO; n];
        for t in &self.triangles {
            let [a, b, c] = t.map(|v| self.positions[v as usize]);
            let inside = (-field((a + b + c) / 3.0)).max(0.0);
            let nrm = (b - a).cross(c - a);
            for &v in t {
                depth[v as usize] += inside;
                count[v as usize] += 1;
                normals[v as usize] += nrm;
            }
        }
        for v in 0..n {
            if count[v] > 0 {
                let push = depth[v] / f64::from(count[v]);
                self.positions[v] += normals[v].normalize_or_zero() * push;
            }
        }
    }
}
