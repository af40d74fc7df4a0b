//! Mass-spring meshes of soft tissue (paper §3.1): generation and state.
//!
//! A mesh is two nested closed shells of nodes over an ellipsoid: the outer surface and an
//! inner shell at [`INNER_SHELL_SCALE`] of its size. Springs run along the edges of both
//! shells, radially between corresponding nodes, and diagonally across each radial quad for
//! shear. Nodes near the bone are attached to it. All state lives in the frame of the bone
//! the mesh belongs to, so following the bone (§3.2) is free and exact.

use std::f64::consts::PI;

use glam::DVec3;

use crate::geometry::{MeshData, vertex_normals};

/// Size of the inner shell relative to the outer surface, about the ellipsoid centre.
pub const INNER_SHELL_SCALE: f64 = 0.45;

/// A damped linear spring between two nodes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spring {
    /// First node.
    pub a: u32,
    /// Second node.
    pub b: u32,
    /// Rest length (m).
    pub rest_length: f64,
    /// Stiffness (N/m).
    pub stiffness: f64,
    /// Damping along the spring (N·s/m).
    pub damping: f64,
}

/// How a tissue mesh is shaped and resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EllipsoidSpec {
    /// Centre in the bone frame (m).
    pub centre: DVec3,
    /// Semi-axes along the bone frame's X, Y, Z (m).
    pub radii: DVec3,
    /// Latitude rings between the poles of each shell.
    pub rings: usize,
    /// Nodes around each ring.
    pub segments: usize,
    /// Nodes whose rest Y (bone frame) is above this are attached to the bone (m).
    pub attach_above_y: f64,
}

/// Material of a tissue mesh.
#[derive(Clone, Copy, Debug, PartialEq, bevy_reflect::Reflect)]
pub struct TissueMaterial {
    /// Young's modulus (Pa); a spring of rest length l gets stiffness E·l.
    pub youngs_modulus: f64,
    /// Density (kg/m³); node masses share density × volume.
    pub density: f64,
    /// Damping ratio of a single spring with the mean node mass at each end.
    pub damping_ratio: f64,
    /// Bulk modulus (Pa) of the tissue's pressure: a mesh whose volume V departs from its
    /// rest volume V₀ is pushed back by the pressure p = −K·(V − V₀)/V₀ on its outer
    /// surface, a force inside the integration (and inside the implicit solve's matrix), so
    /// the volume is held by a force that contacts feel rather than by the projection alone.
    /// 0 (the paper's model) leaves the volume to the projection. Default 1e8 Pa (a
    /// twentieth of water's 2.2 GPa, stiff enough that the projection rarely has to act):
    /// with the projection alone the springs of a crushed pulp undo the volume each step
    /// and the projection puts it back, a cycle in which a mesh can fall asleep dented by
    /// millimetres or creep, and the pulp carries 0.17 N where a fingertip carries newtons.
    pub bulk_modulus: f64,
    /// Stiffness of a zero-length spring from every node to its rest place on its bone, per
    /// kilogram of the node's mass (N/m per kg, i.e. 1/s²: a node of mass m gets m times
    /// this), so the tissue's response does not change with the resolution: the fibrous septa
    /// that tie the pulp's fat to the bone, and what keeps a mesh from settling folded inside
    /// out once something has pushed it over its bone. 0 (the paper's model) for none.
    pub septum_stiffness: f64,
}

impl Default for TissueMaterial {
    fn default() -> Self {
        Self {
            youngs_modulus: 50e3,
            density: 1100.0,
            damping_ratio: 1.0,
            bulk_modulus: 1e8,
            septum_stiffness: 0.0,
        }
    }
}

/// One soft-tissue mesh, in the frame of its bone.
#[derive(Clone, Debug, PartialEq)]
pub struct TissueMesh {
    /// Node positions (m).
    pub positions: Vec<DVec3>,
    /// Node velocities (m/s).
    pub velocities: Vec<DVec3>,
    /// Rest positions (m).
    pub rest: Vec<DVec3>,
    /// Node masses (kg).
    pub masses: Vec<f64>,
    /// `true` for nodes attached to the bone: they never move in the bone frame.
    pub attached: Vec<bool>,
    /// The springs.
    pub springs: Vec<Spring>,
    /// Outer-surface triangles, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// Number of outer-surface nodes; they are nodes `0..surface_count`.
    pub surface_count: usize,
    /// Enclosed volume at rest (m³).
    pub rest_volume: f64,
    /// Stiffness of the volume (N/m⁵): the energy ½·κ·(V − V₀)², κ = K / V₀ for the
    /// material's bulk modulus K. 0 for none.
    pub volume_stiffness: f64,
    /// Stiffness (N/m) of each node's septum: [`TissueMaterial::septum_stiffness`] times the
    /// node mass.
    pub septum_stiffness: f64,
    /// A uniform acceleration (m/s², mesh frame) that acts on every node as the force m·a:
    /// gravity on a free soft body. Zero on the hand's tissue (its weight is the bones').
    pub body_acceleration: DVec3,
    /// Forces from outside on single nodes (N, mesh frame), one per node or none
    /// ([`TissueSystem::set_node_forces`](super::TissueSystem::set_node_forces)).
    pub node_forces: Vec<DVec3>,
}

fn shell(spec: &EllipsoidSpec, scale: f64) -> Vec<DVec3> {
    let (r, s) = (spec.rings, spec.segments);
    let mut p = Vec::with_capacity(r * s + 2);
    let radii = spec.radii * scale;
    p.push(spec.centre - DVec3::X * radii.x);
    for k in 1..=r {
        let theta = PI * k as f64 / (r + 1) as f64;
        for j in 0..s {
            // Offset alternate rings by half a segment: better-shaped triangles.
            let phi = 2.0 * PI * (j as f64 + 0.5 * (k % 2) as f64) / s as f64;
            p.push(
                spec.centre
                    + DVec3::new(
                        -radii.x * theta.cos(),
                        radii.y * theta.sin() * phi.cos(),
                        radii.z * theta.sin() * phi.sin(),
                    ),
            );
        }
    }
    p.push(spec.centre + DVec3::X * radii.x);
    p
}

fn shell_triangles(rings: usize, segments: usize) -> Vec<[u32; 3]> {
    let (r, s) = (rings, segments);
    let last = (r * s + 1) as u32;
    let ring = |k: usize, j: usize| (1 + k * s + j % s) as u32;
    let mut t = Vec::with_capacity(2 * r * s);
    for j in 0..s {
        t.push([0, ring(0, j + 1), ring(0, j)]);
    }
    for k in 0..r - 1 {
        // Ring k (0-based) is shifted by half a segment when k is even: zig-zag the band.
        for j in 0..s {
            let (a, b) = (ring(k, j), ring(k, j + 1));
            let (c, d) = (ring(k + 1, j), ring(k + 1, j + 1));
            if k % 2 == 0 {
                t.push([a, b, d]);
                t.push([a, d, c]);
            } else {
                t.push([a, b, c]);
                t.push([b, d, c]);
            }
        }
    }
    for j in 0..s {
        t.push([last, ring(r - 1, j), ring(r - 1, j + 1)]);
    }
    t
}

/// Signed volume (m³) enclosed by `triangles` over `positions`: (1/6) Σ a·(b × c).
pub fn enclosed_volume(positions: &[DVec3], triangles: &[[u32; 3]]) -> f64 {
    triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            a.dot(b.cross(c))
        })
        .sum::<f64>()
        / 6.0
}

impl TissueMesh {
    /// Builds a two-shell ellipsoid mesh. Nodes: 2·(rings·segments + 2).
    pub fn ellipsoid(spec: &EllipsoidSpec, material: &TissueMaterial) -> Self {
        let outer = shell(spec, 1.0);
        let inner = shell(spec, INNER_SHELL_SCALE);
        let n = outer.len();
        let triangles = shell_triangles(spec.rings, spec.segments);
        let mut rest = outer;
        rest.extend(inner);

        let mut edges = Vec::with_capacity(3 * triangles.len() / 2);
        for t in &triangles {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                if a < b {
                    edges.push((a, b));
                }
            }
        }
        let m = n as u32;
        let mut pairs = Vec::with_capacity(4 * edges.len() + n);
        for &(a, b) in &edges {
            pairs.push((a, b));
            pairs.push((a + m, b + m));
            pairs.push((a, b + m));
            pairs.push((b, a + m));
        }
        for i in 0..m {
            pairs.push((i, i + m));
        }
        let volume = enclosed_volume(&rest, &triangles);
        let node_mass = material.density * volume / rest.len() as f64;
        let springs = pairs
            .into_iter()
            .map(|(a, b)| {
                let l = rest[a as usize].distance(rest[b as usize]);
                let k = material.youngs_modulus * l;
                // Critical damping of two node masses joined by this spring is 2·√(k·m/2).
                let c = material.damping_ratio * 2.0 * (k * node_mass * 0.5).sqrt();
                Spring {
                    a,
                    b,
                    rest_length: l,
                    stiffness: k,
                    damping: c,
                }
            })
            .collect();
        let attached = rest.iter().map(|p| p.y > spec.attach_above_y).collect();
        Self {
            positions: rest.clone(),
            velocities: vec![DVec3::ZERO; rest.len()],
            masses: vec![node_mass; rest.len()],
            rest,
            attached,
            springs,
            triangles,
            surface_count: n,
            rest_volume: volume,
            volume_stiffness: material.bulk_modulus / volume,
            septum_stiffness: material.septum_stiffness * node_mass,
            body_acceleration: DVec3::ZERO,
            node_forces: Vec::new(),
        }
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.positions.len()
    }

    /// Current enclosed volume of the outer surface (m³).
    pub fn volume(&self) -> f64 {
        enclosed_volume(&self.positions, &self.triangles)
    }

    /// Relative volume error |V − V₀| / V₀.
    pub fn volume_error(&self) -> f64 {
        (self.volume() - self.rest_volume).abs() / self.rest_volume
    }

    /// The outer surface as an engine-neutral mesh (m, as `f32`), for drawing.
    pub fn surface_mesh_data(&self) -> MeshData {
        let mut normals = Vec::new();
        self.surface_normals(&mut normals);
        MeshData {
            positions: self.positions[..self.surface_count]
                .iter()
                .map(|p| p.as_vec3().to_array())
                .collect(),
            normals: normals.iter().map(|n| n.as_vec3().to_array()).collect(),
            indices: self.triangles.iter().flatten().copied().collect(),
        }
    }

    /// Area-weighted vertex normals of the outer surface, written into `out` (unit vectors).
    pub fn surface_normals(&self, out: &mut Vec<DVec3>) {
        out.resize(self.surface_count, DVec3::ZERO);
        vertex_normals(
            self.triangles.iter().copied(),
            |i| self.positions[i],
            DVec3::ZERO,
            out,
        );
    }
}
