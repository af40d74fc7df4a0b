//! The index fingertip pad pressed by a rigid plate: normal force and contact area against
//! the pulp's compression, the experiment of Serina et al. (1997) and Pawluk & Howe (1999).
//! The finger is held still (its bones do not feel the plate) and a flat plate under the
//! distal pad rises at a constant slow speed; every few steps the plate's force, the pad's
//! compression (plate travel since first touch) and the contact area (the surface area of
//! the nodes resting on the plate) are printed, and written as CSV with `--csv`.
//!
//! ```sh
//! cargo run --release --example press [-- --resolution 3 --speed 1 --friction 0.8 --verbose --csv docs/perf/press.csv]
//! ```
//!
//! `--verbose` prints, every tenth step, the pad's contact constraints split into those that
//! push and those that pull. Experimental: the force this prints is not yet credible (see the
//! README, "Objects").

use bevy_hand::anatomy::{Digit, HandModel};
use bevy_hand::collision::ContactObject;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{BoneId, BonePose, pose_of};
use bevy_hand::tissue::{ContactModel, TissueConfig, TissueStepOptions, TissueSystem};
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;

/// Plate half extents (m): 16 mm along the finger, 24 mm across, 5 mm thick.
const PLATE: [f32; 3] = [0.008, 0.0025, 0.012];

fn fail(message: String) -> ! {
    eprintln!("press: {message}");
    std::process::exit(2);
}

/// Area (m²) of the surface nodes of `part` resting on object `k`: a third of each
/// surrounding triangle's area per node.
fn contact_area(tissue: &TissueSystem, part: usize, k: usize) -> f64 {
    let mesh = &tissue.parts[part].mesh;
    let surface = &tissue.collision.surfaces[part];
    let mut area = 0.0;
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| i as usize);
        let (pa, pb, pc) = (mesh.positions[a], mesh.positions[b], mesh.positions[c]);
        let third = 0.5 * (pb - pa).cross(pc - pa).length() / 3.0;
        for i in [a, b, c] {
            if surface.resting_object(i) == Some(k) {
                area += third;
            }
        }
    }
    area
}

fn main() {
    let mut args = std::env::args().skip(1);
    let (mut resolution, mut speed, mut csv_path) = (3usize, 1.0f64, None);
    let mut model_kind = ContactModel::Frictional;
    let mut mu: Option<f64> = None;
    let mut verbose = false;
    while let Some(a) = args.next() {
        let mut value = || {
            args.next()
                .unwrap_or_else(|| fail(format!("{a} takes a value")))
        };
        match a.as_str() {
            "--resolution" => resolution = value().parse().unwrap_or_else(|e| fail(format!("{e}"))),
            "--speed" => speed = value().parse().unwrap_or_else(|e| fail(format!("{e}"))),
            "--csv" => csv_path = Some(value()),
            "--pinned" => model_kind = ContactModel::Pinned,
            "--verbose" => verbose = true,
            "--friction" => mu = Some(value().parse().unwrap_or_else(|e| fail(format!("{e}")))),
            other => fail(format!("unknown argument {other:?}")),
        }
    }
    let config = TissueConfig {
        resolution,
        digits: [false, true, false, false, false],
        palm: false,
        ..Default::default()
    };
    let mut sim = HandSimulation::new(HandModel::generic(), None);
    sim.set_tissue(Some(&config))
        .unwrap_or_else(|e| fail(format!("tissue: {e}")));
    let options = TissueStepOptions {
        contact_model: model_kind,
        ..Default::default()
    };
    let dt = 0.01;
    // Let the finger settle at rest first.
    for _ in 0..20 {
        sim.step(dt, &options);
    }
    let tissue = sim.tissue.as_ref().expect("tissue");
    let pad = tissue
        .parts
        .iter()
        .position(|p| p.id == Some(BoneId::Phalanx(Digit::Index, 2)))
        .unwrap_or_else(|| fail("no index distal pad".into()));
    let pose = pose_of(&sim.poses, tissue.parts[pad].bone);
    // The pad's most palmar node (hand frame −Y is palmar).
    let lowest = tissue.parts[pad]
        .mesh
        .positions
        .iter()
        .map(|&p| pose.transform_point(p))
        .min_by(|a, b| a.y.total_cmp(&b.y))
        .expect("nodes");
    let start_gap = 0.5e-3;
    let plate_pose = |travel: f64| BonePose {
        rotation: DQuat::IDENTITY,
        translation: DVec3::new(
            lowest.x,
            lowest.y - start_gap - PLATE[1] as f64 + travel,
            lowest.z,
        ),
    };
    let shape = SharedShape::cuboid(PLATE[0], PLATE[1], PLATE[2]);
    let mut plate =
        ContactObject::new(shape, plate_pose(0.0)).unwrap_or_else(|e| fail(format!("plate: {e}")));
    if let Some(mu) = mu {
        // Against the skin's own coefficients the contact takes the mean: give both.
        plate
            .set_friction(bevy_hand::collision::Friction {
                static_coefficient: mu,
                dynamic_coefficient: mu,
            })
            .unwrap_or_else(|e| fail(format!("plate: {e}")));
    }
    let tissue = sim.tissue.as_mut().expect("tissue");
    let k = tissue.add_object(plate);
    println!(
        "# index pad, resolution {resolution}, {} nodes, plate rising at {speed} mm/s, δ = {} ms, {:?} contacts",
        tissue.parts[pad].mesh.node_count(),
        dt * 1e3,
        model_kind
    );
    println!("compression_mm,force_n,area_mm2,contact_nodes,penetration_mm,step_us");
    let mut csv = String::from("compression_mm,force_n,area_mm2,contact_nodes,penetration_mm\n");
    let travel_end = start_gap + 4.0e-3;
    let steps = (travel_end / (speed * 1e-3) / dt).ceil() as usize;
    let mut touched: Option<f64> = None;
    let mut worst_penetration: f64 = 0.0;
    for step in 1..=steps {
        let travel = (step as f64 * dt * speed * 1e-3).min(travel_end);
        let tissue = sim.tissue.as_mut().expect("tissue");
        tissue
            .move_object(k, plate_pose(travel))
            .unwrap_or_else(|e| fail(format!("{e}")));
        let start = std::time::Instant::now();
        let (_, stats) = sim.step(dt, &options);
        let us = start.elapsed().as_secs_f64() * 1e6;
        worst_penetration = worst_penetration.max(stats.max_penetration_after);
        let tissue = sim.tissue.as_ref().expect("tissue");
        let object = &tissue.objects()[k];
        if object.contacts > 0 && touched.is_none() {
            touched = Some(travel);
        }
        let compression = touched.map_or(0.0, |t0| travel - t0);
        // The plate is pushed down (−Y) by the pad.
        let force = -object.force.y;
        let area = contact_area(tissue, pad, k);
        let line = format!(
            "{:.3},{:.4},{:.2},{},{:.4}",
            compression * 1e3,
            force,
            area * 1e6,
            object.contacts,
            stats.max_penetration_after * 1e3
        );
        csv.push_str(&line);
        csv.push('\n');
        if step % 10 == 0 {
            println!("{line},{us:.0}");
            if verbose {
                let part = &tissue.parts[pad];
                let (mut pos, mut neg, mut nneg, mut nstick) = (0.0, 0.0, 0, 0);
                for (i, c) in part.constraints.iter().enumerate() {
                    if let bevy_hand::tissue::NodeConstraint::Contact { normal, stick, .. } = c {
                        let g = part.contact_forces[i].dot(*normal);
                        if g >= 0.0 {
                            pos += g
                        } else {
                            neg += g;
                            nneg += 1
                        }
                        if *stick {
                            nstick += 1
                        }
                    }
                }
                println!(
                    "#   contact constraints: push {pos:.4} N, pull {neg:.4} N ({nneg} pulling), {nstick} sticking, asleep {}",
                    part.sleeping
                );
            }
        }
    }
    println!(
        "# deepest penetration after any step: {:.4} mm",
        worst_penetration * 1e3
    );
    if let Some(p) = csv_path
        && let Err(e) = std::fs::write(&p, csv)
    {
        fail(format!("{p}: {e}"));
    }
}
