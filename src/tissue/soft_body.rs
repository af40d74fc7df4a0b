//! Free soft bodies: a mass-spring ball attached to no bone, built and stepped with the
//! tissue's own machinery (springs, pressure, volume projection, the implicit solve, the
//! collision layers), so the scene's rigid objects and the hand's pulps can squeeze it and it
//! springs back when released (flexible objects without avian). It lives in the
//! hand frame and falls under the simulation's gravity when that is on
//! ([`set_soft_body_gravity`](TissueSystem::set_soft_body_gravity)).

use glam::DVec3;

use super::constraint::NodeConstraint;
use super::mesh::{EllipsoidSpec, TissueMaterial, TissueMesh};
use super::part::TissuePart;
use super::system::TissueSystem;
use super::validate::TissueError;
use crate::collision::ContactSurface;
use crate::contact::NO_CONTACT;

/// A soft ball to add to a hand's tissue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoftBodySpec {
    /// Centre in the hand frame (m).
    pub centre: DVec3,
    /// Radius (m).
    pub radius: f64,
    /// Its material; `septum_stiffness` must be 0 (a septum ties a node to a bone it does not
    /// have).
    pub material: TissueMaterial,
    /// Latitude rings between the poles of each of its two shells (≥ 3).
    pub rings: usize,
    /// Nodes around each ring (≥ 3).
    pub segments: usize,
}

impl Default for SoftBodySpec {
    /// A 40 mm ball of the tissue's default material, 10 rings of 14 nodes.
    fn default() -> Self {
        Self {
            centre: DVec3::ZERO,
            radius: 0.02,
            material: TissueMaterial::default(),
            rings: 10,
            segments: 14,
        }
    }
}

impl SoftBodySpec {
    /// Checks the spec: a finite centre, a radius > 0 m, at least 3 rings and segments, a
    /// valid material without septa.
    pub fn validate(&self) -> Result<(), TissueError> {
        let bad = |field, value: f64, rule| Err(TissueError::SoftBody { field, value, rule });
        for (field, value) in [
            ("centre.x", self.centre.x),
            ("centre.y", self.centre.y),
            ("centre.z", self.centre.z),
        ] {
            if !value.is_finite() {
                return bad(field, value, "finite (m)");
            }
        }
        if !(self.radius.is_finite() && self.radius > 0.0) {
            return bad("radius", self.radius, "finite and > 0 m");
        }
        if self.rings < 3 {
            return bad("rings", self.rings as f64, "an integer ≥ 3");
        }
        if self.segments < 3 {
            return bad("segments", self.segments as f64, "an integer ≥ 3");
        }
        self.material.validate()?;
        if self.material.septum_stiffness != 0.0 {
            return bad(
                "material.septum_stiffness",
                self.material.septum_stiffness,
                "0 (a free body has no bone to tie its nodes to)",
            );
        }
        Ok(())
    }
}

impl TissueSystem {
    /// Adds a free soft ball; returns its part index. A spec that does not validate is an
    /// error naming the field, and nothing is added. The skin never anchors on it, and it is
    /// left out of [`deepest_dent`](Self::deepest_dent) (it moves as a whole).
    pub fn add_soft_body(&mut self, spec: &SoftBodySpec) -> Result<usize, TissueError> {
        spec.validate()?;
        let shape = EllipsoidSpec {
            centre: spec.centre,
            radii: DVec3::splat(spec.radius),
            rings: spec.rings,
            segments: spec.segments,
            // No node is attached: it has no bone.
            attach_above_y: f64::INFINITY,
        };
        let mesh = TissueMesh::ellipsoid(&shape, &spec.material);
        mesh.validate()?;
        self.collision.surfaces.push(ContactSurface::new(
            None,
            &mesh.positions,
            &mesh.rest,
            mesh.surface_count,
            &mesh.triangles,
        ));
        let mut part = TissuePart::new(None, None, mesh);
        part.free = true;
        // Awake: under gravity it must fall; it sleeps only resting on something.
        part.sleeping = false;
        self.parts.push(part);
        self.collision.select_all();
        self.objects_changed = true;
        Ok(self.parts.len() - 1)
    }

    /// Removes the free soft body of part `k`; the parts after it move down one index.
    /// Returns whether there was one (a part that is the hand's own tissue is never removed).
    /// Nodes of other meshes that rested on it let go.
    pub fn remove_soft_body(&mut self, k: usize) -> bool {
        if !self.parts.get(k).is_some_and(|p| p.free) || k >= self.collision.surfaces.len() {
            return false;
        }
        self.parts.remove(k);
        self.collision.surfaces.remove(k);
        for (surface, part) in self.collision.surfaces.iter_mut().zip(&mut self.parts) {
            for (i, with) in surface.resting.with.iter_mut().enumerate() {
                if *with == NO_CONTACT {
                    continue;
                }
                match (*with as usize).cmp(&k) {
                    std::cmp::Ordering::Equal => {
                        *with = NO_CONTACT;
                        if let Some(c) = part.constraints.get_mut(i) {
                            *c = NodeConstraint::attachment(part.mesh.attached[i]);
                        }
                        part.sleeping = false;
                    }
                    std::cmp::Ordering::Greater => *with -= 1,
                    std::cmp::Ordering::Less => {}
                }
            }
        }
        self.collision.select_all();
        self.objects_changed = true;
        true
    }

    /// Sets the gravity (m/s², hand frame) every free soft body feels; zero for none.
    pub fn set_soft_body_gravity(&mut self, gravity: DVec3) {
        for part in self.parts.iter_mut().filter(|p| p.free) {
            if part.mesh.body_acceleration != gravity {
                part.mesh.body_acceleration = gravity;
                part.sleeping = false;
            }
        }
    }

    /// The centre of mass of part `k` (m, hand frame for a free body), if it exists.
    pub fn part_centre(&self, k: usize) -> Option<DVec3> {
        let m = &self.parts.get(k)?.mesh;
        let total: f64 = m.masses.iter().sum();
        let weighted = m
            .positions
            .iter()
            .zip(&m.masses)
            .fold(DVec3::ZERO, |s, (p, w)| s + *p * *w);
        Some(weighted / total)
    }
}
