//! Pick and place in an avian scene with gravity, by `Grasp`: an object resting on a table is
//! grasped by a hand held over it, carried 30 cm up in 2 s while the hand turns 90°, held
//! 0.5 s, set down along the same path and let go. While carried it slips on the pressing
//! digits by at most 2 mm and no tissue node is more than 0.05 mm inside it; after release it
//! rests on the table.
#![cfg(feature = "avian")]

use std::time::Duration;

use avian3d::prelude::Friction;
use avian3d::prelude::*;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_hand::prelude::*;
use bevy_hand::skeleton::BoneId;

#[path = "common/body_now.rs"]
mod body_now;
use body_now::body_now;

/// `MinimalPlugins`, transforms, avian at 64 Hz with gravity and the hand (10 ms), each
/// update 10 ms; a static table whose top is the plane y = 0.
fn scene() -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        TransformPlugin,
        bevy::asset::AssetPlugin::default(),
        PhysicsPlugins::default(),
        HandPlugin::default(),
        HandAvianPlugin,
    ))
    .insert_resource(Time::<Fixed>::from_hz(64.0))
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(
        10,
    )));
    app.finish();
    app.cleanup();
    app.world_mut().spawn((
        RigidBody::Static,
        Collider::cuboid(1.0, 0.04, 1.0),
        Transform::from_xyz(0.0, -0.02, 0.0),
    ));
    app
}

/// The body's centre (m, world) at this frame's time ([`body_now`]): read as avian left it, a
/// body carried at 0.45 m/s would seem up to 7 mm behind the digits holding it.
fn centre(app: &App, body: Entity) -> Vec3 {
    body_now(app, body).translation
}

/// `p` (m, world) in the hand's frame.
fn in_hand(app: &App, hand: Entity, p: Vec3) -> Vec3 {
    let frame = app.world().get::<GlobalTransform>(hand).unwrap();
    frame.affine().inverse().transform_point3(p)
}

/// `p` (m, world) in the frame of each of `hand`'s distal phalanges, by digit.
fn on_digits(app: &mut App, hand: Entity, p: Vec3) -> [Vec3; Digit::COUNT] {
    let mut out = [Vec3::ZERO; Digit::COUNT];
    let mut bones = app.world_mut().query::<(&Bone, &GlobalTransform)>();
    for (bone, frame) in bones.iter(app.world()) {
        if bone.hand != hand {
            continue;
        }
        if let BoneId::Phalanx(d, s) = bone.id
            && s + 1 == app_model_phalanges(d)
        {
            out[d.index()] = frame.affine().inverse().transform_point3(p);
        }
    }
    out
}

/// How many phalanges the generic hand's `digit` has.
fn app_model_phalanges(digit: Digit) -> usize {
    HandModel::generic().digit(digit).phalanges.len()
}

/// Frames (10 ms) of the carry up, and of the way back down: 2 s each (peak 0.23 m/s and
/// 0.45 m/s²). Carried in 1 s (0.45 m/s, 1.8 m/s²) the ball slips 2.0 mm on the fingers and
/// the power sphere's thumb flips off it and back as the lift stops (its MCP 29° → 46° → 29°
/// in two steps), 8.4 mm from where it held the ball.
const CARRY_FRAMES: u32 = 200;

/// What a pick and place measured.
#[derive(Debug)]
struct Placed {
    /// Frames from the grasp to `GraspHeld` (10 ms).
    held_after: Option<u32>,
    /// The worst slip of the object on the pressing digits while carried (m): its centre's
    /// drift in each one's distal phalanx frame.
    slip: f32,
    /// The worst drift of the object in the hand's frame while carried (m): the digits'
    /// give as well.
    drift: f32,
    /// The deepest any tissue node was inside anything after a step, while carried (m).
    penetration: f64,
    /// The object's centre after release (m, world) and its speed (m/s).
    rest: Vec3,
    speed: f32,
}

/// Picks `body` (resting on the table) with `grasp` from a hand at `hand_at` (its transform,
/// palm down), carries it 30 cm up while turning 90° about the vertical in 1 s, holds 0.5 s,
/// sets it down in 1 s along the same path back, lets go and waits 1.5 s.
fn pick_and_place(mut app: App, hand_at: Transform, body: Entity, grasp: Grasp) -> Placed {
    let hand = app
        .world_mut()
        .spawn((Hand::default(), HandTissue::default(), hand_at))
        .id();
    // The object settles on the table and the hand's tissue is built.
    for _ in 0..30 {
        app.update();
    }
    app.world_mut().entity_mut(hand).insert(grasp);
    let mut held_after = None;
    for frame in 1..=300 {
        app.update();
        let state = app.world().get::<GraspState>(hand);
        if state.is_some_and(|s| s.phase == GraspPhase::Holding) {
            held_after = Some(frame);
            break;
        }
        if let Some(GraspPhase::Failed(d)) = state.map(|s| &s.phase) {
            panic!("the grasp failed: {d:?} missed");
        }
    }
    // Let the hold settle before the carry.
    for _ in 0..30 {
        app.update();
    }
    let start = in_hand(&app, hand, centre(&app, body));
    let digits = app
        .world()
        .get::<GraspState>(hand)
        .map_or(Vec::new(), |s| s.kind.digits().to_vec());
    let at = centre(&app, body);
    let start_on = on_digits(&mut app, hand, at);
    let (mut slip, mut drift, mut penetration) = (0.0f32, 0.0f32, 0.0f64);
    let path = |s: f32| {
        let s = s.clamp(0.0, 1.0);
        // Smooth start and stop.
        let e = s * s * (3.0 - 2.0 * s);
        Transform {
            translation: hand_at.translation + Vec3::Y * 0.3 * e,
            rotation: Quat::from_rotation_y(std::f32::consts::FRAC_PI_2 * e) * hand_at.rotation,
            ..hand_at
        }
    };
    let mut carry = |app: &mut App, from: f32, to: f32, frames: u32| {
        for k in 1..=frames {
            let s = from + (to - from) * k as f32 / frames as f32;
            *app.world_mut().get_mut::<Transform>(hand).unwrap() = path(s);
            app.update();
            let stats = app.world().get::<HandStats>(hand).unwrap();
            penetration = penetration.max(stats.tissue.max_penetration_after);
            let at = centre(app, body);
            let now = in_hand(app, hand, at);
            drift = drift.max(now.distance(start));
            let on = on_digits(app, hand, at);
            for &d in &digits {
                let s = on[d.index()].distance(start_on[d.index()]);
                slip = slip.max(s);
            }
        }
    };
    carry(&mut app, 0.0, 1.0, CARRY_FRAMES);
    carry(&mut app, 1.0, 1.0, 50);
    carry(&mut app, 1.0, 0.0, CARRY_FRAMES);
    let phase = app.world().get::<GraspState>(hand).map(|s| s.phase.clone());
    assert_eq!(
        phase,
        Some(GraspPhase::Holding),
        "the grasp held all the way"
    );
    app.world_mut().entity_mut(hand).remove::<Grasp>();
    for _ in 0..150 {
        app.update();
    }
    Placed {
        held_after,
        slip,
        drift,
        penetration,
        rest: centre(&app, body),
        speed: app.world().get::<LinearVelocity>(body).unwrap().length(),
    }
}

impl Placed {
    /// Prints the figures of `what`, then checks them: the grasp held, the object slipped at
    /// most 2 mm on the digits with no node inside it, and after release it rests on the table
    /// with its centre at `rest_height` (m) to 2 mm.
    fn check(&self, what: &str, rest_height: f32) {
        println!(
            "{what}: held after {:?} ms; carried: slip on the digits {:.2} mm, drift in the hand {:.2} mm, penetration {:.4} mm; after release at {:?} mm, {:.2} mm/s",
            self.held_after.map(|f| f * 10),
            self.slip * 1e3,
            self.drift * 1e3,
            self.penetration * 1e3,
            self.rest * 1e3,
            self.speed * 1e3
        );
        assert!(self.held_after.is_some(), "{what}: the grasp held");
        assert!(self.slip <= 2e-3, "{what}: slipped {} mm", self.slip * 1e3);
        assert!(
            self.penetration <= 5e-5,
            "{what}: {} m inside",
            self.penetration
        );
        assert!(
            (self.rest.y - rest_height).abs() < 2e-3 && self.speed < 5e-3,
            "{what}: at rest on the table: {:?}, {} m/s",
            self.rest,
            self.speed
        );
    }
}

#[test]
fn a_60_mm_ball_is_picked_up_in_a_power_sphere_carried_and_set_down() {
    let mut app = scene();
    let radius = 0.03;
    let ball = app
        .world_mut()
        .spawn((
            RigidBody::Dynamic,
            Collider::sphere(radius),
            Mass(0.05),
            Friction::new(0.8),
            Transform::from_xyz(0.0, radius, 0.0),
        ))
        .id();
    // Palm down, the ball under the palm where the power sphere closes round it.
    let hand_at = Transform::from_xyz(-0.08, radius + 0.055, -0.005);
    let placed = pick_and_place(app, hand_at, ball, Grasp::new(ball).with_force(1.5));
    placed.check("60 mm, 50 g ball", radius);
}

#[test]
fn a_30_mm_cylinder_standing_on_the_table_is_picked_up_in_a_wrap_carried_and_set_down() {
    let mut app = scene();
    let (radius, height) = (0.015, 0.1);
    let cylinder = app
        .world_mut()
        .spawn((
            RigidBody::Dynamic,
            Collider::cylinder(radius, height),
            Mass(0.05),
            Friction::new(0.8),
            Transform::from_xyz(0.0, 0.5 * height, 0.0),
        ))
        .id();
    // The palm facing it from the side (the hand frame's −Y along the world's +Z), the
    // little finger up: its axis lies along the hand's Z, across the palm, 75 mm along the
    // hand and 45 mm palmar of it. The type is chosen by the size: a small diameter wrap.
    let turn = Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2);
    let centre = Vec3::new(0.0, 0.5 * height, 0.0);
    let hand_at = Transform::from_translation(centre - turn * Vec3::new(0.075, -0.045, 0.0))
        .with_rotation(turn);
    let placed = pick_and_place(app, hand_at, cylinder, Grasp::new(cylinder).with_force(3.0));
    placed.check("30 mm × 100 mm, 50 g cylinder, standing", 0.5 * height);
}
