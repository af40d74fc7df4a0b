//! The prism layer of one mesh with its bounding-volume tree (parry3d's `Bvh`), kept in the
//! mesh's own (bone) frame: rigid bone motion never degrades the tree, so a refit per step
//! is enough and a rebuild happens only when deformation has grown the tree.

use glam::DVec3;
use parry3d::bounding_volume::Aabb;
use parry3d::math::Vector;
use parry3d::partitioning::{Bvh, BvhBuildStrategy, BvhWorkspace};

use super::prism::Prism;

/// Padding of every box (m), so f32 rounding never drops a candidate.
const PAD: f64 = 1e-6;

fn aabb(lo: DVec3, hi: DVec3) -> Aabb {
    let lo = lo - DVec3::splat(PAD);
    let hi = hi + DVec3::splat(PAD);
    Aabb::new(
        Vector::new(lo.x as f32, lo.y as f32, lo.z as f32),
        Vector::new(hi.x as f32, hi.y as f32, hi.z as f32),
    )
}

fn root_volume(bvh: &Bvh) -> f64 {
    if bvh.is_empty() {
        return 0.0;
    }
    let r = bvh.root_aabb();
    let e = r.maxs - r.mins;
    (e.x as f64) * (e.y as f64) * (e.z as f64)
}

/// The prisms of one mesh and the tree over them.
pub struct CollisionLayer {
    /// Inward offset of the second layer (m): no node may move further in one step.
    pub thickness: f64,
    prisms: Vec<Prism>,
    bvh: Bvh,
    workspace: BvhWorkspace,
    built_volume: f64,
    /// Times the tree was rebuilt because refits had degraded it.
    pub rebuilds: u32,
    /// Local-frame bounds of all prisms (m).
    pub bounds: (DVec3, DVec3),
}

impl CollisionLayer {
    /// Builds the prisms and the tree for a surface: `positions` of its nodes (m, bone frame),
    /// its outward-wound `triangles` and its unit vertex `normals`.
    pub fn new(
        positions: &[DVec3],
        triangles: &[[u32; 3]],
        normals: &[DVec3],
        thickness: f64,
    ) -> Self {
        let mut layer = Self {
            thickness,
            prisms: Vec::with_capacity(triangles.len()),
            bvh: Bvh::new(),
            workspace: BvhWorkspace::default(),
            built_volume: 0.0,
            rebuilds: 0,
            bounds: (DVec3::ZERO, DVec3::ZERO),
        };
        layer.compute_prisms(positions, triangles, normals);
        layer.rebuild();
        layer.rebuilds = 0;
        layer
    }

    fn compute_prisms(&mut self, positions: &[DVec3], triangles: &[[u32; 3]], normals: &[DVec3]) {
        self.prisms.clear();
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for t in triangles {
            let top = t.map(|i| positions[i as usize]);
            let bottom = t.map(|i| positions[i as usize] - normals[i as usize] * self.thickness);
            let prism = Prism { top, bottom };
            let (a, b) = prism.bounds();
            lo = lo.min(a);
            hi = hi.max(b);
            self.prisms.push(prism);
        }
        self.bounds = (lo, hi);
    }

    fn rebuild(&mut self) {
        let boxes: Vec<Aabb> = self
            .prisms
            .iter()
            .map(|p| {
                let (lo, hi) = p.bounds();
                aabb(lo, hi)
            })
            .collect();
        self.bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
        self.built_volume = root_volume(&self.bvh);
        self.rebuilds += 1;
    }

    /// Recomputes the prisms for the deformed surface and refits the tree; rebuilds it if the
    /// root box has grown past twice its size at the last build.
    pub fn update(&mut self, positions: &[DVec3], triangles: &[[u32; 3]], normals: &[DVec3]) {
        let leaves = self.prisms.len();
        self.compute_prisms(positions, triangles, normals);
        if self.prisms.len() != leaves {
            // A different mesh: the tree's leaves do not match the prisms.
            self.rebuild();
            return;
        }
        for (i, p) in self.prisms.iter().enumerate() {
            let (lo, hi) = p.bounds();
            self.bvh
                .insert_or_update_partially(aabb(lo, hi), i as u32, 0.0);
        }
        self.bvh.refit(&mut self.workspace);
        if root_volume(&self.bvh) > 2.0 * self.built_volume {
            self.rebuild();
        }
    }

    /// The deepest penetration (m) of the local-frame point `p` into this mesh's prisms, with
    /// the prism's outward normal, or `None` if it lies in none.
    ///
    /// Only prisms that face `facing` (the node's own outward normal, this frame; zero for
    /// any) count: a prism whose normal agrees with it lies behind the node's own surface.
    /// Where a pulp is crushed thinner than its layer the prisms of its two sides overlap,
    /// and a node resting on one side sits inside the other side's prisms; pushed out of
    /// those it is pushed back in by the first (a node of the saturated run stayed
    /// 0.12 mm deep through every pass).
    pub fn penetration(&self, p: DVec3, facing: DVec3) -> Option<(f64, DVec3)> {
        let q = aabb(p, p);
        let mut best: Option<(f64, DVec3)> = None;
        for leaf in self.bvh.intersect_aabb(&q) {
            let prism = &self.prisms[leaf as usize];
            if prism.normal().dot(facing) <= 0.0 && prism.contains(p) {
                let d = prism.depth(p).max(0.0);
                if best.is_none_or(|(b, _)| d > b) {
                    best = Some((d, prism.normal()));
                }
            }
        }
        best
    }
}
