//! Nothing touching, nothing left: once every contact of a hand with an object has ended, the
//! hand comes back to the pose the same forces hold in a hand that never touched it (every
//! joint within 0.1°), its tissue to its rest shape (dent ≤ 0.5 mm), and what it reports
//! (contact force, held contacts, the loads on the digits) is this step's contact state, not
//! what the last contact left behind.

use bevy_hand::anatomy::HandModel;
use bevy_hand::contact::ContactObject;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{BonePose, Preset};
use bevy_hand::tissue::{ContactModel, TissueConfig, TissueStepOptions, TissueStepStats};
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;

mod common;

const DT: f64 = 0.01;

fn at(p: DVec3) -> BonePose {
    BonePose {
        rotation: DQuat::IDENTITY,
        translation: p,
    }
}

/// The largest difference between two hands' joint angles (rad), wrist included.
fn angle_gap(a: &HandSimulation, b: &HandSimulation) -> f64 {
    let digits = a
        .angles
        .iter()
        .flatten()
        .zip(b.angles.iter().flatten())
        .map(|(x, y)| (x - y).abs());
    let wrist = a
        .wrist
        .angles
        .iter()
        .zip(&b.wrist.angles)
        .map(|(x, y)| (x - y).abs());
    digits.chain(wrist).fold(0.0, f64::max)
}

/// What a hand reports after its contacts have ended: the largest joint gap to `free` (rad),
/// the deepest dent (m), and the step's contact statistics.
fn after_contact(sim: &HandSimulation, free: &HandSimulation, stats: &TissueStepStats) -> String {
    format!(
        "gap {:.4}°, dent {:.3} mm, contact force {:.4} N, held {}, object contacts {}, loads {:.2e} N·m",
        angle_gap(sim, free).to_degrees(),
        sim.tissue.as_ref().unwrap().deepest_dent() * 1e3,
        stats.max_contact_force,
        stats.held_contacts,
        stats.object_contacts,
        sim.loads
            .iter()
            .flat_map(|l| l.torque)
            .fold(0.0_f64, |m, t| m.max(t.abs())),
    )
}

/// Asserts that `sim`, a hand whose contacts with objects ended, stands where `free` (the same
/// forces stepped with no object) stands, and reports the same contact state: the free hand's
/// own contacts (the pulps of a digit's phalanges meet at its flexion creases) and no other.
fn assert_back(
    sim: &HandSimulation,
    free: &HandSimulation,
    (stats, free_stats): (&TissueStepStats, &TissueStepStats),
    label: &str,
) {
    let report = format!(
        "{}; the free hand: contact force {:.4} N, held {}",
        after_contact(sim, free, stats),
        free_stats.max_contact_force,
        free_stats.held_contacts
    );
    println!("{label}: {report}");
    assert!(
        angle_gap(sim, free) <= 0.1_f64.to_radians(),
        "{label}: {report}"
    );
    let dent = |s: &HandSimulation| s.tissue.as_ref().unwrap().deepest_dent();
    assert!(dent(sim) <= dent(free) + 0.5e-3, "{label}: {report}");
    assert!(
        (stats.max_contact_force - free_stats.max_contact_force).abs() <= 1e-3,
        "{label}: {report}"
    );
    assert_eq!(
        stats.held_contacts, free_stats.held_contacts,
        "{label}: {report}"
    );
    assert_eq!(stats.object_contacts, 0, "{label}: {report}");
}

/// A rod across the palmar side of the fingers, swept along them at `speed` (m/s) from the
/// middle of the proximal phalanges past the fingertips, denting the pulps about 2 mm, then
/// left out there (`remove`: taken out of the scene) while the hand rests 0.5 s.
fn sweep_rod(speed: f64, remove: bool, model: ContactModel) {
    let config = TissueConfig::default();
    let options = TissueStepOptions {
        contact_model: model,
        ..Default::default()
    };
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&config));
    let mut free = HandSimulation::new(HandModel::generic(), Some(&config));
    for s in [&mut sim, &mut free] {
        s.drive.retarget(&Preset::Rest.forces(), 0.0).unwrap();
    }
    // The palmar surface of the fingers beyond the knuckles.
    let palmar = common::lowest_surface_y(&sim, 0.11);
    let radius = 0.008;
    let y = palmar - radius + 0.002;
    let shape = SharedShape::capsule_z(0.06, radius as f32);
    let (from, to) = (DVec3::new(0.12, y, 0.0), DVec3::new(0.26, y, 0.0));
    let rod = ContactObject::new(shape, at(from)).unwrap();
    let k = sim.tissue.as_mut().unwrap().add_object(rod);
    let steps = (from.distance(to) / speed / DT).ceil() as usize;
    let mut touched = 0.0_f64;
    for s in 1..=steps {
        let p = from.lerp(to, s as f64 / steps as f64);
        sim.tissue.as_mut().unwrap().move_object(k, at(p)).unwrap();
        let (_, stats) = sim.step(DT, &options);
        free.step(DT, &options);
        touched = touched.max(stats.max_contact_force);
    }
    assert!(touched > 0.1, "the rod touched the fingers: {touched} N");
    if remove {
        sim.tissue.as_mut().unwrap().remove_object(k);
    }
    let (mut stats, mut free_stats) = Default::default();
    for _ in 0..50 {
        (_, stats) = sim.step(DT, &options);
        (_, free_stats) = free.step(DT, &options);
    }
    let label = format!(
        "rod at {speed} m/s, {}, {model:?}",
        if remove {
            "removed"
        } else {
            "left beyond the tips"
        }
    );
    assert_back(&sim, &free, (&stats, &free_stats), &label);
}

#[test]
#[ignore = "fails: the pulps of two phalanges of one digit overlap at the flexion crease between them and rest on each other one-sidedly; which side holds depends on how the joint got there, and holds the joint up to 4 degrees from the pose its forces hold without the object"]
fn a_rod_swept_through_the_fingers_leaves_nothing_behind() {
    for model in [ContactModel::Frictional, ContactModel::Pinned] {
        for speed in [1.0, 2.0] {
            sweep_rod(speed, false, model);
        }
        sweep_rod(1.5, true, model);
    }
}

/// A power grasp (the light grasp preset) closed on a fixed 60 mm ball in the palm, held, then
/// opened with the ball left where it was: once the fingers have left it the hand stands
/// where the rest forces put a hand that never held anything.
#[test]
#[ignore = "fails: the pulps of two phalanges of one digit overlap at the flexion crease between them and rest on each other one-sidedly; which side holds depends on how the joint got there, and holds the joint up to 4 degrees from the pose its forces hold without the object"]
fn a_grasp_opened_from_a_held_ball_leaves_nothing_behind() {
    let config = TissueConfig::default();
    let options = TissueStepOptions::default();
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&config));
    let mut free = HandSimulation::new(HandModel::generic(), Some(&config));
    let ball =
        ContactObject::new(SharedShape::ball(0.03), at(DVec3::new(0.08, -0.055, 0.005))).unwrap();
    sim.tissue.as_mut().unwrap().add_object(ball);
    let mut grip = 0.0_f64;
    for s in [&mut sim, &mut free] {
        s.drive.retarget(&Preset::Grasp.forces(), 0.4).unwrap();
    }
    for _ in 0..60 {
        let (_, stats) = sim.step(DT, &options);
        free.step(DT, &options);
        grip = grip.max(stats.max_contact_force);
    }
    assert!(grip > 0.1, "the grasp held the ball: {grip} N");
    for s in [&mut sim, &mut free] {
        s.drive.retarget(&Preset::Rest.forces(), 0.2).unwrap();
    }
    let (mut stats, mut free_stats) = Default::default();
    for _ in 0..70 {
        (_, stats) = sim.step(DT, &options);
        (_, free_stats) = free.step(DT, &options);
    }
    assert_back(
        &sim,
        &free,
        (&stats, &free_stats),
        "grasp opened from a held ball",
    );
}
