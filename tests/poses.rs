//! The pose library: every pose parses, and the inverse reaches each one it can.

use bevy_hand::anatomy::{Digit, DofKind, HandModel, WristDof};
use bevy_hand::skeleton::{
    AngleTable, PoseError, PoseLibrary, SolverOptions, forces_for_targets, solve_hand, solve_wrist,
    wrist_forces_for_targets,
};

const LIBRARY: &str = include_str!("../assets/poses/library.poses.ron");

/// Poses the current thumb and finger tendons cannot hold, and why: each must really be out
/// of reach (a pose that becomes reachable must leave this list).
const OUT_OF_REACH: &[&str] = &[];

#[test]
fn every_library_pose_is_reached_by_the_inverse_within_2_degrees_rms() {
    let library = PoseLibrary::from_ron(LIBRARY).unwrap();
    let model = HandModel::generic();
    let options = SolverOptions::default();
    let rest = AngleTable::default();
    let names = |f: &dyn Fn(&str) -> bool| -> Vec<String> {
        library
            .poses
            .iter()
            .map(|p| p.name.clone())
            .filter(|n| f(n))
            .collect()
    };
    assert!(library.poses.len() >= 15, "{:?}", names(&|_| true));
    let mut missed = Vec::new();
    for pose in &library.poses {
        let targets = pose.targets().unwrap();
        let forces = forces_for_targets(&model, &targets, &[], &rest, &options);
        let reached = solve_hand(&model, &forces.forces, &rest, &options);
        let wrist = wrist_forces_for_targets(&model, &targets.wrist, &[0.0; 2], None);
        let wrist_reached = solve_wrist(&model, &wrist.forces, None, &[0.0; 2], 1e-10);
        let (mut sum, mut count, mut worst) = (0.0, 0, (0.0_f64, ""));
        for dof in WristDof::ALL {
            if let Some(t) = targets.wrist[dof.index()] {
                let off = (wrist_reached.angles[dof.index()] - t).to_degrees();
                sum += off * off;
                count += 1;
                if off.abs() > worst.0.abs() {
                    worst = (off, dof.name());
                }
            }
        }
        for digit in Digit::ALL {
            for dof in DofKind::ALL {
                if let Some(t) = targets.get(digit, dof) {
                    let off = (reached.angles[digit.index()][dof.index()] - t).to_degrees();
                    sum += off * off;
                    count += 1;
                    if off.abs() > worst.0.abs() {
                        worst = (off, dof.name());
                    }
                }
            }
        }
        let rms = (sum / count as f64).sqrt();
        let effort: f64 = forces.forces.iter().flatten().map(|f| f * f).sum();
        println!(
            "{:<24} feix {:>4}: RMS {rms:.3}°, worst {:.2}° ({}), Σf² {effort:.2} N²",
            pose.name,
            pose.feix.map_or("-".into(), |n| n.to_string()),
            worst.0,
            worst.1
        );
        if rms > 2.0 {
            missed.push(pose.name.clone());
        }
    }
    assert_eq!(
        missed,
        OUT_OF_REACH
            .iter()
            .map(|s| s.to_string())
            .collect::<Vec<_>>(),
        "poses missed by more than 2° RMS"
    );
}

#[test]
fn a_malformed_or_non_finite_library_is_an_error_naming_it() {
    let err =
        PoseLibrary::from_ron("(poses: [(name: \"x\", degrees: {Index: {Pip: 1.0,}}, oops: 1)])")
            .unwrap_err();
    assert!(matches!(err, PoseError::Parse(_)), "{err}");
    assert!(err.to_string().contains("oops"), "{err}");
    let err =
        PoseLibrary::from_ron("(poses: [(name: \"x\", degrees: {Ring: {Dip: inf}})])").unwrap_err();
    assert!(
        err.to_string().contains("Ring") && err.to_string().contains("Dip"),
        "{err}"
    );
    let err =
        PoseLibrary::from_ron("(poses: [(name: \"x\", degrees: {}), (name: \"x\", degrees: {})])")
            .unwrap_err();
    assert_eq!(err, PoseError::Duplicate("x".into()));
}

#[test]
fn a_library_saved_and_read_again_is_the_same() {
    let library = PoseLibrary::from_ron(LIBRARY).unwrap();
    assert_eq!(PoseLibrary::from_ron(&library.to_ron()).unwrap(), library);
}

/// The compiled-in library is the shipped file, whole, and a pose is found by its name: an
/// empty or stale builtin would pose nothing without a word.
#[test]
fn the_builtin_library_is_the_shipped_file_and_finds_poses_by_name() {
    let builtin = PoseLibrary::builtin();
    assert_eq!(builtin, &PoseLibrary::from_ron(LIBRARY).unwrap());
    let pinch = builtin.targets("tip pinch").unwrap();
    assert!(pinch.get(Digit::Index, DofKind::Pip).is_some());
    assert_eq!(
        builtin.targets("no such pose"),
        Err(PoseError::Unknown("no such pose".into()))
    );
}
