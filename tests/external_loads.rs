//! Forces on the bones from outside the hand ([`PointLoad`]): the contact reaction stage adds
//! them to the digits' loads, so the equilibrium balances them like the tissue's own contacts.

use bevy_hand::anatomy::{Digit, DofKind, HandModel};
use bevy_hand::simulation::{HandSimulation, LoadError, PointLoad};
use bevy_hand::skeleton::{BoneId, Preset, bone_layout};
use bevy_hand::tissue::{TissueConfig, TissueStepOptions};
use glam::DVec3;

const DT: f64 = 0.01;

fn hand() -> HandSimulation {
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()));
    sim.drive.retarget(&Preset::Rest.forces(), 0.0).unwrap();
    sim
}

/// The index fingertip (m, hand frame): the far end of its distal phalanx.
fn index_tip(sim: &HandSimulation) -> DVec3 {
    let layout = bone_layout(&sim.model);
    let b = layout
        .iter()
        .position(|&id| id == BoneId::Phalanx(Digit::Index, 2))
        .unwrap();
    let length = sim.model.digit(Digit::Index).phalanges[2].length;
    sim.poses[b].transform_point(DVec3::X * length)
}

/// The index's flexion at its three flexion joints (rad).
fn index_flexion(sim: &HandSimulation) -> f64 {
    let a = &sim.angles[Digit::Index.index()];
    [DofKind::McpFlexion, DofKind::Pip, DofKind::Dip]
        .iter()
        .map(|k| a[k.index()])
        .sum()
}

/// A dorsal push of `force` (N) on the index fingertip, following the tip, for `steps`
/// steps.
fn push_tip(sim: &mut HandSimulation, force: f64, steps: usize) {
    let options = TissueStepOptions::default();
    for _ in 0..steps {
        let load = PointLoad {
            bone: BoneId::Phalanx(Digit::Index, 2),
            point: index_tip(sim),
            force: DVec3::Y * force,
            stiffness: 0.0,
        };
        sim.set_external_loads(&[load]).unwrap();
        sim.step(DT, &options);
    }
}

/// A push on the back of the fingertip opens the finger against its flexors, more for more
/// force; a load on the palm's side of a joint it does not cross moves nothing else: the
/// middle finger stands where it stands without the push.
#[test]
fn a_push_on_the_fingertip_opens_the_finger() {
    let mut flexion = Vec::new();
    let mut middles = Vec::new();
    for force in [0.0, 0.05, 0.1] {
        let mut sim = hand();
        push_tip(&mut sim, force, 60);
        flexion.push(index_flexion(&sim).to_degrees());
        middles.push(sim.angles[Digit::Middle.index()]);
    }
    println!("index flexion under 0, 0.05 and 0.1 N on its tip: {flexion:.2?}°");
    assert!(
        flexion[0] - flexion[1] > 2.0 && flexion[1] - flexion[2] > 2.0,
        "the push opens the index, more for more force: {flexion:?}°"
    );
    for m in &middles[1..] {
        for (a, b) in m.iter().zip(&middles[0]) {
            assert!(
                (a - b).abs() < 1e-3_f64.to_radians(),
                "{m:?} vs {:?}",
                middles[0]
            );
        }
    }
}

/// A hand whose tissue has come to rest still answers a load set while it rests: the rest
/// of the step skips the tissue, not the load.
#[test]
fn a_load_set_on_a_hand_at_rest_moves_it() {
    let mut sim = hand();
    let options = TissueStepOptions::default();
    let mut steps = 0;
    while !sim.tissue.as_ref().unwrap().last_step_rested() {
        sim.step(DT, &options);
        steps += 1;
        assert!(steps < 500, "the hand at rest forces comes to rest");
    }
    let before = index_flexion(&sim);
    push_tip(&mut sim, 0.1, 30);
    let after = index_flexion(&sim);
    println!(
        "at rest after {steps} steps; index flexion {:.2}° → {:.2}° under 0.1 N",
        before.to_degrees(),
        after.to_degrees()
    );
    assert!(before - after > 2f64.to_radians());
}

/// A load with a non-finite field or a negative stiffness is an error naming the load and
/// the field, and the loads stay as they were.
#[test]
fn bad_loads_are_named_errors_and_change_nothing() {
    let mut sim = hand();
    let good = PointLoad {
        bone: BoneId::Phalanx(Digit::Index, 2),
        point: DVec3::new(0.2, 0.0, 0.0),
        force: DVec3::Y * 0.1,
        stiffness: 10.0,
    };
    sim.set_external_loads(&[good]).unwrap();
    let nan = PointLoad {
        force: DVec3::new(0.0, f64::NAN, 0.0),
        ..good
    };
    let error = sim.set_external_loads(&[good, nan]).unwrap_err();
    assert!(matches!(
        error,
        LoadError::NotFinite {
            index: 1,
            field: "force.y",
            ..
        }
    ));
    assert_eq!(
        error.to_string(),
        "external load 1: force.y = NaN is not finite"
    );
    let soft = PointLoad {
        stiffness: -1.0,
        ..good
    };
    assert!(matches!(
        sim.set_external_loads(&[soft]),
        Err(LoadError::Stiffness { index: 0, .. })
    ));
    assert_eq!(sim.external_loads(), &[good]);
}
