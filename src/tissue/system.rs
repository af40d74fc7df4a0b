//! All soft tissue of one hand, and one simulation step of it (paper §3.2–3.4), as a short
//! pipeline of named stages; see [`TissueSystem::step`].

use bevy_platform::time::Instant;
use glam::{DQuat, DVec3};

use crate::anatomy::{HandModel, Side};
use crate::collision::{Collision, ContactSurface, Hold};
use crate::geometry::{mirror_points_z, reverse_winding};
use crate::skeleton::{BoneId, BonePose, pose_of};

use super::config::{TissueConfig, TissueStepOptions, TissueStepStats};
use super::integrate::{IntegratorWorkspace, substep};
use super::mesh::TissueMesh;
use super::part::TissuePart;
use super::shapes::tissue_shapes;
use super::springs::{spring_forces, stiffest_mode};
use super::volume::VolumeWorkspace;

/// Most collision substeps per step: enough for a joint to swing its full range in one step.
pub const MAX_COLLISION_SUBSTEPS: u32 = 256;

/// Every soft-tissue mesh of a hand, and their collision surfaces.
pub struct TissueSystem {
    /// The meshes.
    pub parts: Vec<TissuePart>,
    /// Their collision surfaces, one per part in the same order.
    pub collision: Collision,
    integrator_ws: IntegratorWorkspace,
    volume_ws: VolumeWorkspace,
    mode_scratch: Vec<(f64, f64)>,
    /// Bone poses of the current collision substep, reused.
    interpolated: Vec<BonePose>,
    /// Spring forces of one part, for the contact release test (N).
    forces: Vec<DVec3>,
}

fn interpolate(a: &BonePose, b: &BonePose, s: f64) -> BonePose {
    BonePose {
        rotation: DQuat::slerp(a.rotation, b.rotation, s),
        translation: a.translation.lerp(b.translation, s),
    }
}

fn mirror(mesh: &mut TissueMesh) {
    mirror_points_z(mesh.positions.iter_mut().chain(mesh.rest.iter_mut()));
    reverse_winding(&mut mesh.triangles);
}

impl TissueSystem {
    /// Tissue for `model`, with bones indexed as in `layout` ([`crate::skeleton::bone_layout`]).
    pub fn for_hand(model: &HandModel, layout: &[BoneId], config: &TissueConfig) -> Self {
        let mut parts = Vec::new();
        let mut surfaces = Vec::new();
        for shape in tissue_shapes(model, layout, config) {
            let mut mesh = TissueMesh::ellipsoid(&shape.spec, &config.material);
            if model.side == Side::Left {
                mirror(&mut mesh);
            }
            surfaces.push(ContactSurface::new(
                shape.bone,
                &mesh.positions,
                &mesh.rest,
                mesh.surface_count,
                &mesh.triangles,
            ));
            parts.push(TissuePart::new(shape.bone, shape.id, mesh));
        }
        Self {
            parts,
            collision: Collision::new(surfaces),
            integrator_ws: IntegratorWorkspace::default(),
            volume_ws: VolumeWorkspace::default(),
            mode_scratch: Vec::new(),
            interpolated: Vec::new(),
            forces: Vec::new(),
        }
    }

    /// Total nodes.
    pub fn node_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.node_count()).sum()
    }

    /// Total springs.
    pub fn spring_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.springs.len()).sum()
    }

    /// Mechanical energy of all tissue relative to its bones (J): kinetic energy of the node
    /// velocities in the bone frames plus the potential energy of the springs.
    pub fn energy(&self) -> f64 {
        let mut e = 0.0;
        for part in &self.parts {
            let m = &part.mesh;
            for (v, &mass) in m.velocities.iter().zip(&m.masses) {
                e += 0.5 * mass * v.length_squared();
            }
            for s in &m.springs {
                let l = m.positions[s.a as usize].distance(m.positions[s.b as usize]);
                e += 0.5 * s.stiffness * (l - s.rest_length).powi(2);
            }
        }
        e
    }

    /// Wakes every mesh, so the next step integrates them all (for measurements).
    pub fn wake(&mut self) {
        for p in &mut self.parts {
            p.sleeping = false;
        }
    }

    /// One step of `dt` (s) from the bone poses `previous` to `poses` (hand frame, in
    /// [`crate::skeleton::bone_layout`] order). The stages:
    ///
    /// 1. [`collision substeps`](Self::collision_substeps): enough that no surface node moves
    ///    more than its layer thickness in one;
    /// 2. per substep, at the bone poses interpolated to it: **collide** (hold resting
    ///    contacts, detect, project onto separating planes) and **deform** (integrate the
    ///    springs of awake meshes with contact nodes pinned, restore the volume, sleep);
    /// 3. **separate**: a last detect-and-project at the final poses, so the step ends
    ///    without interpenetration;
    /// 4. measure the displacement bound for the next step and the volume error, and list the
    ///    mesh pairs in contact ([`Collision::touching_pairs`]).
    ///
    /// Tissue follows its bone rigidly for free: each mesh lives in its bone's frame.
    pub fn step(
        &mut self,
        previous: &[BonePose],
        poses: &[BonePose],
        dt: f64,
        options: &TissueStepOptions,
    ) -> TissueStepStats {
        let mut stats = TissueStepStats::default();
        let substeps = self.collision_substeps(previous, poses);
        stats.collision_substeps = substeps;
        let h = dt / substeps as f64;
        for part in &mut self.parts {
            part.reattach();
            part.start.clone_from(&part.mesh.positions);
        }
        let mut interpolated = std::mem::take(&mut self.interpolated);
        interpolated.clear();
        interpolated.extend_from_slice(poses);
        for s in 1..=substeps {
            let t = s as f64 / substeps as f64;
            for (k, p) in interpolated.iter_mut().enumerate() {
                *p = match previous.get(k) {
                    Some(a) => interpolate(a, &poses[k], t),
                    None => poses[k],
                };
            }
            let start = Instant::now();
            self.collide(&interpolated, options, &mut stats);
            stats.collision_us += start.elapsed().as_secs_f64() * 1e6;
            let start = Instant::now();
            self.deform(h, options, &mut stats);
            stats.deformation_us += start.elapsed().as_secs_f64() * 1e6;
        }
        self.interpolated = interpolated;
        stats.max_penetration_after = self.separate(poses, options);
        self.collision.update_touching();
        for part in &mut self.parts {
            part.last_displacement = part
                .mesh
                .positions
                .iter()
                .zip(&part.start)
                .map(|(a, b)| a.distance(*b))
                .fold(0.0, f64::max);
        }
        stats.max_volume_error = self
            .parts
            .iter()
            .map(|p| p.mesh.volume_error())
            .fold(0.0, f64::max);
        stats
    }

    /// Collision substeps for a step from `previous` to `poses`: so that no surface node moves
    /// more than its layer thickness in one, counting its bone's rigid motion and, for an awake
    /// mesh, the last step's deformation.
    pub fn collision_substeps(&self, previous: &[BonePose], poses: &[BonePose]) -> u32 {
        let mut ratio: f64 = 1.0;
        for (part, surface) in self.parts.iter().zip(&self.collision.surfaces) {
            let (a, b) = (pose_of(previous, part.bone), pose_of(poses, part.bone));
            let layer = &surface.layer;
            let reach = layer.bounds.0.length().max(layer.bounds.1.length());
            let angle = (a.rotation.inverse() * b.rotation).to_axis_angle().1.abs();
            let rigid = (b.translation - a.translation).length() + angle * reach;
            // Deformation this step is bounded by the last step's: tissue moves smoothly at the
            // scale of a step, its fast modes only jitter in place.
            let deform = if part.sleeping {
                0.0
            } else {
                part.last_displacement
            };
            ratio = ratio.max((rigid + deform) / layer.thickness);
        }
        (ratio.ceil() as u32).clamp(1, MAX_COLLISION_SUBSTEPS)
    }

    /// Stage: the meshes' surfaces at `poses`, for collision.
    fn sync(&mut self, poses: &[BonePose]) {
        for (part, surface) in self.parts.iter().zip(&mut self.collision.surfaces) {
            let m = &part.mesh;
            surface.sync(&m.positions[..m.surface_count], &m.triangles, poses);
        }
    }

    /// Stage: collision at one substep's `poses`. Pins the attached nodes, keeps the resting
    /// contacts that still hold, then detects and projects until nothing penetrates.
    fn collide(
        &mut self,
        poses: &[BonePose],
        options: &TissueStepOptions,
        stats: &mut TissueStepStats,
    ) {
        for part in &mut self.parts {
            part.pinned.clone_from(&part.mesh.attached);
        }
        self.sync(poses);
        self.hold_contacts(poses);
        for pass in 0..options.collision_passes.max(1) {
            let found = self.collision.detect(poses);
            if pass == 0 {
                stats.max_penetration_before = stats.max_penetration_before.max(found.deepest);
                stats.contacts = stats.contacts.max(found.contacts);
                stats.pairs_tested = stats.pairs_tested.max(found.pairs);
            }
            if found.contacts == 0 {
                break;
            }
            self.resolve(poses);
        }
    }

    /// Applies the collision's verdict on each resting contact: a held node is pinned and
    /// stopped, a released one wakes its mesh.
    fn hold_contacts(&mut self, poses: &[BonePose]) {
        let Self {
            parts,
            collision,
            forces,
            ..
        } = self;
        for (a, part) in parts.iter_mut().enumerate() {
            if !collision.surfaces[a].has_resting_contacts() {
                continue;
            }
            // A sleeping mesh's springs are at rest: only an awake one can pull a node off.
            let forces = (!part.sleeping).then(|| {
                let m = &part.mesh;
                forces.resize(m.node_count(), DVec3::ZERO);
                spring_forces(m, &m.positions, &m.velocities, forces);
                &forces[..]
            });
            collision.hold(a, poses, forces, |i, verdict| match verdict {
                Hold::Held => {
                    part.pinned[i] = true;
                    part.mesh.velocities[i] = DVec3::ZERO;
                }
                Hold::Released => part.sleeping = false,
            });
        }
    }

    /// Projects the detected contacts and moves, stops and pins their nodes.
    fn resolve(&mut self, poses: &[BonePose]) {
        self.collision.resolve(poses);
        for p in self.collision.projections() {
            let part = &mut self.parts[p.surface];
            part.mesh.positions[p.node] = p.local;
            part.mesh.velocities[p.node] = DVec3::ZERO;
            part.pinned[p.node] = true;
            if p.wakes {
                part.sleeping = false;
            }
        }
    }

    /// Stage: deformation over one collision substep of `h` (s): integrate every awake mesh
    /// with its pinned nodes held, restore its volume, and let it sleep once at rest.
    fn deform(&mut self, h: f64, options: &TissueStepOptions, stats: &mut TissueStepStats) {
        for part in &mut self.parts {
            if part.sleeping {
                continue;
            }
            let steps = if options.substeps > 0 {
                options.substeps
            } else {
                let (w2, g) = stiffest_mode(&part.mesh, &mut self.mode_scratch);
                let stable = options.integrator.stable_step(w2, g);
                ((h / stable).ceil() as u32).max(1)
            };
            stats.integration_substeps = stats.integration_substeps.max(steps);
            let hs = h / steps as f64;
            for _ in 0..steps {
                substep(
                    &mut part.mesh,
                    &part.pinned,
                    options.integrator,
                    hs,
                    &mut self.integrator_ws,
                );
            }
            part.restore_free_volume(options, h, &mut self.volume_ws);
            stats.nodes_integrated += part.mesh.node_count();
            // Resting contacts are held by `hold_contacts`, so a mesh pressed against
            // another may sleep too: it wakes when a contact moves it or lets it go. It
            // sleeps only at its rest volume, which nothing restores while it sleeps.
            let moving = part
                .mesh
                .velocities
                .iter()
                .any(|v| v.length() > options.sleep_speed);
            if !moving && part.mesh.volume_error() < options.volume_tolerance {
                part.sleeping = true;
            }
        }
    }

    /// Stage: deformation and the volume projection moved free nodes near a contact; project
    /// once more at the final `poses` so the step ends without interpenetration. Returns the
    /// deepest penetration left (m).
    fn separate(&mut self, poses: &[BonePose], options: &TissueStepOptions) -> f64 {
        self.sync(poses);
        let mut after = 0.0;
        for _ in 0..options.collision_passes.max(1) {
            let found = self.collision.detect(poses);
            after = found.deepest;
            if found.contacts == 0 {
                break;
            }
            self.resolve(poses);
            // This projection answers the contact projection, not an integration step: it
            // changes no velocity.
            for part in self.parts.iter_mut().filter(|p| !p.sleeping) {
                part.restore_free_volume(options, 0.0, &mut self.volume_ws);
            }
            self.sync(poses);
            after = self.collision.detect(poses).deepest;
        }
        for _ in 0..options.collision_passes.max(1) {
            if after <= 0.0 {
                break;
            }
            // Last projections without volume correction: contacts win over volume.
            self.resolve(poses);
            self.sync(poses);
            after = self.collision.detect(poses).deepest;
        }
        after
    }
}
