//! The cost of avian beside the hand: one hand with tissue, palm up and cupped, in a headless
//! App, (1) without avian, (2) with avian and no bodies, (3) with avian and a 40 mm ball
//! dropped onto the palm every 0.5 s at a seeded random place (they roll off onto a floor and
//! stay there), (4) the same balls dropped 1 m away from the hand; and first (0) the hand
//! alone with its `HandStep` schedule on Bevy's multi-threaded executor (the plugin runs it
//! single-threaded). Prints the wall time per App
//! update (one 10 ms hand step each; avian stepping with the hands, at 100 Hz): mean, median, p95, worst, and the
//! real-time factor; and, per update, how much of it the hand's step took (`HandStep`), how
//! much avian's own step (`PhysicsSystems::Prepare` to `Writeback`) and how much the coupling
//! (the hand's systems in `PhysicsSystems::First`: capsules driven, loads applied), all
//! measured in one run.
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

#[path = "common/cup.rs"]
mod cup;
use cup::cup;

const UPDATES: usize = 600;

/// Wall time (µs) of the hand's step, avian's own step and the coupling in this update, and
/// when each started.
#[derive(Resource, Default)]
struct Split {
    hand: f64,
    avian: f64,
    coupling: f64,
    started: Option<Instant>,
}

fn start(mut split: ResMut<Split>) {
    split.started = Some(Instant::now());
}

/// Adds the time since the last `start` to the part `part` picks.
fn stop(part: fn(&mut Split) -> &mut f64) -> impl FnMut(ResMut<Split>) {
    move |mut split: ResMut<Split>| {
        if let Some(t) = split.started.take() {
            *part(&mut split) += t.elapsed().as_secs_f64() * 1e6;
        }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Scene {
    /// The hand alone with `HandStep` on Bevy's multi-threaded executor (the plugin runs it
    /// single-threaded): the executor's own cost, in the same run.
    HandOnlyMultiThreaded,
    HandOnly,
    AvianNoBodies,
    AvianDroppedBalls,
    AvianBallsAway,
}

/// Per-update wall times (µs): the whole update, the hand's step, avian's step, the coupling.
#[derive(Default)]
struct Times {
    update: Vec<f64>,
    hand: Vec<f64>,
    avian: Vec<f64>,
    coupling: Vec<f64>,
    /// Per update, the tissue's nodes resting on objects and the nodes it integrated, at
    /// the update's last hand step: what the hand's step costs follow.
    object_contacts: Vec<f64>,
    nodes_integrated: Vec<f64>,
    /// Per update, the last hand step's collision substeps, CG iterations, and its
    /// collision, object and deformation time (µs).
    substeps: Vec<f64>,
    iterations: Vec<f64>,
    collision_us: Vec<f64>,
    objects_us: Vec<f64>,
    deformation_us: Vec<f64>,
}

fn run(scene: Scene) -> (Times, u64, usize) {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        TransformPlugin,
        bevy::asset::AssetPlugin::default(),
    ));
    let hand_only = matches!(scene, Scene::HandOnly | Scene::HandOnlyMultiThreaded);
    if !hand_only {
        app.add_plugins((PhysicsPlugins::default(), HandAvianPlugin));
    }
    app.add_plugins(HandPlugin::default())
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(
            10,
        )));
    if scene == Scene::HandOnlyMultiThreaded {
        app.edit_schedule(HandStep, |s| {
            s.set_executor(bevy::ecs::schedule::MultiThreadedExecutor::new());
        });
    }
    app.init_resource::<Split>()
        .add_systems(HandStep, start.before(HandSystems::Drive))
        .add_systems(
            HandStep,
            stop(|s| &mut s.hand).after(HandSystems::Diagnostics),
        );
    if !hand_only {
        app.add_systems(
            FixedPostUpdate,
            (
                start.before(PhysicsSystems::First),
                stop(|s| &mut s.coupling)
                    .after(PhysicsSystems::First)
                    .before(PhysicsSystems::Prepare),
                start
                    .after(PhysicsSystems::First)
                    .before(PhysicsSystems::Prepare),
                stop(|s| &mut s.avian).after(PhysicsSystems::Writeback),
            )
                .chain(),
        );
    }
    app.finish();
    app.cleanup();
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            HandTissue::default(),
            cup(),
            Transform::from_rotation(Quat::from_rotation_x(std::f32::consts::PI)),
        ))
        .id();
    if !hand_only {
        app.world_mut().spawn((
            RigidBody::Static,
            Collider::half_space(Vec3::Y),
            Transform::from_xyz(0.0, -0.15, 0.0),
        ));
    }
    let mut rng = Rng::new(5);
    let mut times = Times::default();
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
        *app.world_mut().resource_mut::<Split>() = Split::default();
        let start = Instant::now();
        app.update();
        times.update.push(start.elapsed().as_secs_f64() * 1e6);
        let split = app.world().resource::<Split>();
        times.hand.push(split.hand);
        times.avian.push(split.avian);
        times.coupling.push(split.coupling);
        let stats = app.world().get::<HandStats>(hand).unwrap();
        times
            .object_contacts
            .push(stats.tissue.object_contacts as f64);
        times
            .nodes_integrated
            .push(stats.tissue.nodes_integrated as f64);
        times.substeps.push(stats.tissue.collision_substeps as f64);
        times
            .iterations
            .push(stats.tissue.solver_iterations_total as f64);
        times.collision_us.push(stats.tissue.collision_us);
        times.objects_us.push(stats.tissue.objects_us);
        times.deformation_us.push(stats.tissue.deformation_us);
    }
    let steps = app.world().get::<HandStats>(hand).unwrap().steps;
    (times, steps, balls)
}

fn main() {
    for (scene, name) in [
        (
            Scene::HandOnlyMultiThreaded,
            "hand alone, HandStep on the multi-threaded executor",
        ),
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
        let summary = stats::summarize(&times.update);
        println!(
            "{name}: {UPDATES} updates, {steps} hand steps, {balls} balls: {}",
            summary.describe(steps, 0.01)
        );
        let rest: Vec<f64> = (0..times.update.len())
            .map(|i| times.update[i] - times.hand[i] - times.avian[i] - times.coupling[i])
            .collect();
        for (part, t) in [
            ("the hand's step", &times.hand),
            ("avian's step", &times.avian),
            ("the coupling", &times.coupling),
            ("the rest of the update (Bevy's schedules)", &rest),
        ] {
            let s = stats::summarize(t);
            println!(
                "    of it {part}: µs per update mean {:.0}, median {:.0}, p95 {:.0}, max {:.0}",
                s.mean, s.median, s.p95, s.max
            );
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        println!(
            "    the tissue's last step in each update (means): {:.1} nodes resting on objects, {:.0} nodes integrated, {:.2} collision substeps, {:.0} CG iterations; collision {:.0} µs (of it objects {:.0}), deformation {:.0} µs",
            mean(&times.object_contacts),
            mean(&times.nodes_integrated),
            mean(&times.substeps),
            mean(&times.iterations),
            mean(&times.collision_us),
            mean(&times.objects_us),
            mean(&times.deformation_us)
        );
    }
}
