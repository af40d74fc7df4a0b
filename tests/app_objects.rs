//! Objects in a headless App: an entity with a `HandObject` and a transform pushes the
//! hand's tissue, whichever way the hand is placed and turned, and gets the load; contact
//! start and end are messages; despawning it lets the hand go on; with the reaction on, it
//! pushes the finger back.

use std::time::Duration;

use bevy::prelude::*;
use bevy_hand::plugin::{
    HandObject, HandObjectLoad, ObjectContactEnded, ObjectContactStarted, tissue_surface_positions,
};
use bevy_hand::prelude::*;
use parry3d::shape::SharedShape;

mod common;

use common::app::headless_app;

#[test]
fn a_ball_pressed_into_the_palm_of_a_turned_hand_is_pushed_back_and_reported() {
    let mut app = headless_app(Duration::from_millis(10), false);
    // The hand somewhere in the world, turned: the object's pose must come into its frame.
    let hand_transform =
        Transform::from_xyz(0.3, 1.0, -0.2).with_rotation(Quat::from_rotation_y(1.0));
    let hand = app
        .world_mut()
        .spawn((Hand::default(), HandTissue::default(), hand_transform))
        .id();
    app.update();
    // The palm pad's most palmar node (hand frame −Y), in the world.
    let (palm, palm_transform) = {
        let world = app.world_mut();
        let mut q = world.query::<(&SoftTissue, &Name, &GlobalTransform)>();
        let (t, _, g) = q
            .iter(world)
            .find(|(t, n, _)| t.hand == hand && n.as_str() == "palm pad")
            .expect("a palm pad");
        (*t, *g)
    };
    let lowest = tissue_surface_positions(app.world(), palm)
        .into_iter()
        .map(Vec3::from_array)
        .min_by(|a, b| a.y.total_cmp(&b.y))
        .expect("nodes");
    let radius = 0.015;
    // A ball below the palm, its top 1 mm short of the pad; then raised 3 mm into it.
    let below = |rise: f32| {
        let local = lowest - Vec3::Y * (radius + 1e-3 - rise);
        Transform::from_translation(palm_transform.transform_point(local))
    };
    let ball = app
        .world_mut()
        .spawn((HandObject::new(SharedShape::ball(radius)), below(0.0)))
        .id();
    let (mut started, mut ended) = (0, 0);
    let mut most = 0;
    let mut load = HandObjectLoad::default();
    for step in 1..=40 {
        let rise = (step as f32 * 0.1e-3).min(3e-3);
        *app.world_mut().get_mut::<Transform>(ball).unwrap() = below(rise);
        app.update();
        started += app
            .world_mut()
            .resource_mut::<Messages<ObjectContactStarted>>()
            .drain()
            .filter(|m| m.hand == hand && m.object == ball)
            .count();
        ended += app
            .world_mut()
            .resource_mut::<Messages<ObjectContactEnded>>()
            .drain()
            .count();
        if let Some(l) = app.world().get::<HandObjectLoad>(ball)
            && l.contacts >= most
        {
            most = l.contacts;
            load = *l;
        }
    }
    // The palm faces the hand's −Y: the tissue pushes the ball that way, in the world.
    let palmar = (hand_transform.rotation * Vec3::NEG_Y).normalize();
    println!(
        "ball 2 mm into the palm pad: {most} nodes holding force on it, load {:?} N (along the palm's normal {:.3} N)",
        load.force,
        load.force.dot(palmar)
    );
    assert!(started >= 1, "the contact started");
    // The palm pad's nodes are several millimetres apart at the paper's resolution.
    assert!(most >= 1, "the ball touched the pad: {most} nodes");
    assert!(
        load.force.dot(palmar) > 0.0,
        "the pad pushes the ball away from the palm: {:?}",
        load.force
    );
    // Lower it away: the contact ends, once for every start (nodes that bounce off the ball
    // and are caught again start it again: a known chatter); despawn it: the hand steps on.
    *app.world_mut().get_mut::<Transform>(ball).unwrap() = below(-0.02);
    for _ in 0..45 {
        app.update();
        ended += app
            .world_mut()
            .resource_mut::<Messages<ObjectContactEnded>>()
            .drain()
            .count();
        started += app
            .world_mut()
            .resource_mut::<Messages<ObjectContactStarted>>()
            .drain()
            .count();
    }
    println!("{started} contact starts and {ended} ends over the press and withdrawal");
    assert_eq!(ended, started, "every start has its end");
    assert_eq!(
        app.world().get::<HandObjectLoad>(ball).map(|l| l.contacts),
        Some(0),
        "nothing rests on the withdrawn ball"
    );
    app.world_mut().despawn(ball);
    for _ in 0..3 {
        app.update();
    }
}

#[test]
fn a_degenerate_object_is_left_out_and_the_hand_keeps_stepping() {
    let mut app = headless_app(Duration::from_millis(10), false);
    let hand = app
        .world_mut()
        .spawn((Hand::default(), HandTissue::default()))
        .id();
    let bad = app
        .world_mut()
        .spawn((
            HandObject::new(SharedShape::ball(0.0)),
            Transform::default(),
        ))
        .id();
    // A good object far from the hand: linked, so it gets a load each step.
    let good = app
        .world_mut()
        .spawn((
            HandObject::new(SharedShape::ball(0.01)),
            Transform::from_xyz(0.0, 1.0, 0.0),
        ))
        .id();
    for _ in 0..5 {
        app.update();
    }
    assert!(app.world().get::<JointAngles>(hand).is_some());
    assert!(
        app.world().get::<HandObjectLoad>(good).is_some(),
        "the good object takes part"
    );
    assert!(
        app.world().get::<HandObjectLoad>(bad).is_none(),
        "the degenerate one is left out"
    );
}

#[test]
fn with_the_reaction_on_a_ball_raised_under_the_fingertip_pushes_the_finger_back() {
    let mut app = headless_app(Duration::from_millis(10), false);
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
    let before = app.world().get::<JointAngles>(hand).unwrap().clone();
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
        .spawn((HandObject::new(SharedShape::ball(radius)), below(0.0)))
        .id();
    for step in 1..=60 {
        let rise = (step as f32 * 0.1e-3).min(4e-3);
        *app.world_mut().get_mut::<Transform>(ball).unwrap() = below(rise);
        app.update();
    }
    let after = app.world().get::<JointAngles>(hand).unwrap().clone();
    let (dip, mcp) = (
        (Digit::Index, DofKind::Dip),
        (Digit::Index, DofKind::McpFlexion),
    );
    let torque = after.contact_torque[mcp.0.index()][mcp.1.index()];
    let load = *app.world().get::<HandObjectLoad>(ball).unwrap();
    println!(
        "index MCP {:.1}° → {:.1}°, DIP {:.1}° → {:.1}°, contact torque at the MCP {torque:.4} N·m, \
         load on the ball {} N",
        before.degrees(mcp.0, mcp.1),
        after.degrees(mcp.0, mcp.1),
        before.degrees(dip.0, dip.1),
        after.degrees(dip.0, dip.1),
        load.force
    );
    assert!(torque < 0.0, "the ball extends the MCP: {torque} N·m");
    assert!(
        after.get(mcp.0, mcp.1) < before.get(mcp.0, mcp.1) - 0.01,
        "the finger is pushed back"
    );
    assert!(
        load.force.y < 0.0,
        "the hand pushes the ball down: {}",
        load.force
    );
    for row in after.angles.iter().chain(after.contact_torque.iter()) {
        assert!(row.iter().all(|v| v.is_finite()));
    }
}
