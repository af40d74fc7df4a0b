//! A free soft ball (flexible objects without avian): squeezed between two
//! kinematic plates to half its diameter and released, it keeps its volume, is not
//! penetrated, pushes the plates with equal and opposite forces, and springs back.

use bevy_hand::anatomy::HandModel;
use bevy_hand::contact::ContactObject;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::BonePose;
use bevy_hand::tissue::{SoftBodySpec, TissueConfig, TissueError, TissueStepOptions};
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;

/// Where the ball sits: 15 cm above the back of the hand, touching nothing of it (m).
const CENTRE: DVec3 = DVec3::new(0.05, 0.15, 0.0);
const RADIUS: f64 = 0.02;
/// Half the plates' thickness (m).
const PLATE: f64 = 0.005;

fn plate_at(gap_half: f64, above: bool) -> BonePose {
    let sign = if above { 1.0 } else { -1.0 };
    BonePose {
        rotation: DQuat::IDENTITY,
        translation: CENTRE + DVec3::Y * sign * (gap_half + PLATE),
    }
}

/// A hand of `model` with tissue and a soft ball of `radius` (m) at `centre` (m, hand frame);
/// the ball's part index.
fn with_ball(model: HandModel, centre: DVec3, radius: f64) -> (HandSimulation, usize) {
    let mut sim = HandSimulation::new(model, Some(&TissueConfig::default()));
    let ball = sim
        .tissue
        .as_mut()
        .unwrap()
        .add_soft_body(&SoftBodySpec {
            centre,
            radius,
            ..Default::default()
        })
        .unwrap();
    (sim, ball)
}

/// The ball's extent along Y (m).
fn height(sim: &HandSimulation, part: usize) -> f64 {
    let m = &sim.tissue.as_ref().unwrap().parts[part].mesh;
    let ys = m.positions[..m.surface_count].iter().map(|p| p.y);
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    hi - lo
}

#[test]
fn a_soft_ball_squeezed_to_half_its_diameter_and_released_keeps_its_volume() {
    let (mut sim, ball) = with_ball(HandModel::generic(), CENTRE, RADIUS);
    let tissue = sim.tissue.as_mut().unwrap();
    let shape = SharedShape::cuboid(0.04, PLATE as f32, 0.04);
    let start = RADIUS + 0.002;
    let top = tissue.add_object(ContactObject::new(shape.clone(), plate_at(start, true)).unwrap());
    let bottom = tissue.add_object(ContactObject::new(shape, plate_at(start, false)).unwrap());
    let rest_volume = tissue.parts[ball].mesh.rest_volume;
    let options = TissueStepOptions::default();
    let dt = 0.01;
    // The plates close at 0.05 m/s each until the gap is half the diameter, hold, open.
    let squeezed = 0.5 * RADIUS;
    let (mut penetration, mut worst_volume, mut flattest): (f64, f64, f64) =
        (0.0, 0.0, f64::INFINITY);
    let mut balance: Option<(f64, f64)> = None;
    for step in 0..200 {
        let t = step as f64 * dt;
        let gap_half = if t < 0.3 {
            (start - 0.05 * t).max(squeezed)
        } else if t < 0.8 {
            squeezed
        } else {
            (squeezed + 0.05 * (t - 0.8)).min(RADIUS + 0.02)
        };
        let tissue = sim.tissue.as_mut().unwrap();
        tissue.move_object(top, plate_at(gap_half, true)).unwrap();
        tissue
            .move_object(bottom, plate_at(gap_half, false))
            .unwrap();
        let (_, stats) = sim.step(dt, &options);
        penetration = penetration.max(stats.max_penetration_after);
        let tissue = sim.tissue.as_ref().unwrap();
        let mesh = &tissue.parts[ball].mesh;
        assert!(
            mesh.positions.iter().all(|p| p.is_finite()),
            "NaN at step {step}"
        );
        worst_volume = worst_volume.max((mesh.volume() / rest_volume - 1.0).abs());
        flattest = flattest.min(height(&sim, ball));
        if (0.6..0.8).contains(&t) {
            let objects = tissue.object_loads();
            let (a, b) = (objects[top].force, objects[bottom].force);
            balance = Some(((a + b).length(), a.length().max(b.length())));
        }
    }
    let tissue = sim.tissue.as_ref().unwrap();
    let mesh = &tissue.parts[ball].mesh;
    let volume = mesh.volume() / rest_volume - 1.0;
    let (imbalance, push) = balance.unwrap();
    let end_height = height(&sim, ball);
    let centre = tissue.part_centre(ball).unwrap();
    println!(
        "soft ball: flattest {:.2} mm (gap {:.1} mm), penetration {:.4} mm, worst volume \
         error {worst_volume:.1e}, after release {volume:+.1e}, height {:.2} mm of {:.1}; \
         held push {push:.3} N per plate, imbalance {imbalance:.2e} N; centre moved {:.3} mm",
        flattest * 1e3,
        2.0 * squeezed * 1e3,
        penetration * 1e3,
        end_height * 1e3,
        2.0 * RADIUS * 1e3,
        centre.distance(CENTRE) * 1e3
    );
    assert!(penetration <= 0.05e-3, "{} mm", penetration * 1e3);
    assert!(volume.abs() <= 0.01, "volume after release {volume}");
    assert!(worst_volume <= 0.01, "worst volume error {worst_volume}");
    // Squeezed to the gap (the plates' faces, within the collision margin)...
    assert!(flattest <= 2.0 * squeezed + 1e-3, "{flattest} m");
    // ...pushing both plates with equal and opposite forces...
    assert!(push > 0.05, "{push} N");
    assert!(imbalance <= 0.05 * push, "{imbalance} of {push} N");
    // ...and round again after.
    assert!(end_height >= 0.95 * 2.0 * RADIUS, "{end_height} m");
}

#[test]
fn a_bad_soft_body_is_an_error_naming_the_field_and_adds_nothing() {
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()));
    let tissue = sim.tissue.as_mut().unwrap();
    let parts = tissue.parts.len();
    let good = SoftBodySpec::default();
    let cases = [
        (
            SoftBodySpec {
                radius: -0.01,
                ..good
            },
            "soft_body.radius",
        ),
        (
            SoftBodySpec {
                centre: DVec3::new(f64::NAN, 0.0, 0.0),
                ..good
            },
            "soft_body.centre.x",
        ),
        (SoftBodySpec { rings: 2, ..good }, "soft_body.rings"),
    ];
    for (spec, field) in cases {
        let e = tissue.add_soft_body(&spec).unwrap_err();
        assert!(e.to_string().contains(field), "{e}");
    }
    let mut septa = good;
    septa.material.septum_stiffness = 1e6;
    assert!(matches!(
        tissue.add_soft_body(&septa),
        Err(TissueError::SoftBody {
            field: "material.septum_stiffness",
            ..
        })
    ));
    let mut soft = good;
    soft.material.youngs_modulus = -5.0;
    assert!(matches!(
        tissue.add_soft_body(&soft),
        Err(TissueError::Material {
            field: "youngs_modulus",
            ..
        })
    ));
    assert_eq!(tissue.parts.len(), parts, "nothing was added");
    assert_eq!(tissue.collision.surfaces.len(), parts);
}

#[test]
fn the_fingers_close_on_a_soft_ball_in_the_palm_and_let_it_go() {
    use bevy_hand::anatomy::{Digit, TendonKind};
    use bevy_hand::skeleton::{ForceTable, Preset};
    // The power grasp's 60 mm ball, soft: the fingers close on it with 3 N of FDP and 2 N of
    // FDS over 0.4 s, hold, and open to rest.
    let (mut sim, ball) = with_ball(HandModel::generic(), DVec3::new(0.08, -0.058, 0.005), 0.03);
    let mut grip = Preset::Grasp.forces();
    for d in [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little] {
        grip[d.index()][TendonKind::Fdp.index()] = 3.0;
        grip[d.index()][TendonKind::Fds.index()] = 2.0;
    }
    let rest: ForceTable = Preset::Rest.forces();
    sim.drive.retarget(&grip, 0.4).unwrap();
    let options = TissueStepOptions::default();
    let rest_volume = sim.tissue.as_ref().unwrap().parts[ball].mesh.rest_volume;
    let (mut penetration, mut worst_volume, mut dent): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut contact_torque: f64 = 0.0;
    for step in 0..250 {
        if step == 150 {
            sim.drive.retarget(&rest, 0.3).unwrap();
        }
        let (solution, stats) = sim.step(0.01, &options);
        penetration = penetration.max(stats.max_penetration_after);
        let tissue = sim.tissue.as_ref().unwrap();
        let mesh = &tissue.parts[ball].mesh;
        assert!(
            mesh.positions.iter().all(|p| p.is_finite()),
            "NaN at {step}"
        );
        worst_volume = worst_volume.max((mesh.volume() / rest_volume - 1.0).abs());
        let radius = mesh.positions[..mesh.surface_count]
            .iter()
            .map(|p| p.distance(tissue.part_centre(ball).unwrap()))
            .fold(f64::INFINITY, f64::min);
        dent = dent.max(0.03 - radius);
        if step == 149 {
            contact_torque = solution
                .contact_torque
                .iter()
                .flatten()
                .fold(0.0, |m, t| m.max(t.abs()));
        }
    }
    let mesh = &sim.tissue.as_ref().unwrap().parts[ball].mesh;
    let volume = mesh.volume() / rest_volume - 1.0;
    println!(
        "soft ball in the palm: penetration {:.4} mm, worst volume error {worst_volume:.1e}, \
         after release {volume:+.1e}, deepest dent of the ball {:.2} mm, largest contact \
         torque held {contact_torque:.4} N·m",
        penetration * 1e3,
        dent * 1e3
    );
    assert!(penetration <= 0.05e-3, "{} mm", penetration * 1e3);
    assert!(worst_volume <= 0.01 && volume.abs() <= 0.01);
    // The ball pushes the fingers back: its contacts reach the joints.
    assert!(contact_torque > 1e-3, "{contact_torque} N·m");
}

#[test]
fn a_soft_ball_dropped_on_a_plate_comes_to_rest_carried_by_its_weight() {
    // Gravity on: the ball falls 20 mm onto a fixed plate, settles, sleeps, and the plate
    // carries its weight. The ball and the plate live in the hand frame; with a wrist, gravity
    // would sag the hand 19° and tilt the plate with it, so this hand has none.
    let mut model = HandModel::generic();
    model.wrist = None;
    let (mut sim, ball) = with_ball(model, CENTRE, RADIUS);
    let g = DVec3::new(0.0, -9.81, 0.0);
    sim.options.solver.gravity = Some(g);
    let tissue = sim.tissue.as_mut().unwrap();
    let plate = tissue.add_object(
        ContactObject::new(
            SharedShape::cuboid(0.05, PLATE as f32, 0.05),
            plate_at(RADIUS + 0.02, false),
        )
        .unwrap(),
    );
    let mass: f64 = tissue.parts[ball].mesh.masses.iter().sum();
    let rest_volume = tissue.parts[ball].mesh.rest_volume;
    let options = TissueStepOptions::default();
    let mut penetration: f64 = 0.0;
    let mut slept_at = None;
    for step in 0..300 {
        let (_, stats) = sim.step(0.01, &options);
        penetration = penetration.max(stats.max_penetration_after);
        let part = &sim.tissue.as_ref().unwrap().parts[ball];
        assert!(
            part.mesh.positions.iter().all(|p| p.is_finite()),
            "NaN at {step}"
        );
        if part.sleeping && slept_at.is_none() {
            slept_at = Some(step);
        }
    }
    let tissue = sim.tissue.as_ref().unwrap();
    let mesh = &tissue.parts[ball].mesh;
    let top_of_plate = CENTRE.y - RADIUS - 0.02;
    let lowest = mesh.positions[..mesh.surface_count]
        .iter()
        .map(|p| p.y)
        .fold(f64::INFINITY, f64::min);
    let weight = mass * 9.81;
    let carried = tissue.object_loads()[plate].force;
    let volume = mesh.volume() / rest_volume - 1.0;
    println!(
        "dropped soft ball ({:.1} g): asleep from step {slept_at:?}, lowest node {:.3} mm \
         above the plate, penetration {:.4} mm, the plate carries {:.4} N of its {weight:.4} N \
         weight (direction {:.3?}), volume {volume:+.1e}, sag {:.2} mm",
        mass * 1e3,
        (lowest - top_of_plate) * 1e3,
        penetration * 1e3,
        carried.length(),
        carried.normalize_or_zero(),
        (tissue.part_centre(ball).unwrap().y - (top_of_plate + RADIUS)) * -1e3
    );
    assert!(penetration <= 0.05e-3, "{} mm", penetration * 1e3);
    assert!(
        (lowest - top_of_plate).abs() < 1e-3,
        "it rests on the plate"
    );
    assert!(slept_at.is_some(), "it comes to rest");
    assert!(volume.abs() <= 0.01, "{volume}");
    assert!(
        (carried.length() / weight - 1.0).abs() < 0.05 && carried.y < 0.0,
        "{carried} N against {weight} N"
    );
}

/// A free soft ball dropped 1 cm onto the palm pad of the palm-up hand, under its weight: it
/// rolls toward the heel of the hand and comes to rest there, on the bones (the free body's
/// bone obstacles, `tissue::bone_obstacles`) and the tissue, without sinking through the
/// hand (before them it rested 0.3 s on a few pinned nodes, then fell through).
#[test]
fn a_soft_ball_dropped_into_the_palm_up_hand_rests_on_the_palm() {
    // Palm up: gravity along the hand frame's +Y (toward the back of the hand). The 40 mm
    // ball starts 1 cm over the palm pad.
    let (mut sim, ball) = with_ball(HandModel::generic(), DVec3::new(0.05, -0.05, 0.0), 0.02);
    sim.options.free_body_gravity = Some(DVec3::Y * 9.81);
    let rest_volume = sim.tissue.as_ref().unwrap().parts[ball].mesh.rest_volume;
    let options = TissueStepOptions::default();
    let (mut penetration, mut worst_volume): (f64, f64) = (0.0, 0.0);
    let mut centres = Vec::new();
    for step in 0..200 {
        let (_, stats) = sim.step(0.01, &options);
        penetration = penetration.max(stats.max_penetration_after);
        let t = sim.tissue.as_ref().unwrap();
        let mesh = &t.parts[ball].mesh;
        assert!(
            mesh.positions.iter().all(|p| p.is_finite()),
            "NaN at step {step}"
        );
        worst_volume = worst_volume.max((mesh.volume() / rest_volume - 1.0).abs());
        centres.push(t.part_centre(ball).unwrap());
    }
    let end = *centres.last().unwrap();
    // Over the last 0.5 s.
    let moved = centres[150..]
        .iter()
        .map(|c| c.distance(end))
        .fold(0.0, f64::max);
    let top = {
        let m = &sim.tissue.as_ref().unwrap().parts[ball].mesh;
        m.positions[..m.surface_count]
            .iter()
            .map(|p| p.y)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    println!(
        "soft ball dropped 1 cm onto the palm: at rest at {:.2?} mm (hand frame; it rolled \
         toward the heel), its top {:.2} mm palmar of the hand frame's origin, moved {:.3} mm in \
         the last 0.5 s; penetration {:.4} mm, worst volume error {:.1e}",
        end * 1e3,
        -top * 1e3,
        moved * 1e3,
        penetration * 1e3,
        worst_volume
    );
    assert!(moved < 0.1e-3, "still moving: {:.3} mm", moved * 1e3);
    // Palmar of the bones' plane: its top stays below the metacarpals' axes (y ≈ 0).
    assert!(top < -2e-3, "it went into the hand: top at y = {top} m");
    assert!(penetration <= 0.05e-3, "{} mm", penetration * 1e3);
    assert!(worst_volume <= 0.01, "volume error {worst_volume}");
}
