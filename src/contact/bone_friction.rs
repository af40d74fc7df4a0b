//! Friction where a bone rests on a rigid object through the pulp.
//!
//! A bone's barrier ([`crate::skeleton::Barrier`]) stands for the pulp squeezed as far as it
//! goes between the bone and the object: it carries most of a firm grasp's normal force, so
//! it must carry that force's friction too. Without it an object held against the bones
//! slides along them, resisted only by the engine's damping: a ball held palm down creeps
//! 3.7 mm in 2 s with every finger frozen.
//!
//! Each pushing barrier sticks to the object at an anchor, the object's material point that
//! was under the bone when the push began (kept in the object's frame, so it moves with the
//! object). The anchor's tangential distance from the point under the bone now stretches a
//! spring of [`BONE_STICK_STIFFNESS`]; past the static cone `μₛ N` the anchor slides to the
//! kinetic `μₖ N` (Coulomb friction as an elastic-plastic stick, as the tissue's held
//! contacts do). An anchor whose barrier stopped pushing is dropped at the next step.

use glam::DVec3;

use super::bone_anchor::{BoneAnchor, BoneSite};
use super::object::ContactObject;

/// Tangential stiffness of a bone's stick on an object (N/m): a fifth of the barrier's
/// normal stiffness ([`crate::skeleton::BARRIER_STIFFNESS`]), so 1 N of friction stretches
/// it 0.5 mm. A choice, not a measurement: stiff enough that a held object stays within a
/// millimetre, soft enough that the engine's implicit step barely changes.
pub const BONE_STICK_STIFFNESS: f64 = 2e3;

/// Steps an anchor outlives its last push: a bone that hovers at the object's surface pushes
/// one step and not the next, and a fresh anchor each time would forget the stick.
pub const IDLE_STEPS: u8 = 10;

impl ContactObject {
    /// The friction force (N, hand frame) on this object where the bone at `site` pushes it
    /// with `push` (N ≥ 0) through `surface` (m, hand frame, the surface point under the
    /// bone), `normal` the object's outward unit normal there. The first push of a site
    /// anchors it and is frictionless.
    pub(crate) fn bone_friction(
        &mut self,
        site: BoneSite,
        surface: DVec3,
        normal: DVec3,
        push: f64,
    ) -> DVec3 {
        let pose = self.pose;
        let back = pose.rotation.inverse();
        let to_local = |p: DVec3| back * (p - pose.translation);
        if !(surface.is_finite() && normal.is_finite() && push.is_finite() && push > 0.0) {
            return DVec3::ZERO;
        }
        let Some(anchor) = self.bone_anchors.iter_mut().find(|a| a.site == site) else {
            self.bone_anchors.push(BoneAnchor {
                site,
                local: to_local(surface),
                idle: 0,
            });
            return DVec3::ZERO;
        };
        anchor.idle = 0;
        let stretch = pose.transform_point(anchor.local) - surface;
        let tangential = stretch - stretch.dot(normal) * normal;
        let force = -BONE_STICK_STIFFNESS * tangential;
        if force.length() <= self.friction.static_coefficient * push {
            return force;
        }
        // Sliding: the anchor is dragged to where the spring pulls the kinetic force.
        let slide = self.friction.dynamic_coefficient * push;
        let direction = tangential.normalize_or_zero();
        anchor.local = to_local(surface + direction * (slide / BONE_STICK_STIFFNESS));
        -slide * direction
    }

    /// Drops the anchors no bone pushed over the last [`IDLE_STEPS`] calls (one a step).
    pub(crate) fn prune_bone_anchors(&mut self) {
        self.bone_anchors.retain(|a| a.idle < IDLE_STEPS);
        for anchor in &mut self.bone_anchors {
            anchor.idle += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::Friction;
    use crate::skeleton::BonePose;
    use parry3d::shape::SharedShape;

    fn cube() -> ContactObject {
        let mut cube =
            ContactObject::new(SharedShape::cuboid(0.01, 0.01, 0.01), BonePose::default()).unwrap();
        cube.set_friction(Friction {
            static_coefficient: 0.8,
            dynamic_coefficient: 0.6,
        })
        .unwrap();
        cube
    }

    const SITE: BoneSite = BoneSite {
        hand: 0,
        digit: 1,
        segment: 2,
        sample: 0,
    };

    #[test]
    fn a_stuck_bone_pulls_the_object_back_by_its_stretch_inside_the_cone() {
        let mut cube = cube();
        let top = DVec3::new(0.0, 0.01, 0.0);
        assert_eq!(cube.bone_friction(SITE, top, DVec3::Y, 2.0), DVec3::ZERO);
        cube.prune_bone_anchors();
        // The object moved 0.3 mm along +X under the still bone: pulled back along −X by
        // k · 0.3 mm = 0.6 N, inside the 1.6 N cone.
        cube.set_pose(BonePose {
            translation: DVec3::new(3e-4, 0.0, 0.0),
            ..Default::default()
        })
        .unwrap();
        let f = cube.bone_friction(SITE, top, DVec3::Y, 2.0);
        assert!((f - DVec3::new(-0.6, 0.0, 0.0)).length() < 1e-9, "{f:?}");
        // A normal motion stretches nothing.
        let f = cube.bone_friction(SITE, top - DVec3::Y * 1e-4, DVec3::Y, 2.0);
        assert!((f - DVec3::new(-0.6, 0.0, 0.0)).length() < 1e-9, "{f:?}");
    }

    #[test]
    fn past_the_static_cone_the_bone_slides_with_the_kinetic_force() {
        let mut cube = cube();
        let top = DVec3::new(0.0, 0.01, 0.0);
        cube.bone_friction(SITE, top, DVec3::Y, 1.0);
        // 2 mm under a 1 N push: 4 N wanted, past 0.8 N; slides at 0.6 N.
        let moved = top + DVec3::new(0.0, 0.0, 2e-3);
        let f = cube.bone_friction(SITE, moved, DVec3::Y, 1.0);
        assert!((f - DVec3::new(0.0, 0.0, 0.6)).length() < 1e-9, "{f:?}");
        // The anchor was dragged along: the same stretch again pulls the kinetic force, and
        // moving back by it releases the spring.
        let f = cube.bone_friction(SITE, moved, DVec3::Y, 1.0);
        assert!((f - DVec3::new(0.0, 0.0, 0.6)).length() < 1e-9, "{f:?}");
        let back = moved - DVec3::new(0.0, 0.0, 0.6 / BONE_STICK_STIFFNESS);
        assert!(cube.bone_friction(SITE, back, DVec3::Y, 1.0).length() < 1e-9);
    }

    #[test]
    fn an_anchor_not_pushed_for_its_idle_steps_is_dropped_and_bad_input_is_no_force() {
        let mut cube = cube();
        let top = DVec3::new(0.0, 0.01, 0.0);
        cube.bone_friction(SITE, top, DVec3::Y, 1.0);
        for _ in 0..IDLE_STEPS {
            cube.prune_bone_anchors();
        }
        // Still there after one prune fewer: the old anchor pulls.
        let mut kept = cube.clone();
        kept.bone_anchors.iter_mut().for_each(|a| a.idle -= 1);
        kept.prune_bone_anchors();
        let far = top + DVec3::X * 5e-3;
        assert!(kept.bone_friction(SITE, far, DVec3::Y, 1.0).length() > 0.5);
        cube.prune_bone_anchors();
        // A new anchor where the bone is now: no force however far it is from the old one.
        assert_eq!(cube.bone_friction(SITE, far, DVec3::Y, 1.0), DVec3::ZERO);
        assert_eq!(
            cube.bone_friction(SITE, far, DVec3::Y, f64::NAN),
            DVec3::ZERO
        );
        assert_eq!(cube.bone_friction(SITE, far, DVec3::Y, -1.0), DVec3::ZERO);
        let nan = DVec3::splat(f64::NAN);
        assert_eq!(cube.bone_friction(SITE, nan, DVec3::Y, 1.0), DVec3::ZERO);
    }
}
