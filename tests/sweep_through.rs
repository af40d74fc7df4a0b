//! A kinematic ball dragged straight through the fingers (as the viewer's mouse can) and
//! away: with the septa (`TissueMaterial::septum_stiffness`), or with the default tissue
//! pressure alone, the tissue it pushed over its bone comes back to its rest shape; the
//! paper's tissue (neither) settles with a pulp folded inside out, which the test prints.

use bevy_hand::anatomy::HandModel;
use bevy_hand::contact::ContactObject;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::BonePose;
use bevy_hand::tissue::{TissueConfig, TissueMaterial, TissueStepOptions};
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;

/// Drags a 30 mm ball at 0.3 m/s from the palmar side through the middle finger's proximal
/// phalanx to the back of the hand, removes it and lets the hand rest 1.5 s: the largest
/// node offset from its rest place on its bone (m), the penetration left while it moved (m)
/// and the final volume error.
fn drag_through(septum_stiffness: f64, bulk_modulus: f64) -> (f64, f64, f64) {
    let config = TissueConfig {
        material: TissueMaterial {
            septum_stiffness,
            bulk_modulus,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&config));
    let options = TissueStepOptions::default();
    let from = DVec3::new(0.115, -0.04, -0.04);
    let to = DVec3::new(0.115, 0.04, 0.04);
    let at = |p: DVec3| BonePose {
        rotation: DQuat::IDENTITY,
        translation: p,
    };
    let ball = ContactObject::new(SharedShape::ball(0.015), at(from)).unwrap();
    let k = sim.tissue.as_mut().unwrap().add_object(ball);
    let steps = (from.distance(to) / 0.3 / 0.01).ceil() as usize;
    let mut penetration: f64 = 0.0;
    for s in 1..=steps {
        let p = from.lerp(to, s as f64 / steps as f64);
        sim.tissue.as_mut().unwrap().move_object(k, at(p)).unwrap();
        let (_, stats) = sim.step(0.01, &options);
        penetration = penetration.max(stats.max_penetration_after);
    }
    sim.tissue.as_mut().unwrap().remove_object(k);
    let mut volume = 0.0;
    for _ in 0..150 {
        let (_, stats) = sim.step(0.01, &options);
        volume = stats.max_volume_error;
    }
    let offset = sim
        .tissue
        .as_ref()
        .unwrap()
        .parts
        .iter()
        .flat_map(|p| p.mesh.positions.iter().zip(&p.mesh.rest))
        .map(|(p, r)| p.distance(*r))
        .fold(0.0, f64::max);
    (offset, penetration, volume)
}

#[test]
fn with_septa_the_tissue_recovers_after_a_ball_is_dragged_through_the_fingers() {
    let pressure = TissueMaterial::default().bulk_modulus;
    let (offset, penetration, volume) = drag_through(1e6, pressure);
    let (unseptate, _, _) = drag_through(0.0, pressure);
    let (paper, _, _) = drag_through(0.0, 0.0);
    println!(
        "ball dragged through the middle finger: 1.5 s after, the largest node offset from rest \
         is {:.2} mm with septa of 1e6 N/m per kg, {:.2} mm without them (the default pressure \
         alone), {:.2} mm with neither (the paper's tissue: a pulp folded over its bone); \
         penetration {:.3} mm while it moved, volume error {volume:.1e}",
        offset * 1e3,
        unseptate * 1e3,
        paper * 1e3,
        penetration * 1e3
    );
    for (label, offset) in [
        ("with septa", offset),
        ("with the pressure alone", unseptate),
    ] {
        assert!(
            offset < 0.5e-3,
            "{label}: a node is still {:.2} mm off",
            offset * 1e3
        );
    }
    assert!(
        penetration <= 0.05e-3,
        "penetration {} mm",
        penetration * 1e3
    );
    assert!(volume < 1e-3, "volume error {volume}");
}

#[test]
fn a_negative_septum_stiffness_is_an_error_naming_it() {
    let bad = TissueMaterial {
        septum_stiffness: -1.0,
        ..Default::default()
    };
    let message = bad.validate().unwrap_err().to_string();
    assert!(message.contains("septum_stiffness"), "{message}");
}
