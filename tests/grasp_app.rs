//! `Grasp` in a headless App: put on a hand beside a 60 mm ball it chooses a power sphere,
//! closes and holds with every digit near its force (`GraspHeld`, the bones' contacts on the
//! ball in `HandContacts`), and removed it lets go (`GraspReleased`) and the hand opens off
//! the ball; a grasp of a ball out of reach is a `GraspFailed` naming the digits; a grasp of
//! an entity that is no object fails at once; a bad force is a `HandInputError`; a cube put
//! where `GraspState::placement` says is held by the tip pinch.

use std::time::Duration;

use bevy::prelude::*;
use bevy_hand::plugin::{HandContacts, HandObject};
use bevy_hand::prelude::*;

mod common;

use common::app::headless_app;

#[derive(Resource, Default)]
struct Heard {
    held: Vec<GraspHeld>,
    failed: Vec<GraspFailed>,
    released: Vec<GraspReleased>,
    errors: Vec<String>,
}

fn listen(
    mut heard: ResMut<Heard>,
    mut held: MessageReader<GraspHeld>,
    mut failed: MessageReader<GraspFailed>,
    mut released: MessageReader<GraspReleased>,
    mut errors: MessageReader<HandInputError>,
) {
    heard.held.extend(held.read().copied());
    heard.failed.extend(failed.read().cloned());
    heard.released.extend(released.read().copied());
    heard
        .errors
        .extend(errors.read().map(|e| e.error.to_string()));
}

fn app() -> App {
    let mut app = headless_app(Duration::from_millis(10), false);
    app.init_resource::<Heard>().add_systems(Update, listen);
    app
}

fn touching(app: &App, hand: Entity, ball: Entity) -> usize {
    app.world().get::<HandContacts>(hand).map_or(0, |c| {
        c.contacts.iter().filter(|c| c.object == ball).count()
    })
}

#[test]
fn a_grasp_closes_on_a_ball_holds_it_and_lets_go_when_removed() {
    let mut app = app();
    let ball = app
        .world_mut()
        .spawn((
            HandObject::sphere(0.03),
            Transform::from_xyz(0.08, -0.055, 0.005),
        ))
        .id();
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            HandTissue::default(),
            Grasp::new(ball).with_force(1.0),
        ))
        .id();
    for _ in 0..200 {
        app.update();
    }
    let state = app.world().get::<GraspState>(hand).unwrap().clone();
    let bones = touching(&app, hand, ball);
    println!(
        "grasp of a 60 mm ball: {:?}, {:?}, digits push {:?} N, {bones} bones on the ball",
        state.kind,
        state.phase,
        state.force.map(|f| (f * 1000.0).round() / 1000.0)
    );
    assert_eq!(state.kind, GraspKind::PowerSphere, "chosen by size");
    assert_eq!(state.phase, GraspPhase::Holding);
    for f in state.force {
        assert!((0.5..=1.5).contains(&f), "{f} N for 1 N");
    }
    let heard = app.world().resource::<Heard>();
    assert_eq!(heard.held.len(), 1, "one GraspHeld: {:?}", heard.held);
    assert_eq!((heard.held[0].hand, heard.held[0].object), (hand, ball));
    assert!(bones >= 5, "{bones} bones push the ball");

    app.world_mut().entity_mut(hand).remove::<Grasp>();
    for _ in 0..80 {
        app.update();
    }
    let heard = app.world().resource::<Heard>();
    assert_eq!(heard.released.len(), 1);
    assert!(app.world().get::<GraspState>(hand).is_none());
    let still = touching(&app, hand, ball);
    assert!(
        still < bones,
        "{still} bones still push the ball after letting go"
    );
}

#[test]
fn a_grasp_of_a_ball_out_of_reach_fails_naming_the_digits() {
    let mut app = app();
    let ball = app
        .world_mut()
        .spawn((
            HandObject::sphere(0.03),
            Transform::from_xyz(0.08, -0.25, 0.0),
        ))
        .id();
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            HandTissue::default(),
            Grasp::new(ball).with_kind(GraspKind::PowerSphere),
        ))
        .id();
    for _ in 0..250 {
        app.update();
    }
    let heard = app.world().resource::<Heard>();
    assert_eq!(heard.failed.len(), 1, "{:?}", heard.failed);
    assert_eq!(
        heard.failed[0].digits.len(),
        5,
        "{:?}",
        heard.failed[0].digits
    );
    assert!(heard.held.is_empty());
    let state = app.world().get::<GraspState>(hand).unwrap();
    assert!(matches!(state.phase, GraspPhase::Failed(_)));
}

#[test]
fn a_grasp_of_no_object_or_with_a_bad_force_is_heard_at_once() {
    let mut app = app();
    let nothing = app.world_mut().spawn(Transform::default()).id();
    let ball = app
        .world_mut()
        .spawn((
            HandObject::sphere(0.03),
            Transform::from_xyz(0.08, -0.055, 0.005),
        ))
        .id();
    app.world_mut()
        .spawn((Hand::default(), HandTissue::default(), Grasp::new(nothing)));
    let bad = app
        .world_mut()
        .spawn((
            Hand::default(),
            HandTissue::default(),
            Grasp::new(ball).with_force(f64::NAN),
        ))
        .id();
    for _ in 0..5 {
        app.update();
    }
    let heard = app.world().resource::<Heard>();
    assert_eq!(heard.failed.len(), 1, "{:?}", heard.failed);
    assert_eq!(heard.failed[0].object, nothing);
    assert!(heard.failed[0].digits.is_empty());
    assert!(
        heard
            .errors
            .iter()
            .any(|e| e.contains("force") && e.contains("NaN")),
        "{:?}",
        heard.errors
    );
    assert!(
        app.world().get::<Grasp>(bad).is_none(),
        "the bad grasp is removed"
    );
}

/// A cube put where `GraspState::placement` says (the tip pinch's placement, in the hand's
/// frame) is held by the pinch, both pads pushing: a hand turned and moved anywhere pinches a
/// cube placed by it.
#[test]
fn a_cube_put_at_the_tip_pinch_s_placement_is_held() {
    let mut app = app();
    let hand_at = Transform::from_xyz(0.3, 0.2, -0.1).with_rotation(Quat::from_rotation_y(1.0));
    // Far from the hand first: only the placement is asked for.
    let cube = app
        .world_mut()
        .spawn((
            HandObject::from(Cuboid::from_length(0.02)),
            Transform::from_xyz(5.0, 0.0, 0.0),
        ))
        .id();
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            HandTissue::default(),
            hand_at,
            Grasp::new(cube).with_force(2.0),
        ))
        .id();
    let mut placement = None;
    for _ in 0..5 {
        app.update();
        placement = app
            .world()
            .get::<GraspState>(hand)
            .and_then(|s| s.placement);
        if placement.is_some() {
            break;
        }
    }
    let placement = placement.expect("a tip pinch has a placement");
    assert_eq!(
        app.world().get::<GraspState>(hand).unwrap().kind,
        GraspKind::TipPinch
    );
    // Start again with the cube there: a new grasp closes on it.
    app.world_mut().entity_mut(hand).remove::<Grasp>();
    app.update();
    *app.world_mut().get_mut::<Transform>(cube).unwrap() = hand_at * placement;
    app.world_mut()
        .entity_mut(hand)
        .insert(Grasp::new(cube).with_force(2.0));
    let mut held_at = None;
    for frame in 1..=300 {
        app.update();
        if app.world().get::<GraspState>(hand).map(|s| &s.phase) == Some(&GraspPhase::Holding) {
            held_at = Some(frame);
            break;
        }
    }
    let force = app.world().get::<GraspState>(hand).unwrap().force;
    println!(
        "tip pinch of a cube at its placement {placement:?}: held after {held_at:?} frames, pushes {force:.2?} N"
    );
    assert!(held_at.is_some(), "held");
    assert!(force[Digit::Thumb.index()] > 1.0 && force[Digit::Index.index()] > 1.0);
}
