//! A grasp you can ask for, in the core: a power sphere closed on a fixed 60 mm ball in the
//! palm holds it with every digit pushing near its target force; a grasp of a ball out of
//! reach fails and names the digits that missed; bad forces are errors naming the digit; and
//! the automatic choice picks the type for each of the pick-and-place objects by its size.

use bevy_hand::anatomy::{Digit, HandModel};
use bevy_hand::contact::ContactObject;
use bevy_hand::simulation::{GraspControl, GraspError, GraspKind, GraspPhase, HandSimulation};
use bevy_hand::skeleton::BonePose;
use bevy_hand::skeleton::SolverOptions;
use bevy_hand::tissue::{TissueConfig, TissueStepOptions};
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;

/// A 20 mm cube's box (m).
const CUBE: DVec3 = DVec3::splat(0.02);

/// A hand with tissue and a fixed ball of `radius` (m) at `centre` (m, hand frame), grasped
/// with `kind` at `force` (N) per digit for `steps` 10 ms steps. Returns the control after
/// each step.
fn grasp_ball(
    kind: GraspKind,
    radius: f32,
    centre: DVec3,
    force: f64,
    steps: usize,
) -> Vec<GraspControl> {
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()));
    let pose = BonePose {
        rotation: DQuat::IDENTITY,
        translation: centre,
    };
    let ball = sim
        .tissue
        .as_mut()
        .unwrap()
        .add_object(ContactObject::new(SharedShape::ball(radius), pose).unwrap());
    let mut control = GraspControl::new(
        &sim.model,
        kind,
        ball,
        [force; Digit::COUNT],
        DVec3::splat(2.0 * f64::from(radius)),
        &SolverOptions::default(),
    )
    .unwrap();
    let options = TissueStepOptions::default();
    let mut history = Vec::new();
    for _ in 0..steps {
        match control.hold_targets() {
            Some(hold) => sim.set_targets(Some(*hold)).unwrap(),
            None => sim.drive.retarget(&control.forces(), 0.0).unwrap(),
        }
        let (solution, stats) = sim.step(0.01, &options);
        assert!(solution.angles.iter().flatten().all(|a| a.is_finite()));
        assert!(
            stats.max_penetration_after <= 5e-5,
            "{} m",
            stats.max_penetration_after
        );
        control.update(&sim, 0.01);
        history.push(control.clone());
    }
    history
}

#[test]
fn a_power_sphere_closes_on_a_ball_in_the_palm_and_holds_it_near_the_target_forces() {
    let target = 1.0;
    let history = grasp_ball(
        GraspKind::PowerSphere,
        0.03,
        DVec3::new(0.08, -0.055, 0.005),
        target,
        200,
    );
    let held_at = history
        .iter()
        .position(|c| c.phase == GraspPhase::Holding)
        .expect("the grasp holds");
    let last = history.last().unwrap();
    println!(
        "power sphere, 60 mm ball, {target} N a digit: holding from {} ms; after 2 s the digits push {:?} N at closures {:?}",
        (held_at + 1) * 10,
        last.force.map(|f| (f * 1000.0).round() / 1000.0),
        last.closure.map(|c| (c * 100.0).round() / 100.0)
    );
    assert_eq!(last.phase, GraspPhase::Holding);
    for digit in Digit::ALL {
        let f = last.force[digit.index()];
        assert!(
            (0.5 * target..=1.5 * target).contains(&f),
            "{digit:?} pushes {f} N for {target} N"
        );
    }
}

#[test]
fn a_grasp_of_a_ball_out_of_reach_fails_naming_the_digits_that_missed() {
    let history = grasp_ball(
        GraspKind::PowerSphere,
        0.03,
        DVec3::new(0.08, -0.25, 0.0),
        1.0,
        250,
    );
    let failed_at = history
        .iter()
        .position(|c| matches!(c.phase, GraspPhase::Failed(_)));
    println!(
        "power sphere on a ball 25 cm off the palm: failed at {:?} ms",
        failed_at.map(|s| (s + 1) * 10)
    );
    let last = history.last().unwrap();
    match &last.phase {
        GraspPhase::Failed(digits) => assert_eq!(digits.len(), 5, "{digits:?}"),
        other => panic!("the grasp of nothing {other:?}"),
    }
    assert!(last.force.iter().all(|&f| f == 0.0));
}

#[test]
fn a_negative_or_non_finite_force_is_an_error_naming_the_digit() {
    let model = HandModel::generic();
    let mut force = [1.0; Digit::COUNT];
    force[Digit::Index.index()] = -0.5;
    let e = GraspControl::new(
        &model,
        GraspKind::TipPinch,
        0,
        force,
        CUBE,
        &SolverOptions::default(),
    )
    .unwrap_err();
    assert_eq!(
        e,
        GraspError::Force {
            digit: Digit::Index,
            value: -0.5
        }
    );
    assert!(e.to_string().contains("Index"), "{e}");
    force[Digit::Index.index()] = f64::NAN;
    assert!(
        GraspControl::new(
            &model,
            GraspKind::TipPinch,
            0,
            force,
            CUBE,
            &SolverOptions::default()
        )
        .is_err()
    );
    // A digit that does not press in a tip pinch may have any force: it is not used.
    force[Digit::Index.index()] = 1.0;
    force[Digit::Little.index()] = f64::NAN;
    assert!(
        GraspControl::new(
            &model,
            GraspKind::TipPinch,
            0,
            force,
            CUBE,
            &SolverOptions::default()
        )
        .is_ok()
    );
}

#[test]
fn the_automatic_choice_picks_each_pick_and_place_object_s_grasp_by_its_size() {
    let cases = [
        (DVec3::splat(0.06), GraspKind::PowerSphere, "60 mm ball"),
        (
            DVec3::new(0.03, 0.1, 0.03),
            GraspKind::SmallDiameter,
            "30 mm cylinder",
        ),
        (
            DVec3::new(0.07, 0.2, 0.07),
            GraspKind::LargeDiameter,
            "70 mm bottle",
        ),
        (DVec3::splat(0.02), GraspKind::TipPinch, "20 mm cube"),
        (
            DVec3::new(0.002, 0.05, 0.08),
            GraspKind::LateralPinch,
            "card",
        ),
        (DVec3::splat(0.035), GraspKind::Tripod, "35 mm ball"),
    ];
    for (size, kind, what) in cases {
        assert_eq!(GraspKind::auto(size), kind, "{what}");
    }
    let model = HandModel::generic();
    for kind in GraspKind::ALL {
        assert!(
            GraspControl::new(&model, kind, 0, [1.0; 5], CUBE, &SolverOptions::default()).is_ok(),
            "{kind:?}'s pose is in the library"
        );
    }
}

/// A held ball that shrinks to a 2 mm bead for one step (every contact lets go, as when the
/// hand jerks it) and grows back is still held; shrunk for good, the grasp is lost within
/// `LOST_TIME` and a step, naming every pressing digit. (Shrunk, not moved: a ball pulled
/// out of the hand in one step sweeps through the thumb wrapped under it.)
#[test]
fn a_held_grasp_outlasts_a_step_without_contact_and_is_lost_when_the_object_is_gone() {
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()));
    let at = |translation| BonePose {
        rotation: DQuat::IDENTITY,
        translation,
    };
    let centre = DVec3::new(0.08, -0.055, 0.005);
    let (whole, bead) = (0.03f32, 0.001f32);
    let tissue = sim.tissue.as_mut().unwrap();
    let ball = tissue.add_object(ContactObject::new(SharedShape::ball(0.03), at(centre)).unwrap());
    let mut control = GraspControl::new(
        &sim.model,
        GraspKind::PowerSphere,
        ball,
        [1.0; Digit::COUNT],
        DVec3::splat(0.06),
        &SolverOptions::default(),
    )
    .unwrap();
    let options = TissueStepOptions::default();
    let step = |sim: &mut HandSimulation, control: &mut GraspControl, radius: f32| {
        sim.tissue
            .as_mut()
            .unwrap()
            .reshape_object(ball, SharedShape::ball(radius))
            .unwrap();
        match control.hold_targets() {
            Some(hold) => sim.set_targets(Some(*hold)).unwrap(),
            None => sim.drive.retarget(&control.forces(), 0.0).unwrap(),
        }
        sim.step(0.01, &options);
        control.update(sim, 0.01);
    };
    for _ in 0..200 {
        step(&mut sim, &mut control, whole);
    }
    assert_eq!(control.phase, GraspPhase::Holding);
    step(&mut sim, &mut control, bead);
    assert!(
        control.force.iter().all(|&f| f == 0.0),
        "{:?}",
        control.force
    );
    assert_eq!(
        control.phase,
        GraspPhase::Holding,
        "one step without contact"
    );
    for _ in 0..20 {
        step(&mut sim, &mut control, whole);
    }
    assert_eq!(control.phase, GraspPhase::Holding, "back in the hand");
    let mut lost_after = None;
    for k in 1..=30 {
        step(&mut sim, &mut control, bead);
        if matches!(control.phase, GraspPhase::Failed(_)) {
            lost_after = Some(k);
            break;
        }
    }
    println!("shrunk for good: lost after {lost_after:?} steps");
    let k = lost_after.expect("the grasp is lost");
    assert!((10..=11).contains(&k), "lost after {k} steps");
    assert_eq!(control.phase, GraspPhase::Failed(Digit::ALL.to_vec()));
}

/// A pinch is planned for the object's thickness: the placement it gives puts a box of that
/// thickness with a face on each pad, so a 20 mm and a 2 mm tip or lateral pinch place their
/// objects differently; and a pinch across 200 mm, more than the thumb and index span, is
/// an error naming the thickness, not a grasp that closes on nothing.
#[test]
fn a_pinch_is_planned_for_the_object_s_thickness_or_refused() {
    let model = HandModel::generic();
    for kind in [GraspKind::TipPinch, GraspKind::LateralPinch] {
        let plan = |thickness: f64| {
            GraspControl::new(
                &model,
                kind,
                0,
                [1.0; 5],
                DVec3::new(thickness, thickness.max(0.05), thickness.max(0.08)),
                &SolverOptions::default(),
            )
            .map(|c| c.placement().expect("a pinch has a placement"))
        };
        let (cube, card) = (plan(0.02).unwrap(), plan(0.002).unwrap());
        println!(
            "{kind:?}: a 20 mm box centred at {:.1?} mm, a 2 mm card at {:.1?} mm",
            cube.translation * 1e3,
            card.translation * 1e3
        );
        assert!(
            cube.translation.distance(card.translation) > 5e-3,
            "{kind:?}: the placement follows the thickness"
        );
        match plan(0.2) {
            Err(GraspError::Pinch { thickness, .. }) => assert_eq!(thickness, 0.2),
            other => panic!("{kind:?} across 200 mm: {other:?}"),
        }
    }
    let power = GraspControl::new(
        &model,
        GraspKind::PowerSphere,
        0,
        [1.0; 5],
        CUBE,
        &SolverOptions::default(),
    )
    .unwrap();
    assert!(power.placement().is_none());
    let bad = GraspControl::new(
        &model,
        GraspKind::TipPinch,
        0,
        [1.0; 5],
        DVec3::new(f64::NAN, 0.0, 0.0),
        &SolverOptions::default(),
    );
    assert!(matches!(bad, Err(GraspError::Size { .. })), "{bad:?}");
}

/// A hook's placement is where its fingers close on a bar: a fixed 20 mm bar put there is
/// held by all four fingers, each pushing 1.5–4 N for a 3 N target, within 1.5 s; the thumb,
/// which a hook leaves out, pushes nothing.
#[test]
fn a_hook_closes_on_a_bar_at_its_placement_with_all_four_fingers() {
    let model = HandModel::generic();
    let size = DVec3::new(0.02, 0.16, 0.02);
    let solver = SolverOptions::default();
    let placed = GraspControl::new(&model, GraspKind::Hook, 0, [3.0; 5], size, &solver)
        .unwrap()
        .placement()
        .expect("a hook has a placement");
    let mut sim = HandSimulation::new(model.clone(), Some(&TissueConfig::default()));
    let bar = sim
        .tissue
        .as_mut()
        .unwrap()
        .add_object(ContactObject::new(SharedShape::cylinder(0.08, 0.01), placed).unwrap());
    let mut control =
        GraspControl::new(&model, GraspKind::Hook, bar, [3.0; 5], size, &solver).unwrap();
    let options = TissueStepOptions::default();
    let mut held_at = None;
    for step in 1..=200 {
        match control.hold_targets() {
            Some(hold) => sim.set_targets(Some(*hold)).unwrap(),
            None => sim.drive.retarget(&control.forces(), 0.0).unwrap(),
        }
        sim.step(0.01, &options);
        control.update(&sim, 0.01);

        if held_at.is_none() && control.phase == GraspPhase::Holding {
            held_at = Some(step);
        }
    }
    println!(
        "hook on a 20 mm bar at {:.1?} mm: holding from {:?} ms, pushes {:.2?} N",
        placed.translation * 1e3,
        held_at.map(|s| s * 10),
        control.force
    );
    assert!(held_at.is_some_and(|s| s <= 150), "held at {held_at:?}");
    assert_eq!(control.phase, GraspPhase::Holding);
    assert_eq!(control.force[Digit::Thumb.index()], 0.0);
    for finger in [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little] {
        let f = control.force[finger.index()];
        assert!((1.5..=4.0).contains(&f), "{finger:?}: {f} N");
    }
}
