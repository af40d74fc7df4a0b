//! The tissue against the scene's rigid objects: a surface node found inside an object is put
//! on its surface and held there by a contact constraint with Coulomb friction, let go when
//! its contact force would pull, and the forces the contacts take are summed into the load
//! the hand puts on each object.

use glam::DVec3;
use parry3d::shape::SharedShape;

use crate::anatomy::Digit;
use crate::collision::{Collision, overlap};
use crate::contact::{
    BONE_STICK_STIFFNESS, BoneSite, CONTACT_MARGIN, ContactObject, ObjectAt, ObjectError,
    ObjectLoad, ObjectPush, Obstacle,
};
use crate::skeleton::{BoneId, BonePose};

use super::constraint::NodeConstraint;
use super::system::TissueSystem;

/// Depth (m) below which a node on an object's surface touches it rather than penetrates: the
/// object is queried in f32 (parry), about 1e-8 m at hand scale.
const TOUCHING: f64 = 1e-7;

/// A point of an object moves at most this far from its origin for the substep count (m):
/// the hand's size, so a half-space's infinite extent does not count.
const REACH: f64 = 0.3;

/// How far (m) beyond the surfaces' box of the last step an object counts as near: the most
/// a surface moves in a step before it is stepped again (a bone must move for the tissue to
/// wake, and the box is taken afresh then), with room to spare.
const REACH_MARGIN: f64 = 0.02;

impl TissueSystem {
    /// Adds a rigid object for the tissue to touch; returns its index.
    pub fn add_object(&mut self, object: ContactObject) -> usize {
        self.collision.objects.push(object);
        self.collision.object_loads.push(ObjectLoad::default());
        self.objects_changed = true;
        self.collision.objects.len() - 1
    }

    /// The objects, in the order they were added.
    pub fn objects(&self) -> &[ContactObject] {
        &self.collision.objects
    }

    /// The hand's load on each object over the last step, in the order of
    /// [`objects`](Self::objects).
    pub fn object_loads(&self) -> &[ObjectLoad] {
        &self.collision.object_loads
    }

    /// The pushes the hand's tissue nodes and bones put on the objects over the last step,
    /// each where it acts: per object they sum to its [`object_loads`](Self::object_loads)
    /// force.
    pub fn object_pushes(&self) -> &[ObjectPush] {
        &self.collision.object_pushes
    }

    /// Moves object `k` to `pose` (hand frame) by the end of the next step. An unknown index
    /// or a non-finite pose is an error and nothing moves.
    pub fn move_object(&mut self, k: usize, pose: BonePose) -> Result<(), ObjectError> {
        match self.collision.objects.get_mut(k) {
            Some(object) if object.pose == pose => Ok(()),
            Some(object) => {
                object.set_pose(pose)?;
                // A far object's motion changes nothing: the tissue may go on resting.
                if Self::can_reach(self.reach, object) {
                    self.objects_changed = true;
                }
                Ok(())
            }
            None => Err(ObjectError::Pose {
                field: "object index",
                value: k as f64,
            }),
        }
    }

    /// Gives object `k` a new shape by the next step (a body that deforms). An unknown index
    /// or a degenerate shape is an error and the object keeps its shape.
    pub fn reshape_object(&mut self, k: usize, shape: SharedShape) -> Result<(), ObjectError> {
        let Some(object) = self.collision.objects.get_mut(k) else {
            return Err(ObjectError::Pose {
                field: "object index",
                value: k as f64,
            });
        };
        object.set_shape(shape)?;
        if Self::can_reach(self.reach, object) {
            self.objects_changed = true;
        }
        Ok(())
    }

    /// Removes object `k` (later objects move down one index) and lets go of every contact
    /// with it.
    pub fn remove_object(&mut self, k: usize) -> Option<ContactObject> {
        if k >= self.collision.objects.len() {
            return None;
        }
        for (surface, part) in self.collision.surfaces.iter_mut().zip(&mut self.parts) {
            for with in &mut surface.on_objects.with {
                match *with {
                    Some(Obstacle::Object(j)) if j == k => {
                        *with = None;
                        part.sleeping = false;
                    }
                    Some(Obstacle::Object(j)) if j > k => *with = Some(Obstacle::Object(j - 1)),
                    _ => {}
                }
            }
        }
        self.objects_changed = true;
        if k < self.collision.object_loads.len() {
            self.collision.object_loads.remove(k);
        }
        Some(self.collision.objects.remove(k))
    }

    /// Takes the hand-frame box (m) the surfaces span at the bones' poses at the step's start
    /// and end, grown by [`REACH_MARGIN`]: an object outside it can touch nothing this step.
    pub(crate) fn update_reach(&mut self, previous: &[BonePose], poses: &[BonePose]) {
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for surface in &self.collision.surfaces {
            for at in [previous, poses] {
                let (a, b) = surface.world_box(&surface.pose(at));
                lo = lo.min(a);
                hi = hi.max(b);
            }
        }
        self.reach = (
            lo - DVec3::splat(REACH_MARGIN),
            hi + DVec3::splat(REACH_MARGIN),
        );
    }

    /// Whether `object`'s swept box over the step meets the surfaces' box of the last step.
    fn can_reach(reach: (DVec3, DVec3), object: &ContactObject) -> bool {
        let (a, b) = object.swept_box();
        a.cmple(reach.1).all() && b.cmpge(reach.0).all()
    }

    /// Largest distance (m) an object that can reach the tissue this step moves over it, for
    /// the collision substeps. An object clear of the surfaces' box touches nothing, however
    /// fast it moves: without this a ball falling past the hand at 2 m/s substepped the whole
    /// tissue 20-fold.
    pub(crate) fn object_travel(&self) -> f64 {
        self.collision
            .objects
            .iter()
            .filter(|o| Self::can_reach(self.reach, o))
            .map(|o| o.travel(REACH))
            .fold(0.0, f64::max)
    }

    /// Stage, at fraction `t` of the step with the bones at `poses`: every surface node inside
    /// an object goes onto its surface and starts resting on it. With `hold = Some((t_end,
    /// h))`, the next integration lasts `h` (s) and ends at fraction `t_end`, and every resting
    /// node is constrained to the object (sticking or sliding, with Coulomb friction) at
    /// where the object will be then, or let go: so a node on a moving object moves with it,
    /// instead of standing still against its own neighbours while the object is projected
    /// through it. Returns the deepest penetration found (m) and records the deepest push in
    /// each part's dent.
    pub(crate) fn touch_objects(
        &mut self,
        poses: &[BonePose],
        t: f64,
        hold: Option<(f64, f64)>,
    ) -> f64 {
        let mut deepest: f64 = 0.0;
        if !self.touches_objects() {
            return 0.0;
        }
        let Collision {
            surfaces,
            objects,
            bones,
            ..
        } = &mut self.collision;
        // The objects' poses once per substep, the scene's then the bones' obstacles: a
        // slerp per node and object cost more than the nodes' own tests.
        let seen = &mut self.scratch.object_poses;
        seen.clear();
        seen.extend(objects.iter().chain(bones.iter().map(|(_, o)| o)).map(|o| {
            let at = o.pose_at(t);
            ObjectAt {
                at,
                ahead: hold.map_or(at, |(t_end, _)| o.pose_at(t_end)),
                swept: o.swept_box(),
            }
        }));
        for (surface, part) in surfaces.iter_mut().zip(&mut self.parts) {
            if objects.is_empty() && !part.free {
                // Only free bodies meet the bones.
                continue;
            }
            let pose = surface.pose(poses);
            // The box of this part's surface nodes, grown by the contact margin: what an
            // object or a bone must meet for any of them to touch it.
            let grow = DVec3::splat(CONTACT_MARGIN);
            let surface_nodes = part.mesh.surface_count.min(part.mesh.positions.len());
            let (lo, hi) = part.mesh.positions[..surface_nodes]
                .iter()
                .map(|&p| pose.translation + pose.rotation * p)
                .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), w| {
                    (lo.min(w), hi.max(w))
                });
            let own_box = (lo - grow, hi + grow);
            // Free bodies also rest on the bones (`bone_obstacles`): those whose swept box
            // meets the body's, found once per part (a bit each; past 64 bones, all).
            let near_bones: u64 = if part.free && !bones.is_empty() {
                bones.iter().enumerate().fold(0, |mask, (j, (_, o))| {
                    if j >= 64 || overlap(o.swept_box(), own_box) {
                        mask | 1u64.checked_shl(j as u32).unwrap_or(u64::MAX)
                    } else {
                        mask
                    }
                })
            } else {
                0
            };
            let inverse = pose.rotation.inverse();
            let count = part
                .mesh
                .surface_count
                .min(surface.on_objects.len())
                .min(part.constraints.len());
            let mut pushed: f64 = 0.0;
            for i in 0..count {
                let w = pose.translation + pose.rotation * part.mesh.positions[i];
                let on = surface.on_objects.with[i];
                let scene = objects
                    .iter()
                    .enumerate()
                    .map(|(k, o)| (Obstacle::Object(k), o));
                let bones_here: &[(usize, ContactObject)] = if part.free { bones } else { &[] };
                let skeleton = bones_here
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| {
                        let bit = 1u64.checked_shl(*j as u32).unwrap_or(u64::MAX);
                        near_bones & bit != 0 || on == Some(Obstacle::Bone(*j))
                    })
                    .map(|(j, (_, o))| (Obstacle::Bone(j), o));
                for (k, object) in scene.chain(skeleton) {
                    // A node rests on one object at a time.
                    if on.is_some_and(|o| o != k) {
                        continue;
                    }
                    let resting = on == Some(k);
                    let slot = match k {
                        Obstacle::Bone(j) => objects.len() + j,
                        Obstacle::Object(k) => k,
                    };
                    let ObjectAt { at, ahead, swept } = seen[slot];
                    if !resting && !overlap(swept, own_box) {
                        continue;
                    }
                    let back = at.rotation.inverse();
                    // Where a point of the object (object frame) will be, in the bone frame.
                    let ahead_local = |q: DVec3| {
                        inverse * (ahead.translation + ahead.rotation * q - pose.translation)
                    };
                    let hint = resting.then(|| at.rotation * surface.on_objects.plane[i].1);
                    let mut found = object.touch(&at, w, CONTACT_MARGIN, hint);
                    // A free body's node that came in this step goes back out through the
                    // face it entered by (its frame is the hand's, so its start is too).
                    if part.free
                        && !resting
                        && found.is_some_and(|t| t.distance < -TOUCHING)
                        && let Some(from) = part.start.get(i)
                        && let Some(entry) = object.entry(&at, *from, w)
                    {
                        found = Some(entry);
                    }
                    let Some(touch) = found else {
                        if resting {
                            surface.on_objects.with[i] = None;
                            part.sleeping = false;
                        }
                        continue;
                    };
                    let n_object = back * touch.normal;
                    let n_own = inverse * touch.normal;
                    if touch.distance < -TOUCHING {
                        // Inside: onto the surface, anchored where it lands.
                        deepest = deepest.max(-touch.distance);
                        pushed = pushed.max(-touch.distance);
                        let local = inverse * (touch.point - pose.translation);
                        part.mesh.positions[i] = local;
                        part.mesh.velocities[i] = DVec3::ZERO;
                        part.sleeping = false;
                        let anchor = back * (touch.point - at.translation);
                        if resting {
                            surface.on_objects.plane[i] = (anchor, n_object);
                        } else {
                            surface.on_objects.start(i, Some(k), anchor, n_object);
                        }
                        if let Some((_, h)) = hold {
                            let target = ahead_local(anchor);
                            // It moves with the object from here.
                            part.mesh.velocities[i] = (target - local) / h;
                            part.constraints[i] = NodeConstraint::Contact {
                                normal: n_own,
                                anchor: target,
                                stick: surface.on_objects.stick[i],
                                friction: DVec3::ZERO,
                            };
                        }
                    } else if resting && hold.is_some() {
                        // Outside within the margin, or on the surface: it stays while it
                        // presses.
                        // Let go when its contact pulled, or, on a scene object, when the
                        // last integration's active set freed it for pulling (its force then
                        // reads zero): kept, a node on a plate lifted off a soft ball would
                        // move up with it each step and the ball's top stick to the plate.
                        // Not on the bones' obstacles: let go from them so, the soft ball the
                        // fingers close on in the palm sinks 2.6 mm into the palm's tissue
                        // (`tests/soft_body.rs`).
                        let force = part.contact_forces.get(i).copied().unwrap_or_default();
                        let freed = part.was_freed(i) && matches!(k, Obstacle::Object(_));
                        if force.dot(n_own) < 0.0 || freed {
                            surface.on_objects.with[i] = None;
                            part.sleeping = false;
                            break;
                        }
                        surface.on_objects.plane[i].1 = n_object;
                        let q = back * (w - at.translation);
                        let offset = q - surface.on_objects.plane[i].0;
                        let slide = offset - n_object * offset.dot(n_object);
                        let friction = surface.friction.combine(object.friction);
                        let kinetic = surface.on_objects.friction_step(
                            i,
                            friction,
                            back * (pose.rotation * force),
                            slide,
                        );
                        let stick = surface.on_objects.stick[i];
                        // Sticking, it follows its point of the object; sliding, only the
                        // surface's normal binds it.
                        let anchor = if stick {
                            ahead_local(surface.on_objects.plane[i].0)
                        } else {
                            ahead_local(back * (touch.point - at.translation))
                        };
                        part.constraints[i] = NodeConstraint::Contact {
                            normal: n_own,
                            anchor,
                            stick,
                            friction: inverse * (at.rotation * kinetic),
                        };
                    }
                    break;
                }
            }
            part.dent += pushed;
        }
        deepest
    }

    /// Adds to object `k`'s load a force `force` (N) the hand exerts on it through `at` (m),
    /// both in the hand frame: the bones' push where they rest on it through the pulp (see
    /// [`crate::skeleton::Barrier`]), by `bone`. Counted until the next step's loads replace
    /// it. `stiffness` (N/m) is how fast that push grows as the object moves into the bone.
    pub fn add_object_load(
        &mut self,
        k: usize,
        bone: BoneId,
        force: DVec3,
        at: DVec3,
        stiffness: f64,
    ) {
        if let (Some(object), Some(load)) = (
            self.collision.objects.get(k),
            self.collision.object_loads.get_mut(k),
        ) && force.is_finite()
            && at.is_finite()
            && stiffness.is_finite()
        {
            let lever = at - object.pose.translation;
            let torque = lever.cross(force);
            self.collision.object_pushes.push(ObjectPush {
                object: k,
                point: at,
                force,
                stiffness: stiffness.max(0.0),
                bone: true,
                by: Some(bone),
            });
            load.force += force;
            load.torque += torque;
            load.bone_force += force;
            load.bone_torque += torque;
            load.stiffness += stiffness.max(0.0);
            load.rotational_stiffness += stiffness.max(0.0) * lever.length_squared();
        }
    }

    /// Adds to object `k`'s load the bone at `site` pushing it with `push` (N ≥ 0) through
    /// `surface` (m, hand frame) against its outward normal `normal` (hand frame), with the
    /// friction of the bone's stick there (`collision::bone_friction`). Returns the friction
    /// force on the object (N, hand frame); zero for an unknown object or bad input.
    pub fn add_bone_push(
        &mut self,
        k: usize,
        site: BoneSite,
        (surface, normal): (DVec3, DVec3),
        push: f64,
    ) -> DVec3 {
        let Some(object) = self.collision.objects.get_mut(k) else {
            return DVec3::ZERO;
        };
        let friction = object.bone_friction(site, surface, normal, push);
        if push.is_finite()
            && push > 0.0
            && let Some(load) = self.collision.object_loads.get_mut(k)
        {
            load.bone_push += push;
            load.bone_friction += friction;
        }
        if friction != DVec3::ZERO
            && let Some(&digit) = Digit::ALL.get(usize::from(site.digit))
        {
            let bone = BoneId::Phalanx(digit, site.segment.into());
            self.add_object_load(k, bone, friction, surface, BONE_STICK_STIFFNESS);
        }
        friction
    }

    /// Stage, at the end of the step at `poses`: the force and torque on each object, from the
    /// forces its resting nodes took in their last integration; the objects' start poses for
    /// the next step.
    pub(crate) fn sum_object_loads(&mut self, poses: &[BonePose]) {
        let Collision {
            surfaces,
            objects,
            object_loads,
            object_pushes,
            ..
        } = &mut self.collision;
        object_loads.resize(objects.len(), ObjectLoad::default());
        object_pushes.clear();
        for (object, load) in objects.iter_mut().zip(object_loads.iter_mut()) {
            object.prune_bone_anchors();
            *load = ObjectLoad::default();
        }
        for (surface, part) in surfaces.iter().zip(&self.parts) {
            let pose = surface.pose(poses);
            for (i, &on) in surface.on_objects.with.iter().enumerate() {
                let Some(Obstacle::Object(index)) = on else {
                    continue;
                };
                let (Some(object), Some(load), Some(f)) = (
                    objects.get(index),
                    object_loads.get_mut(index),
                    part.contact_forces.get(i),
                ) else {
                    continue;
                };
                load.resting += 1;
                // Only contacts that held in the integration carry force.
                if !part
                    .constraints
                    .get(i)
                    .is_some_and(NodeConstraint::is_contact)
                {
                    continue;
                }
                // The tissue pushes the object as hard as the object pushes the tissue.
                let on_object = -(pose.rotation * *f);
                let w = pose.translation + pose.rotation * part.mesh.positions[i];
                let lever = w - object.pose.translation;
                let k = part.node_stiffness.get(i).copied().unwrap_or(0.0);
                object_pushes.push(ObjectPush {
                    object: index,
                    point: w,
                    force: on_object,
                    stiffness: k,
                    bone: false,
                    by: part.id,
                });
                load.force += on_object;
                load.torque += lever.cross(on_object);
                load.stiffness += k;
                load.rotational_stiffness += k * lever.length_squared();
                load.damping += part.node_damping.get(i).copied().unwrap_or(0.0);
                load.contacts += 1;
            }
        }
        for object in objects.iter_mut() {
            object.previous = object.pose;
        }
    }
}
