//! Binding the rest skin to the bones (dual-quaternion skinning) and to the soft-tissue
//! surface (a frame on the nearest tissue triangle), and deforming it each step.

use std::sync::Arc;

use glam::{DQuat, DVec3};

use crate::geometry::{MeshData, closest_on_triangle, vertex_normals};
use crate::skeleton::{BonePose, pose_of};
use crate::tissue::TissueSystem;

use super::field::SkinField;

/// Most bones that move one skin vertex.
pub const MAX_INFLUENCES: usize = 4;

/// Which bones move one vertex and how much; weights sum to 1.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BoneInfluence {
    /// Bone indices ([`crate::skeleton::bone_layout`] order); `u32::MAX` is the hand frame.
    pub bones: [u32; MAX_INFLUENCES],
    /// Weights, summing to 1; unused slots are 0.
    pub weights: [f32; MAX_INFLUENCES],
}

/// Where a vertex sits over the soft tissue: a point on a tissue surface triangle and an
/// offset in that triangle's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TissueAnchor {
    /// Tissue part.
    pub part: u32,
    /// Surface node indices of the triangle.
    pub nodes: [u32; 3],
    /// Barycentric coordinates of the anchor point.
    pub barycentric: [f64; 3],
    /// Offset of the vertex from the anchor in the triangle frame (edge, in-plane, normal) (m).
    pub offset: DVec3,
    /// How much the tissue, rather than the bones, places this vertex (0..1).
    pub weight: f64,
}

/// Blend width (m) over which bone weights fall off with the distance beyond the nearest
/// primitive: about the width of a skin crease band at a joint.
const WEIGHT_BAND: f64 = 6e-3;
/// Blend width (m) of the weights across the wrist, between the forearm and the carpus: the
/// wrist's skin creases spread over about 15 mm, and a 6 mm band bent it at a corner.
const WRIST_BAND: f64 = 15e-3;
/// Skin within this distance (m) beyond the offset follows the tissue fully...
const TISSUE_FULL: f64 = 2.5e-3;
/// ... and beyond this distance (m) not at all.
const TISSUE_NONE: f64 = 6e-3;

/// The bone influences of a rest-pose vertex at `p` (hand frame of the field's hand).
pub fn bone_influence(field: &SkinField, p: DVec3) -> BoneInfluence {
    let mut best: Vec<(u32, f64)> = Vec::new();
    let distances: Vec<(u32, f64)> = field
        .primitives
        .iter()
        .map(|prim| {
            (
                prim.bone.map(|b| b as u32).unwrap_or(u32::MAX),
                prim.distance(p),
            )
        })
        .collect();
    let (nearest_bone, nearest) = distances.iter().copied().fold(
        (u32::MAX, f64::INFINITY),
        |a, b| if b.1 < a.1 { b } else { a },
    );
    let forearm = field.forearm.map(|b| b as u32);
    for (bone, d) in distances {
        let band = if forearm.is_some() && (Some(bone) == forearm || Some(nearest_bone) == forearm)
        {
            WRIST_BAND
        } else {
            WEIGHT_BAND
        };
        let w = (1.0 - (d - nearest) / band).max(0.0).powi(2);
        if w <= 0.0 {
            continue;
        }
        match best.iter_mut().find(|b| b.0 == bone) {
            Some(b) => b.1 = b.1.max(w),
            None => best.push((bone, w)),
        }
    }
    best.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    best.truncate(MAX_INFLUENCES);
    let total: f64 = best.iter().map(|b| b.1).sum();
    let mut out = BoneInfluence {
        bones: [u32::MAX; MAX_INFLUENCES],
        weights: [0.0; MAX_INFLUENCES],
    };
    for (i, (bone, w)) in best.iter().enumerate() {
        out.bones[i] = *bone;
        out.weights[i] = (w / total) as f32;
    }
    if total <= 0.0 {
        out.weights[0] = 1.0;
    }
    out
}

/// The rest skin of one hand model: shared by every hand with that model and setting.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinTemplate {
    /// Rest vertex positions, hand frame (m).
    pub rest: Vec<DVec3>,
    /// Three vertex indices per triangle, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
    /// Bone influences per vertex.
    pub influences: Vec<BoneInfluence>,
    /// Rest poses of the bones the influences refer to.
    pub rest_poses: Vec<BonePose>,
    /// Distance (m) from the tissue surface out to the skin.
    pub offset: f64,
}

/// Orthonormal frame of a triangle: first edge, in-plane perpendicular, normal.
fn triangle_frame(a: DVec3, b: DVec3, c: DVec3) -> Option<[DVec3; 3]> {
    let e = (b - a).try_normalize()?;
    let n = (b - a).cross(c - a).try_normalize()?;
    Some([e, n.cross(e), n])
}

/// A unit dual quaternion (real, dual) of a rigid motion.
fn dual_quaternion(pose: &BonePose) -> (DQuat, DQuat) {
    let t = pose.translation;
    let dual = DQuat::from_xyzw(t.x, t.y, t.z, 0.0) * pose.rotation * 0.5;
    (pose.rotation, dual)
}

/// The deformed skin of one hand: the shared template, this hand's tissue anchors, and the
/// output buffers, which keep their capacity from step to step.
#[derive(Clone, Debug)]
pub struct SkinSurface {
    /// The rest skin.
    pub template: Arc<SkinTemplate>,
    /// Tissue anchors, one per vertex (`None` where the bones alone place the skin).
    anchors: Vec<Option<TissueAnchor>>,
    /// Surface node counts of the tissue the anchors were made for.
    tissue_signature: Vec<usize>,
    /// Deformed vertex positions, hand frame (m).
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals.
    pub normals: Vec<[f32; 3]>,
    motions: Vec<(DQuat, DQuat)>,
    /// The same motions as rigid transforms, for vertices with one influence.
    rigid: Vec<BonePose>,
    accumulated: Vec<DVec3>,
    /// Tissue surface nodes in the hand frame this step, per part (m); reused.
    tissue_world: Vec<Vec<DVec3>>,
}

fn signature(tissue: &TissueSystem) -> Vec<usize> {
    tissue.parts.iter().map(|p| p.mesh.surface_count).collect()
}

impl SkinSurface {
    /// A skin at rest over `template`, following only the bones until
    /// [`bind_tissue`](Self::bind_tissue).
    pub fn new(template: Arc<SkinTemplate>) -> Self {
        let n = template.rest.len();
        let mut s = Self {
            positions: template
                .rest
                .iter()
                .map(|p| p.as_vec3().to_array())
                .collect(),
            normals: vec![[0.0; 3]; n],
            anchors: vec![None; n],
            tissue_signature: Vec::new(),
            motions: Vec::with_capacity(template.rest_poses.len()),
            rigid: Vec::with_capacity(template.rest_poses.len()),
            accumulated: vec![DVec3::ZERO; n],
            tissue_world: Vec::new(),
            template,
        };
        s.recompute_normals();
        s
    }

    /// The deformed skin as an engine-neutral mesh (m, hand frame), for drawing.
    pub fn mesh_data(&self) -> MeshData {
        MeshData {
            positions: self.positions.clone(),
            normals: self.normals.clone(),
            indices: self.template.indices.clone(),
        }
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.template.indices.len() / 3
    }

    /// Anchors the skin over `tissue` (at rest): vertices within a few mm beyond the skin
    /// offset from a tissue surface follow that surface, blending into the bones further out.
    pub fn bind_tissue(&mut self, tissue: &TissueSystem) {
        let t = &self.template;
        let mut world: Vec<Vec<DVec3>> = Vec::with_capacity(tissue.parts.len());
        for part in &tissue.parts {
            let pose = pose_of(&t.rest_poses, part.bone);
            world.push(
                part.mesh.rest[..part.mesh.surface_count]
                    .iter()
                    .map(|&p| pose.transform_point(p))
                    .collect(),
            );
        }
        for (v, p) in t.rest.iter().enumerate() {
            let mut best: Option<(f64, u32, [u32; 3], [f64; 3])> = None;
            for (pi, part) in tissue.parts.iter().enumerate().filter(|(_, p)| !p.free) {
                let w = &world[pi];
                for tri in &part.mesh.triangles {
                    let [a, b, c] = tri.map(|i| w[i as usize]);
                    let bc = closest_on_triangle(*p, a, b, c);
                    let q = a * bc[0] + b * bc[1] + c * bc[2];
                    let d = q.distance(*p);
                    if best.is_none_or(|bst| d < bst.0) {
                        best = Some((d, pi as u32, *tri, bc));
                    }
                }
            }
            self.anchors[v] = best.and_then(|(d, part, nodes, bc)| {
                let beyond = d - t.offset;
                let weight = ((TISSUE_NONE - beyond) / (TISSUE_NONE - TISSUE_FULL)).clamp(0.0, 1.0);
                if weight <= 0.0 {
                    return None;
                }
                let w = &world[part as usize];
                let [a, b, c] = nodes.map(|i| w[i as usize]);
                let frame = triangle_frame(a, b, c)?;
                let q = a * bc[0] + b * bc[1] + c * bc[2];
                let r = *p - q;
                // Smoothstep: the blend into bone-driven skin has no kink.
                let weight = weight * weight * (3.0 - 2.0 * weight);
                Some(TissueAnchor {
                    part,
                    nodes,
                    barycentric: bc,
                    offset: DVec3::new(r.dot(frame[0]), r.dot(frame[1]), r.dot(frame[2])),
                    weight,
                })
            });
        }
        self.tissue_signature = signature(tissue);
    }

    /// Drops the tissue anchors: the bones alone place the skin.
    pub fn unbind_tissue(&mut self) {
        self.anchors.fill(None);
        self.tissue_signature.clear();
    }

    /// Whether the anchors were made for this tissue (same parts and surface node counts).
    pub fn is_bound_to(&self, tissue: &TissueSystem) -> bool {
        // Compared in place: this runs every step, so it must not allocate.
        self.tissue_signature.len() == tissue.parts.len()
            && self
                .tissue_signature
                .iter()
                .zip(&tissue.parts)
                .all(|(&n, p)| n == p.mesh.surface_count)
    }

    /// Vertices that follow the tissue at all.
    pub fn anchored_vertices(&self) -> usize {
        self.anchors.iter().filter(|a| a.is_some()).count()
    }

    /// Places every vertex from the bone `poses` (hand frame, [`crate::skeleton::bone_layout`]
    /// order) and, where anchored, the tissue surface; then recomputes the normals. Tissue that
    /// does not match the one bound is ignored (the bones alone place the skin).
    pub fn update(&mut self, poses: &[BonePose], tissue: Option<&TissueSystem>) {
        let template = Arc::clone(&self.template);
        self.motions.clear();
        self.rigid.clear();
        for (i, rest) in template.rest_poses.iter().enumerate() {
            let pose = poses.get(i).copied().unwrap_or(*rest);
            let inverse_rotation = rest.rotation.inverse();
            let motion = BonePose {
                rotation: pose.rotation * inverse_rotation,
                translation: pose.translation
                    - pose.rotation * (inverse_rotation * rest.translation),
            };
            self.motions.push(dual_quaternion(&motion));
            self.rigid.push(motion);
        }
        let tissue = tissue.filter(|t| self.is_bound_to(t));
        if let Some(tissue) = tissue {
            // Each surface node to the hand frame once, not once per skin vertex over it.
            self.tissue_world.resize_with(tissue.parts.len(), Vec::new);
            for (world, part) in self.tissue_world.iter_mut().zip(&tissue.parts) {
                let pose = pose_of(poses, part.bone);
                world.clear();
                world.extend(
                    part.mesh.positions[..part.mesh.surface_count]
                        .iter()
                        .map(|&p| pose.transform_point(p)),
                );
            }
        }
        for (v, rest) in template.rest.iter().enumerate() {
            let inf = &template.influences[v];
            let anchor = tissue.and(self.anchors[v].as_ref());
            let mut p = if anchor.is_some_and(|a| a.weight >= 1.0) {
                // Placed by the tissue alone.
                DVec3::ZERO
            } else if inf.weights[0] >= 1.0 {
                // One bone: a rigid transform, no blending.
                self.rigid
                    .get(inf.bones[0] as usize)
                    .map_or(*rest, |m| m.transform_point(*rest))
            } else {
                self.blend(inf, *rest)
            };
            if let Some(anchor) = anchor {
                let world = &self.tissue_world[anchor.part as usize];
                let [a, b, c] = anchor.nodes.map(|i| world[i as usize]);
                if let Some(f) = triangle_frame(a, b, c) {
                    let bc = anchor.barycentric;
                    let q = a * bc[0] + b * bc[1] + c * bc[2];
                    let o = anchor.offset;
                    let on_tissue = q + f[0] * o.x + f[1] * o.y + f[2] * o.z;
                    p = p.lerp(on_tissue, anchor.weight);
                }
            }
            self.positions[v] = p.as_vec3().to_array();
        }
        self.recompute_normals();
    }

    /// Dual-quaternion blend of a vertex's bone motions applied to its rest position.
    fn blend(&self, inf: &BoneInfluence, rest: DVec3) -> DVec3 {
        let identity = (DQuat::IDENTITY, real_zero());
        let motion = |k: usize| {
            self.motions
                .get(inf.bones[k] as usize)
                .copied()
                .unwrap_or(identity)
        };
        let first = motion(0);
        let (mut real, mut dual) = (real_zero(), real_zero());
        for k in 0..MAX_INFLUENCES {
            let w = f64::from(inf.weights[k]);
            if w <= 0.0 {
                continue;
            }
            let (r, d) = motion(k);
            // Blend on the same hemisphere as the first influence.
            let s = if r.dot(first.0) < 0.0 { -w } else { w };
            real += r * s;
            dual += d * s;
        }
        let norm = real.length();
        let (real, dual) = (real * (1.0 / norm), dual * (1.0 / norm));
        let t = dual * real.conjugate() * 2.0;
        real * rest + DVec3::new(t.x, t.y, t.z)
    }

    /// Area-weighted vertex normals of the current positions.
    fn recompute_normals(&mut self) {
        let positions = &self.positions;
        vertex_normals(
            self.template.indices.as_chunks::<3>().0.iter().copied(),
            |i| glam::Vec3::from_array(positions[i]).as_dvec3(),
            DVec3::Y,
            &mut self.accumulated,
        );
        for (dst, n) in self.normals.iter_mut().zip(&self.accumulated) {
            *dst = n.as_vec3().to_array();
        }
    }
}

fn real_zero() -> DQuat {
    DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0)
}
