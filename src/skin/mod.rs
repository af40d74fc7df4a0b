//! The skin (paper §4, and its call for a better skin model): one closed surface over bones
//! and soft tissue. Plain Rust, no ECS.
//!
//! ```no_run
//! use bevy_hand::anatomy::HandModel;
//! use bevy_hand::skin::{SkinConfig, SkinTemplate};
//!
//! // A 2000-triangle skin for the generic hand (about two seconds to build in release).
//! let skin = SkinTemplate::build(&HandModel::generic(), &SkinConfig::default()).unwrap();
//! # let _ = skin;
//! ```
//!
//! How it is built, once per model and setting ([`SkinTemplate::build`]):
//! 1. an implicit surface at rest (`SkinField`): a smooth union of tapered capsules round
//!    the bones and the soft-tissue ellipsoids grown by the skin offset, so fingers join the
//!    palm with webs instead of the paper's separately extruded parts;
//! 2. polygonised by marching tetrahedra on a fine grid (`marching_tetrahedra`): closed
//!    and manifold by construction;
//! 3. simplified to the triangle budget by quadric edge collapse that keeps it manifold
//!    (`decimate`), and its vertices put back onto the implicit surface;
//! 4. bound: each vertex to up to four bones (dual-quaternion skinning, which keeps volume at
//!    the knuckles where linear blending collapses), and, near the tissue, to a frame on the
//!    nearest tissue triangle ([`SkinSurface::bind_tissue`]).
//!
//! Each step the skin follows the bones and the deformed tissue, so contact flattening shows,
//! and its normals are recomputed. The connectivity never changes, so no pose can open a
//! crack: the skin stays watertight through every joint's range.

mod binding;
mod decimate;
mod field;
mod polygonize;
mod topology;

use std::sync::Arc;

use glam::DVec3;

use crate::anatomy::{HandModel, Side};
use crate::geometry::{mirror_points_z, reverse_winding};
use crate::skeleton::{AngleTable, BonePose, bone_layout, pose_hand, pose_of};

pub use crate::geometry::closest_on_triangle;
pub use binding::{BoneInfluence, MAX_INFLUENCES, SkinSurface, SkinTemplate, TissueAnchor};
pub use topology::{Topology, check_topology};
// Stages of the skin build, internal: polygonise the implicit field, simplify, bind.
pub(crate) use binding::bone_influence;
pub(crate) use decimate::decimate;
pub(crate) use field::SkinField;
pub(crate) use polygonize::{TriMesh, marching_tetrahedra};

/// How fine the skin is and where it lies.
#[derive(Clone, Copy, Debug, PartialEq, bevy_reflect::Reflect)]
pub struct SkinConfig {
    /// Triangle budget: 2000 is the paper's; 20 000 and 100 000 suit film.
    pub triangles: usize,
    /// Distance from the soft-tissue surface out to the skin (m): epidermis and dermis.
    pub offset: f64,
}

impl Default for SkinConfig {
    fn default() -> Self {
        Self {
            triangles: 2000,
            offset: 1.0e-3,
        }
    }
}

/// Fewest triangles a skin may have.
pub const MIN_SKIN_TRIANGLES: usize = 500;
/// Most triangles a skin may have.
pub const MAX_SKIN_TRIANGLES: usize = 1_000_000;

/// A skin setting that cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SkinError {
    /// `triangles` outside [`MIN_SKIN_TRIANGLES`]..=[`MAX_SKIN_TRIANGLES`].
    #[error("skin.triangles = {0}: must be between {MIN_SKIN_TRIANGLES} and {MAX_SKIN_TRIANGLES}")]
    Triangles(usize),
    /// `offset` negative, NaN or more than 5 mm.
    #[error("skin.offset = {0} m: must be finite, at least 0 and at most 0.005")]
    Offset(f64),
    /// The model is too large for the skin's polygonisation grid at this budget: `cells`
    /// grid cells, more than [`MAX_SKIN_GRID_CELLS`] (bounded so that memory is).
    #[error(
        "skin grid of {cells} cells for this model and skin.triangles: must be at most {MAX_SKIN_GRID_CELLS} (a smaller model or budget)"
    )]
    GridTooLarge {
        /// Cells the grid would have.
        cells: f64,
    },
    /// The polygonised surface is not a closed manifold (a model too thin for the grid).
    #[error("skin surface of the model is not closed and manifold: {0:?}")]
    NotManifold(Topology),
}

impl SkinConfig {
    /// Checks the setting, naming the bad field and value.
    pub fn validate(&self) -> Result<(), SkinError> {
        if !(MIN_SKIN_TRIANGLES..=MAX_SKIN_TRIANGLES).contains(&self.triangles) {
            return Err(SkinError::Triangles(self.triangles));
        }
        if !(self.offset.is_finite() && (0.0..=5e-3).contains(&self.offset)) {
            return Err(SkinError::Offset(self.offset));
        }
        Ok(())
    }
}

/// Most cells the polygonisation grid may have: each holds one `f64` while the surface is
/// extracted, so this bounds that grid to 1.2 GB. The generic hand at the largest budget
/// ([`MAX_SKIN_TRIANGLES`]) needs a third of it; what needs more is a model far larger than a
/// hand.
pub const MAX_SKIN_GRID_CELLS: f64 = 1.5e8;

/// Grid step (m) of the polygonisation: fine enough for the gaps between fingers, and fine
/// enough that simplification has at least twice the budget to choose from.
fn grid_step(triangles: usize) -> f64 {
    // Measured: a 1.6 mm grid gives about 160 000 triangles on the generic hand; the count
    // grows as 1/h².
    let for_budget = 1.6e-3 * (160_000.0 / (4.0 * triangles as f64)).sqrt();
    for_budget.min(2.5e-3)
}

/// Points on the rest soft-tissue surfaces of the right-hand version of `model` (hand frame,
/// m), twice as dense as the default tissue so that any resolution's nodes lie between them.
fn tissue_samples(model: &HandModel) -> Vec<DVec3> {
    let mut right = model.clone();
    right.side = Side::Right;
    let layout = bone_layout(&right);
    let mut poses = vec![BonePose::default(); layout.len()];
    pose_hand(&right, &AngleTable::default(), &mut poses);
    let config = crate::tissue::TissueConfig {
        resolution: 2,
        ..Default::default()
    };
    let mut out = Vec::new();
    for shape in crate::tissue::tissue_shapes(&right, &layout, &config) {
        let pose = pose_of(&poses, shape.bone);
        let mesh = crate::tissue::TissueMesh::ellipsoid(&shape.spec, &config.material);
        out.extend(
            mesh.rest[..mesh.surface_count]
                .iter()
                .map(|&p| pose.transform_point(p)),
        );
    }
    out
}

/// Pushes skin vertices outward until every `sample` lies behind the skin by a fifth of the
/// `offset` (m): where a coarse skin's flat triangles cut across tightly curved tissue (a
/// fingertip pulp is 8 mm across), the sagitta is larger than the offset. The push spreads to
/// neighbouring vertices with a decay, so the skin swells smoothly instead of in facets.
fn enclose_tissue(mesh: &mut TriMesh, samples: &[DVec3], offset: f64) {
    /// Most a vertex moves in one pass (m).
    const MAX_PUSH: f64 = 0.5e-3;
    let margin = 0.2 * offset;
    let n = mesh.positions.len();
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); n];
    for t in &mesh.triangles {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            if !neighbours[a as usize].contains(&b) {
                neighbours[a as usize].push(b);
                neighbours[b as usize].push(a);
            }
        }
    }
    for _ in 0..10 {
        let mut normals = vec![DVec3::ZERO; n];
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
            let nrm = (b - a).cross(c - a);
            for &v in t {
                normals[v as usize] += nrm;
            }
        }
        let mut push = vec![0.0f64; n];
        let flat: Vec<[f32; 3]> = mesh
            .positions
            .iter()
            .map(|p| p.as_vec3().to_array())
            .collect();
        let indices: Vec<u32> = mesh.triangles.iter().flatten().copied().collect();
        for &q in samples {
            // Only a sample outside the skin (by its winding number: the nearest face alone
            // misjudges near edges) pushes the skin, and only the nearest triangle.
            if winding_number(&flat, &indices, q) >= 0.5 {
                continue;
            }
            let mut best = (f64::INFINITY, 0usize);
            for (i, t) in mesh.triangles.iter().enumerate() {
                let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
                let w = closest_on_triangle(q, a, b, c);
                let d = (a * w[0] + b * w[1] + c * w[2]).distance_squared(q);
                if d < best.0 {
                    best = (d, i);
                }
            }
            let need = (best.0.sqrt() + margin).min(MAX_PUSH);
            for &v in &mesh.triangles[best.1] {
                push[v as usize] = push[v as usize].max(need);
            }
        }
        if push.iter().all(|&p| p <= 0.0) {
            return;
        }
        for _ in 0..2 {
            let spread: Vec<f64> = (0..n)
                .map(|v| {
                    let around = neighbours[v]
                        .iter()
                        .map(|&w| push[w as usize])
                        .fold(0.0, f64::max);
                    push[v].max(0.5 * around)
                })
                .collect();
            push = spread;
        }
        for v in 0..n {
            mesh.positions[v] += normals[v].normalize_or_zero() * push[v];
        }
    }
}

impl SkinTemplate {
    /// Builds the rest skin of `model` for `config`: polygonise, simplify, bind to the bones.
    pub fn build(model: &HandModel, config: &SkinConfig) -> Result<Self, SkinError> {
        config.validate()?;
        let field = SkinField::at_rest(model, config.offset);
        let h = grid_step(config.triangles);
        let (lo, hi) = field.bounds(2.0 * h);
        let extent = (hi - lo) / h;
        let cells = (extent.x.max(1.0) * extent.y.max(1.0) * extent.z.max(1.0)).max(0.0);
        if cells.is_nan() || cells > MAX_SKIN_GRID_CELLS {
            return Err(SkinError::GridTooLarge { cells });
        }
        let mut mesh = marching_tetrahedra(|p| field.value(p), lo, hi, h);
        mesh.keep_largest_component();
        mesh.relax(3, |p| field.project(p));
        let mut mesh = decimate(&mesh, config.triangles, |p| field.project(p));
        mesh.fit_outward(|p| field.value(p));
        // Fine skins (edges under about 2 mm) have sagittas well under the offset.
        if config.triangles < 10_000 {
            enclose_tissue(&mut mesh, &tissue_samples(model), config.offset);
        }
        let influences = mesh
            .positions
            .iter()
            .map(|&p| bone_influence(&field, p))
            .collect();
        if model.side == Side::Left {
            mirror_points_z(&mut mesh.positions);
            reverse_winding(&mut mesh.triangles);
        }
        let indices: Vec<u32> = mesh.triangles.iter().flatten().copied().collect();
        let topology = check_topology(&indices, mesh.positions.len());
        if !topology.is_watertight_manifold() {
            return Err(SkinError::NotManifold(topology));
        }
        let mut rest_poses = vec![BonePose::default(); bone_layout(model).len()];
        pose_hand(model, &AngleTable::default(), &mut rest_poses);
        Ok(Self {
            rest: mesh.positions,
            indices,
            influences,
            rest_poses,
            offset: config.offset,
        })
    }

    /// A fresh deformable skin over this template.
    pub fn instance(self: &Arc<Self>) -> SkinSurface {
        SkinSurface::new(Arc::clone(self))
    }

    /// Signed volume enclosed by the rest skin (m³).
    pub fn rest_volume(&self) -> f64 {
        let tris: Vec<[u32; 3]> = self
            .indices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect();
        crate::tissue::enclosed_volume(&self.rest, &tris)
    }
}

/// Generalised winding number of the closed mesh at `p`: about 1 inside, 0 outside
/// (Jacobson et al. 2013), robust to the small self-overlaps a fist makes.
pub fn winding_number(positions: &[[f32; 3]], indices: &[u32], p: DVec3) -> f64 {
    let mut total = 0.0;
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]]
            .map(|i| glam::Vec3::from_array(positions[i as usize]).as_dvec3() - p);
        let (la, lb, lc) = (a.length(), b.length(), c.length());
        let num = a.dot(b.cross(c));
        let den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
        total += 2.0 * num.atan2(den);
    }
    total / (4.0 * std::f64::consts::PI)
}
