//! Criterion benches of every stage of a step, of the whole step, of the tissue's cost against
//! its resolution, and of N hands in one headless App.
//!
//! ```sh
//! cargo bench --bench stages
//! ```
//!
//! All at δ = 10 ms in a held fist (the tissue in contact), one thread.

use std::hint::black_box;
use std::time::Duration;

use bevy::app::{TaskPoolOptions, TaskPoolThreadAssignmentPolicy};
use bevy::asset::AssetPlugin;
use bevy::mesh::MeshPlugin;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_hand::anatomy::HandModel;
use bevy_hand::plugin::{to_bevy_mesh, write_vertices};
use bevy_hand::prelude::{
    Hand, HandPlugin, HandSettings, HandSkin, HandTissue, Preset, SkinConfig, TendonForces,
};
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{pose_hand, solve_hand};
use bevy_hand::tissue::{TissueConfig, TissueStepOptions};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

const DT: f64 = 0.01;

/// A hand ramped into a fist over 0.3 s and held to 1 s (with the reaction on, the bones are
/// still settling at 0.6 s: the tissue stage timed there ran a full collision pass, 102 µs).
fn held_fist(tissue: Option<&TissueConfig>, skin: Option<usize>) -> HandSimulation {
    let mut sim = HandSimulation::new(HandModel::generic(), tissue);
    if let Some(triangles) = skin {
        sim = sim
            .with_skin(&SkinConfig {
                triangles,
                ..Default::default()
            })
            .unwrap();
    }
    sim.drive.retarget(&Preset::Fist.forces(), 0.3).unwrap();
    let options = TissueStepOptions::default();
    for _ in 0..100 {
        sim.step(DT, &options);
    }
    sim
}

fn stages(c: &mut Criterion) {
    let options = TissueStepOptions::default();
    let mut group = c.benchmark_group("stage");
    group.sample_size(30);
    let mut sim = held_fist(Some(&TissueConfig::default()), Some(2000));
    // The held poses, taken before the equilibrium bench overwrites them with its unloaded
    // solve (whose thumb, without the tissue's push, stands 0.35° off the held one: the
    // tissue would then time a step with a moving bone).
    let (poses, previous) = (sim.poses.clone(), sim.previous.clone());
    let forces = Preset::Fist.forces();
    group.bench_function("equilibrium + FK", |b| {
        b.iter(|| {
            let s = solve_hand(
                &sim.model,
                black_box(&forces),
                &sim.angles,
                &sim.options.solver,
            );
            pose_hand(&sim.model, &s.angles, &mut sim.poses);
        })
    });
    // Follow is free: tissue lives in its bone's frame. Collision and deformation are one
    // substepped step; the bench times the step and reports both parts' shares below.
    let tissue = sim.tissue.as_mut().unwrap();
    group.bench_function("tissue: collision + deformation (held fist)", |b| {
        b.iter(|| tissue.step(&previous, &poses, DT, &options))
    });
    let s = tissue.step(&previous, &poses, DT, &options);
    println!(
        "held fist tissue step: collision {:.0} µs, deformation {:.0} µs",
        s.collision_us, s.deformation_us
    );
    for triangles in [2000, 20_000] {
        let mut sim = held_fist(Some(&TissueConfig::default()), Some(triangles));
        let (poses, tissue) = (sim.poses.clone(), sim.tissue.take());
        let skin = sim.skin.as_mut().unwrap();
        group.bench_function(BenchmarkId::new("skin", triangles), |b| {
            b.iter(|| skin.update(&poses, tissue.as_ref()))
        });
        let mut mesh = to_bevy_mesh(&skin.mesh_data());
        group.bench_function(BenchmarkId::new("upload", triangles), |b| {
            b.iter(|| {
                write_vertices(
                    &mut mesh,
                    skin.positions.iter().copied(),
                    skin.normals.iter().copied(),
                )
            })
        });
    }
    let mut sim = held_fist(Some(&TissueConfig::default()), Some(2000));
    group.bench_function("whole step (held fist, tissue, 2k skin)", |b| {
        b.iter(|| sim.step(DT, &options))
    });
    let mut sim = held_fist(None, Some(2000));
    group.bench_function("whole step (held fist, no tissue, 2k skin)", |b| {
        b.iter(|| sim.step(DT, &options))
    });
    group.finish();
}

fn resolution(c: &mut Criterion) {
    let options = TissueStepOptions::default();
    let mut group = c.benchmark_group("tissue step by resolution");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    for level in [1usize, 2, 4, 8] {
        let config = TissueConfig {
            resolution: level,
            ..Default::default()
        };
        // Every mesh awake in the rest pose: the per-node cost of integration, volume and
        // collision detection without the contact-dependent substep count.
        let mut sim = HandSimulation::new(HandModel::generic(), Some(&config));
        let poses = sim.poses.clone();
        let tissue = sim.tissue.as_mut().unwrap();
        let nodes = tissue.node_count();
        tissue.wake();
        let s = tissue.step(&poses, &poses, DT, &options);
        println!(
            "{nodes} nodes, one awake step: collision {:.0} µs, deformation {:.0} µs, substeps {} × {}",
            s.collision_us, s.deformation_us, s.collision_substeps, s.integration_substeps
        );
        group.bench_function(BenchmarkId::new("nodes", nodes), |b| {
            b.iter(|| {
                tissue.wake();
                tissue.step(&poses, &poses, DT, &options)
            })
        });
    }
    group.finish();
}

fn app_with_hands(n: usize, tissue: bool, skin: bool, parallel: bool) -> App {
    let mut app = App::new();
    // Bevy's default pools give the compute pool one thread on a 2-core machine (IO and async
    // compute take one each), and a parallel query with one thread runs serially: give the
    // compute pool both cores, as an app that wants the hands in parallel here would.
    let compute = TaskPoolThreadAssignmentPolicy {
        min_threads: 2,
        ..TaskPoolOptions::default().compute
    };
    app.add_plugins((
        MinimalPlugins.set(TaskPoolPlugin {
            task_pool_options: TaskPoolOptions {
                compute,
                ..default()
            },
        }),
        TransformPlugin,
        AssetPlugin::default(),
        MeshPlugin,
        HandPlugin::default(),
    ))
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(
        10,
    )));
    for i in 0..n {
        let mut e = app.world_mut().spawn((
            Hand::default(),
            TendonForces {
                target: Preset::Fist.forces(),
                ..TendonForces::default().with_transition(0.3)
            },
            Transform::from_xyz(0.3 * i as f32, 0.0, 0.0),
        ));
        if tissue {
            e.insert(HandTissue::default());
        }
        if skin {
            e.insert(HandSkin::default());
        }
    }
    // Skins build on the async compute pool: wait for them without stepping.
    app.world_mut().resource_mut::<HandSettings>().enabled = false;
    let skins = |app: &mut App| {
        let world = app.world_mut();
        world
            .query::<&bevy_hand::plugin::Skin>()
            .iter(world)
            .count()
    };
    while skin && skins(&mut app) < n {
        app.update();
        std::thread::sleep(Duration::from_millis(5));
    }
    let mut settings = app.world_mut().resource_mut::<HandSettings>();
    settings.enabled = true;
    settings.parallel = parallel;
    for _ in 0..60 {
        app.update();
    }
    app
}

fn hands(c: &mut Criterion) {
    let mut group = c.benchmark_group("hands per App update (one 10 ms step)");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    // Hands step in parallel on the compute pool; "serial" is the same App with
    // `HandSettings::parallel` off, for the gain on this machine's cores.
    for (label, tissue, skin, parallel) in [
        ("skeleton", false, false, true),
        ("skeleton + skin", false, true, true),
        ("tissue + skin", true, true, true),
        ("tissue + skin, serial", true, true, false),
    ] {
        for n in [1usize, 8, 32, 64] {
            let mut app = app_with_hands(n, tissue, skin, parallel);
            group.bench_function(BenchmarkId::new(label, n), |b| b.iter(|| app.update()));
        }
    }
    group.finish();
}

criterion_group!(benches, stages, resolution, hands);
criterion_main!(benches);
