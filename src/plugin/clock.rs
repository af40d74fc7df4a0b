//! The hands' own fixed-step clock: δ = 10 ms by default (the paper's), independent of the
//! app's `Time<Fixed>`, which other fixed-step users (avian, game logic) keep as they set it.

use std::time::Duration;

use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;

/// The schedule one hand step runs in when [`HandPlugin`](super::HandPlugin) keeps its own
/// clock (the default). It holds the chained [`HandSystems`](super::HandSystems) phases and
/// runs zero or more times per frame, from `RunFixedMainLoop` after `FixedMain`, so a frame's
/// hand steps see that frame's fixed-step physics and `Update` sees the new pose.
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
}

impl HandClock {
    /// The paper's δ = 10 ms, at most 10 steps (0.1 s of simulation) per frame.
    pub const DEFAULT: Self = Self {
        timestep: Duration::from_millis(10),
        max_steps_per_frame: 10,
        overstep: Duration::ZERO,
        steps_last_frame: 0,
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
}

impl Default for HandClock {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Runs [`HandStep`] once per δ of virtual time elapsed, with `Time` set to the hands' clock.
pub(crate) fn run_hand_steps(world: &mut World) {
    // Without Bevy's TimePlugin there is no virtual time to follow: nothing steps.
    let Some(delta) = world.get_resource::<Time<Virtual>>().map(|t| t.delta()) else {
        return;
    };
    let mut steps = 0;
    {
        let mut clock = world.resource_mut::<Time<HandClock>>();
        let context = clock.context_mut();
        context.overstep += delta;
        if context.timestep.is_zero() {
            // A zero step would loop forever: step nothing and keep no backlog.
            context.overstep = Duration::ZERO;
        }
    }
    let _ = world.try_schedule_scope(HandStep, |world, schedule| {
        loop {
            let mut clock = world.resource_mut::<Time<HandClock>>();
            let context = *clock.context();
            if context.timestep.is_zero() || context.overstep < context.timestep {
                break;
            }
            if steps >= context.max_steps_per_frame {
                // Too far behind: drop the backlog instead of slowing every later frame.
                clock.context_mut().overstep = Duration::ZERO;
                break;
            }
            clock.context_mut().overstep -= context.timestep;
            clock.advance_by(context.timestep);
            let generic = clock.as_generic();
            *world.resource_mut::<Time>() = generic;
            schedule.run(world);
            steps += 1;
        }
    });
    world
        .resource_mut::<Time<HandClock>>()
        .context_mut()
        .steps_last_frame = steps;
    let virtual_time = world.resource::<Time<Virtual>>().as_generic();
    *world.resource_mut::<Time>() = virtual_time;
}
