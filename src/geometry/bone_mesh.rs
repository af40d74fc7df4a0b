//! Procedural bone surfaces: closed surfaces of revolution about the bone's local X axis,
//! with a shaft and a head at each end, about 200 triangles each (paper §2.2).

use std::f64::consts::PI;

use crate::anatomy::{DigitModel, FixedBoneShape, HandModel, Side};
use crate::skeleton::{BoneId, bone_layout};

use super::mesh_data::MeshData;

/// Rings between the two poles of a bone surface.
pub const BONE_RINGS: usize = 10;
/// Vertices around each ring.
pub const BONE_SEGMENTS: usize = 10;
/// Triangles per bone: quads between rings plus a fan at each pole.
pub const BONE_TRIANGLES: usize = 2 * BONE_SEGMENTS * (BONE_RINGS - 1) + 2 * BONE_SEGMENTS;

/// The outline of a bone of revolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoneProfile {
    /// Start of the bone along local X (m).
    pub x0: f64,
    /// End of the bone along local X (m).
    pub x1: f64,
    /// Mid-shaft radius (m).
    pub radius: f64,
    /// Extra width of the proximal head, as a fraction of `radius`.
    pub base_head: f64,
    /// Extra width of the distal head, as a fraction of `radius`.
    pub distal_head: f64,
    /// Palmar–dorsal (Y) thickness relative to the width (Z).
    pub flatten: f64,
    /// Exponent of the end rounding: 1 gives an ellipsoid, smaller gives blunter ends.
    pub bluntness: f64,
}

impl BoneProfile {
    /// Radius of the outline at `t` in [0, 1] along the bone, before end rounding.
    fn width(&self, t: f64) -> f64 {
        let bump = |c: f64, w: f64| (-((t - c) / w).powi(2)).exp();
        self.radius * (1.0 + self.base_head * bump(0.1, 0.13) + self.distal_head * bump(0.9, 0.13))
    }

    /// The closed mesh of this outline.
    pub fn mesh(&self) -> MeshData {
        let mut m = MeshData::default();
        let (r, s) = (BONE_RINGS, BONE_SEGMENTS);
        m.positions.push([self.x0 as f32, 0.0, 0.0]);
        for k in 1..=r {
            let theta = PI * k as f64 / (r + 1) as f64;
            let t = 0.5 * (1.0 - theta.cos());
            let x = self.x0 + (self.x1 - self.x0) * t;
            let w = self.width(t) * theta.sin().powf(self.bluntness);
            for j in 0..s {
                let phi = 2.0 * PI * j as f64 / s as f64;
                m.positions.push([
                    x as f32,
                    (w * self.flatten * phi.cos()) as f32,
                    (w * phi.sin()) as f32,
                ]);
            }
        }
        m.positions.push([self.x1 as f32, 0.0, 0.0]);
        let last = (m.positions.len() - 1) as u32;
        let ring = |k: usize, j: usize| (1 + k * s + j % s) as u32;
        // Triangles wind so that normals point away from the X axis.
        for j in 0..s {
            m.indices.extend([0, ring(0, j + 1), ring(0, j)]);
        }
        for k in 0..r - 1 {
            for j in 0..s {
                let (a, b, c, d) = (
                    ring(k, j),
                    ring(k, j + 1),
                    ring(k + 1, j),
                    ring(k + 1, j + 1),
                );
                m.indices.extend([a, b, d, a, d, c]);
            }
        }
        for j in 0..s {
            m.indices.extend([last, ring(r - 1, j), ring(r - 1, j + 1)]);
        }
        m.recompute_normals();
        m
    }
}

fn metacarpal_profile(d: &DigitModel) -> BoneProfile {
    let mc = &d.metacarpal;
    BoneProfile {
        x0: 0.0,
        x1: mc.length + 0.9 * mc.radius,
        radius: mc.radius * 0.8,
        base_head: 0.5,
        distal_head: 0.75,
        flatten: 0.85,
        bluntness: 0.45,
    }
}

fn phalanx_profile(d: &DigitModel, s: usize) -> BoneProfile {
    let p = &d.phalanges[s];
    let distal = s + 1 == d.phalanges.len();
    BoneProfile {
        // The base starts a little past the head of the bone before it: a joint gap.
        x0: 0.5 * p.radius,
        x1: if distal {
            p.length
        } else {
            p.length + 0.5 * p.radius
        },
        radius: p.radius * 0.75,
        base_head: 0.55,
        distal_head: if distal { 0.2 } else { 0.45 },
        flatten: 0.8,
        bluntness: 0.45,
    }
}

/// The mesh of every bone of a hand, in [`bone_layout`] order, in each bone's local frame.
/// A left hand gets mirrored meshes.
pub fn bone_meshes(model: &HandModel) -> Vec<MeshData> {
    bone_layout(model)
        .into_iter()
        .map(|id| {
            let profile = match id {
                BoneId::Fixed(i) => match &model.fixed_bones[i].shape {
                    FixedBoneShape::Ellipsoid { radii } => BoneProfile {
                        x0: -radii[0],
                        x1: radii[0],
                        radius: radii[2],
                        base_head: 0.0,
                        distal_head: 0.0,
                        flatten: radii[1] / radii[2],
                        bluntness: 1.0,
                    },
                    FixedBoneShape::Long { length, radius } => BoneProfile {
                        x0: 0.0,
                        x1: *length,
                        radius: *radius * 0.75,
                        base_head: 0.0,
                        distal_head: 0.9,
                        flatten: 0.8,
                        bluntness: 0.4,
                    },
                },
                BoneId::Metacarpal(d) => metacarpal_profile(model.digit(d)),
                BoneId::Phalanx(d, s) => phalanx_profile(model.digit(d), s),
            };
            let mesh = profile.mesh();
            match model.side {
                Side::Right => mesh,
                Side::Left => mesh.mirrored_z(),
            }
        })
        .collect()
}
