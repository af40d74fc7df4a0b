//! The cost of avian beside the hand: one hand with tissue, palm up and cupped, in a headless
//! App, (1) without avian, (2) with avian and no bodies, (3) with avian and a 40 mm ball
//! dropped onto the palm every 0.5 s at a seeded random place (they roll off onto a floor and
//! stay there), (4) the same balls dropped 1 m away from the hand. Prints the wall time per App update (one 10 ms hand step each; avian at
//! 64 Hz): mean, median, p95, worst, and the real-time factor, all measured in one run.
//!
//! ```sh
//! cargo run --release --features avian --example avian_drop
//! ```

#[path = "common/rng.rs"]
mod rng;
#[path = "common/stats.rs"]
mod stats;
use rng::Rng;

use std::time::{Duration, Instant};

use avian3d::prelude::*;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_hand::prelude::*;

#[path = "../tests/common/grasp_forces.rs"]
mod grasp_forces;

const UPDATES: usize = 600;

#[derive(Clone, Copy, PartialEq)]
enum Scene {
    HandOnly,
    AvianNoBodies,
    AvianDroppedBalls,
    AvianBallsAway,
}

fn run(scene: Scene) -> (Vec<f64>, u64, usize) {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        TransformPlugin,
        bevy::asset::AssetPlugin::default(),
    ));
    if scene != Scene::HandOnly {
        app.add_plugins(PhysicsPlugins::default());
    }
    app.add_plugins(HandPlugin::default())
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(
            10,
        )));
    app.finish();
    app.cleanup();
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            HandTissue::default(),
            grasp_forces::cup(),
            Transform::from_rotation(Quat::from_rotation_x(std::f32::consts::PI)),
        ))
        .id();
    if scene != Scene::HandOnly {
        app.world_mut().spawn((
            RigidBody::Static,
            Collider::half_space(Vec3::Y),
            Transform::from_xyz(0.0, -0.15, 0.0),
        ));
    }
    let mut rng = Rng::new(5);
    let mut times = Vec::with_capacity(UPDATES);
    let mut balls = 0;
    for update in 0..UPDATES {
        let dropping = matches!(scene, Scene::AvianDroppedBalls | Scene::AvianBallsAway);
        if dropping && update % 50 == 25 {
            let away = if scene == Scene::AvianBallsAway {
                1.0
            } else {
                0.0
            };
            let at = Vec3::new(
                (away + 0.02 + 0.07 * rng.unit()) as f32,
                0.10,
                (0.04 * rng.unit() - 0.02) as f32,
            );
            app.world_mut().spawn((
                RigidBody::Dynamic,
                Collider::sphere(0.02),
                Mass(0.05),
                Transform::from_translation(at),
            ));
            balls += 1;
        }
        let start = Instant::now();
        app.update();
        times.push(start.elapsed().as_secs_f64() * 1e6);
    }
    let steps = app.world().get::<HandStats>(hand).unwrap().steps;
    (times, steps, balls)
}

fn main() {
    for (scene, name) in [
        (Scene::HandOnly, "hand alone (no avian)"),
        (Scene::AvianNoBodies, "hand + avian, a floor, no bodies"),
        (
            Scene::AvianDroppedBalls,
            "hand + avian, a ball dropped every 0.5 s",
        ),
        (
            Scene::AvianBallsAway,
            "hand + avian, the same balls dropped 1 m away",
        ),
    ] {
        let (times, steps, balls) = run(scene);
        let summary = stats::summarize(&times);
        println!(
            "{name}: {UPDATES} updates, {steps} hand steps, {balls} balls: {}",
            summary.describe(steps, 0.01)
        );
    }
}
