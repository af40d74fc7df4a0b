//! Skin cost at several triangle budgets, in a headless App with tissue: build time, then the
//! median µs per step of the skin stage and of its mesh upload over a fist and release.
//!
//! `cargo run --release --example skin_timing`

use std::time::{Duration, Instant};

use bevy::prelude::*;
use bevy_hand::prelude::*;

// The headless App the tests use.
#[path = "../tests/common/app.rs"]
mod headless;

use headless::{headless_app, wait_for_skins};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    println!("| triangles | vertices | build (s) | skin µs/step | upload µs/step |");
    println!("|---|---|---|---|---|");
    for triangles in [2_000usize, 20_000, 100_000] {
        let mut app = headless_app(Duration::from_millis(10), true);
        let hand = app
            .world_mut()
            .spawn((
                Hand::default(),
                HandTissue::default(),
                HandSkin {
                    config: SkinConfig {
                        triangles,
                        ..default()
                    },
                },
                TendonForces::default().with_transition(0.3),
            ))
            .id();
        // The rest skin builds on the async compute pool; the hand waits without stepping.
        let start = Instant::now();
        wait_for_skins(&mut app, &[hand]);
        let build = start.elapsed().as_secs_f64();
        let (mut skin, mut upload) = (Vec::new(), Vec::new());
        for frame in 0..200 {
            if frame % 100 == 0 {
                let target = if frame == 0 {
                    Preset::Fist.forces()
                } else {
                    Preset::Rest.forces()
                };
                app.world_mut()
                    .get_mut::<TendonForces>(hand)
                    .unwrap()
                    .target = target;
            }
            app.update();
            let t = app.world().get::<HandTimings>(hand).unwrap();
            skin.push(t.skin_us);
            upload.push(t.skin_upload_us);
        }
        let vertices = bevy_hand::plugin::skin_surface(app.world(), hand)
            .map(|(p, _)| p.len())
            .unwrap_or(0);
        let tris = app.world().get::<HandStats>(hand).unwrap().skin_triangles;
        println!(
            "| {tris} | {vertices} | {build:.2} | {:.1} | {:.1} |",
            median(skin),
            median(upload)
        );
    }
}
