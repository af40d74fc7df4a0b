//! Tip and lateral pinches of a fixed 20 mm cube with the tissue's reaction on, driven by the
//! tendon forces that hold the pinch pose pressing the cube with 2 N
//! (`Opposition::grip_forces`): the thumb and index both press it with about that, no node
//! sinks into it by more than the suite's 0.05 mm, and the pulps are not crushed
//! (`assets/scenarios/objects/tip_pinch_cube.ron` and `lateral_pinch_cube.ron` run the same).

use bevy_hand::anatomy::{Digit, HandModel};
use bevy_hand::contact::ContactObject;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{
    AngleTable, BonePose, Opposition, OppositionGoal, OppositionSite, PINCH_ROLL, SolverOptions,
    opposition_at,
};
use bevy_hand::tissue::{TissueConfig, TissueStepOptions};
use glam::DVec3;
use parry3d::shape::SharedShape;

/// Half the cube's edge (m).
const HALF_EDGE: f64 = 0.01;
/// The pads on the cube's faces.
const POSED_GAP: f64 = 2.0 * HALF_EDGE;
/// The cube's shift along the thumb's distal phalanx (m): its face then ends 4 mm short of
/// the thumb's pad point on the IP's side, and the thumb's IP and proximal phalanx clear
/// its edge.
const CLEAR_IP: f64 = 6e-3;
/// How hard each digit presses (N).
const GRIP: f64 = 2.0;

/// The pinch pose, and where the cube goes: centred between the finger's site and the
/// thumb's pad, a face on the site (the example `opposition` prints the same numbers).
fn posed(site: OppositionSite, prefer: [f64; 3], roll: f64) -> (Opposition, BonePose) {
    let mut table = AngleTable::default();
    let row = &mut table[Digit::Index.index()];
    use bevy_hand::anatomy::DofKind::*;
    row[McpFlexion.index()] = prefer[0].to_radians();
    row[Pip.index()] = prefer[1].to_radians();
    row[Dip.index()] = prefer[2].to_radians();
    let goal = OppositionGoal {
        finger: Digit::Index,
        site,
        gap: POSED_GAP,
        prefer: Some(table),
        roll,
    };
    let found = opposition_at(&HandModel::generic(), &goal).unwrap();
    let mut cube = found.between(&HandModel::generic());
    cube.translation += cube.rotation * DVec3::Y * CLEAR_IP;
    (found, cube)
}

struct Pinch {
    penetration: f64,
    volume_error: f64,
    force: f64,
    thumb_contacts: usize,
    index_contacts: usize,
    /// The net force of each digit's pulps in contact (N).
    thumb_force: f64,
    index_force: f64,
    dent: f64,
    /// Largest departure of a thumb or index joint from the posed angles (rad).
    off_pose: f64,
}

fn pinch((found, cube): (Opposition, BonePose)) -> Pinch {
    let model = HandModel::generic();
    let options = SolverOptions::default();
    // Two keyframes: the pose with no grip brings the pads onto the cube's faces, then the
    // grip. A grip's torques with nothing yet to push on would swing the thumb (its CMC's
    // 0.1 N·m/rad against some 0.2 N·m of grip torque) far past the cube.
    let reach = found.grip_forces(&model, 0.0, &options).unwrap().forces;
    let squeeze = found.grip_forces(&model, GRIP, &options).unwrap().forces;
    let mut sim = HandSimulation::new(model, None);
    sim.set_tissue(Some(&TissueConfig::default())).unwrap();
    let half = HALF_EDGE as f32;
    let object = ContactObject::new(SharedShape::cuboid(half, half, half), cube).unwrap();
    sim.tissue.as_mut().unwrap().add_object(object);
    sim.drive.retarget(&reach, 0.4).unwrap();
    let options = TissueStepOptions::default();
    let (mut penetration, mut volume_error): (f64, f64) = (0.0, 0.0);
    for step in 0..120 {
        if step == 60 {
            sim.drive.retarget(&squeeze, 0.3).unwrap();
        }
        let (solution, stats) = sim.step(0.01, &options);
        assert!(solution.converged, "KKT {}", solution.kkt_residual);
        assert!(sim.angles.iter().flatten().all(|a| a.is_finite()));
        penetration = penetration.max(stats.max_penetration_after);
        volume_error = volume_error.max(stats.max_volume_error);
    }
    let load = &sim.tissue.as_ref().unwrap().object_loads()[0];
    Pinch {
        penetration,
        volume_error,
        force: load.force.length(),
        thumb_contacts: sim.loads[Digit::Thumb.index()].contacts,
        index_contacts: sim.loads[Digit::Index.index()].contacts,
        thumb_force: sim.loads[Digit::Thumb.index()].force.length(),
        index_force: sim.loads[Digit::Index.index()].force.length(),
        dent: sim.tissue.as_ref().unwrap().deepest_dent(),
        off_pose: [Digit::Thumb, Digit::Index]
            .iter()
            .flat_map(|d| {
                let (a, b) = (&sim.angles[d.index()], &found.angles[d.index()]);
                a.iter().zip(b).map(|(x, y)| (x - y).abs())
            })
            .fold(0.0, f64::max),
    }
}

fn check(label: &str, p: &Pinch) {
    println!(
        "{label}: penetration {:.4} mm, volume error {:.1e}, {:.3} N on the cube; thumb {} \
         contacts, {:.2} N; index {} contacts, {:.2} N; deepest dent {:.2} mm; the largest \
         joint {:.1}° from the posed pinch (the cube's edges stop the fingers first)",
        p.penetration * 1e3,
        p.volume_error,
        p.force,
        p.thumb_contacts,
        p.thumb_force,
        p.index_contacts,
        p.index_force,
        p.dent * 1e3,
        p.off_pose.to_degrees()
    );
    assert!(
        p.off_pose < 30f64.to_radians(),
        "{label}: a joint strayed {:.1}° from the pinch",
        p.off_pose.to_degrees()
    );
    assert!(
        p.penetration <= 0.05e-3,
        "{label}: penetration {} m",
        p.penetration
    );
    assert!(
        p.volume_error <= 1e-3,
        "{label}: volume error {}",
        p.volume_error
    );
    assert!(
        p.thumb_force > 0.2 && p.index_force > 0.2,
        "{label}: both the thumb and the index press"
    );
    assert!(
        p.dent < 5e-3,
        "{label}: the pulps are crushed by {} m",
        p.dent
    );
    assert!(p.force > 0.05, "{label}: the pinch force is reported");
}

#[test]
fn a_tip_pinch_of_a_20_mm_cube_presses_it_between_the_pads() {
    check(
        "tip pinch",
        &pinch(posed(OppositionSite::Pad, [60.0, 75.0, 35.0], PINCH_ROLL)),
    );
}

#[test]
fn a_lateral_pinch_of_a_20_mm_cube_presses_it_on_the_side_of_the_index() {
    check(
        "lateral pinch",
        &pinch(posed(OppositionSite::RadialSide, [60.0, 70.0, 30.0], 0.0)),
    );
}
