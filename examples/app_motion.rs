//! One hand with tissue and skin in a headless App, as a game would run it: random tendon
//! forces (a new target in [0, 10] N every 0.1 s, seeded) while the hand's root entity moves
//! and turns. Prints the wall time per App update (one 10 ms step each): mean, median, p95,
//! worst, and the real-time factor.
//!
//! ```sh
//! cargo run --release --example app_motion
//! ```

#[path = "common/rng.rs"]
mod rng;
#[path = "common/stats.rs"]
mod stats;
use rng::Rng;

use std::time::{Duration, Instant};

use bevy::prelude::*;
use bevy_hand::prelude::*;
use bevy_hand::skeleton::ForceTable;

// The headless App the tests use.
#[path = "../tests/common/app.rs"]
mod headless;

use headless::{headless_app, wait_for_skins};

const UPDATES: usize = 500;

fn main() {
    let mut app = headless_app(Duration::from_millis(10), true);
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            HandTissue::default(),
            HandSkin::default(),
            TendonForces::default().with_transition(0.1),
        ))
        .id();
    wait_for_skins(&mut app, &[hand]);

    let model = HandModel::generic();
    // Seeded: every run is the same motion.
    let mut rng = Rng::new(11);
    let mut unit = move || rng.unit();
    let mut times = Vec::with_capacity(UPDATES);
    for update in 0..UPDATES {
        let t = update as f32 * 0.01;
        if update % 10 == 0 {
            let mut target = ForceTable::default();
            for d in &model.digits {
                for tendon in &d.tendons {
                    target[d.digit.index()][tendon.kind.index()] = 10.0 * unit();
                }
            }
            app.world_mut()
                .get_mut::<TendonForces>(hand)
                .unwrap()
                .target = target;
        }
        // The root moves on a circle and turns, as an actor's hand would.
        *app.world_mut().get_mut::<Transform>(hand).unwrap() =
            Transform::from_xyz(0.2 * t.cos(), 0.1 * (2.0 * t).sin(), 0.2 * t.sin())
                .with_rotation(Quat::from_rotation_y(t) * Quat::from_rotation_x(0.5 * t));
        let start = Instant::now();
        app.update();
        times.push(start.elapsed().as_secs_f64() * 1e6);
    }
    let steps = app.world().get::<HandStats>(hand).unwrap().steps;
    let summary = stats::summarize(&times);
    println!(
        "{UPDATES} updates, {steps} hand steps: {}",
        summary.describe(steps, 0.01)
    );
}
