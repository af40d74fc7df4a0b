//! One stepping path: the plugin steps hands with the core's `HandSimulation`, so a scenario
//! run through a headless App and through the core gives the same state bit for bit; the
//! plugin keeps its own clock and leaves the app's `Time<Fixed>` alone.

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_hand::plugin::{Bone, HandClock, HandError, skin_surface, tissue_surface_positions};
use bevy_hand::prelude::*;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::tissue::{TissueError, TissueStepOptions};

mod common;

use common::app::{headless_app, soft_tissue_count, wait_for_skins};

fn app(frame: Duration) -> App {
    headless_app(frame, true)
}

fn steps(app: &App, hand: Entity) -> u64 {
    app.world().get::<HandStats>(hand).unwrap().steps
}

/// Fist for `switch` steps, then release: the scenario both paths run.
fn target(step: usize, switch: usize) -> Preset {
    if step < switch {
        Preset::Fist
    } else {
        Preset::Rest
    }
}

#[test]
fn a_scenario_through_the_plugin_and_through_the_core_is_bit_identical() {
    const STEPS: usize = 50;
    const SWITCH: usize = 25;
    let mut app = app(Duration::from_millis(10));
    // Two hands, so the parallel stages are exercised too.
    let hands: Vec<Entity> = (0..2)
        .map(|i| {
            app.world_mut()
                .spawn((
                    Hand::default(),
                    HandTissue::default(),
                    HandSkin::default(),
                    TendonForces::default().with_transition(0.2),
                    Transform::from_xyz(0.3 * i as f32, 0.0, 0.0),
                ))
                .id()
        })
        .collect();
    wait_for_skins(&mut app, &hands);
    assert_eq!(steps(&app, hands[0]), 0);

    let mut core = HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()))
        .with_skin(&SkinConfig::default())
        .unwrap();
    let options = TissueStepOptions::default();
    for step in 0..STEPS {
        let preset = target(step, SWITCH);
        for &h in &hands {
            let mut forces = app.world_mut().get_mut::<TendonForces>(h).unwrap();
            forces.target = preset.forces();
        }
        if *core.drive.target() != preset.forces() {
            core.drive.retarget(&preset.forces(), 0.2).unwrap();
        }
        app.update();
        core.step(0.01, &options);
        for &h in &hands {
            assert_eq!(steps(&app, h), step as u64 + 1, "one step per 10 ms update");
        }
    }
    let tissue = core.tissue.as_ref().unwrap();
    let world = app.world_mut();
    let parts: Vec<SoftTissue> = world.query::<&SoftTissue>().iter(world).copied().collect();
    let bones: Vec<(Bone, Transform)> = world
        .query::<(&Bone, &Transform)>()
        .iter(world)
        .map(|(b, t)| (*b, *t))
        .collect();
    for &h in &hands {
        let angles = app.world().get::<JointAngles>(h).unwrap();
        assert_eq!(angles.angles, core.angles, "joint angles, bit for bit");
        let mut compared = 0;
        for part in parts.iter().filter(|p| p.hand == h) {
            let mesh = &tissue.parts[part.part].mesh;
            let expected: Vec<[f32; 3]> = mesh.positions[..mesh.surface_count]
                .iter()
                .map(|p| p.as_vec3().to_array())
                .collect();
            assert_eq!(tissue_surface_positions(app.world(), *part), expected);
            compared += 1;
        }
        assert_eq!(compared, tissue.parts.len());
        let (skin, _) = skin_surface(app.world(), h).unwrap();
        assert_eq!(skin, core.skin.as_ref().unwrap().positions.as_slice());
        for (bone, transform) in bones.iter().filter(|(b, _)| b.hand == h) {
            let pose = core.poses[bone.index];
            assert_eq!(transform.translation, pose.translation.as_vec3());
        }
    }
    // The scenario did something: the tissue touched and the fingers moved.
    assert!(core.angles.iter().flatten().any(|a| a.abs() > 0.1));
}

#[test]
fn the_hands_keep_their_own_clock_and_leave_time_fixed_alone() {
    // 25 ms frames: the 10 ms clock steps 2 or 3 times a frame, 2.5 on average.
    let mut app = app(Duration::from_millis(25));
    let hand = app.world_mut().spawn(Hand::default()).id();
    for _ in 0..40 {
        app.update();
    }
    assert_eq!(
        app.world().resource::<Time<Fixed>>().timestep(),
        Time::<Fixed>::default().timestep(),
        "the app's fixed step is untouched"
    );
    let elapsed = app.world().resource::<Time<Virtual>>().elapsed();
    let clock = app.world().resource::<Time<HandClock>>();
    assert_eq!(clock.context().timestep, Duration::from_millis(10));
    let expected = (elapsed.as_nanos() / Duration::from_millis(10).as_nanos()) as u64;
    assert_eq!(steps(&app, hand), expected, "{elapsed:?} of virtual time");
    assert_eq!(clock.elapsed(), Duration::from_millis(10) * expected as u32);
}

#[test]
fn the_hands_can_step_in_a_schedule_of_the_app() {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        TransformPlugin,
        HandPlugin::new(FixedUpdate),
    ))
    .insert_resource(Time::<Fixed>::from_hz(50.0))
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(
        20,
    )));
    let hand = app.world_mut().spawn(Hand::default()).id();
    for _ in 0..10 {
        app.update();
    }
    let fixed = app.world().resource::<Time<Fixed>>();
    let expected = (fixed.elapsed().as_millis() / 20) as u64;
    assert!(expected > 0);
    assert_eq!(steps(&app, hand), expected, "one hand step per fixed tick");
}

#[test]
fn an_out_of_range_tissue_resolution_is_rejected_and_the_old_tissue_kept() {
    let mut app = app(Duration::from_millis(10));
    let hand = app
        .world_mut()
        .spawn((Hand::default(), HandTissue::default()))
        .id();
    app.update();
    assert_eq!(soft_tissue_count(&mut app), 15);
    let triangles = |app: &App| app.world().get::<HandStats>(hand).unwrap().tissue_triangles;
    let coarse = triangles(&app);
    for bad in [0, 1000] {
        app.world_mut()
            .get_mut::<HandTissue>(hand)
            .unwrap()
            .config
            .resolution = bad;
        app.update();
        let errors: Vec<HandInputError> = app
            .world_mut()
            .resource_mut::<Messages<HandInputError>>()
            .drain()
            .collect();
        assert_eq!(errors.len(), 1, "resolution {bad}");
        let HandError::Tissue(TissueError::Config { field, value, .. }) = &errors[0].error else {
            panic!("{:?}", errors[0]);
        };
        assert_eq!((*field, *value), ("resolution", bad as f64));
        assert!(errors[0].error.to_string().contains("tissue.resolution"));
        assert_eq!(soft_tissue_count(&mut app), 15, "the old tissue is kept");
        assert_eq!(triangles(&app), coarse, "the old tissue is kept");
    }
    // A valid setting again builds the finer tissue.
    app.world_mut()
        .get_mut::<HandTissue>(hand)
        .unwrap()
        .config
        .resolution = 2;
    app.update();
    assert_eq!(soft_tissue_count(&mut app), 15);
    // Level n has about n² times the nodes.
    assert!(
        triangles(&app) > 3 * coarse,
        "{} vs {coarse}",
        triangles(&app)
    );
}

/// What a system ordered between the substep sets saw: the substep and its count, per run.
#[derive(Resource, Default)]
struct SeenSubsteps(Vec<(u32, u32)>);

/// A system of the user's runs between [`HandSystems::Collision`] and
/// [`HandSystems::Deformation`] in the substep schedule: once per collision substep of the
/// step, in order, and as many times as the tissue step reports substeps.
#[test]
fn a_system_can_run_between_a_substeps_collision_and_its_deformation() {
    use bevy_hand::plugin::{HandSubstep, HandSubstepSchedule};
    let mut app = app(Duration::from_millis(10));
    app.init_resource::<SeenSubsteps>().add_systems(
        HandSubstepSchedule,
        (|substep: Res<HandSubstep>, mut seen: ResMut<SeenSubsteps>| {
            seen.0.push((substep.current, substep.count));
        })
        .after(HandSystems::Collision)
        .before(HandSystems::Deformation),
    );
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            HandTissue::default(),
            TendonForces::default().with_transition(0.2),
        ))
        .id();
    app.update();
    app.world_mut()
        .get_mut::<TendonForces>(hand)
        .unwrap()
        .target = Preset::Fist.forces();
    let mut reported = 0;
    for _ in 0..30 {
        let before = app.world().resource::<SeenSubsteps>().0.len();
        app.update();
        let seen = &app.world().resource::<SeenSubsteps>().0[before..];
        let stats = app.world().get::<HandStats>(hand).unwrap();
        // One hand step per 10 ms update: the runs of this update are this step's substeps.
        assert_eq!(seen.len() as u32, stats.tissue.collision_substeps);
        for (k, &(current, count)) in seen.iter().enumerate() {
            assert_eq!((current, count), (k as u32 + 1, seen.len() as u32));
        }
        reported += stats.tissue.collision_substeps;
    }
    assert!(
        reported > 30,
        "the closing fist takes several substeps a step: {reported}"
    );
}
