//! The wrist: its muscles' strength against measured moments, its equilibrium (analytic with
//! and without gravity), its inverse, the forearm bones and the skin over it, bad input, and
//! the palm entity in an App.

use std::time::Duration;

use bevy::prelude::*;
use bevy_hand::anatomy::{HandModel, JointLimits, WristDof, WristTendon};
use bevy_hand::plugin::Bone;
use bevy_hand::prelude::*;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{
    BoneId, ForceError, ForceTransition, TargetAngles, TargetError, WristForces, bone_layout,
    palm_pose, solve_wrist, wrist_forces_for_targets, wrist_rotation,
};
use bevy_hand::skin::SkinConfig;
use bevy_hand::tissue::{TissueConfig, TissueStepOptions};
use glam::{DQuat, DVec3, Vec3};

mod common;

use common::Rng;
use common::app::headless_app;

const G: DVec3 = DVec3::new(0.0, -9.81, 0.0);

fn wrist_forces(pairs: &[(WristTendon, f64)]) -> WristForces {
    let mut f = WristForces::default();
    for &(t, v) in pairs {
        f[t.index()] = v;
    }
    f
}

/// Sum over the muscles of F_max × arm, each muscle counted where its arm points `sign`.
fn peak_moment(model: &HandModel, dof: WristDof, sign: f64) -> f64 {
    let wrist = model.wrist.as_ref().unwrap();
    wrist
        .tendons
        .iter()
        .map(|t| (sign * t.moment_arms[dof.index()].r0).max(0.0) * t.max_force)
        .sum()
}

#[test]
fn the_muscles_peak_moments_lie_in_the_measured_ranges() {
    // Delp, Grierson & Buchanan (1996), J. Biomech. 29(10): peak isometric moments of 10 men
    // (N·m): flexion 5.2–18.7, extension 3.4–9.4, radial 7.9–15.3, ulnar 5.9–11.9.
    let model = HandModel::generic();
    let cases = [
        ("flexion", WristDof::Flexion, 1.0, 5.2, 18.7),
        ("extension", WristDof::Flexion, -1.0, 3.4, 9.4),
        ("radial", WristDof::Deviation, -1.0, 7.9, 15.3),
        ("ulnar", WristDof::Deviation, 1.0, 5.9, 11.9),
    ];
    for (name, dof, sign, lo, hi) in cases {
        let m = peak_moment(&model, dof, sign);
        println!("{name}: {m:.1} N·m (measured {lo}–{hi})");
        assert!((lo..=hi).contains(&m), "{name}: {m} N·m");
    }
}

#[test]
fn without_gravity_the_equilibrium_is_the_clamped_spring_balance() {
    let model = HandModel::generic();
    let wrist = model.wrist.as_ref().unwrap();
    let mut rng = Rng(7);
    for _ in 0..200 {
        let forces: WristForces = std::array::from_fn(|_| rng.uniform(0.0, 40.0));
        let s = solve_wrist(&model, &forces, None, &[0.0; 2], 1e-10);
        for dof in WristDof::ALL {
            let j = dof.index();
            let d = wrist.dof(dof);
            let torque: f64 = wrist
                .tendons
                .iter()
                .map(|t| t.moment_arms[j].r0 * forces[t.kind.index()])
                .sum();
            let free = d.rest_angle + torque / d.stiffness;
            let expected = d.limits.clamp(free);
            assert!((s.angles[j] - expected).abs() < 1e-12, "{dof:?}");
            // What the limit carries balances the rest: k (θ − θ₀) = drive + limit.
            let balance = d.stiffness * (s.angles[j] - d.rest_angle) - torque - s.limit_torque[j];
            assert!(balance.abs() < 1e-12, "{dof:?}: {balance}");
        }
        assert!(s.kkt_residual < 1e-12);
    }
}

#[test]
fn each_muscle_moves_the_wrist_its_way() {
    let model = HandModel::generic();
    let expect = [
        (WristTendon::Fcr, 1.0, -1.0),
        (WristTendon::Fcu, 1.0, 1.0),
        (WristTendon::Ecrl, -1.0, -1.0),
        (WristTendon::Ecrb, -1.0, -1.0),
        (WristTendon::Ecu, -1.0, 1.0),
    ];
    for (tendon, flexion, ulnar) in expect {
        let s = solve_wrist(
            &model,
            &wrist_forces(&[(tendon, 5.0)]),
            None,
            &[0.0; 2],
            1e-10,
        );
        assert_eq!(s.angles[0].signum(), flexion, "{tendon:?} flexion");
        assert_eq!(s.angles[1].signum(), ulnar, "{tendon:?} deviation");
    }
}

/// The flexion θ at which a relaxed hand hangs, palm down: k θ = m g L cos θ, by bisection.
fn hanging_flexion(k: f64, mgl: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, std::f64::consts::FRAC_PI_2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if k * mid < mgl * mid.cos() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The angle (rad) between two rotations, accurate near zero (`angle_between` is an acos).
fn angle(a: DQuat, b: DQuat) -> f64 {
    let d = a * b.inverse();
    2.0 * DVec3::new(d.x, d.y, d.z).length().min(1.0).asin()
}

#[test]
fn a_relaxed_hand_palm_down_hangs_where_gravity_meets_the_spring() {
    // The generic hand's centre of mass lies 1.2 mm radial of the wrist centre, which couples
    // a little deviation in; put it in the flexion plane so the balance is one equation.
    let mut model = HandModel::generic();
    let w = model.wrist.as_mut().unwrap();
    w.centre_of_mass[2] = w.centre[2];
    let generic = solve_wrist(&HandModel::generic(), &[0.0; 5], Some(G), &[0.0; 2], 1e-12);
    println!(
        "generic hand: {:.3}° flexion, {:.2e} rad deviation",
        generic.angles[0].to_degrees(),
        generic.angles[1]
    );
    assert!(generic.angles[1].abs() < 0.01);
    let wrist = model.wrist.as_ref().unwrap();
    let lever = DVec3::from_array(wrist.centre_of_mass) - DVec3::from_array(wrist.centre);
    let mgl = wrist.hand_mass * 9.81 * lever.x;
    let expected = hanging_flexion(wrist.flexion.stiffness, mgl);
    let s = solve_wrist(&model, &[0.0; 5], Some(G), &[0.0; 2], 1e-12);
    println!(
        "hangs at {:.3}° (analytic {:.3}°), {} steps, deviation {:.2e} rad",
        s.angles[0].to_degrees(),
        expected.to_degrees(),
        s.iterations,
        s.angles[1]
    );
    assert!((s.angles[0] - expected).abs() < 1e-9, "{:?}", s.angles);
    assert!(s.angles[1].abs() < 1e-12, "{:?}", s.angles);
    assert!(s.kkt_residual < 1e-9);
    // Palm up, the same hand falls into extension by the same angle.
    let up = solve_wrist(&model, &[0.0; 5], Some(-G), &[0.0; 2], 1e-12);
    assert!((up.angles[0] + expected).abs() < 1e-9, "{:?}", up.angles);
}

#[test]
fn the_inverse_reaches_every_target_in_range_with_bounded_forces() {
    let model = HandModel::generic();
    let wrist = model.wrist.as_ref().unwrap();
    let mut rng = Rng(11);
    let mut worst: f64 = 0.0;
    for case in 0..300 {
        let gravity = (case % 2 == 0).then_some(G);
        let target = [
            rng.uniform(-65f64.to_radians(), 75f64.to_radians()),
            rng.uniform(-18f64.to_radians(), 28f64.to_radians()),
        ];
        let t = wrist_forces_for_targets(&model, &target.map(Some), &[0.0; 2], gravity);
        for tendon in &wrist.tendons {
            let f = t.forces[tendon.kind.index()];
            assert!(f.is_finite() && (0.0..=tendon.max_force).contains(&f));
        }
        // Forward again.
        let s = solve_wrist(&model, &t.forces, gravity, &target, 1e-12);
        let miss = (s.angles[0] - target[0])
            .abs()
            .max((s.angles[1] - target[1]).abs());
        worst = worst.max(miss);
    }
    println!("round trip: worst {worst:.2e} rad");
    assert!(worst < 1e-5, "{worst} rad");
}

#[test]
fn the_inverse_spends_the_least_effort() {
    // Any other non-negative forces with the same wrist torque cost more: walk along the
    // null space of the 2 × 5 arm matrix from the inverse's answer.
    let model = HandModel::generic();
    let wrist = model.wrist.as_ref().unwrap();
    let target = [0.5, 0.2];
    let t = wrist_forces_for_targets(&model, &target.map(Some), &[0.0; 2], None);
    let effort = |f: &WristForces| -> f64 {
        wrist
            .tendons
            .iter()
            .map(|x| (f[x.kind.index()] / x.max_force).powi(2))
            .sum()
    };
    // The null space of A: the eigenvectors of AᵀA (5 × 5, rank 2) with eigenvalue 0.
    let arms = nalgebra::DMatrix::from_fn(2, 5, |j, t| wrist.tendons[t].moment_arms[j].r0);
    let eigen = (arms.transpose() * &arms).symmetric_eigen();
    let mut order: Vec<usize> = (0..5).collect();
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    let null: Vec<Vec<f64>> = order[..3]
        .iter()
        .map(|&c| eigen.eigenvectors.column(c).iter().copied().collect())
        .collect();
    let mut rng = Rng(3);
    let mut tried = 0;
    for _ in 0..500 {
        let mut f = t.forces;
        for v in &null {
            let c = rng.uniform(-5.0, 5.0);
            for (x, n) in f.iter_mut().zip(v) {
                *x += c * n;
            }
        }
        if f.iter().any(|&x| x < 0.0) {
            continue;
        }
        tried += 1;
        assert!(effort(&f) >= effort(&t.forces) - 1e-12);
    }
    assert!(tried > 20, "only {tried} feasible perturbations");
}

#[test]
fn an_unreachable_target_gives_the_limit_and_says_how_far() {
    let model = HandModel::generic();
    let t = wrist_forces_for_targets(&model, &[Some(2.5), Some(-1.0)], &[0.0; 2], Some(G));
    let s = solve_wrist(&model, &t.forces, Some(G), &[0.0; 2], 1e-12);
    let wrist = model.wrist.as_ref().unwrap();
    // The least effort pushes just onto the limit (the inverse's residual weight allows
    // 1e-5 rad).
    assert!(
        (s.angles[0] - wrist.flexion.limits.max).abs() < 1e-6,
        "{:?}",
        s.angles
    );
    assert!(
        (s.angles[1] - wrist.deviation.limits.min).abs() < 1e-6,
        "{:?}",
        s.angles
    );
    assert!(t.forces.iter().all(|f| f.is_finite() && *f >= 0.0));
    // The simulation reports the distance to the target it could not reach.
    let mut sim = HandSimulation::new(model.clone(), None);
    let mut targets = TargetAngles::default();
    targets.set_wrist(WristDof::Flexion, Some(2.5));
    sim.set_targets(Some(targets)).unwrap();
    for _ in 0..3 {
        sim.step(0.01, &TissueStepOptions::default());
    }
    let residual = 2.5 - wrist.flexion.limits.max;
    assert!(
        (sim.report.target_residual - residual).abs() < 1e-6,
        "{}",
        sim.report.target_residual
    );
}

#[test]
fn the_forearm_bones_stay_on_the_forearm_and_the_proximal_row_turns_by_half() {
    let model = HandModel::generic();
    let layout = bone_layout(&model);
    let rest = HandSimulation::new(model.clone(), None).poses;
    let mut sim = HandSimulation::new(model.clone(), None);
    let mut targets = TargetAngles::default();
    targets.set_wrist(WristDof::Flexion, Some(0.9));
    targets.set_wrist(WristDof::Deviation, Some(0.3));
    sim.set_targets(Some(targets)).unwrap();
    for _ in 0..3 {
        sim.step(0.01, &TissueStepOptions::default());
    }
    assert!(
        sim.report.target_residual < 1e-6,
        "{}",
        sim.report.target_residual
    );
    assert_eq!(sim.palm, palm_pose(&model, &sim.wrist.angles));
    for (i, id) in layout.iter().enumerate() {
        let BoneId::Fixed(b) = *id else { continue };
        let share = model.fixed_bones[b].forearm_share;
        // In the forearm frame the bone turned by (1 − share) of the wrist.
        let in_forearm = sim.palm.rotation * sim.poses[i].rotation;
        let kept = 1.0 - share;
        let a = sim.wrist.angles;
        let expected = wrist_rotation(&[a[0] * kept, a[1] * kept]) * rest[i].rotation;
        assert!(
            angle(in_forearm, expected) < 1e-5,
            "{}",
            model.fixed_bones[b].name
        );
        let at = sim.palm.transform_point(sim.poses[i].translation);
        if share == 1.0 {
            assert!(at.distance(rest[i].translation) < 1e-12);
        }
    }
    // A fingertip moves with the palm: the middle distal phalanx is where the palm put it.
    let tip = layout
        .iter()
        .position(|&id| id == BoneId::Phalanx(Digit::Middle, 2))
        .unwrap();
    assert_eq!(sim.poses[tip], rest[tip]);
    let moved = sim.palm.transform_point(rest[tip].translation);
    assert!(moved.distance(rest[tip].translation) > 0.05);
}

#[test]
fn a_left_hand_wrist_mirrors_the_right() {
    let right = HandModel::generic();
    let left = right.mirrored();
    let forces = wrist_forces(&[(WristTendon::Fcu, 10.0), (WristTendon::Ecrl, 4.0)]);
    let g = DVec3::new(0.3, -9.0, 2.0);
    let r = solve_wrist(&right, &forces, Some(g), &[0.0; 2], 1e-12);
    let l = solve_wrist(
        &left,
        &forces,
        Some(DVec3::new(g.x, g.y, -g.z)),
        &[0.0; 2],
        1e-12,
    );
    assert!((r.angles[0] - l.angles[0]).abs() < 1e-10);
    assert!((r.angles[1] - l.angles[1]).abs() < 1e-10);
    let p = DVec3::new(0.08, 0.01, 0.02);
    let mirror = |v: DVec3| DVec3::new(v.x, v.y, -v.z);
    let a = palm_pose(&right, &r.angles).transform_point(p);
    let b = palm_pose(&left, &l.angles).transform_point(mirror(p));
    assert!(a.distance(mirror(b)) < 1e-12);
}

#[test]
fn bad_wrist_input_is_named_and_changes_nothing() {
    let mut model = HandModel::generic();
    model.wrist.as_mut().unwrap().flexion.limits = JointLimits::degrees(30.0, -30.0);
    let e = model.validate().unwrap_err().to_string();
    assert!(e.contains("wrist.flexion.limits"), "{e}");
    let mut model = HandModel::generic();
    model.wrist.as_mut().unwrap().deviation.stiffness = -1.0;
    let e = model.validate().unwrap_err().to_string();
    assert!(
        e.contains("wrist.deviation.stiffness") && e.contains("-1"),
        "{e}"
    );
    let mut model = HandModel::generic();
    model.fixed_bones[0].forearm_share = 1.5;
    let e = model.validate().unwrap_err().to_string();
    assert!(e.contains("forearm_share") && e.contains("1.5"), "{e}");

    let mut drive = ForceTransition::default();
    let before = drive.clone();
    let nan = wrist_forces(&[(WristTendon::Ecu, f64::NAN)]);
    let err = drive
        .retarget_with_wrist(&Default::default(), &nan, 0.1)
        .unwrap_err();
    assert!(matches!(
        err,
        ForceError::WristNonFinite {
            tendon: WristTendon::Ecu,
            ..
        }
    ));
    assert!(err.to_string().contains("Ecu"), "{err}");
    let negative = wrist_forces(&[(WristTendon::Fcr, -2.0)]);
    assert!(matches!(
        drive.retarget_with_wrist(&Default::default(), &negative, 0.1),
        Err(ForceError::WristNegative { .. })
    ));
    assert_eq!(drive, before);

    let mut sim = HandSimulation::new(HandModel::generic(), None);
    let mut targets = TargetAngles::default();
    targets.set_wrist(WristDof::Deviation, Some(f64::INFINITY));
    let err = sim.set_targets(Some(targets)).unwrap_err();
    assert!(matches!(
        err,
        TargetError::WristNonFinite {
            dof: WristDof::Deviation,
            ..
        }
    ));
    assert!(sim.targets().is_none());
}

#[test]
fn a_model_without_a_wrist_is_the_old_hand() {
    let mut model = HandModel::generic();
    model.wrist = None;
    let mut sim = HandSimulation::new(model.clone(), None);
    sim.drive
        .retarget_with_wrist(&Preset::Fist.forces(), &[30.0; 5], 0.0)
        .unwrap();
    sim.step(0.01, &TissueStepOptions::default());
    assert_eq!(sim.wrist.angles, [0.0; 2]);
    assert_eq!(sim.palm, Default::default());
    let mut generic = HandSimulation::new(HandModel::generic(), None);
    generic.drive.retarget(&Preset::Fist.forces(), 0.0).unwrap();
    generic.step(0.01, &TissueStepOptions::default());
    assert_eq!(sim.poses, generic.poses, "a straight wrist changes no bone");
}

fn skin_points(sim: &HandSimulation) -> Vec<DVec3> {
    sim.skin
        .as_ref()
        .unwrap()
        .positions
        .iter()
        .map(|p| Vec3::from_array(*p).as_dvec3())
        .collect()
}

fn skin_volume(sim: &HandSimulation) -> f64 {
    let s = sim.skin.as_ref().unwrap();
    let p = skin_points(sim);
    s.template
        .indices
        .chunks_exact(3)
        .map(|t| p[t[0] as usize].dot(p[t[1] as usize].cross(p[t[2] as usize])))
        .sum::<f64>()
        / 6.0
}

#[test]
fn the_skin_follows_over_the_wrist() {
    let model = HandModel::generic();
    let mut sim = HandSimulation::new(model.clone(), Some(&TissueConfig::default()))
        .with_skin(&SkinConfig {
            triangles: 4000,
            ..Default::default()
        })
        .unwrap();
    let rest = skin_points(&sim);
    let rest_volume = skin_volume(&sim);
    let mut targets = TargetAngles::default();
    targets.set_wrist(WristDof::Flexion, Some(60f64.to_radians()));
    targets.set_wrist(WristDof::Deviation, Some(20f64.to_radians()));
    sim.move_to_targets(targets, 0.3).unwrap();
    for _ in 0..40 {
        sim.step(0.01, &TissueStepOptions::default());
    }
    assert!(sim.report.target_residual < 1e-6);
    let now = skin_points(&sim);
    assert!(now.iter().all(|p| p.is_finite()));
    let centre = DVec3::from_array(model.wrist.as_ref().unwrap().centre);
    let (mut forearm, mut hand) = (0.0_f64, 0.0_f64);
    let (mut n_forearm, mut n_hand) = (0, 0);
    for (r, p) in rest.iter().zip(&now) {
        let in_forearm = sim.palm.transform_point(*p);
        if r.x < centre.x - 0.035 {
            // Well up the forearm: the skin stays where it was in the forearm frame.
            forearm = forearm.max(in_forearm.distance(*r));
            n_forearm += 1;
        } else if r.x > centre.x + 0.04 {
            // Beyond the carpus: it moves with the hand (the tissue under it may deform).
            hand = hand.max(p.distance(*r));
            n_hand += 1;
        }
    }
    let volume = skin_volume(&sim) / rest_volume - 1.0;
    println!(
        "forearm skin ({n_forearm} vertices) moved {:.3} mm in the forearm frame; hand skin \
         ({n_hand}) {:.3} mm in the hand frame; volume {:+.2} %",
        forearm * 1e3,
        hand * 1e3,
        volume * 100.0
    );
    assert!(n_forearm > 50 && n_hand > 200);
    assert!(forearm < 1e-4, "{forearm} m");
    assert!(hand < 2e-3, "{hand} m");
    assert!(volume.abs() < 0.05, "{volume}");
}

#[test]
fn in_an_app_the_palm_turns_and_the_forearm_stays() {
    let mut app = headless_app(Duration::from_millis(10), false);
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            JointTargets::default()
                .with_wrist_degrees(WristDof::Flexion, 45.0)
                .with_wrist_degrees(WristDof::Deviation, 0.0),
            Transform::from_xyz(0.1, 0.2, 0.0),
        ))
        .id();
    for _ in 0..20 {
        app.update();
    }
    let angles = app.world().get::<JointAngles>(hand).unwrap();
    assert!((angles.wrist(WristDof::Flexion) - 45f64.to_radians()).abs() < 1e-6);
    let forces = app.world().get::<TendonForces>(hand).unwrap();
    assert!(forces.wrist[WristTendon::Fcr.index()] + forces.wrist[WristTendon::Fcu.index()] > 0.0);
    let world = app.world_mut();
    let (palm, palm_transform) = world
        .query::<(&Palm, &Transform)>()
        .iter(world)
        .map(|(p, t)| (*p, *t))
        .next()
        .unwrap();
    assert_eq!(palm.hand, hand);
    let turned = palm_transform.rotation.angle_between(Quat::IDENTITY);
    assert!((turned - 45f32.to_radians()).abs() < 1e-4, "{turned}");
    let model = HandModel::generic();
    let rest = HandSimulation::new(model.clone(), None).poses;
    for (bone, global) in world.query::<(&Bone, &GlobalTransform)>().iter(world) {
        let BoneId::Fixed(b) = bone.id else { continue };
        if model.fixed_bones[b].forearm_share < 1.0 {
            continue;
        }
        // The radius and ulna stay where the hand entity puts the forearm.
        let expected = Vec3::new(0.1, 0.2, 0.0) + rest[bone.index].translation.as_vec3();
        assert!(global.translation().distance(expected) < 1e-5);
        let r = DQuat::from_xyzw(
            global.rotation().x as f64,
            global.rotation().y as f64,
            global.rotation().z as f64,
            global.rotation().w as f64,
        );
        assert!(r.angle_between(rest[bone.index].rotation) < 1e-5);
    }
}

#[test]
fn in_an_app_gravity_hangs_the_hand_from_the_forearm_as_it_is_turned() {
    // Palm down (the forearm as spawned) and palm up (turned 180° about its long axis): the
    // relaxed wrist hangs into flexion, then extension, where the core's solve puts it for
    // gravity in the forearm frame.
    let model = HandModel::generic();
    for (turn, name) in [(0.0_f32, "palm down"), (std::f32::consts::PI, "palm up")] {
        let mut app = headless_app(Duration::from_millis(10), false);
        app.world_mut()
            .resource_mut::<HandSettings>()
            .gravity_enabled = true;
        let rotation = Quat::from_rotation_x(turn);
        let hand = app
            .world_mut()
            .spawn((Hand::default(), Transform::from_rotation(rotation)))
            .id();
        for _ in 0..10 {
            app.update();
        }
        let got = app.world().get::<JointAngles>(hand).unwrap().wrist;
        let g = (rotation.inverse() * Vec3::new(0.0, -9.81, 0.0)).as_dvec3();
        let expected = solve_wrist(&model, &[0.0; 5], Some(g), &[0.0; 2], 1e-10).angles;
        println!(
            "{name}: wrist {:.3}° / {:.3}° (core {:.3}° / {:.3}°)",
            got[0].to_degrees(),
            got[1].to_degrees(),
            expected[0].to_degrees(),
            expected[1].to_degrees()
        );
        assert!((got[0] - expected[0]).abs() < 1e-6 && (got[1] - expected[1]).abs() < 1e-6);
        assert!(expected[0].abs() > 0.3, "{name}: the hand hangs");
        assert_eq!(expected[0].signum(), if turn == 0.0 { 1.0 } else { -1.0 });
    }
}

#[test]
fn saturated_and_switching_forces_with_gravity_in_any_direction_stay_in_range() {
    // Hard cases: every muscle anywhere in [0, F_max] (a tenth of the draws all at F_max),
    // gravity from any direction, warm starts from the last answer or from a far limit.
    let model = HandModel::generic();
    let wrist = model.wrist.as_ref().unwrap();
    let mut rng = Rng(99);
    let mut warm = [0.0; 2];
    let (mut worst_kkt, mut most_steps): (f64, u32) = (0.0, 0);
    for case in 0..3000 {
        let forces: WristForces = std::array::from_fn(|t| {
            let f_max = wrist.tendons[t].max_force;
            if case % 10 == 0 {
                f_max
            } else {
                rng.uniform(0.0, f_max)
            }
        });
        let g = DVec3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        )
        .normalize_or_zero()
            * 9.81;
        if case % 7 == 0 {
            warm = [wrist.flexion.limits.max, wrist.deviation.limits.min];
        }
        let s = solve_wrist(&model, &forces, Some(g), &warm, 1e-10);
        for (dof, a) in WristDof::ALL.iter().zip(s.angles) {
            let l = wrist.dof(*dof).limits;
            assert!(a.is_finite() && a >= l.min && a <= l.max, "{dof:?} {a}");
        }
        worst_kkt = worst_kkt.max(s.kkt_residual);
        most_steps = most_steps.max(s.iterations);
        warm = s.angles;
    }
    println!("hard cases: worst KKT {worst_kkt:.1e} N·m, most Newton steps {most_steps}");
    assert!(worst_kkt < 1e-9, "{worst_kkt}");
}
