//! The tissue stage as systems: [`begin_tissue_step`] plans every hand's step, then
//! [`HandSubstepSchedule`] runs once per collision substep — [`HandSystems::Collision`] then
//! [`HandSystems::Deformation`] — as many times as the hand that needs most (a hand needing
//! fewer sits the rest out), and [`end_tissue_step`] separates and measures; the contact
//! reaction follows in [`HandSystems::ContactReaction`]. Each system calls one stage method
//! of [`HandSimulation`](crate::simulation::HandSimulation), so the App steps a hand exactly
//! as [`HandSimulation::step`](crate::simulation::HandSimulation::step) does.

use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;

use crate::simulation::is_step;
use crate::tissue::TissueStepOptions;

use super::rig::HandRig;
use super::sets::HandSystems;
use super::settings::HandSettings;
use super::stats::{HandStats, HandTimings};

/// The schedule of one collision substep of the tissue stage, run by the plugin once per
/// substep inside [`HandSystems::Tissue`]; its sets are [`HandSystems::Collision`] then
/// [`HandSystems::Deformation`]. Order a system between them to see the tissue between a
/// substep's collision and its integration.
#[derive(ScheduleLabel, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct HandSubstepSchedule;

/// Which collision substep [`HandSubstepSchedule`] is running: `current` of `count` (the
/// most any hand needs this step), from 1.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq, Reflect)]
#[reflect(Resource)]
pub struct HandSubstep {
    /// The substep running (1 to `count`; 0 outside the substeps).
    pub current: u32,
    /// The substeps of this step: the most any hand needs.
    pub count: u32,
}

fn tissue_options(settings: &HandSettings) -> TissueStepOptions {
    TissueStepOptions {
        integrator: settings.integrator,
        substeps: settings.tissue_substeps,
        schedule: settings.tissue_schedule,
        contact_model: settings.tissue_contact_model,
        ..default()
    }
}

/// Plans every hand's tissue step of this δ; the substeps the most demanding hand needs go to
/// [`HandSubstep::count`].
pub(crate) fn begin_tissue_step(
    time: Res<Time>,
    settings: Res<HandSettings>,
    mut substep: ResMut<HandSubstep>,
    mut hands: Query<&mut HandRig>,
) {
    *substep = HandSubstep::default();
    let dt = time.delta_secs_f64();
    if !is_step(dt) {
        return;
    }
    let options = tissue_options(&settings);
    for mut rig in &mut hands {
        rig.substeps = if rig.sim.tissue.is_some() {
            rig.sim.begin_tissue(dt, &options)
        } else {
            0
        };
        substep.count = substep.count.max(rig.substeps);
    }
}

/// Runs [`HandSubstepSchedule`] once per substep.
pub(crate) fn run_tissue_substeps(world: &mut World) {
    let count = world.resource::<HandSubstep>().count;
    for s in 1..=count {
        world.resource_mut::<HandSubstep>().current = s;
        world.run_schedule(HandSubstepSchedule);
    }
    world.resource_mut::<HandSubstep>().current = 0;
}

/// Runs `stage` on every hand that has substep `substep.current`, hands in parallel (see
/// [`HandSettings::parallel`]).
fn each_hand_at_substep(
    settings: &HandSettings,
    substep: &HandSubstep,
    hands: &mut Query<&mut HandRig>,
    stage: impl Fn(&mut HandRig, u32) + Send + Sync,
) {
    let s = substep.current;
    let run = |mut rig: Mut<HandRig>| {
        if s <= rig.substeps {
            stage(&mut rig, s);
        }
    };
    if settings.parallel {
        hands.par_iter_mut().for_each(run);
    } else {
        hands.iter_mut().for_each(run);
    }
}

/// [`HandSystems::Collision`]: each hand's collision at this substep.
pub(crate) fn collision_substep(
    settings: Res<HandSettings>,
    substep: Res<HandSubstep>,
    mut hands: Query<&mut HandRig>,
) {
    each_hand_at_substep(&settings, &substep, &mut hands, |rig, s| {
        rig.sim.collision_substep(s)
    });
}

/// [`HandSystems::Deformation`]: each hand's deformation at this substep, after its
/// collision.
pub(crate) fn deformation_substep(
    settings: Res<HandSettings>,
    substep: Res<HandSubstep>,
    mut hands: Query<&mut HandRig>,
) {
    each_hand_at_substep(&settings, &substep, &mut hands, |rig, s| {
        rig.sim.deformation_substep(s)
    });
}

/// Ends every hand's tissue step: separation, sleep, the loads on the objects, the step's
/// statistics and times.
pub(crate) fn end_tissue_step(
    time: Res<Time>,
    mut hands: Query<(&mut HandRig, &mut HandStats, &mut HandTimings)>,
) {
    if !is_step(time.delta_secs_f64()) {
        return;
    }
    for (mut rig, mut stats, mut timings) in &mut hands {
        if rig.sim.tissue.is_none() {
            continue;
        }
        rig.substeps = 0;
        stats.tissue = rig.sim.end_tissue();
        timings.collision_us = rig.sim.report.timings.collision_us;
        timings.deformation_us = rig.sim.report.timings.deformation_us;
    }
}

/// [`HandSystems::ContactReaction`]: each hand's contact reaction on its joints, for the next
/// equilibrium, with the bones' pushes added to the objects' loads.
pub(crate) fn contact_reaction(time: Res<Time>, mut hands: Query<(&mut HandRig, &mut HandStats)>) {
    if !is_step(time.delta_secs_f64()) {
        return;
    }
    for (mut rig, mut stats) in &mut hands {
        if rig.sim.tissue.is_none() {
            continue;
        }
        rig.sim.contact_reaction();
        stats.reaction_residual = rig.sim.report.reaction_residual;
    }
}

/// Adds the substep schedule and its sets to `app`.
pub(crate) fn add_substep_schedule(app: &mut App) {
    app.init_schedule(HandSubstepSchedule)
        .init_resource::<HandSubstep>()
        .register_type::<HandSubstep>()
        .configure_sets(
            HandSubstepSchedule,
            (HandSystems::Collision, HandSystems::Deformation).chain(),
        )
        .add_systems(
            HandSubstepSchedule,
            (
                collision_substep.in_set(HandSystems::Collision),
                deformation_substep.in_set(HandSystems::Deformation),
            ),
        );
}
