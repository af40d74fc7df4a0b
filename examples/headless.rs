//! A hand with no window: `MinimalPlugins`, a fist-and-release sequence, and the joint angles
//! and µs per step printed as it goes.
//!
//! ```sh
//! cargo run --release --example headless
//! ```

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_hand::prelude::*;

fn main() {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, TransformPlugin, HandPlugin::default()))
        // One 10 ms fixed step per update, independent of wall-clock time.
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(
            10,
        )));
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            TendonForces::default().with_transition(0.3),
        ))
        .id();
    app.update();

    println!("step  phase    index MCP/PIP/DIP (deg)  thumb MCP/IP (deg)  solve µs  iterations");
    let mut equilibrium_us = Vec::new();
    let mut step = 0;
    for (phase, preset, steps) in [
        ("fist", Preset::Fist, 50),
        ("release", Preset::Rest, 50),
        ("fist", Preset::Fist, 50),
        ("extend", Preset::Extend, 50),
    ] {
        app.world_mut()
            .get_mut::<TendonForces>(hand)
            .unwrap()
            .target = preset.forces();
        for i in 0..steps {
            app.update();
            step += 1;
            let timings = app.world().get::<HandTimings>(hand).unwrap();
            equilibrium_us.push(timings.drive_us + timings.equilibrium_us);
            if i % 10 == 9 {
                let a = app.world().get::<JointAngles>(hand).unwrap();
                let s = app.world().get::<HandStats>(hand).unwrap();
                println!(
                    "{step:4}  {phase:7}  {:6.1} {:6.1} {:6.1}        {:6.1} {:6.1}      {:7.2}  {:3}",
                    a.degrees(Digit::Index, DofKind::McpFlexion),
                    a.degrees(Digit::Index, DofKind::Pip),
                    a.degrees(Digit::Index, DofKind::Dip),
                    a.degrees(Digit::Thumb, DofKind::McpFlexion),
                    a.degrees(Digit::Thumb, DofKind::Ip),
                    equilibrium_us.last().unwrap(),
                    s.solver_iterations,
                );
            }
        }
    }
    equilibrium_us.sort_by(f64::total_cmp);
    let median = equilibrium_us[equilibrium_us.len() / 2];
    let p95 = equilibrium_us[equilibrium_us.len() * 95 / 100];
    println!(
        "{} steps; drive + equilibrium + bone transforms: median {median:.2} µs/step, p95 {p95:.2} µs/step (δ = 10 ms)",
        equilibrium_us.len()
    );
}
