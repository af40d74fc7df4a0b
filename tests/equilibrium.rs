//! Equilibrium of the tendon-driven digits against analytic solutions (paper §2.3).

mod common;

use bevy_hand::anatomy::{Digit, DofKind, HandModel, MomentArm, TendonKind};
use bevy_hand::skeleton::{
    AngleTable, ForceTable, MAX_DOFS, SolverOptions, digit_kinematics, solve_digit, solve_hand,
};
use common::Rng;
use glam::DVec3;

fn forces_with(digit: Digit, tendon: TendonKind, f: f64) -> ForceTable {
    let mut t = ForceTable::default();
    t[digit.index()][tendon.index()] = f;
    t
}

#[test]
fn one_tendon_within_limits_gives_r_f_over_k() {
    let model = HandModel::generic();
    for digit in Digit::ALL {
        let d = model.digit(digit);
        for (ti, tendon) in d.tendons.iter().enumerate() {
            let f = 0.3;
            let sol = solve_hand(
                &model,
                &forces_with(digit, tendon.kind, f),
                &AngleTable::default(),
                &SolverOptions::default(),
            );
            for (j, dof) in d.dofs.iter().enumerate() {
                let expected = d.tendons[ti].moment_arms[j].r0 * f / dof.stiffness;
                let clamped = dof.limits.clamp(expected);
                let got = sol.angles[digit.index()][dof.kind.index()];
                assert!(
                    (got - clamped).abs() < 1e-6,
                    "{digit:?} {:?} {:?}: got {got}, expected {clamped}",
                    tendon.kind,
                    dof.kind
                );
            }
            assert!(sol.converged);
        }
    }
}

#[test]
fn unsaturated_fdp_matches_to_1e6_rad_on_every_index_joint() {
    // 0.5 N of FDP leaves every index DOF strictly inside its limits.
    let model = HandModel::generic();
    let d = model.digit(Digit::Index);
    let sol = solve_hand(
        &model,
        &forces_with(Digit::Index, TendonKind::Fdp, 0.5),
        &AngleTable::default(),
        &SolverOptions::default(),
    );
    let fdp = &d.tendons[d.tendon_index(TendonKind::Fdp).unwrap()];
    for (j, dof) in d.dofs.iter().enumerate() {
        let a = fdp.moment_arms[j].r0 * 0.5 / dof.stiffness;
        assert!(a >= dof.limits.min && a <= dof.limits.max);
        let got = sol.angles[1][dof.kind.index()];
        assert!((got - a).abs() < 1e-6, "{:?}: {got} vs {a}", dof.kind);
        assert_eq!(sol.limit_torque[1][dof.kind.index()], 0.0);
    }
}

#[test]
fn saturated_joints_sit_on_the_bound_with_the_surplus_as_multiplier() {
    let model = HandModel::generic();
    let d = model.digit(Digit::Middle);
    let f = 30.0;
    let sol = solve_hand(
        &model,
        &forces_with(Digit::Middle, TendonKind::Fdp, f),
        &AngleTable::default(),
        &SolverOptions::default(),
    );
    let fdp = &d.tendons[d.tendon_index(TendonKind::Fdp).unwrap()];
    for (j, dof) in d.dofs.iter().enumerate() {
        let tau = fdp.moment_arms[j].r0 * f;
        let a = sol.angles[2][dof.kind.index()];
        let mu = sol.limit_torque[2][dof.kind.index()];
        if tau / dof.stiffness > dof.limits.max {
            assert_eq!(
                a, dof.limits.max,
                "{:?} must sit on its upper limit",
                dof.kind
            );
            // Upper-limit multiplier μ_hi = τ − k·max ≥ 0, reported as −μ_hi.
            let mu_hi = -mu;
            assert!(mu_hi >= 0.0);
            assert!((mu_hi - (tau - dof.stiffness * dof.limits.max)).abs() < 1e-9);
        }
    }
    // Extension saturates the lower limits instead.
    let sol = solve_hand(
        &model,
        &forces_with(Digit::Middle, TendonKind::Ext, 20.0),
        &AngleTable::default(),
        &SolverOptions::default(),
    );
    let pip = sol.angles[2][DofKind::Pip.index()];
    assert_eq!(pip, 0.0);
    let mu_lo = sol.limit_torque[2][DofKind::Pip.index()];
    assert!((mu_lo - 20.0 * 0.004).abs() < 1e-9, "μ_lo = {mu_lo}");
}

#[test]
fn angle_dependent_moment_arm_matches_closed_form() {
    // k a = f (r0 + r1 a)  ⇒  a = f r0 / (k − f r1).
    let mut model = HandModel::generic();
    let d = &mut model.digits[Digit::Ring.index()];
    let fdp = d.tendon_index(TendonKind::Fdp).unwrap();
    let pip = d.dof_index(DofKind::Pip).unwrap();
    d.tendons[fdp].moment_arms = vec![MomentArm::default(); 4];
    d.tendons[fdp].moment_arms[pip] = MomentArm {
        r0: 0.009,
        r1: 0.004,
    };
    let d = &model.digits[Digit::Ring.index()];
    let f = 1.5;
    let k = d.dofs[pip].stiffness;
    let expected = f * 0.009 / (k - f * 0.004);
    let mut forces = [0.0; TendonKind::COUNT];
    forces[TendonKind::Fdp.index()] = f;
    let sol = solve_digit(d, &forces, &[0.0; MAX_DOFS], &SolverOptions::default());
    assert!(sol.converged);
    assert!(
        (sol.angles[pip] - expected).abs() < 1e-9,
        "{} vs {expected}",
        sol.angles[pip]
    );
}

#[test]
fn more_fdp_never_extends_any_joint() {
    let model = HandModel::generic();
    let mut rng = Rng(7);
    for _ in 0..50 {
        let mut forces = ForceTable::default();
        for row in forces.iter_mut() {
            for f in row.iter_mut() {
                *f = rng.uniform(0.0, 3.0);
            }
        }
        let mut previous = solve_hand(
            &model,
            &forces,
            &AngleTable::default(),
            &SolverOptions::default(),
        );
        for step in 1..=40 {
            for row in &mut forces[1..5] {
                row[TendonKind::Fdp.index()] += 0.25 * step as f64 / 10.0;
            }
            let sol = solve_hand(&model, &forces, &previous.angles, &SolverOptions::default());
            for d in 1..5 {
                for k in [DofKind::McpFlexion, DofKind::Pip, DofKind::Dip] {
                    assert!(
                        sol.angles[d][k.index()] >= previous.angles[d][k.index()] - 1e-12,
                        "digit {d} {k:?} extended"
                    );
                }
            }
            previous = sol;
        }
    }
}

#[test]
fn limits_hold_and_kkt_is_satisfied_for_1000_random_force_sets() {
    let model = HandModel::generic();
    let mut rng = Rng(0x1234_5678);
    let mut warm = AngleTable::default();
    for _ in 0..1000 {
        let mut forces = ForceTable::default();
        for row in forces.iter_mut() {
            for f in row.iter_mut() {
                // Mostly unresisted-motion forces, sometimes a strong pinch.
                *f = if rng.uniform(0.0, 1.0) < 0.1 {
                    rng.uniform(0.0, 120.0)
                } else {
                    rng.uniform(0.0, 35.0)
                };
            }
        }
        let sol = solve_hand(&model, &forces, &warm, &SolverOptions::default());
        assert!(sol.converged, "KKT residual {}", sol.kkt_residual);
        for d in &model.digits {
            for dof in &d.dofs {
                let a = sol.angles[d.digit.index()][dof.kind.index()];
                assert!(a.is_finite());
                assert!(
                    a >= dof.limits.min && a <= dof.limits.max,
                    "{:?} {:?} = {a}",
                    d.digit,
                    dof.kind
                );
                let mu = sol.limit_torque[d.digit.index()][dof.kind.index()];
                if a > dof.limits.min && a < dof.limits.max {
                    assert_eq!(mu, 0.0);
                } else if a == dof.limits.min {
                    assert!(mu >= 0.0);
                } else {
                    assert!(mu <= 0.0);
                }
            }
        }
        warm = sol.angles;
    }
}

#[test]
fn quadratic_energy_converges_in_at_most_three_newton_iterations_per_digit() {
    let model = HandModel::generic();
    let sol = solve_hand(
        &model,
        &bevy_hand::skeleton::Preset::Pinch.forces(),
        &AngleTable::default(),
        &SolverOptions::default(),
    );
    assert!(sol.converged);
    assert!(sol.iterations <= 3 * 5, "{} iterations", sol.iterations);
}

#[test]
fn gravity_equilibrium_is_a_constrained_minimum() {
    // Palm down: gravity along −Y of the hand flexes the relaxed fingers a little.
    let model = HandModel::generic();
    let d = model.digit(Digit::Middle);
    let g = DVec3::new(0.0, -9.81, 0.0);
    let options = SolverOptions {
        gravity: Some(g),
        ..Default::default()
    };
    let sol = solve_digit(d, &[0.0; TendonKind::COUNT], &[0.0; MAX_DOFS], &options);
    assert!(sol.converged, "residual {}", sol.kkt_residual);
    let mcp = sol.angles[0];
    assert!(mcp > 0.01, "gravity should flex the MCP, got {mcp}");

    // Energy by direct evaluation: springs plus gravity potential of the segment centres.
    let energy = |a: &[f64; MAX_DOFS]| {
        let k = digit_kinematics(d, a);
        let mut e = 0.0;
        for (j, dof) in d.dofs.iter().enumerate() {
            e += 0.5 * dof.stiffness * a[j] * a[j];
        }
        for (s, seg) in d.phalanges.iter().enumerate() {
            let c = k.bones[1 + s].transform_point(DVec3::X * 0.5 * seg.length);
            e -= seg.mass * g.dot(c);
        }
        e
    };
    let e0 = energy(&sol.angles);
    for j in 0..d.dofs.len() {
        for h in [-1e-4, 1e-4] {
            let mut a = sol.angles;
            a[j] = d.dofs[j].limits.clamp(a[j] + h);
            assert!(
                energy(&a) >= e0 - 1e-15,
                "perturbing DOF {j} by {h} lowered the energy"
            );
        }
    }
}
