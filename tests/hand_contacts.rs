//! Contact you can read in an App: a ball under the index fingertip, pressed by the flexors
//! until the distal bone's barrier pushes it through the pulp, is heard as a `HandContactStart` with the bone
//! and a non-zero force (as a message and by an observer on the ball); the hand's
//! `HandContacts` sum to the ball's `HandObjectLoad`, force and barrier share alike (the two
//! reports of one set of pushes); and the ball taken away ends every contact it began.

use std::time::Duration;

use bevy::prelude::*;
use bevy_hand::plugin::{
    HandContactEnd, HandContactEvents, HandContactStart, HandContacts, HandObject, HandObjectLoad,
    tissue_surface_positions,
};
use bevy_hand::prelude::*;
use bevy_hand::skeleton::BoneId;

mod common;

use common::app::headless_app;

/// What the test hears: messages read after each update, events seen by the ball's observer.
#[derive(Resource, Default)]
struct Heard {
    started: Vec<HandContactStart>,
    ended: Vec<HandContactEnd>,
    observed: Vec<HandContactStart>,
}

fn listen(
    mut heard: ResMut<Heard>,
    mut started: MessageReader<HandContactStart>,
    mut ended: MessageReader<HandContactEnd>,
) {
    heard.started.extend(started.read().copied());
    heard.ended.extend(ended.read().copied());
}

#[test]
fn a_barrier_held_press_is_heard_with_its_bone_and_force_and_ends_when_the_ball_leaves() {
    let mut app = headless_app(Duration::from_millis(10), false);
    app.init_resource::<Heard>().add_systems(Update, listen);
    app.world_mut()
        .resource_mut::<HandSettings>()
        .tissue_reaction = true;
    let hand = app
        .world_mut()
        .spawn((Hand::default(), HandTissue::default(), Transform::default()))
        .id();
    for _ in 0..20 {
        app.update();
    }
    let (pulp, pulp_transform) = {
        let world = app.world_mut();
        let mut q = world.query::<(&SoftTissue, &Name, &GlobalTransform)>();
        let (t, _, g) = q
            .iter(world)
            .find(|(t, n, _)| t.hand == hand && n.as_str().contains("index distal"))
            .expect("the index distal pulp");
        (*t, *g)
    };
    let lowest = tissue_surface_positions(app.world(), pulp)
        .into_iter()
        .map(|p| pulp_transform.transform_point(Vec3::from_array(p)))
        .min_by(|a, b| a.y.total_cmp(&b.y))
        .expect("nodes");
    let radius = 0.01;
    let below = |rise: f32| Transform::from_translation(lowest - Vec3::Y * (radius + 1e-3 - rise));
    let ball = app
        .world_mut()
        .spawn((HandObject::sphere(radius), HandContactEvents, below(0.0)))
        .observe(|touch: On<HandContactStart>, mut heard: ResMut<Heard>| {
            heard.observed.push(*touch);
        })
        .id();
    // The index flexors press the fingertip onto the ball until the distal bone's barrier
    // carries 50 mN of the push.
    let press = TendonForces::default()
        .with(Digit::Index, TendonKind::Fdp, 3.0)
        .with(Digit::Index, TendonKind::Fds, 2.0)
        .with_transition(0.2);
    app.world_mut().entity_mut(hand).insert(press);
    let mut barrier_step = None;
    for step in 1..=150 {
        app.update();
        let load = app
            .world()
            .get::<HandObjectLoad>(ball)
            .copied()
            .unwrap_or_default();
        if load.bone_force.length() > 0.05 {
            barrier_step = Some(step);
            break;
        }
    }
    let barrier_step = barrier_step.expect("the distal bone's barrier presses the ball");
    let load = *app.world().get::<HandObjectLoad>(ball).unwrap();
    let contacts = app
        .world()
        .get::<HandContacts>(hand)
        .unwrap()
        .contacts
        .clone();
    let distal = Some(BoneId::Phalanx(Digit::Index, 2));
    println!(
        "barrier from step {barrier_step}: load {} N (bones {} N); contacts {:?}",
        load.force, load.bone_force, contacts
    );
    // The two reports of the same pushes agree, to f32 rounding.
    let sum: Vec3 = contacts.iter().map(|c| c.force).sum();
    let barrier: Vec3 = contacts.iter().map(|c| c.barrier_force).sum();
    assert!(
        (sum - load.force).length() <= 1e-4 * load.force.length().max(1e-3),
        "contacts {sum} N, load {} N",
        load.force
    );
    assert!(
        (barrier - load.bone_force).length() <= 1e-4 * load.bone_force.length().max(1e-3),
        "barriers {barrier} N, load's bones {} N",
        load.bone_force
    );
    let held = contacts
        .iter()
        .find(|c| c.bone == distal && c.barrier_force.length() > 0.05)
        .expect("the distal phalanx's contact carries its barrier");
    assert!(held.object == ball);
    assert!(
        held.normal.y > 0.5,
        "the ball's top faces the pad above it: {}",
        held.normal
    );
    assert!(
        (held.point
            - app
                .world()
                .get::<GlobalTransform>(ball)
                .unwrap()
                .translation())
        .length()
            < radius + 2e-3,
        "the point is on the ball: {}",
        held.point
    );
    let heard = app.world().resource::<Heard>();
    let start = heard
        .started
        .iter()
        .find(|s| s.bone == distal && s.object == ball)
        .expect("a start for the distal phalanx");
    assert!(start.hand == hand && start.entity == ball);
    assert!(start.force.length() > 0.0 && start.force.is_finite());
    assert!(
        heard
            .observed
            .iter()
            .any(|s| s.entity == ball && s.bone == distal),
        "the ball's observer heard the distal phalanx"
    );
    let began = heard.started.len();
    // Taken away: every contact it began ends, and the hand touches nothing.
    *app.world_mut().get_mut::<Transform>(ball).unwrap() = below(-0.02);
    for _ in 0..5 {
        app.update();
    }
    let heard = app.world().resource::<Heard>();
    assert_eq!(
        heard.ended.len(),
        began,
        "{:?} against {:?}",
        heard.ended,
        heard.started
    );
    for s in &heard.started {
        assert!(
            heard
                .ended
                .iter()
                .any(|e| e.bone == s.bone && e.object == s.object),
            "{s:?} ended"
        );
    }
    assert!(
        app.world()
            .get::<HandContacts>(hand)
            .unwrap()
            .contacts
            .is_empty()
    );
}
