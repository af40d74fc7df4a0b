//! Joint angles in, tendon forces out: the inverse against the forward equilibrium.

use bevy_hand::anatomy::{Digit, DofKind, HandModel, TendonKind};
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{
    AngleTable, ForceTable, SolverOptions, TargetAngles, TargetError, forces_for_targets,
    solve_hand,
};
use bevy_hand::tissue::TissueStepOptions;

/// Finger and thumb forces (N) that put every joint somewhere inside its range.
fn mid_forces(scale: f64) -> ForceTable {
    let mut f = ForceTable::default();
    for (k, digit) in [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little]
        .into_iter()
        .enumerate()
    {
        let row = &mut f[digit.index()];
        row[TendonKind::Ext.index()] = 0.6 * scale;
        row[TendonKind::Inl.index()] = (0.2 + 0.1 * k as f64) * scale;
        row[TendonKind::Inr.index()] = 0.3 * scale;
        row[TendonKind::Fdp.index()] = (0.8 + 0.2 * k as f64) * scale;
        row[TendonKind::Fds.index()] = 0.5 * scale;
    }
    f[Digit::Thumb.index()][TendonKind::Fpl.index()] = 0.8 * scale;
    f[Digit::Thumb.index()][TendonKind::Epl.index()] = 0.3 * scale;
    f
}

/// Σ (f / F_max)² over the model's tendons: what the inverse minimises.
fn effort(f: &ForceTable) -> f64 {
    let model = HandModel::generic();
    let mut sum = 0.0;
    for (digit, d) in model.digits.iter().zip(Digit::ALL) {
        for t in &digit.tendons {
            let x = f[d.index()][t.kind.index()] / t.max_force.unwrap_or(1.0);
            sum += x * x;
        }
    }
    sum
}

fn largest_difference(a: &AngleTable, b: &AngleTable) -> f64 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn forces_to_angles_to_forces_to_angles_comes_back_with_no_more_effort() {
    let model = HandModel::generic();
    let options = SolverOptions::default();
    for scale in [0.5, 1.0, 2.0] {
        let forces = mid_forces(scale);
        let forward = solve_hand(&model, &forces, &AngleTable::default(), &options);
        assert!(forward.converged);
        let targets = TargetAngles::all(&model, &forward.angles);
        let inverse = forces_for_targets(&model, &targets, &[], &forward.angles, &options);
        assert!(
            inverse
                .forces
                .iter()
                .flatten()
                .all(|f| f.is_finite() && *f >= 0.0),
            "forces {:?}",
            inverse.forces
        );
        let again = solve_hand(&model, &inverse.forces, &AngleTable::default(), &options);
        let off = largest_difference(&again.angles, &forward.angles);
        println!(
            "×{scale}: effort Σ(f/F_max)² {:.3e} given, {:.3e} found; angles back within {:.2e} rad \
             (predicted {:.2e}); {} active-set steps",
            effort(&forces),
            effort(&inverse.forces),
            off,
            inverse.predicted_residual,
            inverse.steps
        );
        assert!(off < 1e-4, "the pose came back {off} rad off");
        assert!(
            effort(&inverse.forces) <= effort(&forces) * (1.0 + 1e-6),
            "the inverse spent more than the forces that made the pose"
        );
    }
}

#[test]
fn a_subset_of_targets_is_met_and_the_rest_left_free() {
    let model = HandModel::generic();
    let options = SolverOptions::default();
    let mut targets = TargetAngles::default();
    targets
        .set(Digit::Index, DofKind::Pip, Some(40f64.to_radians()))
        .set(Digit::Ring, DofKind::McpFlexion, Some(30f64.to_radians()))
        .set(
            Digit::Little,
            DofKind::McpAbduction,
            Some(-5f64.to_radians()),
        );
    let rest = AngleTable::default();
    let inverse = forces_for_targets(&model, &targets, &[], &rest, &options);
    let reached = solve_hand(&model, &inverse.forces, &rest, &options);
    let residual = targets.residual(&reached.angles);
    println!(
        "index PIP {:.3}°, ring MCP {:.3}°, little abduction {:.3}°: residual {residual:.2e} rad",
        reached.angles[Digit::Index.index()][DofKind::Pip.index()].to_degrees(),
        reached.angles[Digit::Ring.index()][DofKind::McpFlexion.index()].to_degrees(),
        reached.angles[Digit::Little.index()][DofKind::McpAbduction.index()].to_degrees(),
    );
    assert!(residual < 1e-4, "targets missed by {residual} rad");
    // Untargeted digits get no force.
    assert!(
        inverse.forces[Digit::Middle.index()]
            .iter()
            .all(|f| *f == 0.0)
    );
}

#[test]
fn an_unreachable_target_gives_the_nearest_pose_a_residual_and_no_nan() {
    let model = HandModel::generic();
    let mut sim = HandSimulation::new(model, None);
    let mut targets = TargetAngles::default();
    // Past the MCP's 90° limit; and a thumb IP held straight with its MCP bent 40°, which a
    // thumb of one flexor and one extensor could not hold (they turn both joints alike) and
    // the five thumb muscles can.
    targets
        .set(Digit::Index, DofKind::McpFlexion, Some(120f64.to_radians()))
        .set(Digit::Thumb, DofKind::McpFlexion, Some(40f64.to_radians()))
        .set(Digit::Thumb, DofKind::Ip, Some(0.0));
    sim.set_targets(Some(targets)).unwrap();
    let options = TissueStepOptions::default();
    for _ in 0..5 {
        sim.step(0.01, &options);
    }
    let forces = sim.drive.current();
    assert!(forces.iter().flatten().all(|f| f.is_finite() && *f >= 0.0));
    assert!(sim.angles.iter().flatten().all(|a| a.is_finite()));
    let mcp = sim.angles[Digit::Index.index()][DofKind::McpFlexion.index()];
    let thumb = &sim.angles[Digit::Thumb.index()];
    println!(
        "index MCP {:.2}° for 120°; thumb MCP {:.2}° / IP {:.2}° for 40° / 0°; residual \
         {:.2}° reported, predicted at the targets {:.3} rad",
        mcp.to_degrees(),
        thumb[DofKind::McpFlexion.index()].to_degrees(),
        thumb[DofKind::Ip.index()].to_degrees(),
        sim.report.target_residual.to_degrees(),
        sim.report.target_forces.predicted_residual
    );
    assert!(
        (mcp - 90f64.to_radians()).abs() < 1e-6,
        "the MCP stops at its limit"
    );
    assert!(
        sim.report.target_residual >= 30f64.to_radians() - 1e-6,
        "the residual reports the 30° the limit keeps"
    );
    assert!(
        (thumb[DofKind::McpFlexion.index()] - 40f64.to_radians()).abs() < 1e-3
            && thumb[DofKind::Ip.index()].abs() < 1e-3,
        "the thumb's muscles hold its MCP and IP apart"
    );
}

#[test]
fn a_hand_holds_its_targets_step_after_step() {
    let mut sim = HandSimulation::new(HandModel::generic(), None);
    let forward = solve_hand(
        &sim.model,
        &mid_forces(1.5),
        &AngleTable::default(),
        &SolverOptions::default(),
    );
    sim.set_targets(Some(TargetAngles::all(&sim.model, &forward.angles)))
        .unwrap();
    let options = TissueStepOptions::default();
    for _ in 0..3 {
        sim.step(0.01, &options);
    }
    println!(
        "residual after 3 steps: {:.2e} rad",
        sim.report.target_residual
    );
    assert!(sim.report.target_residual < 1e-4);
}

#[test]
fn a_target_that_is_not_a_number_is_an_error_naming_it_and_the_old_targets_stay() {
    let mut sim = HandSimulation::new(HandModel::generic(), None);
    let mut good = TargetAngles::default();
    good.set(Digit::Middle, DofKind::Pip, Some(0.5));
    sim.set_targets(Some(good)).unwrap();
    let mut bad = good;
    bad.set(Digit::Ring, DofKind::Dip, Some(f64::NAN));
    let err = sim.set_targets(Some(bad)).unwrap_err();
    assert!(matches!(
        err,
        TargetError::NonFinite {
            digit: Digit::Ring,
            dof: DofKind::Dip,
            ..
        }
    ));
    let text = err.to_string();
    assert!(text.contains("Ring") && text.contains("Dip"), "{text}");
    assert_eq!(sim.targets(), Some(&good));
}

#[test]
fn a_target_held_against_a_contact_takes_the_forces_that_balance_it() {
    use bevy_hand::skeleton::{DigitLoad, solve_loaded_hand};
    let model = HandModel::generic();
    let options = SolverOptions::default();
    let mut targets = TargetAngles::default();
    targets
        .set(Digit::Index, DofKind::McpFlexion, Some(30f64.to_radians()))
        .set(Digit::Index, DofKind::Pip, Some(45f64.to_radians()))
        .set(Digit::Index, DofKind::Dip, Some(20f64.to_radians()));
    let rest = AngleTable::default();
    let free = forces_for_targets(&model, &targets, &[], &rest, &options);
    // Something pressing the fingertip back: 0.02 N·m against PIP flexion, 0.01 against DIP,
    // stiff (N·m/rad) as a contact is.
    let mut load = DigitLoad {
        torque: [0.0, 0.0, -0.02, -0.01],
        contacts: 1,
        ..Default::default()
    };
    load.stiffness[2][2] = 0.5;
    load.stiffness[3][3] = 0.5;
    load.at = [
        30f64.to_radians(),
        0.0,
        45f64.to_radians(),
        20f64.to_radians(),
    ];
    let mut loads = vec![DigitLoad::default(); 5];
    loads[Digit::Index.index()] = load;
    let held = forces_for_targets(&model, &targets, &loads, &rest, &options);
    let with = solve_loaded_hand(&model, &held.forces, &loads, &rest, &options);
    let residual = targets.residual(&with.angles);
    let i = Digit::Index.index();
    let extra = |k: DofKind| {
        with.drive_torque[i][k.index()]
            - solve_hand(&model, &free.forces, &rest, &options).drive_torque[i][k.index()]
    };
    println!(
        "held against the contact: residual {residual:.2e} rad; tendon torque added at PIP \
         {:.4} N·m, DIP {:.4} N·m; contact torque there {:.4}, {:.4} N·m",
        extra(DofKind::Pip),
        extra(DofKind::Dip),
        with.contact_torque[i][DofKind::Pip.index()],
        with.contact_torque[i][DofKind::Dip.index()]
    );
    assert!(residual < 1e-4, "missed by {residual} rad");
    // Where the pose is the same, the tendons make up exactly what the contact takes away.
    assert!((extra(DofKind::Pip) - 0.02).abs() < 1e-5);
    assert!((extra(DofKind::Dip) - 0.01).abs() < 1e-5);
}

#[test]
fn targets_moved_to_over_a_transition_pass_halfway_at_half_time() {
    let mut sim = HandSimulation::new(HandModel::generic(), None);
    let mut targets = TargetAngles::default();
    targets.set(Digit::Middle, DofKind::Pip, Some(60f64.to_radians()));
    sim.move_to_targets(targets, 0.2).unwrap();
    let options = TissueStepOptions::default();
    let pip =
        |sim: &HandSimulation| sim.angles[Digit::Middle.index()][DofKind::Pip.index()].to_degrees();
    let start = pip(&sim);
    let mut halfway = 0.0;
    for step in 1..=30 {
        sim.step(0.01, &options);
        if step == 10 {
            halfway = pip(&sim);
        }
    }
    println!(
        "middle PIP {start:.2}° → {halfway:.2}° at 0.1 s → {:.3}° at 0.3 s; residual {:.1e} rad",
        pip(&sim),
        sim.report.target_residual
    );
    assert!((halfway - (start + 60.0) / 2.0).abs() < 0.01, "{halfway}°");
    assert!((pip(&sim) - 60.0).abs() < 1e-3);
    for bad in [-0.1, f64::NAN] {
        assert!(matches!(
            sim.move_to_targets(targets, bad),
            Err(TargetError::BadDuration { .. })
        ));
    }
    assert_eq!(sim.targets(), Some(&targets));
}

#[test]
fn no_tendon_is_asked_more_than_its_maximum_force() {
    // Targets held against a load far past what the muscles can: 3 N·m pushing the index
    // PIP back, stiff as a rigid object behind the pulp. The forces stop at F_max, the pose
    // gives, and the residual says by how much.
    use bevy_hand::skeleton::DigitLoad;
    let model = HandModel::generic();
    let options = SolverOptions::default();
    let mut targets = TargetAngles::default();
    targets
        .set(Digit::Index, DofKind::McpFlexion, Some(0.5))
        .set(Digit::Index, DofKind::Pip, Some(0.8))
        .set(Digit::Index, DofKind::Dip, Some(0.3));
    let mut load = DigitLoad {
        torque: [0.0, 0.0, -3.0, 0.0],
        contacts: 1,
        at: [0.5, 0.0, 0.8, 0.3],
        ..Default::default()
    };
    load.stiffness[2][2] = 50.0;
    let mut loads = vec![DigitLoad::default(); 5];
    loads[Digit::Index.index()] = load;
    let held = forces_for_targets(&model, &targets, &loads, &AngleTable::default(), &options);
    let index = model.digit(Digit::Index);
    let mut at_max = 0;
    for t in &index.tendons {
        let f = held.forces[Digit::Index.index()][t.kind.index()];
        let cap = t.max_force.unwrap();
        println!("{:?}: {f:.2} N of {cap} N", t.kind);
        assert!(
            f.is_finite() && f >= 0.0 && f <= cap * (1.0 + 1e-12),
            "{:?}: {f} N",
            t.kind
        );
        if f >= cap * (1.0 - 1e-9) {
            at_max += 1;
        }
    }
    println!("predicted residual {:.3} rad", held.predicted_residual);
    assert!(at_max >= 1, "some muscle is at its maximum");
    assert!(held.predicted_residual > 0.01, "the pose gives and says so");
}
