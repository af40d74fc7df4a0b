//! All soft tissue of one hand, and one simulation step of it (paper §3.2–3.4), as a short
//! pipeline of named stages; see [`TissueSystem::step`].

use bevy_platform::time::Instant;
use glam::DVec3;

use crate::anatomy::{HandModel, Side};
use crate::collision::{Collision, ContactSurface, bone_capsules};
use crate::geometry::{mirror_points_z, reverse_winding};
use crate::skeleton::{BoneId, BonePose, interpolate_poses, parent_index};

use super::config::{CollisionSchedule, TissueConfig, TissueStepOptions, TissueStepStats};
use super::deform::integrate;
use super::mesh::TissueMesh;
use super::part::TissuePart;
use super::schedule::Deformation;
use super::scratch::TissueScratch;
use super::shapes::tissue_shapes;

pub use crate::collision::MAX_COLLISION_SUBSTEPS;

/// Every soft-tissue mesh of a hand, and their collision surfaces.
pub struct TissueSystem {
    /// The meshes.
    pub parts: Vec<TissuePart>,
    /// Their collision surfaces, one per part in the same order.
    pub collision: Collision,
    /// Each bone's parent in the same layout, `None` for a bone on the hand frame.
    pub(super) parents: Vec<Option<usize>>,
    /// Buffers the step reuses.
    pub(super) scratch: TissueScratch,
    /// Deepest penetration the last step left (m).
    pub(super) last_penetration: f64,
    /// The bone poses the last full step ended at (empty before the first).
    pub(super) settled_poses: Vec<BonePose>,
    /// An object was added, removed or moved since the last full step.
    pub(crate) objects_changed: bool,
    /// Hand-frame box (m) the surfaces spanned over the last step, grown: objects outside it
    /// touch nothing (`TissueSystem::update_reach`).
    pub(crate) reach: (DVec3, DVec3),
    /// The last step was [`at_rest`](Self::at_rest): it changed nothing.
    pub(super) rested: bool,
    /// The step between [`begin_step`](Self::begin_step) and [`end_step`](Self::end_step).
    running: Option<RunningStep>,
}

/// A step under way: what its stages share.
struct RunningStep {
    /// Its length (s).
    dt: f64,
    options: TissueStepOptions,
    /// Its collision substeps.
    substeps: u32,
    /// Its statistics so far.
    stats: TissueStepStats,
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
            if config.inner_shell_attached {
                let surface = mesh.surface_count;
                mesh.attached[surface..].fill(true);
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
        let mut collision = Collision::new(surfaces);
        collision.bones = bone_capsules(model, layout);
        let parents = layout.iter().map(|id| parent_index(layout, *id)).collect();
        Self::assembled(parts, collision, parents)
    }

    /// A system of `parts` and their `collision` surfaces, whose bones have the `parents`
    /// given (each bone's parent in the pose list, `None` for a bone on the system's frame).
    pub(super) fn assembled(
        parts: Vec<TissuePart>,
        collision: Collision,
        parents: Vec<Option<usize>>,
    ) -> Self {
        Self {
            parts,
            collision,
            parents,
            scratch: TissueScratch::default(),
            last_penetration: 0.0,
            settled_poses: Vec::new(),
            objects_changed: false,
            reach: (DVec3::NEG_INFINITY, DVec3::INFINITY),
            rested: false,
            running: None,
        }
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
    /// 1. **sweep** ([`Collision::sweep`]): the surface pairs that can meet during the step,
    ///    each with enough collision substeps that none of its nodes moves more than the other
    ///    surface's layer thickness *relative to it* between two; the step takes the largest;
    /// 2. per substep, at the bone poses interpolated joint by joint: **collide** the pairs due
    ///    at it (hold resting contacts, detect, project onto separating planes); a mesh the
    ///    projections have dented by more than its layer thickness since it was last
    ///    integrated **deforms** up to that time;
    /// 3. **deform** every awake mesh up to the step's end, once: integrate its springs with
    ///    its contact nodes constrained to the surfaces they rest on, restore its volume, let it sleep once at rest;
    /// 4. **separate**: a last detect-and-project of every pair at the final poses, so the step
    ///    ends without interpenetration;
    /// 5. measure the displacement bound for the next step and the volume error, and list the
    ///    mesh pairs in contact ([`Collision::touching_pairs`]).
    ///
    /// Tissue follows its bone rigidly for free: each mesh lives in its bone's frame, and a
    /// mesh that touches nothing sleeps. So the cost follows contact, not finger speed; a
    /// step in which nothing can change (every mesh asleep, no bone moved, no object) does
    /// nothing.
    pub fn step(
        &mut self,
        previous: &[BonePose],
        poses: &[BonePose],
        dt: f64,
        options: &TissueStepOptions,
    ) -> TissueStepStats {
        let substeps = self.begin_step(previous, poses, dt, options);
        for s in 1..=substeps {
            self.collision_substep(s, previous, poses);
            self.deformation_substep(s);
        }
        self.end_step(previous, poses)
    }

    /// Stage 1 of [`step`](Self::step): plans a step of `dt` (s) from `previous` to `poses`:
    /// returns its collision substeps, each to be run by
    /// [`collision_substep`](Self::collision_substep) then
    /// [`deformation_substep`](Self::deformation_substep), before
    /// [`end_step`](Self::end_step); zero when nothing can change (the step is at rest).
    pub fn begin_step(
        &mut self,
        previous: &[BonePose],
        poses: &[BonePose],
        dt: f64,
        options: &TissueStepOptions,
    ) -> u32 {
        self.update_reach(previous, poses);
        self.pose_bone_obstacles(previous, poses);
        self.rested = self.at_rest(previous, poses);
        let mut stats = TissueStepStats::default();
        if self.rested {
            self.running = None;
            return 0;
        }
        for part in &mut self.parts {
            part.reattach();
            part.start.clone_from(&part.mesh.positions);
            part.integrated_to = 0.0;
            part.dent = 0.0;
            part.hold_forces_fresh = false;
        }
        self.collision.push_out_tries = options.schedule.push_out_tries();
        let start = Instant::now();
        let substeps = match options.schedule {
            CollisionSchedule::Swept => self.collision_substeps(previous, poses),
            CollisionSchedule::Global => self.rigid_substeps(previous, poses),
        };
        let substeps = substeps.max(self.object_substeps());
        stats.collision_substeps = substeps;
        stats.collision_us += start.elapsed().as_secs_f64() * 1e6;
        self.running = Some(RunningStep {
            dt,
            options: *options,
            substeps,
            stats,
        });
        substeps
    }

    /// Stage 2 of [`step`](Self::step), at substep `s` (1 to the count
    /// [`begin_step`](Self::begin_step) returned): collision at the bone poses interpolated
    /// joint by joint to that substep's time, of the surface pairs due at it (hold resting
    /// contacts, detect, project onto separating planes), and the objects last. Does nothing
    /// outside a step.
    pub fn collision_substep(&mut self, s: u32, previous: &[BonePose], poses: &[BonePose]) {
        let Some(mut run) = self.running.take() else {
            return;
        };
        let schedule = run.options.schedule;
        let t = s as f64 / run.substeps as f64;
        let mut interpolated = std::mem::take(&mut self.scratch.interpolated);
        self.interpolate(previous, poses, t, schedule.by_joint(), &mut interpolated);
        let start = Instant::now();
        schedule.select(&mut self.collision, s, run.substeps);
        self.collide(
            &interpolated,
            (t, run.dt, run.substeps),
            &run.options,
            &mut run.stats,
        );
        run.stats.collision_us += start.elapsed().as_secs_f64() * 1e6;
        self.scratch.interpolated = interpolated;
        self.running = Some(run);
    }

    /// Stage 3 of [`step`](Self::step), at substep `s`, after its collision: under the
    /// global schedule every awake mesh integrates the substep; under the swept one the
    /// meshes the projections have dented by more than their layer thickness integrate up to
    /// this substep, and at the last substep every awake mesh integrates to the step's end,
    /// once. Integration holds contact nodes on the surfaces they rest on, restores volume
    /// and lets a mesh at rest sleep. Does nothing outside a step.
    pub fn deformation_substep(&mut self, s: u32) {
        let Some(mut run) = self.running.take() else {
            return;
        };
        let t = s as f64 / run.substeps as f64;
        let start = Instant::now();
        match run.options.schedule.deformation(s, run.substeps) {
            Deformation::Substep => {
                let h = run.dt / run.substeps as f64;
                self.deform(t, run.dt, Some(h), &run.options, &mut run.stats);
            }
            Deformation::Dented => self.deform_dented(t, run.dt, &run.options, &mut run.stats),
            Deformation::ToEnd => self.deform(1.0, run.dt, None, &run.options, &mut run.stats),
        }
        run.stats.deformation_us += start.elapsed().as_secs_f64() * 1e6;
        self.running = Some(run);
    }

    /// Stage 4 of [`step`](Self::step): separates what the deformation left interpenetrating,
    /// lets the meshes at rest sleep, sums the loads on the objects, and returns the step's
    /// statistics (those of a step at rest when [`begin_step`](Self::begin_step) found it
    /// so).
    pub fn end_step(&mut self, previous: &[BonePose], poses: &[BonePose]) -> TissueStepStats {
        let Some(run) = self.running.take() else {
            return self.rest_stats(poses);
        };
        let RunningStep {
            dt,
            options,
            mut stats,
            ..
        } = run;
        let options = &options;
        let start = Instant::now();
        let (after, objects_us) = self.separate(poses, options);
        stats.max_penetration_after = after;
        stats.objects_us += objects_us;
        self.collision.update_touching();
        stats.collision_us += start.elapsed().as_secs_f64() * 1e6;
        let bones_still = previous == poses;
        for part in &mut self.parts {
            part.last_displacement = part
                .mesh
                .positions
                .iter()
                .zip(&part.start)
                .map(|(a, b)| a.distance(*b))
                .fold(0.0, f64::max);
            // A step that brought every node back to where it started, with the bones
            // still, is a rest however its contacts flickered within it (measured: two
            // nodes of a held fist's index pulp let go and pushed back 0.4 mm every step,
            // ending 1e-12 m from where they began, so the mesh never slept).
            // A free body sleeps only resting on something: at the top of a bounce it is
            // still for a moment too.
            let supported = !part.free || part.constraints.iter().any(|c| c.is_contact());
            if !part.sleeping
                && bones_still
                && supported
                && part.last_displacement <= options.sleep_speed * dt
                && part.mesh.volume_error() < options.volume_tolerance
            {
                part.sleeping = true;
                part.mesh.velocities.fill(DVec3::ZERO);
            }
        }
        self.sum_object_loads(poses);
        stats.object_contacts = self.collision.object_loads.iter().map(|o| o.contacts).sum();
        stats.held_contacts = self.held_contacts();
        stats.max_contact_force = self
            .parts
            .iter()
            .map(|p| p.net_contact_force().length())
            .fold(0.0, f64::max);
        stats.max_volume_error = self
            .parts
            .iter()
            .map(|p| p.mesh.volume_error())
            .fold(0.0, f64::max);
        self.last_penetration = stats.max_penetration_after;
        self.settled_poses.clear();
        self.settled_poses.extend_from_slice(poses);
        self.objects_changed = false;
        stats
    }

    /// Whether the last step changed nothing (see [`step`](Self::step)): every node, contact
    /// and contact force is as the step before left it.
    pub fn last_step_rested(&self) -> bool {
        self.rested
    }

    /// Nothing can change this step: every mesh sleeps, the bones stand where the last full
    /// step left them (a hand placed by hand, not stepped there, is collided), the last step
    /// left no penetration, and no object was added, removed or moved since. A held fist or
    /// a held grasp then costs nothing; before, a fist spent 100 µs a step syncing and testing
    /// every pair.
    pub(super) fn at_rest(&self, previous: &[BonePose], poses: &[BonePose]) -> bool {
        !self.objects_changed
            && self.last_penetration == 0.0
            && previous == poses
            && self.settled_poses == poses
            && self.parts.iter().all(|p| p.sleeping)
    }

    /// The bone poses at fraction `t` of a step from `previous` to `poses`, into `out`
    /// ([`interpolate_poses`]).
    pub(super) fn interpolate(
        &self,
        previous: &[BonePose],
        poses: &[BonePose],
        t: f64,
        by_joint: bool,
        out: &mut Vec<BonePose>,
    ) {
        interpolate_poses(&self.parents, previous, poses, t, by_joint, out);
    }

    /// Stage: the meshes' surfaces at `poses`, for collision: those in a selected pair or
    /// resting on another (`all`: every one).
    pub(super) fn sync(&mut self, poses: &[BonePose], all: bool) {
        let collision = &mut self.collision;
        for (i, part) in self.parts.iter().enumerate() {
            let wanted = all || collision.is_selected(i);
            let Some(surface) = collision.surfaces.get_mut(i) else {
                break;
            };
            if !wanted && !surface.has_resting_contacts() {
                continue;
            }
            let m = &part.mesh;
            surface.sync(&m.positions[..m.surface_count], &m.triangles, poses);
        }
    }

    /// Stage: collision at one substep's `poses`, of the selected pairs. Pins the attached
    /// nodes, keeps the resting contacts that still hold, then detects and projects until
    /// nothing penetrates.
    pub(super) fn collide(
        &mut self,
        poses: &[BonePose],
        (t, dt, substeps): (f64, f64, u32),
        options: &TissueStepOptions,
        stats: &mut TissueStepStats,
    ) {
        for part in &mut self.parts {
            part.attach_only();
        }
        let lazy = options.schedule.lazy();
        self.sync(poses, !lazy);
        self.hold_contacts(poses, lazy, options.contact_model);
        if self.collision.any_selected() {
            self.collide_tissue(poses, options, stats);
        }
        // Objects last: a rigid object does not give, so its contacts win; they hold their
        // nodes to where they will be when the next integration ends.
        let ahead = options.schedule.next_integration(t, dt, substeps);
        if self.touches_objects() {
            let start = Instant::now();
            let deepest = self.touch_objects(poses, t, Some(ahead));
            stats.objects_us += start.elapsed().as_secs_f64() * 1e6;
            stats.max_penetration_before = stats.max_penetration_before.max(deepest);
        }
    }

    /// Detect-and-project passes between the selected tissue surface pairs.
    pub(super) fn collide_tissue(
        &mut self,
        poses: &[BonePose],
        options: &TissueStepOptions,
        stats: &mut TissueStepStats,
    ) {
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
            self.resolve(poses, options.contact_model);
        }
    }

    /// Stage, between substeps: integrates up to fraction `t` of the step of `dt` (s) each
    /// awake mesh the projections have dented by more than its layer thickness since it was
    /// last integrated, so its springs answer the push before the next substep pushes again.
    pub(super) fn deform_dented(
        &mut self,
        t: f64,
        dt: f64,
        options: &TissueStepOptions,
        stats: &mut TissueStepStats,
    ) {
        for (part, surface) in self.parts.iter_mut().zip(&self.collision.surfaces) {
            if part.sleeping || part.dent <= surface.layer.thickness {
                continue;
            }
            let h = (t - part.integrated_to) * dt;
            integrate(part, h, options, &mut self.scratch.deform, stats);
            part.integrated_to = t;
            part.dent = 0.0;
        }
    }

    /// Stage: deformation up to fraction `t` of the step of `dt` (s), or by exactly `fixed`
    /// (s): integrate every awake mesh under its node constraints, restore its volume, and
    /// let it sleep once at rest.
    pub(super) fn deform(
        &mut self,
        t: f64,
        dt: f64,
        fixed: Option<f64>,
        options: &TissueStepOptions,
        stats: &mut TissueStepStats,
    ) {
        for part in &mut self.parts {
            if part.sleeping {
                // At rest there is nothing to integrate: its time passes.
                part.integrated_to = t;
                continue;
            }
            let h = fixed.unwrap_or((t - part.integrated_to) * dt);
            if h > 0.0 {
                integrate(part, h, options, &mut self.scratch.deform, stats);
            }
            part.integrated_to = t;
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
}
