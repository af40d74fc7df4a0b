//! A hand moved by its `Transform` moves smoothly through the steps of a frame.
//!
//! The user (an animation, a script, a test) sets a hand's `Transform` once a frame, and a
//! frame holds as many hand and avian steps as its length asks: one at 10 ms frames, five at
//! 50 ms. Read as it is, the hand would jump the whole frame's motion at its first step and
//! stand still for the rest — a jolt that grows with the frame's length: read that way, the
//! palm-down hold of `tests/avian.rs`, turned over 2 s, slips 1.3 mm at 10 ms frames and 4–8
//! mm at 20 to 100 ms frames, so a viewer with slow software-rendered frames would drop what
//! the tests hold. Instead each hand moves, over a frame's steps, from the
//! pose it had reached to the pose its transforms give now, in step with time:
//!
//! - `PreUpdate`: [`take_hand_motion`] reads the pose the hand's `Transform`s give now (not
//!   the `GlobalTransform`, which Bevy propagates only in `PostUpdate`) as where it goes by
//!   this frame's virtual time;
//! - at the start of each hand step, and of each avian step: [`place_hands_at_step_time`] /
//!   [`place_hands_at_fixed_time`] set the hand entity's `GlobalTransform` to the pose at
//!   the step's time, so every stage that reads it (the objects' poses in the hand's frame,
//!   the bones' colliders, the loads' world frame) sees the same smooth motion;
//! - after the fixed steps: [`end_hand_motion`] leaves it at the frame's pose.

use std::time::Duration;

use bevy::prelude::*;
use bevy::transform::helper::TransformHelper;

use super::clock::HandClock;
use super::rig::HandRig;

/// Where a hand goes over this frame's steps: from `from` (its pose at the end of the last
/// frame's steps) to `to` (its transforms' pose now), between those two virtual times.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub(crate) struct HandMotion {
    from: GlobalTransform,
    to: GlobalTransform,
    from_time: Duration,
    to_time: Duration,
}

impl HandMotion {
    /// At rest at `pose` at `time`.
    fn still(pose: GlobalTransform, time: Duration) -> Self {
        Self {
            from: pose,
            to: pose,
            from_time: time,
            to_time: time,
        }
    }

    /// The pose at virtual time `time`: the two ends interpolated (translation and scale
    /// linearly, rotation by slerp), held at the ends outside them.
    pub(crate) fn at(&self, time: Duration) -> GlobalTransform {
        let span = self.to_time.saturating_sub(self.from_time).as_secs_f64();
        if span <= 0.0 || time >= self.to_time {
            return self.to;
        }
        let s = (time.saturating_sub(self.from_time).as_secs_f64() / span).clamp(0.0, 1.0) as f32;
        let (from_scale, from_rotation, from_translation) =
            self.from.to_scale_rotation_translation();
        let (to_scale, to_rotation, to_translation) = self.to.to_scale_rotation_translation();
        GlobalTransform::from(Transform {
            translation: from_translation.lerp(to_translation, s),
            rotation: from_rotation.slerp(to_rotation, s),
            scale: from_scale.lerp(to_scale, s),
        })
    }
}

/// Each frame, before its steps: every hand moves on from where its last frame's steps left
/// it to where its transforms put it now, by this frame's virtual time.
pub(crate) fn take_hand_motion(
    mut commands: Commands,
    time: Res<Time<Virtual>>,
    helper: TransformHelper,
    mut hands: Query<(Entity, Option<&mut HandMotion>), With<HandRig>>,
) {
    let now = time.elapsed();
    for (hand, motion) in &mut hands {
        let Ok(pose) = helper.compute_global_transform(hand) else {
            continue;
        };
        match motion {
            Some(mut motion) => {
                let reached = motion.at(now);
                *motion = HandMotion {
                    from: reached,
                    to: pose,
                    from_time: motion.to_time.min(now),
                    to_time: now,
                };
            }
            None => {
                commands.entity(hand).insert(HandMotion::still(pose, now));
            }
        }
    }
}

fn place(hands: &mut Query<(&HandMotion, &mut GlobalTransform)>, time: Duration) {
    for (motion, mut global) in hands {
        let pose = motion.at(time);
        if *global != pose {
            *global = pose;
        }
    }
}

/// At the start of each hand step: every hand where its motion is at the step's time (the
/// hands' clock, plus what it dropped, is virtual time; in a user schedule, that schedule's
/// `Time`).
pub(crate) fn place_hands_at_step_time(
    time: Res<Time>,
    clock: Option<Res<Time<HandClock>>>,
    mut hands: Query<(&HandMotion, &mut GlobalTransform)>,
) {
    let now = match clock {
        Some(clock) => clock.elapsed() + clock.context().dropped(),
        None => time.elapsed(),
    };
    place(&mut hands, now);
}

/// At the start of each fixed step's physics (avian): every hand where its motion is at the
/// fixed clock's time.
#[cfg(feature = "avian")]
pub(crate) fn place_hands_at_fixed_time(
    time: Res<Time<Fixed>>,
    mut hands: Query<(&HandMotion, &mut GlobalTransform)>,
) {
    place(&mut hands, time.elapsed());
}

/// After the frame's fixed steps: every hand at the frame's pose.
pub(crate) fn end_hand_motion(mut hands: Query<(&HandMotion, &mut GlobalTransform)>) {
    for (motion, mut global) in &mut hands {
        if *global != motion.to {
            *global = motion.to;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_motion_goes_from_its_start_to_its_end_in_step_with_time() {
        let motion = HandMotion {
            from: GlobalTransform::from(Transform::from_xyz(0.0, 0.0, 0.0)),
            to: GlobalTransform::from(
                Transform::from_xyz(0.1, 0.0, 0.0).with_rotation(Quat::from_rotation_z(1.0)),
            ),
            from_time: Duration::from_millis(100),
            to_time: Duration::from_millis(150),
        };
        let quarter = motion.at(Duration::from_millis(112) + Duration::from_micros(500));
        let (_, rotation, translation) = quarter.to_scale_rotation_translation();
        assert!((translation.x - 0.025).abs() < 1e-6, "{translation}");
        assert!(
            (rotation.to_scaled_axis().z - 0.25).abs() < 1e-5,
            "{rotation}"
        );
        assert_eq!(motion.at(Duration::from_millis(90)), motion.from);
        assert_eq!(motion.at(Duration::from_millis(150)), motion.to);
        assert_eq!(motion.at(Duration::from_millis(400)), motion.to);
        let still = HandMotion::still(motion.to, Duration::from_millis(7));
        assert_eq!(still.at(Duration::ZERO), motion.to);
    }
}
