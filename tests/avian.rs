//! The hand in an avian3d 0.7 App (feature `avian`): colliders are objects with no component
//! of ours, the hand's loads move dynamic bodies, and the two clocks keep their own rates.
#![cfg(feature = "avian")]

use std::time::Duration;

use avian3d::prelude::Friction;
use avian3d::prelude::*;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_hand::plugin::{HandObject, HandObjectLoad, HandStep};
use bevy_hand::prelude::*;

#[path = "common/grasp_forces.rs"]
mod grasp_forces;
use grasp_forces::{cup, power_grasp};

/// `MinimalPlugins`, transforms, avian at `physics_hz` and the hand (10 ms), every update
/// advancing virtual time by `frame`.
fn avian_app(frame: Duration, physics_hz: f64) -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        TransformPlugin,
        bevy::asset::AssetPlugin::default(),
        PhysicsPlugins::default(),
        HandPlugin::default(),
    ))
    .insert_resource(Time::<Fixed>::from_hz(physics_hz))
    .insert_resource(TimeUpdateStrategy::ManualDuration(frame));
    app.finish();
    app.cleanup();
    app
}

#[derive(Resource, Default)]
struct Steps {
    hand: u32,
    physics: u32,
}

#[test]
fn a_hand_and_avian_in_one_app_keep_their_own_rates() {
    let mut app = avian_app(Duration::from_secs_f64(1.0 / 60.0), 50.0);
    app.init_resource::<Steps>()
        .add_systems(HandStep, |mut s: ResMut<Steps>| s.hand += 1)
        .add_systems(FixedPostUpdate, |mut s: ResMut<Steps>| s.physics += 1);
    app.world_mut()
        .spawn((Hand::default(), HandTissue::default()));
    // A ball falling beside the hand, far from it: avian steps it, the hand just sees it.
    let ball = app
        .world_mut()
        .spawn((
            RigidBody::Dynamic,
            Collider::sphere(0.02),
            Transform::from_xyz(0.0, 1.0, 0.5),
        ))
        .id();
    for _ in 0..60 {
        app.update();
    }
    let steps = app.world().resource::<Steps>();
    let fallen = 1.0 - app.world().get::<Position>(ball).unwrap().y;
    println!(
        "1 s of frames at 60 Hz: {} hand steps (10 ms), {} avian steps (50 Hz); the ball fell {fallen:.3} m",
        steps.hand, steps.physics
    );
    // The first update advances no time: 59 frames of virtual time.
    let elapsed = app.world().resource::<Time<Virtual>>().elapsed_secs_f64();
    let (hand, physics) = ((elapsed / 0.01) as u32, (elapsed * 50.0) as u32);
    println!("{elapsed:.4} s of virtual time: {hand} hand steps and {physics} avian steps due");
    assert!(steps.hand.abs_diff(hand) <= 1, "hand steps {}", steps.hand);
    assert!(
        steps.physics.abs_diff(physics) <= 1,
        "avian steps {}",
        steps.physics
    );
    // ½ g t² = 4.9 m in 1 s, less the first frame's wait: avian really stepped it.
    assert!((4.0..5.0).contains(&fallen), "fell {fallen} m");
    assert!(
        app.world().get::<HandObject>(ball).is_some(),
        "the collider became a hand object with no component of ours"
    );
}

/// A hand with tissue, palm up (its frame's −Y along the world's +Y), driven by `forces`,
/// stepped `updates` times.
fn palm_up_hand(app: &mut App, forces: TendonForces, updates: u32) -> Entity {
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            HandTissue::default(),
            forces,
            Transform::from_rotation(Quat::from_rotation_x(std::f32::consts::PI)),
        ))
        .id();
    for _ in 0..updates {
        app.update();
    }
    hand
}

/// A dynamic ball of `radius` (m) and `mass` (kg) at `at` (m, `hand`'s frame), with avian
/// friction `friction` (its default without).
fn drop_ball(
    app: &mut App,
    hand: Entity,
    at: Vec3,
    (radius, mass): (f32, f32),
    friction: Option<f32>,
) -> Entity {
    let world_at = app
        .world()
        .get::<GlobalTransform>(hand)
        .unwrap()
        .transform_point(at);
    let mut ball = app.world_mut().spawn((
        RigidBody::Dynamic,
        Collider::sphere(radius),
        Mass(mass),
        Transform::from_translation(world_at),
    ));
    if let Some(f) = friction {
        ball.insert(Friction::new(f));
    }
    ball.id()
}

/// The ball's centre in the hand frame (m).
fn in_hand_frame(app: &App, hand: Entity, ball: Entity) -> Vec3 {
    let hand = app.world().get::<GlobalTransform>(hand).unwrap();
    let ball = app.world().get::<Position>(ball).unwrap().0;
    hand.affine().inverse().transform_point3(ball)
}

/// Steps (10 ms) the hand takes to turn from palm up to palm down.
const TURN_STEPS: u32 = 200;

/// Steps (10 ms) the ball is left to settle palm down before the 2 s hold is measured.
const SETTLE_STEPS: u32 = 50;

#[test]
#[ignore = "open (issue 13): held, but it creeps 2.66 mm in 2 s (bound 2 mm); with skin friction on the capsules it falls out"]
fn a_dynamic_ball_held_palm_down_in_a_power_grasp_slips_under_2_mm() {
    let mut app = avian_app(Duration::from_millis(10), 64.0);
    let palm_up = Quat::from_rotation_x(std::f32::consts::PI);
    let hand = palm_up_hand(&mut app, cup(), 50);
    // A 60 mm, 100 g ball laid into the cupped palm (1 cm above it), left to settle.
    let radius = 0.03;
    let above = Vec3::new(0.06, -(0.016 + radius + 0.01), 0.0);
    let ball = drop_ball(&mut app, hand, above, (radius, 0.1), Some(0.8));
    for _ in 0..150 {
        app.update();
    }
    // Close on it (the grasp example's power grasp), then turn the palm down over 2 s, let it
    // settle 0.5 s, and hold 2 s.
    *app.world_mut().get_mut::<TendonForces>(hand).unwrap() = power_grasp();
    for _ in 0..100 {
        app.update();
    }
    let grasped = in_hand_frame(&app, hand, ball);
    for k in 1..=TURN_STEPS {
        // About the world's Z, the hand's lateral axis: the fingertips go up and over, so the
        // ball rolls into the curled fingers (turned about the fingers' axis, it rolled out
        // past the little finger's side).
        let angle = std::f32::consts::PI * k as f32 / TURN_STEPS as f32;
        let turn = Quat::from_rotation_z(angle) * palm_up;
        app.world_mut().get_mut::<Transform>(hand).unwrap().rotation = turn;
        app.update();
    }
    for _ in 0..SETTLE_STEPS {
        app.update();
    }
    let start = in_hand_frame(&app, hand, ball);
    let mut worst = 0.0f32;
    for _ in 0..200 {
        app.update();
        worst = worst.max(in_hand_frame(&app, hand, ball).distance(start));
    }
    let now = in_hand_frame(&app, hand, ball);
    let load = app
        .world()
        .get::<HandObjectLoad>(ball)
        .copied()
        .unwrap_or_default();
    println!(
        "60 mm, 100 g ball grasped palm up at {:?} mm, turned palm down: at {:?} mm; held 2 s: worst slip {:.2} mm, end {:?} mm; the tissue's load on it {:?} N from {} nodes",
        grasped * 1e3,
        start * 1e3,
        worst * 1e3,
        now * 1e3,
        load.force,
        load.contacts
    );
    assert!(now.is_finite(), "the ball's pose stayed finite");
    assert!(worst <= 2e-3, "slip {:.2} mm", worst * 1e3);
}

#[test]
fn a_ball_dropped_into_the_cupped_hand_comes_to_rest_in_it() {
    // avian at its default 64 Hz, as in `examples/grasp.rs`.
    let mut app = avian_app(Duration::from_millis(10), 64.0);
    // Palm up, the fingers half-curled; the ball 10 cm above the palm.
    let hand = palm_up_hand(&mut app, cup(), 50);
    let above = Vec3::new(0.05, -0.10, 0.0);
    let ball = drop_ball(&mut app, hand, above, (0.02, 0.05), Some(0.8));
    let mut last = Vec3::ZERO;
    let mut settled = None;
    for step in 0..400 {
        app.update();
        let p = in_hand_frame(&app, hand, ball);
        // Settled: under 0.1 mm of motion per 10 ms step from here on.
        if p.distance(last) > 1e-4 {
            settled = None;
        } else if settled.is_none() {
            settled = Some(step);
        }
        last = p;
    }
    let speed = app.world().get::<LinearVelocity>(ball).unwrap().length();
    let place = in_hand_frame(&app, hand, ball);
    println!(
        "40 mm, 50 g ball dropped 10 cm into the cupped hand: after 4 s at {:?} mm in the hand frame, {:.2} mm/s, still since {:?} ms",
        place * 1e3,
        speed * 1e3,
        settled.map(|s| s * 10)
    );
    assert!(place.is_finite());
    assert!(speed < 0.01, "still moving at {speed} m/s");
    assert!(settled.is_some(), "it kept moving");
    // In the hand: palmar of the palm, over the palm or the fingers, between the edges.
    assert!(
        place.y < 0.0 && place.y > -0.05,
        "palmar of the palm: {place:?}"
    );
    assert!(
        place.x > 0.0 && place.x < 0.12 && place.z.abs() < 0.04,
        "over the palm or fingers: {place:?}"
    );
}

#[test]
fn a_ball_dropped_10_cm_onto_the_palm_is_stopped_by_its_bones_not_passed_through() {
    let mut app = avian_app(Duration::from_millis(10), 100.0);
    // Palm up, open.
    let hand = palm_up_hand(&mut app, TendonForces::default(), 10);
    let radius = 0.02;
    let ball = drop_ball(
        &mut app,
        hand,
        Vec3::new(0.04, -0.10, 0.0),
        (radius, 0.05),
        None,
    );
    // Hand frame: +Y is dorsal, the palm's bones are at about y = 0.
    let (mut nearest, mut fastest, mut stopped_at) = (f32::INFINITY, 0.0f32, None);
    for step in 0..40 {
        app.update();
        let p = in_hand_frame(&app, hand, ball);
        let v = app.world().get::<LinearVelocity>(ball).unwrap().length();
        fastest = fastest.max(v);
        nearest = nearest.min(-p.y);
        if stopped_at.is_none() && fastest > 1.0 && v < 0.25 * fastest {
            stopped_at = Some((step, p));
        }
    }
    println!(
        "40 mm, 50 g ball dropped 10 cm onto the open palm: {fastest:.2} m/s at impact, stopped at step {:?}; its centre came to {:.1} mm palmar of the hand frame's origin (radius 20 mm)",
        stopped_at.map(|(s, _)| s),
        nearest * 1e3
    );
    let (_, at) = stopped_at.expect("the ball was stopped");
    assert!(at.is_finite());
    // Stopped on the palmar side, by the bones and the clearance over them, not inside them.
    assert!(
        nearest > radius,
        "centre {:.1} mm palmar: the ball went into the palm",
        nearest * 1e3
    );
    assert!(
        app.world().get::<HandObject>(ball).is_some(),
        "the falling collider is an object for the hand's tissue"
    );
}

#[test]
fn a_kinematic_avian_ball_raised_into_the_palm_pad_is_pushed_back() {
    let mut app = avian_app(Duration::from_millis(10), 100.0);
    let hand = app
        .world_mut()
        .spawn((Hand::default(), HandTissue::default()))
        .id();
    app.update();
    let radius = 0.015;
    // Below the palm (hand frame −Y), rising 50 mm/s: avian moves it by its velocity.
    let ball = app
        .world_mut()
        .spawn((
            RigidBody::Kinematic,
            Collider::sphere(radius),
            LinearVelocity(Vec3::Y * 0.05),
            Transform::from_xyz(0.05, -0.05, 0.0),
        ))
        .id();
    let mut most = HandObjectLoad::default();
    for _ in 0..40 {
        app.update();
        if let Some(l) = app.world().get::<HandObjectLoad>(ball)
            && l.force.y < most.force.y
        {
            most = *l;
        }
    }
    let y = in_hand_frame(&app, hand, ball).y;
    println!(
        "kinematic avian ball raised into the palm (centre now {:.1} mm): most downward load {:?} N from {} nodes",
        y * 1e3,
        most.force,
        most.contacts
    );
    assert!(most.contacts > 0, "the tissue rested on the ball");
    assert!(most.force.y < 0.0, "the palm pushes the ball back down");
}
