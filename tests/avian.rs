//! The hand in an avian3d 0.7 App (feature `avian`): colliders are objects with no component
//! of ours, the hand's loads move dynamic bodies, and the two clocks keep their own rates.
#![cfg(feature = "avian")]

use std::time::Duration;

use avian3d::prelude::Friction;
use avian3d::prelude::*;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_hand::plugin::avian::{AvianStepTime, HandAvianSettings};
use bevy_hand::plugin::{HandClock, HandObject, HandObjectLoad, HandStep};
use bevy_hand::prelude::*;

#[path = "common/body_now.rs"]
mod body_now;
#[path = "common/grasp_forces.rs"]
mod grasp_forces;
use body_now::body_now;
use grasp_forces::{
    LATERAL_PINCH_CUBE, TIP_PINCH_CUBE, cup, index_bent, lateral_pinch_close, lateral_pinch_grip,
    lateral_pinch_targets, power_grasp, tip_pinch_close, tip_pinch_grip,
};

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
        HandAvianPlugin,
    ))
    .insert_resource(Time::<Fixed>::from_hz(physics_hz))
    // The rate asked for, not the hands': these tests check the coupling across two clocks.
    .insert_resource(HandAvianSettings {
        step_avian_with_hands: false,
        ..default()
    })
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

/// What the hands saw of a body at each of their steps: (their clock's time, its position).
#[derive(Resource, Default)]
struct SeenAtHandSteps(Vec<(Duration, Vec3)>);

/// Marks the body [`SeenAtHandSteps`] records.
#[derive(Component)]
struct Coasting;

/// The hands step at 100 Hz and avian at 64 Hz, so most hand steps fall between two avian
/// steps. A body coasting at 1 m/s, seen by the hands where avian's last step left it, would be
/// up to 15.6 mm behind where it is at their step (`plugin::avian`'s
/// `bodies_to_global_transforms` moves it on by its velocity): the hand would meet a
/// carried cube up to 1.6 mm off at 0.1 m/s. Each hand step must see it on its straight line
/// at the step's time, to f32 rounding.
#[test]
fn the_hands_see_a_moving_avian_body_where_it_is_at_their_own_step_time() {
    let mut app = avian_app(Duration::from_millis(10), 64.0);
    app.init_resource::<SeenAtHandSteps>();
    app.add_systems(
        HandStep,
        (|clock: Res<Time<HandClock>>,
          bodies: Query<&GlobalTransform, With<Coasting>>,
          mut seen: ResMut<SeenAtHandSteps>| {
            let now = clock.elapsed() + clock.context().dropped();
            for body in &bodies {
                seen.0.push((now, body.translation()));
            }
        })
        .after(HandSystems::Equilibrium)
        .before(HandSystems::Tissue),
    );
    app.world_mut()
        .spawn((Hand::default(), HandTissue::default()));
    app.update();
    // Far from the hand, coasting at 1 m/s along X with no gravity and nothing to touch.
    let speed = 1.0;
    let ball = app
        .world_mut()
        .spawn((
            Coasting,
            RigidBody::Dynamic,
            Collider::sphere(0.01),
            GravityScale(0.0),
            LinearVelocity(Vec3::X * speed),
            Transform::from_xyz(0.0, 0.5, 0.0),
        ))
        .id();
    for _ in 0..10 {
        app.update();
    }
    // Its line, from where avian's last step left it and when.
    let at = app
        .world()
        .resource::<AvianStepTime>()
        .0
        .expect("avian stepped");
    let x = app.world().get::<Position>(ball).unwrap().0;
    app.world_mut().resource_mut::<SeenAtHandSteps>().0.clear();
    for _ in 0..20 {
        app.update();
    }
    let seen = &app.world().resource::<SeenAtHandSteps>().0;
    assert!(seen.len() >= 20, "{} hand steps seen", seen.len());
    let mut worst = 0.0f32;
    let mut between = 0;
    for &(time, position) in seen {
        let dt = time.as_secs_f32() - at.as_secs_f32();
        let want = x + Vec3::X * speed * dt;
        worst = worst.max(position.distance(want));
        // Steps not on an avian step's time: where the old reading was off.
        if (dt * 64.0 - (dt * 64.0).round()).abs() > 0.05 {
            between += 1;
        }
    }
    println!(
        "a body at 1 m/s seen at {} hand steps ({between} between avian steps): at most {:.2e} m off its line",
        seen.len(),
        worst
    );
    assert!(between >= 10);
    assert!(worst <= 2e-6, "{worst} m off");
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

/// How a closed grasp is held once its object is let go.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Hold {
    /// By the tendon forces that closed it.
    ByForce,
    /// At the angles those forces reached, by joint targets ([`JointTargets::holding`]) for
    /// the digits named.
    ByPosition(&'static [Digit]),
}

/// Drives `hand` with `forces` for `steps` updates, holds it as `hold` says, then lets the
/// kinematic `body` go to avian (dynamic) and steps `settle` more.
fn close_and_let_go(
    app: &mut App,
    (hand, body): (Entity, Entity),
    (forces, steps): (TendonForces, u32),
    hold: Hold,
    settle: u32,
) {
    *app.world_mut().get_mut::<TendonForces>(hand).unwrap() = forces;
    for _ in 0..steps {
        app.update();
    }
    if let Hold::ByPosition(digits) = hold {
        let angles = app.world().get::<JointAngles>(hand).unwrap();
        let targets = JointTargets::holding(angles, digits);
        app.world_mut().entity_mut(hand).insert(targets);
    }
    app.world_mut().entity_mut(body).insert(RigidBody::Dynamic);
    for _ in 0..settle {
        app.update();
    }
}

/// The ball's centre in the hand frame (m).
fn in_hand_frame(app: &App, hand: Entity, ball: Entity) -> Vec3 {
    let hand = app.world().get::<GlobalTransform>(hand).unwrap();
    let ball = body_now(app, ball).translation;
    hand.affine().inverse().transform_point3(ball)
}

/// Every digit, for a grasp held by position.
const ALL_DIGITS: &[Digit] = &Digit::ALL;

/// The power grasp of a ball palm down, closed by tendon forces and held at the angles they
/// reached ([`Hold::ByPosition`]). The fingers wrap it and it is carried over; the bones,
/// through the squeezed pulp, carry most of the grip (the barriers' push), and their friction
/// on the ball (`collision::bone_friction`) keeps it from sliding along them.
///
/// The ball is measured at the frame's time, met by the hand at the hands' step time
/// (`plugin::avian`, `bodies_to_global_transforms`). Held by force the fingers give way and
/// the ball creeps (the figure printed beside the asserted one); held by position it stays
/// within 2 mm.
#[test]
fn a_dynamic_ball_held_palm_down_in_a_power_grasp_slips_under_2_mm() {
    let ten = Duration::from_millis(10);
    let by_force = hold_a_ball_palm_down(ten, Hold::ByForce);
    let worst = hold_a_ball_palm_down(ten, Hold::ByPosition(ALL_DIGITS));
    println!(
        "palm-down power grasp, worst slip over the 2 s hold: held by force {:.2} mm, held by position {:.2} mm",
        by_force * 1e3,
        worst * 1e3
    );
    assert!(worst <= 2e-3, "slip {:.2} mm", worst * 1e3);
}

/// The palm-down hold again with the hand's transform set once every 20, 33, 50 and 100 ms
/// frame (the viewer's software-rendered frames are that slow): a frame of several hand and
/// avian steps moves the hand through them in step with time (`plugin::motion`); a hand that
/// jumped a frame's turn at its first step would shake the ball loose.
#[test]
fn the_palm_down_hold_holds_at_slow_frame_rates_too() {
    for ms in [20, 33, 50, 100] {
        let worst = hold_a_ball_palm_down(Duration::from_millis(ms), Hold::ByPosition(ALL_DIGITS));
        assert!(worst <= 2e-3, "{ms} ms frames: slip {:.2} mm", worst * 1e3);
    }
}

/// The 60 mm, 100 g ball of the palm-down hold grasped palm up (10 ms frames) and held as `hold` says,
/// then turned palm down over 2 s, settled 0.5 s and held 2 s in frames of `frame` each (the
/// hand's transform set once a frame); the worst slip (m) over the hold, in the hand frame.
fn hold_a_ball_palm_down(frame: Duration, hold: Hold) -> f32 {
    let mut app = avian_app(Duration::from_millis(10), 64.0);
    let palm_up = Quat::from_rotation_x(std::f32::consts::PI);
    let hand = palm_up_hand(&mut app, cup(), 50);
    // A 60 mm, 100 g ball held on the palm over the fingers' bases (as if put there by the
    // other hand: kinematic) while the power grasp closes on it (the grasp example's forces),
    // then let go to avian and left 0.5 s palm up.
    let radius = 0.03;
    let place = Vec3::new(0.09, -(0.012 + radius), 0.0);
    let ball = drop_ball(&mut app, hand, place, (radius, 0.1), Some(0.8));
    app.world_mut()
        .entity_mut(ball)
        .insert(RigidBody::Kinematic);
    close_and_let_go(&mut app, (hand, ball), (power_grasp(), 100), hold, 50);
    let grasped = in_hand_frame(&app, hand, ball);
    app.insert_resource(TimeUpdateStrategy::ManualDuration(frame));
    let frames = |seconds: f64| (seconds / frame.as_secs_f64()).round() as u32;
    // Turn the palm down over 2 s about the world's Z, the hand's lateral axis (the
    // fingertips go up and over), let it settle 0.5 s, and hold 2 s.
    let turn_frames = frames(2.0);
    for k in 1..=turn_frames {
        let angle = std::f32::consts::PI * k as f32 / turn_frames as f32;
        let turn = Quat::from_rotation_z(angle) * palm_up;
        app.world_mut().get_mut::<Transform>(hand).unwrap().rotation = turn;
        app.update();
    }
    for _ in 0..frames(0.5) {
        app.update();
    }
    let start = in_hand_frame(&app, hand, ball);
    let mut worst = 0.0f32;
    let mut trace = Vec::new();
    let hold_frames = frames(2.0);
    for k in 1..=hold_frames {
        app.update();
        let slip = in_hand_frame(&app, hand, ball).distance(start);
        worst = worst.max(slip);
        if k % (hold_frames / 4).max(1) == 0 {
            trace.push(format!("{:.2}", slip * 1e3));
        }
    }
    let now = in_hand_frame(&app, hand, ball);
    let load = load_on(&app, ball);
    println!(
        "60 mm, 100 g ball grasped palm up at {:?} mm, held {hold:?}, turned palm down in {} ms frames: at {:?} mm; held 2 s: slip at 0.5 s intervals {} mm, worst {:.2} mm, end {:?} mm; the hand's load on it {:?} N (bones {:?} N, of it their friction {:?} N) from {} nodes",
        grasped * 1e3,
        frame.as_millis(),
        start * 1e3,
        trace.join(" "),
        worst * 1e3,
        now * 1e3,
        load.force,
        load.bone_force,
        load.bone_friction,
        load.contacts
    );
    assert!(now.is_finite(), "the ball's pose stayed finite");
    worst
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
    let mut steps = 0;
    // Up to 10 s; at rest once it has moved under 0.01 mm a step (1 mm/s) for 1 s. (Under
    // 0.1 mm a step, as this test first asked, it was "at rest" at 0.16 s while the palm pad,
    // dented by the fall, still lifted it by 2–3 mm/s; it comes to rest at 7.6 s.)
    // Its height over the palm (m; the hand frame's −Y is up), the lowest so far, and how far
    // it has risen above that: the bounce.
    let (mut lowest, mut bounce) = (f32::INFINITY, 0.0f32);
    while steps < 1000 && settled.is_none_or(|s| steps - s < 100) {
        app.update();
        let p = in_hand_frame(&app, hand, ball);
        lowest = lowest.min(-p.y);
        bounce = bounce.max(-p.y - lowest);
        if p.distance(last) > 1e-5 {
            settled = None;
        } else if settled.is_none() {
            settled = Some(steps);
        }
        last = p;
        steps += 1;
    }
    let speed = app.world().get::<LinearVelocity>(ball).unwrap().length();
    let place = in_hand_frame(&app, hand, ball);
    println!(
        "40 mm, 50 g ball dropped 10 cm into the cupped hand: bounced {:.2} mm; after {} ms at {:?} mm in the hand frame, {:.2} mm/s, still since {:?} ms",
        bounce * 1e3,
        steps * 10,
        place * 1e3,
        speed * 1e3,
        settled.map(|s| s * 10)
    );
    // The tissue's load acts on the ball (`HandAvianSettings::apply_tissue_loads`, on by
    // default): it must damp the fall, not throw the ball back up.
    assert!(
        app.world()
            .resource::<HandAvianSettings>()
            .apply_tissue_loads
    );
    assert!(bounce <= 5e-3, "bounced {bounce} m");
    assert!(place.is_finite());
    assert!(speed < 1e-3, "still moving at {speed} m/s");
    assert!(settled.is_some_and(|s| steps - s >= 100), "it kept moving");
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
    // The fastest it moves after it is stopped: the tissue's load, applied to it, must not
    // throw it (applied explicitly it left at 7.8 m/s).
    let mut rebound = 0.0f32;
    for step in 0..100 {
        app.update();
        let p = in_hand_frame(&app, hand, ball);
        let v = app.world().get::<LinearVelocity>(ball).unwrap().length();
        fastest = fastest.max(v);
        nearest = nearest.min(-p.y);
        if stopped_at.is_none() && fastest > 1.0 && v < 0.25 * fastest {
            stopped_at = Some((step, p));
        } else if stopped_at.is_some() {
            rebound = rebound.max(v);
        }
        let l = load_on(&app, ball);
        println!(
            "{step} p {:?} v {:?} F {:?} bones {:?} k {} n {}",
            p * 1e3,
            app.world().get::<LinearVelocity>(ball).unwrap().0,
            l.force,
            l.bone_force,
            l.stiffness,
            l.contacts
        );
    }
    let rest = in_hand_frame(&app, hand, ball);
    println!(
        "40 mm, 50 g ball dropped 10 cm onto the open palm: {fastest:.2} m/s at impact, stopped at step {:?}, no faster than {rebound:.3} m/s after; its centre came to {:.1} mm palmar of the hand frame's origin (radius 20 mm), at rest {:.1} mm",
        stopped_at.map(|(s, _)| s),
        nearest * 1e3,
        -rest.y * 1e3
    );
    assert!(
        rebound < 0.25 * fastest,
        "thrown back at {rebound} m/s after hitting at {fastest} m/s"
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

/// The hands' load on `body` this step (N, N·m; zero when none touches it).
fn load_on(app: &App, body: Entity) -> HandObjectLoad {
    app.world()
        .get::<HandObjectLoad>(body)
        .copied()
        .unwrap_or_default()
}

/// The cube's pose in the hand frame.
fn pose_in_hand_frame(app: &App, hand: Entity, body: Entity) -> Transform {
    let hand = app
        .world()
        .get::<GlobalTransform>(hand)
        .unwrap()
        .compute_transform();
    let Transform {
        translation: position,
        rotation,
        ..
    } = body_now(app, body);
    let inverse = hand.rotation.inverse();
    Transform::from_translation(inverse * (position - hand.translation))
        .with_rotation(inverse * rotation)
}

/// `body`'s centre in the frame of `hand`'s bone `id` (m).
fn in_bone_frame(
    app: &mut App,
    hand: Entity,
    id: bevy_hand::skeleton::BoneId,
    body: Entity,
) -> Vec3 {
    let centre = body_now(app, body).translation;
    let mut bones = app.world_mut().query::<(&Bone, &GlobalTransform)>();
    let (_, frame) = bones
        .iter(app.world())
        .find(|(b, _)| b.hand == hand && b.id == id)
        .expect("the bone");
    frame.affine().inverse().transform_point3(centre)
}

/// Steps (10 ms) of the wrist path the pinching hand is carried along.
const CARRY_STEPS: u32 = 200;

/// The tip pinch of `assets/scenarios/objects/tip_pinch_cube.ron`, closed by its
/// forces on the kinematic cube, held by position, let go and carried. The generic thumb's
/// pad cannot face the index's at a 20 mm gap (27° apart at best), so the pinch is planned
/// with its contacts rolled over the pulps (`OppositionGoal::roll`, `PINCH_ROLL`), where a
/// flat face touches a round pulp: the thumb's near its pad's centre, the index's 43° round
/// on its radial side, facing within 1.1°. (Asked to face with the pads' centres, the two
/// contacts stay 27° apart, both press the cube's same face, and the cube is lost.)
#[test]
fn a_cube_in_a_tip_pinch_goes_with_the_moving_hand() {
    let worst = tip_pinch().carried("tip pinch", Carry::Moving);
    assert!(worst <= 2e-3, "slip {:.2} mm", worst * 1e3);
}

/// The lateral ("key") pinch of `assets/scenarios/objects/lateral_pinch_cube.ron`, the
/// pinch the generic thumb can make on a 20 mm cube (the pads reach it to 0.01 mm, 2.9° from
/// facing): the thumb's pad on the radial side of the index's middle phalanx. Closed by its
/// forces, held by position, carried along the wrist path; slip measured on the thumb's
/// distal phalanx and the index's middle. Held by force the thumb's 4.7 N against the
/// index's 0.4 N leaves the two digits and the cube to move together along the grip, with
/// only the joints' springs against them (the control below prints it); held by position it
/// stays within 2 mm.
#[test]
fn a_cube_in_a_lateral_pinch_goes_with_the_moving_hand() {
    let worst = key_pinch(None).carried("lateral pinch", Carry::Moving);
    assert!(worst <= 2e-3, "slip {:.2} mm", worst * 1e3);
}

/// The key pinch closed by position too: joint targets bring the thumb and index to the
/// opposition pose (`skeleton::opposition_at`, the scenario's) over 0.4 s, the cube held
/// kinematic; the grip's forces press it, and it is held at the angles they reach. Held by
/// force it slides steadily (printed by the control below); held by position it stays within
/// 2 mm.
#[test]
fn a_cube_in_a_lateral_pinch_closed_by_position_goes_with_the_moving_hand() {
    let worst = key_pinch(Some(lateral_pinch_targets()))
        .carried("lateral pinch closed by position", Carry::Moving);
    assert!(worst <= 2e-3, "slip {:.2} mm", worst * 1e3);
}

/// The controls for the carried pinches: each held by position in a hand that stays still
/// (what the pinch does with nothing moving it), and the key pinches held by force, carried
/// and still (what the hold adds). Still and held by position, every pinch stays within
/// 0.5 mm; the by-force figures are printed, not asserted (they are what the hold is for).
#[test]
fn pinched_cubes_held_by_position_stay_put_in_a_still_hand_and_held_by_force_creep() {
    let tip = tip_pinch().carried("tip pinch", Carry::Still);
    let key = key_pinch(None).carried("lateral pinch", Carry::Still);
    let key_by_position = key_pinch(Some(lateral_pinch_targets()))
        .carried("lateral pinch closed by position", Carry::Still);
    let by_force = |carry| {
        Pinch {
            hold: Hold::ByForce,
            ..key_pinch(Some(lateral_pinch_targets()))
        }
        .carried("lateral pinch closed by position", carry)
    };
    let (carried_by_force, still_by_force) = (by_force(Carry::Moving), by_force(Carry::Still));
    let key_by_force = |carry| {
        Pinch {
            hold: Hold::ByForce,
            ..key_pinch(None)
        }
        .carried("lateral pinch", carry)
    };
    println!(
        "worst slip on the pads; held by position, the hand still: tip pinch {:.2} mm, lateral pinch {:.2} mm, lateral pinch closed by position {:.2} mm; held by force: lateral pinch closed by position carried {:.2} mm, still {:.2} mm; lateral pinch carried {:.2} mm, still {:.2} mm",
        tip * 1e3,
        key * 1e3,
        key_by_position * 1e3,
        carried_by_force * 1e3,
        still_by_force * 1e3,
        key_by_force(Carry::Moving) * 1e3,
        key_by_force(Carry::Still) * 1e3,
    );
    assert!(tip <= 0.5e-3, "{:.2} mm", tip * 1e3);
    assert!(key <= 0.5e-3, "{:.2} mm", key * 1e3);
    assert!(key_by_position <= 0.5e-3, "{:.2} mm", key_by_position * 1e3);
}

/// The tip pinch in a hand whose pads face: a hand whose thumb and index hinge about oblique
/// axes ([`DofModel::axis_tilt`](bevy_hand::anatomy::DofModel)) and whose thumb MCP and IP
/// may hyperextend 30°, the values a random search over tilts found to bring the pads 20 mm
/// apart within 10° of facing (the generic hand: 27°). Not an anatomy the crate claims (the
/// index's PIP and DIP axes lean 28°): a check that the carried tip pinch holds once the pads
/// face, held by position, at grips of 1–6 N. These slips move by up to 0.3 mm with the last
/// bit of the pose. The generic hand's own tip pinch (above) rolls its contacts over the
/// pulps instead.
#[test]
fn a_cube_in_a_tip_pinch_by_a_hand_whose_pads_face_goes_with_the_moving_hand() {
    use bevy_hand::anatomy::JointLimits;
    let mut model = HandModel::generic();
    let tilt = |model: &mut HandModel, digit: Digit, kind: DofKind, degrees: f32| {
        let dofs = &mut model.digits[digit.index()].dofs;
        let dof = dofs.iter_mut().find(|d| d.kind == kind).expect("the DOF");
        dof.axis_tilt = f64::from(degrees).to_radians();
    };
    for (kind, degrees) in [
        (DofKind::CmcFlexion, -16.0),
        (DofKind::CmcAbduction, -30.0),
        (DofKind::McpFlexion, -29.0),
        (DofKind::Ip, 22.0),
    ] {
        tilt(&mut model, Digit::Thumb, kind, degrees);
    }
    for (kind, degrees) in [
        (DofKind::McpFlexion, -29.0),
        (DofKind::Pip, 28.0),
        (DofKind::Dip, 28.0),
    ] {
        tilt(&mut model, Digit::Index, kind, degrees);
    }
    for dof in &mut model.digits[Digit::Thumb.index()].dofs {
        if matches!(dof.kind, DofKind::McpFlexion | DofKind::Ip) {
            dof.limits = JointLimits {
                min: -30f64.to_radians(),
                ..dof.limits
            };
        }
    }
    let gripping = planned_tip_pinch(&model, index_bent([45.0, 55.0, 20.0]), 0.0);
    let worst = gripping(2.0).carried("tip pinch by oblique axes", Carry::Moving);
    let still = gripping(2.0).carried("tip pinch by oblique axes", Carry::Still);
    println!(
        "oblique axes, 2 N grip, the hand still: worst slip {:.2} mm",
        still * 1e3
    );
    assert!(worst <= 2e-3, "slip {:.2} mm", worst * 1e3);
    assert!(still <= 2e-3, "still: slip {:.2} mm", still * 1e3);
    // The same gripped harder or softer (N).
    for grip in [1.0, 3.0, 4.0, 6.0] {
        let slip = gripping(grip).carried("tip pinch by oblique axes", Carry::Moving);
        println!(
            "oblique axes, {grip} N grip: worst slip {:.2} mm",
            slip * 1e3
        );
        assert!(slip <= 2e-3, "{grip} N grip: slip {:.2} mm", slip * 1e3);
    }
}

/// The tip pinch of `assets/scenarios/objects/tip_pinch_cube.ron`, slip measured on the
/// index's distal phalanx.
fn tip_pinch() -> Pinch {
    let (place, turn) = TIP_PINCH_CUBE;
    Pinch {
        model: HandModel::generic(),
        close: tip_pinch_close(),
        grip: tip_pinch_grip(),
        place,
        turn,
        index_pad: 2,
        by_position: None,
        hold: Hold::ByPosition(PINCH_DIGITS),
        settle: RELEASE_SETTLE,
    }
}

/// A tip pinch of a 20 mm cube planned for `model`: the thumb and index angles and the
/// contacts on their pulps from `opposition_at` (the index near `prefer`, the contacts
/// rolling up to `roll` rad over the pulps), the cube between the contacts and shifted 6 mm
/// along the thumb's distal phalanx as in the scenario, and, for a grip (N), the pinch closed
/// with no grip and then gripping, from `Opposition::grip_forces`. Prints where the pinch is.
fn planned_tip_pinch(
    model: &HandModel,
    prefer: bevy_hand::skeleton::AngleTable,
    roll: f64,
) -> impl Fn(f64) -> Pinch + use<> {
    use bevy_hand::skeleton::{OppositionGoal, OppositionSite, SolverOptions, opposition_at};
    let goal = OppositionGoal {
        finger: Digit::Index,
        site: OppositionSite::Pad,
        gap: 0.02,
        prefer: Some(prefer),
        roll,
    };
    let found = opposition_at(model, &goal).expect("the hand has a thumb");
    let degrees = |digit: Digit| -> Vec<String> {
        model
            .digit(digit)
            .dofs
            .iter()
            .map(|d| {
                format!(
                    "{:.0}",
                    found.angles[digit.index()][d.kind.index()].to_degrees()
                )
            })
            .collect()
    };
    println!(
        "tip pinch planned: the contacts 20 mm apart missed by {:.2} mm, {:.1}° from facing, rolled over the pulps by thumb {:.0}° / {:.0}°, index {:.0}° / {:.0}°; thumb [{}]°, index [{}]°",
        found.miss * 1e3,
        found.facing.to_degrees(),
        found.thumb_roll[0].to_degrees(),
        found.thumb_roll[1].to_degrees(),
        found.finger_roll[0].to_degrees(),
        found.finger_roll[1].to_degrees(),
        degrees(Digit::Thumb).join(", "),
        degrees(Digit::Index).join(", "),
    );
    assert!(found.miss < 0.5e-3, "missed by {} m", found.miss);
    assert!(found.facing < 10f64.to_radians());
    let frame = found.between(model);
    let centre = (frame.translation + frame.rotation * bevy::math::DVec3::Y * 6e-3).as_vec3();
    let turn = frame.rotation.to_scaled_axis().as_vec3();
    let model = model.clone();
    move |grip: f64| {
        let forces = |grip: f64, transition: f64| TendonForces {
            target: found
                .grip_forces(&model, grip, &SolverOptions::default())
                .expect("grip forces")
                .forces,
            transition,
            ..Default::default()
        };
        Pinch {
            close: forces(0.0, 0.4),
            grip: forces(grip, 0.3),
            model: model.clone(),
            place: centre.to_array(),
            turn: turn.to_array(),
            index_pad: 2,
            by_position: None,
            hold: Hold::ByPosition(PINCH_DIGITS),
            settle: RELEASE_SETTLE,
        }
    }
}

/// The key pinch of `assets/scenarios/objects/lateral_pinch_cube.ron`, closed by force or by
/// the joint targets `by_position`; slip measured on the index's middle phalanx.
fn key_pinch(by_position: Option<JointTargets>) -> Pinch {
    let (place, turn) = LATERAL_PINCH_CUBE;
    Pinch {
        model: HandModel::generic(),
        close: lateral_pinch_close(),
        grip: lateral_pinch_grip(),
        place,
        turn,
        index_pad: 1,
        by_position,
        hold: Hold::ByPosition(PINCH_DIGITS),
        settle: RELEASE_SETTLE,
    }
}

/// Whether the hand moves along the wrist path once the pinched cube is let go.
#[derive(Clone, Copy, PartialEq)]
enum Carry {
    /// 15 cm forward and 10 cm up, turning 60° and 30°, over 2 s, then 0.5 s still.
    Moving,
    /// Still for the same 2.5 s: the control, what the pinch does with nothing moving it.
    Still,
}

/// A 20 mm, 10 g cube pinched by a hand of `model`: closed on by `close` (kinematic, 0.6 s;
/// by the joint targets `by_position` instead, if given, taken away after, the forces left
/// where they put them), gripped by `grip` (0.4 s), let go to avian.
struct Pinch {
    model: HandModel,
    close: TendonForces,
    grip: TendonForces,
    /// The cube's centre (m), hand frame.
    place: [f32; 3],
    /// The cube's rotation vector (rad), hand frame.
    turn: [f32; 3],
    /// The index's phalanx the slip is measured on (the thumb's is its distal one).
    index_pad: usize,
    by_position: Option<JointTargets>,
    /// How the closed pinch is held once the cube is let go.
    hold: Hold,
    /// Steps (10 ms) from the release to the start of the measure.
    settle: u32,
}

/// The digits of a pinch, for a pinch held by position.
const PINCH_DIGITS: &[Digit] = &[Digit::Thumb, Digit::Index];

/// Steps (10 ms) a let-go pinch settles before its slip is measured.
const RELEASE_SETTLE: u32 = 30;

impl Pinch {
    /// The worst slip (m) on the thumb's distal phalanx and the index's `index_pad` over the
    /// wrist path, or over its still control.
    fn carried(self, label: &str, carry: Carry) -> f32 {
        let Pinch {
            model,
            close,
            grip,
            place,
            turn,
            index_pad,
            by_position,
            hold,
            settle,
        } = self;
        let mut app = avian_app(Duration::from_millis(10), 64.0);
        // Palm down, as when picking a cube off a table.
        let hand = app
            .world_mut()
            .spawn((Hand::new(model), HandTissue::default(), close))
            .id();
        app.update();
        // The 20 mm, 10 g cube where the pinch closes on it, held kinematic while the pads close
        // (0.6 s) and grip (0.4 s); then it is let go to avian.
        let at = app
            .world()
            .get::<GlobalTransform>(hand)
            .unwrap()
            .compute_transform()
            * Transform::from_translation(Vec3::from(place))
                .with_rotation(Quat::from_scaled_axis(Vec3::from(turn)));
        let cube = app
            .world_mut()
            .spawn((
                RigidBody::Kinematic,
                Collider::cuboid(0.02, 0.02, 0.02),
                Mass(0.01),
                at,
            ))
            .id();
        let closing_by_position = by_position.is_some();
        if let Some(targets) = by_position {
            app.world_mut().entity_mut(hand).insert(targets);
        }
        for _ in 0..60 {
            app.update();
        }
        if closing_by_position {
            app.world_mut().entity_mut(hand).remove::<JointTargets>();
        }
        close_and_let_go(&mut app, (hand, cube), (grip, 40), hold, settle);
        let start = pose_in_hand_frame(&app, hand, cube);
        let released = start.translation.distance(Vec3::from(place));
        // Slip is the cube's motion on the two pads: in the frames of the thumb's distal phalanx
        // and the index's `index_pad`. (In the hand frame it also moves as the digits, force
        // sources, give way together under its turning weight; the digits' own weight is off,
        // `HandSettings::gravity_enabled`'s default.)
        use bevy_hand::skeleton::BoneId;
        let pads = [
            BoneId::Phalanx(Digit::Thumb, 1),
            BoneId::Phalanx(Digit::Index, index_pad),
        ];
        let on_pads = |app: &mut App| pads.map(|id| in_bone_frame(app, hand, id, cube));
        let pads_start = on_pads(&mut app);
        // The wrist path: 15 cm forward and 10 cm up, turning 60° about the vertical and 30°
        // about the forearm, over 2 s (smooth: the speed is zero at both ends), then 0.5 s still.
        let (mut worst, mut worst_in_hand) = (0.0f32, 0.0f32);
        let mut trace = Vec::new();
        for k in 1..=CARRY_STEPS + 50 {
            let s = (k.min(CARRY_STEPS) as f32 / CARRY_STEPS as f32).clamp(0.0, 1.0);
            let eased = match carry {
                Carry::Moving => s * s * (3.0 - 2.0 * s),
                Carry::Still => 0.0,
            };
            let mut transform = app.world_mut().get_mut::<Transform>(hand).unwrap();
            transform.translation = Vec3::new(0.15, 0.10, 0.0) * eased;
            transform.rotation = Quat::from_rotation_y(std::f32::consts::FRAC_PI_3 * eased)
                * Quat::from_rotation_x(std::f32::consts::FRAC_PI_6 * eased);
            app.update();
            let now = on_pads(&mut app);
            let slip = now
                .iter()
                .zip(&pads_start)
                .map(|(a, b)| a.distance(*b))
                .fold(0.0f32, f32::max);
            worst = worst.max(slip);
            let in_hand = pose_in_hand_frame(&app, hand, cube);
            worst_in_hand = worst_in_hand.max(in_hand.translation.distance(start.translation));
            if k % 50 == 0 {
                trace.push(format!("{:.2}", slip * 1e3));
            }
            if k % 20 == 0 {
                let a = app.world().get::<JointAngles>(hand).unwrap();
                let l = load_on(&app, cube);
                let turned = in_hand.rotation.angle_between(start.rotation).to_degrees();
                println!(
                    "{k}: slip {:.2} in hand {:.2} turned {turned:.1} deg; thumb {:?} index {:?}; F {:?} bones {:?} n {}",
                    slip * 1e3,
                    in_hand.translation.distance(start.translation) * 1e3,
                    [
                        DofKind::CmcFlexion,
                        DofKind::CmcAbduction,
                        DofKind::McpFlexion,
                        DofKind::Ip
                    ]
                    .map(|d| (a.get(Digit::Thumb, d).to_degrees() * 10.0).round() / 10.0),
                    [DofKind::McpFlexion, DofKind::Pip, DofKind::Dip].map(|d| (a
                        .get(Digit::Index, d)
                        .to_degrees()
                        * 10.0)
                        .round()
                        / 10.0),
                    l.force,
                    l.bone_force,
                    l.contacts
                );
            }
        }
        let end = pose_in_hand_frame(&app, hand, cube);
        let load = load_on(&app, cube);
        let path = match carry {
            Carry::Moving => "carried 15 cm and turned 60° and 30° over 2 s, held 0.5 s",
            Carry::Still => "the hand still for 2.5 s",
        };
        println!(
            "20 mm, 10 g cube in a {label}, held {}: {:.2} mm from where it was pinched once let go; {path}: slip on the pads at 0.5 s intervals {} mm, worst {:.2} mm (in the hand frame {:.2} mm), end {:?} mm (hand frame); the hand's load on it {:?} N from {} nodes",
            match hold {
                Hold::ByForce => "by force",
                Hold::ByPosition(_) => "by position",
            },
            released * 1e3,
            trace.join(" "),
            worst * 1e3,
            worst_in_hand * 1e3,
            end.translation * 1e3,
            load.force,
            load.contacts
        );
        assert!(end.translation.is_finite());
        worst
    }
}

/// The soft ball's surface nodes (m, hand frame: the hand is unturned at the origin).
fn soft_ball_nodes(app: &mut App) -> Vec<Vec3> {
    let mut meshes = app.world_mut().query::<(&SoftTissue, &Name)>();
    let tissue = meshes
        .iter(app.world())
        .find(|(_, n)| n.as_str() == "soft ball")
        .map(|(t, _)| *t)
        .expect("the soft ball's mesh");
    bevy_hand::plugin::tissue_surface_positions(app.world(), tissue)
        .into_iter()
        .map(Vec3::from)
        .collect()
}

/// A hand at the origin and a 40 mm soft ball 30 cm beside it, left 1 s on avian's static
/// floor: the hand's tissue simulates the ball, avian's colliders are objects for it.
fn soft_ball_on_a_floor() -> (App, Entity, Entity) {
    let mut app = avian_app(Duration::from_millis(10), 64.0);
    let hand = app
        .world_mut()
        .spawn((Hand::default(), HandTissue::default()))
        .id();
    app.update();
    let radius = 0.02;
    let centre = Vec3::new(0.3, 0.0, 0.0);
    let ball = app
        .world_mut()
        .spawn((
            SoftBall::new(hand, radius as f64),
            Transform::from_translation(centre),
        ))
        .id();
    app.world_mut().spawn((
        RigidBody::Static,
        Collider::cuboid(0.2, 0.02, 0.2),
        Transform::from_translation(centre - Vec3::Y * (radius + 0.0105)),
    ));
    for _ in 0..100 {
        app.update();
    }
    (app, hand, ball)
}

#[test]
fn a_soft_ball_squeezed_to_half_by_an_avian_plate_springs_back() {
    let (mut app, hand, ball) = soft_ball_on_a_floor();
    let rest = app.world().get::<Transform>(ball).unwrap().translation;
    let extent = |nodes: &[Vec3]| {
        let (lo, hi) = nodes.iter().fold((f32::MAX, f32::MIN), |(lo, hi), p| {
            (lo.min(p.y), hi.max(p.y))
        });
        hi - lo
    };
    let before = extent(&soft_ball_nodes(&mut app));
    // A kinematic plate 1 mm above it comes down at 20 mm/s to half its height, stays 0.5 s,
    // and goes up again.
    let top = rest.y + before / 2.0 + 0.001;
    let plate = app
        .world_mut()
        .spawn((
            RigidBody::Kinematic,
            Collider::cuboid(0.1, 0.02, 0.1),
            Transform::from_translation(Vec3::new(rest.x, top + 0.01, rest.z)),
        ))
        .id();
    let (mut squeezed, mut penetration, mut volume_error) = (f32::MAX, 0.0f64, 0.0f64);
    let speed = 0.02;
    let travel = 0.001 + before / 2.0;
    let down = (travel / speed / 0.01).round() as u32;
    for k in 0..(down + 50 + down + 100) {
        let v = if k < down {
            -speed
        } else if k < down + 50 {
            0.0
        } else if k < 2 * down + 50 {
            speed
        } else {
            0.0
        };
        app.world_mut().get_mut::<LinearVelocity>(plate).unwrap().0 = Vec3::Y * v;
        app.update();

        let nodes = soft_ball_nodes(&mut app);
        assert!(nodes.iter().all(|p| p.is_finite()), "no NaN in the ball");
        squeezed = squeezed.min(extent(&nodes));
        let stats = app.world().get::<HandStats>(hand).unwrap();
        penetration = penetration.max(stats.tissue.max_penetration_after);
        volume_error = volume_error.max(stats.tissue.max_volume_error);
    }
    // Up and clear: let it come back for 1 s more.
    for _ in 0..100 {
        app.update();
    }
    let after = extent(&soft_ball_nodes(&mut app));
    let end_error = app
        .world()
        .get::<HandStats>(hand)
        .unwrap()
        .tissue
        .max_volume_error;
    println!(
        "40 mm soft ball on avian's floor, {:.1} mm tall at rest; squeezed by a kinematic plate to {:.1} mm ({:.0} % of its height), released: {:.1} mm tall; volume error at most {:.2e} while squeezed, {:.2e} after; deepest penetration {:.4} mm",
        before * 1e3,
        squeezed * 1e3,
        100.0 * squeezed / before,
        after * 1e3,
        volume_error,
        end_error,
        penetration * 1e3
    );
    assert!(
        squeezed <= 0.55 * before,
        "squeezed to {squeezed} of {before} m"
    );
    assert!(end_error <= 0.01, "volume error {end_error} after release");
    assert!(penetration <= 0.05e-3, "penetration {penetration} m");
    assert!(
        (after - before).abs() <= 0.1 * before,
        "sprang back to {after} of {before} m"
    );
}

/// Free soft bodies live in their hand's frame (the core's tissue system is the hand's):
/// when the hand moves, `hold_soft_balls_in_the_world` moves a ball's nodes back by the
/// frame's motion (without it this ball was thrown 1.5 m). A static plate 1 mm over it, which
/// sweeps through the ball's frame as the hand moves, does not push it either.
#[test]
fn a_soft_ball_resting_on_a_floor_stays_put_while_the_hand_moves() {
    let (mut app, hand, ball) = soft_ball_on_a_floor();
    let resting = app.world().get::<Transform>(ball).unwrap().translation;
    let top = soft_ball_nodes(&mut app)
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    app.world_mut().spawn((
        RigidBody::Static,
        Collider::cuboid(0.1, 0.01, 0.1),
        Transform::from_translation(Vec3::new(resting.x, top + 0.001 + 0.005, resting.z)),
    ));
    for _ in 0..5 {
        app.update();
    }
    for k in 1..=50 {
        let s = k as f32 / 50.0;
        let mut t = app.world_mut().get_mut::<Transform>(hand).unwrap();
        t.translation = Vec3::new(-0.1, 0.0, 0.05) * s;
        t.rotation = Quat::from_rotation_y(0.5 * s);
        app.update();
    }
    let moved = app
        .world()
        .get::<Transform>(ball)
        .unwrap()
        .translation
        .distance(resting);
    println!(
        "the hand moved 11 cm and turned 29° over 0.5 s: the soft ball on the floor, a plate 1 mm over it, moved {:.1} mm",
        moved * 1e3
    );
    assert!(moved < 1e-3, "the ball moved {moved} m with the hand");
}

#[test]
fn with_the_feature_but_without_avian_s_plugins_the_hand_still_steps() {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        TransformPlugin,
        bevy::asset::AssetPlugin::default(),
        HandPlugin::default(),
        HandAvianPlugin,
    ))
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(
        10,
    )));
    let hand = app
        .world_mut()
        .spawn((Hand::default(), HandTissue::default(), cup()))
        .id();
    for _ in 0..30 {
        app.update();
    }
    let stats = app.world().get::<HandStats>(hand).unwrap();
    assert!(stats.steps >= 25, "{} steps", stats.steps);
}

/// A sensor (avian's trigger volume, which bodies pass through) is no object for the hands:
/// a collider that becomes one loses its object, and gets it back when it stops being one.
#[test]
fn a_sensor_collider_is_not_an_object_for_the_hands() {
    let mut app = avian_app(Duration::from_millis(16), 60.0);
    let solid = app
        .world_mut()
        .spawn((
            RigidBody::Static,
            Collider::sphere(0.03),
            Transform::default(),
        ))
        .id();
    let sensor = app
        .world_mut()
        .spawn((
            RigidBody::Static,
            Collider::sphere(0.03),
            Sensor,
            Transform::from_xyz(0.2, 0.0, 0.0),
        ))
        .id();
    for _ in 0..3 {
        app.update();
    }
    let has = |app: &App, e: Entity| app.world().get::<HandObject>(e).is_some();
    assert!(has(&app, solid), "a plain collider is an object");
    assert!(!has(&app, sensor), "a sensor is not");
    app.world_mut().entity_mut(solid).insert(Sensor);
    app.update();
    assert!(
        !has(&app, solid),
        "a collider that became a sensor lost its object"
    );
    app.world_mut().entity_mut(solid).remove::<Sensor>();
    app.update();
    assert!(
        has(&app, solid),
        "and got it back when it stopped being one"
    );
}

/// The hands fall under avian's gravity: their `HandSettings::gravity` takes avian's `Gravity`
/// when the App starts and whenever it changes.
#[test]
fn the_hands_gravity_follows_avians() {
    let mut app = avian_app(Duration::from_millis(16), 60.0);
    app.insert_resource(Gravity(Vec3::new(0.0, 0.0, -5.0)));
    app.update();
    let gravity = |app: &App| app.world().resource::<HandSettings>().gravity;
    assert_eq!(gravity(&app), Vec3::new(0.0, 0.0, -5.0));
    app.world_mut().resource_mut::<Gravity>().0 = Vec3::new(1.0, -3.0, 0.0);
    app.update();
    assert_eq!(gravity(&app), Vec3::new(1.0, -3.0, 0.0));
}

/// With `HandAvianSettings::follow_gravity` off the hands keep the gravity they were given
/// (weightless soft bodies under a world that falls).
#[test]
fn the_hands_keep_their_own_gravity_when_told() {
    let mut app = avian_app(Duration::from_millis(16), 60.0);
    app.insert_resource(bevy_hand::plugin::avian::HandAvianSettings {
        follow_gravity: false,
        step_avian_with_hands: false,
        ..default()
    });
    app.world_mut().resource_mut::<HandSettings>().gravity = Vec3::ZERO;
    app.insert_resource(Gravity(Vec3::new(0.0, 0.0, -5.0)));
    app.update();
    assert_eq!(app.world().resource::<HandSettings>().gravity, Vec3::ZERO);
}

/// The hands meet only the colliders their layers interact with (avian's rule), and their
/// bones' capsules carry those layers, so avian's bodies on other layers pass them too; a
/// change of the hands' layers takes and lets go of objects to match.
#[test]
fn the_hands_meet_only_the_colliders_their_layers_interact_with() {
    use bevy_hand::plugin::avian::{BoneCollider, HandAvianSettings};
    let mut app = avian_app(Duration::from_millis(16), 60.0);
    palm_up_hand(&mut app, TendonForces::default(), 2);
    let other_layer = CollisionLayers::new(LayerMask(0b10), LayerMask(0b10));
    let plain = app
        .world_mut()
        .spawn((
            RigidBody::Static,
            Collider::sphere(0.03),
            Transform::from_xyz(0.3, 0.0, 0.0),
        ))
        .id();
    let apart = app
        .world_mut()
        .spawn((
            RigidBody::Static,
            Collider::sphere(0.03),
            other_layer,
            Transform::from_xyz(0.5, 0.0, 0.0),
        ))
        .id();
    for _ in 0..2 {
        app.update();
    }
    let has = |app: &App, e: Entity| app.world().get::<HandObject>(e).is_some();
    assert!(
        has(&app, plain),
        "a collider on the default layer is an object"
    );
    assert!(
        !has(&app, apart),
        "one on a layer the hands do not meet is not"
    );
    app.world_mut().resource_mut::<HandAvianSettings>().layers = other_layer;
    for _ in 0..2 {
        app.update();
    }
    assert!(!has(&app, plain), "the hands moved off the default layer");
    assert!(has(&app, apart), "and onto the other one");
    let mut capsules = app
        .world_mut()
        .query_filtered::<&CollisionLayers, With<BoneCollider>>();
    let layers: Vec<CollisionLayers> = capsules.iter(app.world()).copied().collect();
    assert!(!layers.is_empty(), "the bones have capsules");
    assert!(
        layers.iter().all(|l| *l == other_layer),
        "every capsule is on the hands' layers"
    );
}

/// The coupling is a plugin of its own: with the feature on, avian's and the hands' plugins
/// in the App but no `HandAvianPlugin`, a collider is no object for the hands and the bones
/// get no capsules; adding the plugin to the same kind of App gives both.
#[test]
fn without_the_avian_plugin_the_hands_and_avian_do_not_meet() {
    let build = |coupled: bool| {
        let mut app = App::new();
        app.add_plugins((
            MinimalPlugins,
            TransformPlugin,
            bevy::asset::AssetPlugin::default(),
            PhysicsPlugins::default(),
            HandPlugin::default(),
        ))
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(
            10,
        )));
        if coupled {
            app.add_plugins(HandAvianPlugin);
        }
        app.finish();
        app.cleanup();
        app.world_mut().spawn(Hand::default());
        let ball = app
            .world_mut()
            .spawn((Collider::sphere(0.02), Transform::from_xyz(0.05, 0.1, 0.0)))
            .id();
        for _ in 0..3 {
            app.update();
        }
        let world = app.world_mut();
        let capsules = world
            .query::<&bevy_hand::plugin::avian::BoneCollider>()
            .iter(world)
            .count();
        (world.get::<HandObject>(ball).is_some(), capsules)
    };
    assert_eq!(build(false), (false, 0), "without the plugin");
    let (object, capsules) = build(true);
    assert!(
        object && capsules >= 15,
        "with it: object {object}, {capsules} capsules"
    );
}

/// The other half of the two-way coupling (`HandAvianSettings::capsule_reaction`): a 200 g,
/// 20 mm ball dropped 30 cm (2.4 m/s) onto the middle phalanx of a palm-up, open index finger
/// gets through the pulp within a step and strikes the bone's capsule, and avian's impulse on
/// the capsule reaches the joints. The finger, pushed dorsally, gives way further than with
/// the impulses kept from it (only the tissue's and the barriers' pushes reaching its
/// joints, the capsule an unmoving wall), and 1.5 s later it is back within 1° of where the
/// same fall leaves it without them. (Dropped 10 cm, the tissue and the barriers stop the
/// ball before the capsule: nothing to take back.)
#[test]
fn a_ball_striking_a_finger_s_capsule_pushes_the_finger() {
    let strike = |reaction: bool| {
        let mut app = avian_app(Duration::from_millis(10), 100.0);
        app.insert_resource(HandAvianSettings {
            capsule_reaction: reaction,
            step_avian_with_hands: false,
            ..default()
        });
        let hand = palm_up_hand(&mut app, TendonForces::default(), 10);
        let middle = {
            let world = app.world_mut();
            let mut bones = world.query::<(&Bone, &GlobalTransform)>();
            let (_, g) = bones
                .iter(world)
                .find(|(b, _)| {
                    b.hand == hand && b.id == bevy_hand::skeleton::BoneId::Phalanx(Digit::Index, 1)
                })
                .expect("the index middle phalanx");
            g.translation()
        };
        let hand_frame = *app.world().get::<GlobalTransform>(hand).unwrap();
        let above =
            hand_frame.affine().inverse().transform_point3(middle) + Vec3::new(0.005, -0.3, 0.0);
        let ball = drop_ball(&mut app, hand, above, (0.01, 0.2), None);
        let rest = app
            .world()
            .get::<JointAngles>(hand)
            .unwrap()
            .get(Digit::Index, DofKind::McpFlexion);
        let mcp = |app: &App| {
            app.world()
                .get::<JointAngles>(hand)
                .unwrap()
                .get(Digit::Index, DofKind::McpFlexion)
        };
        let mut most = 0.0f64;
        for _ in 0..60 {
            app.update();
            most = most.max((mcp(&app) - rest).abs());
        }
        for _ in 0..150 {
            app.update();
        }
        let _ = ball;
        (most.to_degrees(), mcp(&app).to_degrees())
    };
    let ((with, with_end), (without, without_end)) = (strike(true), strike(false));
    println!(
        "200 g ball dropped 30 cm onto the index: the MCP gives way at most {with:.2}° with avian's impulses on the capsule reaching the joints, {without:.2}° without; 1.5 s later at {with_end:.2}° and {without_end:.2}°"
    );
    assert!(with > without + 2.0, "{with}° against {without}°");
    assert!(
        (with_end - without_end).abs() < 1.0,
        "{with_end}° against {without_end}°"
    );
}

/// At startup the plugin sets avian's fixed clock to the hands' δ (10 ms), so that each avian
/// step follows one hand step; with `step_avian_with_hands` off it keeps the App's rate, and a
/// hand clock of another δ is followed too.
#[test]
fn avian_steps_with_the_hands_unless_told_not_to() {
    let fixed_after_startup = |settings: Option<HandAvianSettings>, hand_dt: f64| {
        let mut app = App::new();
        app.add_plugins((
            MinimalPlugins,
            TransformPlugin,
            bevy::asset::AssetPlugin::default(),
            PhysicsPlugins::default(),
            HandPlugin::default().with_timestep(hand_dt),
            HandAvianPlugin,
        ))
        .insert_resource(Time::<Fixed>::from_hz(64.0));
        if let Some(s) = settings {
            app.insert_resource(s);
        }
        app.finish();
        app.cleanup();
        app.update();
        app.world().resource::<Time<Fixed>>().timestep()
    };
    assert_eq!(fixed_after_startup(None, 0.01), Duration::from_millis(10));
    assert_eq!(fixed_after_startup(None, 0.005), Duration::from_millis(5));
    let off = HandAvianSettings {
        step_avian_with_hands: false,
        ..default()
    };
    assert_eq!(
        fixed_after_startup(Some(off), 0.01),
        Duration::from_micros(15625)
    );
}
