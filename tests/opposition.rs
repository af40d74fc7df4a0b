//! The thumb opposes: Kapandji's test, pad to pad with each fingertip, reached through the
//! tendons.

use bevy_hand::anatomy::{Digit, DofKind, HandModel};
use bevy_hand::skeleton::{
    SolverOptions, TargetAngles, digit_angles, forces_for_targets, opposition, pad, solve_hand,
};

/// Kapandji's opposition test asks the thumb pad onto each fingertip pad; 5 mm is the
/// bound on the gap between the two pad points (each on its pulp's surface).
const KAPANDJI_GAP: f64 = 5e-3;
/// Pad to pad, not pad to side: the two pad normals within this of facing (degrees).
const FACING: f64 = 45.0;

#[test]
fn the_thumb_pad_reaches_each_fingertip_pad_through_its_tendons() {
    let model = HandModel::generic();
    let options = SolverOptions::default();
    for finger in [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little] {
        let found = opposition(&model, finger).expect("the generic hand has a thumb");
        // The angles, as targets, through the inverse and back through the forward
        // equilibrium: the tendons must hold the opposition, not just the kinematics.
        let mut targets = TargetAngles::default();
        for digit in [Digit::Thumb, finger] {
            for dof in &model.digit(digit).dofs {
                targets.set(
                    digit,
                    dof.kind,
                    Some(found.angles[digit.index()][dof.kind.index()]),
                );
            }
        }
        let inverse = forces_for_targets(&model, &targets, &[], &found.angles, &options);
        let reached = solve_hand(&model, &inverse.forces, &found.angles, &options);
        let thumb = model.digit(Digit::Thumb);
        let other = model.digit(finger);
        let (pt, nt) = pad(thumb, &digit_angles(thumb, &reached.angles));
        let (pf, nf) = pad(other, &digit_angles(other, &reached.angles));
        let gap = pt.distance(pf);
        let t = &reached.angles[Digit::Thumb.index()];
        println!(
            "{:>6}: gap {:.2} mm kinematic, {:.2} mm through the tendons, pads {:.0}° from facing; \
             thumb CMC {:.0}° / abd {:.0}° / MCP {:.0}° / IP {:.0}°; residual {:.1e} rad",
            finger.name(),
            found.gap * 1e3,
            gap * 1e3,
            nt.angle_between(-nf).to_degrees(),
            t[DofKind::CmcFlexion.index()].to_degrees(),
            t[DofKind::CmcAbduction.index()].to_degrees(),
            t[DofKind::McpFlexion.index()].to_degrees(),
            t[DofKind::Ip.index()].to_degrees(),
            targets.residual(&reached.angles),
        );
        assert!(
            nt.angle_between(-nf) <= FACING.to_radians(),
            "{finger:?}: the pads are {:.0}° from facing",
            nt.angle_between(-nf).to_degrees()
        );
        assert!(
            gap <= KAPANDJI_GAP,
            "{finger:?}: the pads stay {:.2} mm apart",
            gap * 1e3
        );
        assert!(reached.angles.iter().flatten().all(|a| a.is_finite()));
    }
}

#[test]
fn a_thumb_without_its_cmc_cannot_reach_the_little_finger() {
    // The control: the same search with the CMC locked at 0 (its limits closed) must fail
    // for the little finger, or the test above would prove nothing about the CMC.
    let mut model = HandModel::generic();
    for dof in &mut model.digits[Digit::Thumb.index()].dofs {
        if matches!(dof.kind, DofKind::CmcFlexion | DofKind::CmcAbduction) {
            dof.limits.min = 0.0;
            dof.limits.max = 0.0;
        }
    }
    let found = opposition(&model, Digit::Little).unwrap();
    println!(
        "CMC locked: gap to the little pad {:.1} mm",
        found.gap * 1e3
    );
    assert!(found.gap > KAPANDJI_GAP);
}

#[test]
fn a_bad_gap_or_grip_is_refused_naming_it() {
    use bevy_hand::skeleton::{OppositionGoal, OppositionSite, TargetError, opposition_at};
    let model = HandModel::generic();
    for gap in [-1e-3, f64::NAN, f64::INFINITY] {
        let goal = OppositionGoal {
            gap,
            site: OppositionSite::Pad,
            ..OppositionGoal::pad(Digit::Index)
        };
        assert!(opposition_at(&model, &goal).is_none(), "gap {gap}");
    }
    for roll in [-0.1, f64::NAN, f64::INFINITY] {
        let goal = OppositionGoal {
            roll,
            ..OppositionGoal::pad(Digit::Index)
        };
        assert!(opposition_at(&model, &goal).is_none(), "roll {roll}");
    }
    assert!(
        opposition(&model, Digit::Thumb).is_none(),
        "the thumb opposes no thumb"
    );
    let found = opposition(&model, Digit::Middle).unwrap();
    for grip in [-1.0, f64::NAN] {
        let err = found
            .grip_forces(&model, grip, &SolverOptions::default())
            .unwrap_err();
        assert!(matches!(err, TargetError::BadGrip { .. }), "{err}");
        assert!(err.to_string().contains("grip"), "{err}");
    }
    // A grip the inverse can hold: every force finite and pulling.
    let held = found
        .grip_forces(&model, 2.0, &SolverOptions::default())
        .unwrap();
    assert!(
        held.forces
            .iter()
            .flatten()
            .all(|f| f.is_finite() && *f >= 0.0)
    );
}

#[test]
fn grip_forces_hold_the_pose_against_exactly_the_grip() {
    // The forces of a 2 N grip, with each pad pushed back by 2 N along its normal (the load
    // an object would give, Jᵀf), stand exactly at the pose; with nothing to push on they
    // drive past it, each pad towards the other.
    use bevy_hand::skeleton::{DigitLoad, digit_kinematics, solve_loaded_hand};
    let model = HandModel::generic();
    let options = SolverOptions::default();
    let found = opposition(&model, Digit::Ring).unwrap();
    let grip = 2.0;
    let forces = found.grip_forces(&model, grip, &options).unwrap().forces;
    // The push written out as Jᵀf here, not through `DigitLoad::add_point_force` (which
    // `grip_forces` uses), so the test checks the library against the definition.
    let mut loads = vec![DigitLoad::default(); 5];
    for (digit, point, normal) in [
        (Digit::Thumb, found.thumb_point, found.thumb_normal),
        (Digit::Ring, found.finger_point, found.finger_normal),
    ] {
        let d = model.digit(digit);
        let a = digit_angles(d, &found.angles);
        let k = digit_kinematics(d, &a);
        let load = &mut loads[digit.index()];
        load.at = a;
        for j in 0..d.dofs.len() {
            load.torque[j] = k.axes[j].cross(point - k.pivots[j]).dot(-normal * grip);
        }
    }
    let held = solve_loaded_hand(&model, &forces, &loads, &found.angles, &options);
    let free = solve_hand(&model, &forces, &found.angles, &options);
    let off = |angles: &bevy_hand::skeleton::AngleTable| {
        [Digit::Thumb, Digit::Ring]
            .iter()
            .flat_map(|d| {
                let (a, b) = (&angles[d.index()], &found.angles[d.index()]);
                a.iter()
                    .zip(b)
                    .map(|(x, y)| (x - y).abs())
                    .collect::<Vec<_>>()
            })
            .fold(0.0, f64::max)
    };
    let (pt, _) = pad(
        model.digit(Digit::Thumb),
        &digit_angles(model.digit(Digit::Thumb), &free.angles),
    );
    let (pr, _) = pad(
        model.digit(Digit::Ring),
        &digit_angles(model.digit(Digit::Ring), &free.angles),
    );
    let gap_free = (pt - pr).dot(found.finger_normal);
    println!(
        "ring pinch, 2 N grip: held {:.2e} rad from the pose; without the push {:.1}° off, the \
         thumb's pad {:.1} mm along the ring pad's normal (at the pose {:.1} mm)",
        off(&held.angles),
        off(&free.angles).to_degrees(),
        gap_free * 1e3,
        (found.thumb_point - found.finger_point).dot(found.finger_normal) * 1e3
    );
    assert!(
        held.converged && off(&held.angles) < 1e-6,
        "held {} rad off",
        off(&held.angles)
    );
    assert!(off(&free.angles) > 0.01, "the grip must push past the pose");
}

#[test]
fn a_lateral_grip_asks_nothing_of_the_flexions_beyond_the_push() {
    // The lateral pinch pushes the index's middle phalanx along its flexion axes (radially):
    // the tendons' torque at the PIP and DIP is the same with and without the grip, and only
    // the MCP abduction takes a share.
    use bevy_hand::skeleton::{OppositionGoal, OppositionSite, opposition_at};
    let model = HandModel::generic();
    let options = SolverOptions::default();
    let goal = OppositionGoal {
        site: OppositionSite::RadialSide,
        gap: 0.02,
        ..OppositionGoal::pad(Digit::Index)
    };
    let found = opposition_at(&model, &goal).unwrap();
    let index = model.digit(Digit::Index);
    let dip = index.dof_index(DofKind::Dip).unwrap();
    let pip = index.dof_index(DofKind::Pip).unwrap();
    let abd = index.dof_index(DofKind::McpAbduction).unwrap();
    let torque_at = |grip: f64, j: usize| {
        let f = found.grip_forces(&model, grip, &options).unwrap().forces;
        index
            .tendons
            .iter()
            .map(|t| f[Digit::Index.index()][t.kind.index()] * t.moment_arms[j].r0)
            .sum::<f64>()
    };
    let (dip0, dip2) = (torque_at(0.0, dip), torque_at(2.0, dip));
    let (pip0, pip2) = (torque_at(0.0, pip), torque_at(2.0, pip));
    let (abd0, abd2) = (torque_at(0.0, abd), torque_at(2.0, abd));
    println!(
        "lateral pinch, index tendon torque for a 2 N grip: DIP {dip0:.4} -> {dip2:.4}, PIP \
         {pip0:.4} -> {pip2:.4}, MCP abduction {abd0:.4} -> {abd2:.4} N·m"
    );
    assert!(
        (dip2 - dip0).abs() < 1e-6,
        "the DIP carries none of the push"
    );
    assert!((pip2 - pip0).abs() < 1e-6, "nor the PIP");
    // Little of it: the finger is flexed about 70° at the MCP, so the lever from the MCP to
    // the middle phalanx lies nearly along the abduction axis (dorsal–palmar), and the rest of
    // the push twists the finger about its own length, which no DOF has.
    assert!((abd2 - abd0).abs() > 1e-3, "the MCP abduction carries some");
}

#[test]
fn a_20_mm_tip_pinch_faces_once_its_contacts_roll_over_the_pulps() {
    // The generic pads' centres cannot face 20 mm apart; contacts free to roll over the round
    // pulps can, each on its pulp's surface with the pulp's own normal there.
    use bevy_hand::skeleton::{OppositionGoal, PINCH_ROLL, digit_kinematics, opposition_at};
    let model = HandModel::generic();
    let goal = |roll| OppositionGoal {
        gap: 0.02,
        roll,
        ..OppositionGoal::pad(Digit::Index)
    };
    let centred = opposition_at(&model, &goal(0.0)).unwrap();
    let rolled = opposition_at(&model, &goal(PINCH_ROLL)).unwrap();
    println!(
        "20 mm tip pinch: pads' centres {:.1}° from facing, missed by {:.2} mm; rolled {:.1}°, {:.2} mm (thumb {:.0}° / {:.0}°, index {:.0}° / {:.0}°)",
        centred.facing.to_degrees(),
        centred.miss * 1e3,
        rolled.facing.to_degrees(),
        rolled.miss * 1e3,
        rolled.thumb_roll[0].to_degrees(),
        rolled.thumb_roll[1].to_degrees(),
        rolled.finger_roll[0].to_degrees(),
        rolled.finger_roll[1].to_degrees(),
    );
    assert!(
        centred.facing > 15f64.to_radians(),
        "the control: the centres do not face"
    );
    assert!(rolled.facing < 3f64.to_radians());
    assert!(rolled.miss < 0.1e-3);
    for r in rolled.thumb_roll.iter().chain(&rolled.finger_roll) {
        assert!(r.abs() <= PINCH_ROLL + 1e-9, "roll {r} past its bound");
    }
    // Each contact is on its distal pulp's ellipsoid (the tissue's shape: centre 0.52 of the
    // phalanx out and 0.9 radii palmar, half-axes 0.55 lengths, 1.2 and 1.35 radii), with the
    // ellipsoid's own normal there.
    for (digit, point, normal) in [
        (Digit::Thumb, rolled.thumb_point, rolled.thumb_normal),
        (Digit::Index, rolled.finger_point, rolled.finger_normal),
    ] {
        let d = model.digit(digit);
        let k = digit_kinematics(d, &digit_angles(d, &rolled.angles));
        let s = d.phalanges.len() - 1;
        let (bone, seg) = (k.bones[1 + s], &d.phalanges[s]);
        let inverse = bone.rotation.inverse();
        let q = inverse * (point - bone.translation)
            - glam::DVec3::new(0.52 * seg.length, -0.9 * seg.radius, 0.0);
        let radii = glam::DVec3::new(0.55 * seg.length, 1.2 * seg.radius, 1.35 * seg.radius);
        let on = (q / radii).length();
        let gradient = (q / (radii * radii)).normalize();
        println!(
            "{digit:?}: on the pulp's ellipsoid to {:.1e}, normal {:.2}° off its own",
            on - 1.0,
            gradient.angle_between(inverse * normal).to_degrees()
        );
        assert!((on - 1.0).abs() < 1e-9);
        assert!(gradient.angle_between(inverse * normal) < 1e-6);
    }
}
