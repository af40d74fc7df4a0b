//! The hands' own fixed-step clock: δ = 10 ms by default (the paper's), independent of the
//! app's `Time<Fixed>`, which other fixed-step users (avian, game logic) keep as they set it.

use std::time::Duration;

use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;

/// The schedule one hand step runs in when [`HandPlugin`](super::HandPlugin) keeps its own
/// clock (the default). It holds the chained [`HandSystems`](super::HandSystems) phases and
/// runs zero or more times per frame: in each fixed step (`FixedFirst`), up to the fixed
/// clock's time, so hand and fixed-step physics (avian, in `FixedPostUpdate`) interleave
/// however many fixed steps a frame takes; then from `RunFixedMainLoop` after `FixedMain`,
/// up to virtual time, so `Update` sees the new pose.
#[derive(ScheduleLabel, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct HandStep;

/// The context of `Time<HandClock>`: the hands' step δ and the time not yet stepped.
///
/// Read the step's δ in your own [`HandStep`] systems with `Res<Time>` (it is this clock while
/// the schedule runs) or `Res<Time<HandClock>>`.
#[derive(Clone, Copy, Debug, PartialEq, Reflect)]
pub struct HandClock {
    /// The fixed step δ.
    pub timestep: Duration,
    /// Most steps in one frame: a slow frame drops the time past this rather than spiral.
    pub max_steps_per_frame: u32,
    /// Virtual time accumulated and not yet stepped.
    overstep: Duration,
    /// Steps taken in the last frame.
    steps_last_frame: u32,
    /// Steps taken so far this frame.
    steps_this_frame: u32,
    /// Virtual time the hands skipped, falling behind by more than `max_steps_per_frame`:
    /// they step to virtual time less this.
    dropped: Duration,
}

impl HandClock {
    /// The paper's δ = 10 ms, at most 10 steps (0.1 s of simulation) per frame.
    pub const DEFAULT: Self = Self {
        timestep: Duration::from_millis(10),
        max_steps_per_frame: 10,
        overstep: Duration::ZERO,
        steps_last_frame: 0,
        steps_this_frame: 0,
        dropped: Duration::ZERO,
    };

    /// A clock with step `seconds` (s).
    pub fn from_seconds(seconds: f64) -> Self {
        Self {
            timestep: Duration::from_secs_f64(seconds),
            ..Self::DEFAULT
        }
    }

    /// Steps taken in the last frame.
    pub fn steps_last_frame(&self) -> u32 {
        self.steps_last_frame
    }

    /// Virtual time accumulated and not yet stepped.
    pub fn overstep(&self) -> Duration {
        self.overstep
    }

    /// Virtual time the hands skipped in frames past their step budget: the hands' time plus
    /// this is virtual time.
    pub fn dropped(&self) -> Duration {
        self.dropped
    }
}

impl Default for HandClock {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// In each fixed step (`FixedFirst`, before avian's step in `FixedPostUpdate`): the hands
/// step up to the fixed clock's time. A frame of several fixed steps so interleaves them
/// with avian's — hand steps, avian step, hand steps, … — each side a step behind the other
/// at most, where running all the hand steps after all the fixed ones held avian's bodies on
/// one stale hand load for the whole frame (the viewer's slow frames: three or more avian
/// steps, then as many hand steps). The fixed clock never runs ahead of virtual time, so
/// neither do the hands.
pub(crate) fn run_hand_steps_in_fixed_step(world: &mut World) {
    let Some(target) = world.get_resource::<Time<Fixed>>().map(|t| t.elapsed()) else {
        return;
    };
    if !world.contains_resource::<Time<HandClock>>() {
        return;
    }
    step_to(world, target, false);
    let fixed = world.resource::<Time<Fixed>>().as_generic();
    *world.resource_mut::<Time>() = fixed;
}

/// After the fixed steps (`RunFixedMainLoop`): the hands step up to virtual time, once per δ,
/// with `Time` set to the hands' clock while they step and back to virtual time after.
pub(crate) fn run_hand_steps(world: &mut World) {
    // Without Bevy's TimePlugin there is no virtual time to follow: nothing steps.
    let Some(target) = world.get_resource::<Time<Virtual>>().map(|t| t.elapsed()) else {
        return;
    };
    step_to(world, target, true);
    let mut clock = world.resource_mut::<Time<HandClock>>();
    let context = clock.context_mut();
    context.steps_last_frame = std::mem::take(&mut context.steps_this_frame);
    let virtual_time = world.resource::<Time<Virtual>>().as_generic();
    *world.resource_mut::<Time>() = virtual_time;
}

/// Runs [`HandStep`] once per whole δ from the hands' time up to `target` (virtual time, less
/// what was dropped), with `Time` set to the hands' clock. At the end of a frame (`frame_end`)
/// a backlog past the frame's step budget is dropped, and what is left is the overstep.
fn step_to(world: &mut World, target: Duration, frame_end: bool) {
    let _ = world.try_schedule_scope(HandStep, |world, schedule| {
        loop {
            let mut clock = world.resource_mut::<Time<HandClock>>();
            let context = *clock.context();
            let due = target
                .saturating_sub(context.dropped)
                .saturating_sub(clock.elapsed());
            if context.timestep.is_zero() || due < context.timestep {
                clock.context_mut().overstep = if context.timestep.is_zero() {
                    // A zero step would loop forever: step nothing and keep no backlog.
                    Duration::ZERO
                } else {
                    due
                };
                break;
            }
            if context.steps_this_frame >= context.max_steps_per_frame {
                if frame_end {
                    // Too far behind: drop the backlog instead of slowing every later frame.
                    let context = clock.context_mut();
                    context.dropped += due;
                    context.overstep = Duration::ZERO;
                }
                break;
            }
            clock.context_mut().steps_this_frame += 1;
            clock.advance_by(context.timestep);
            let generic = clock.as_generic();
            *world.resource_mut::<Time>() = generic;
            schedule.run(world);
        }
    });
}
