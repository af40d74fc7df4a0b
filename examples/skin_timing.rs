//! Skin cost at several triangle budgets, in a headless App with tissue: build time, then the
//! median µs per step of the skin stage and of its mesh upload over a fist and release.
//!
//! `cargo run --release --example skin_timing`

use std::time::{Duration, Instant};

use bevy::asset::AssetPlugin;
use bevy::mesh::MeshPlugin;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_hand::prelude::*;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    println!("| triangles | vertices | build (s) | skin µs/step | upload µs/step |");
    println!("|---|---|---|---|---|");
    for triangles in [2_000usize, 20_000, 100_000] {
        let mut app = App::new();
        app.add_plugins((
            MinimalPlugins,
            TransformPlugin,
            AssetPlugin::default(),
            MeshPlugin,
            HandPlugin::default(),
        ))
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(
            10,
        )));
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
        app.world_mut().resource_mut::<HandSettings>().enabled = false;
        while bevy_hand::plugin::skin_surface(app.world(), hand).is_none() {
            app.update();
            std::thread::sleep(Duration::from_millis(1));
        }
        app.world_mut().resource_mut::<HandSettings>().enabled = true;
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
