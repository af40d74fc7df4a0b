//! Newton's third law at the interfaces of a contact, every step, in a power grasp of a ball, a
//! tip pinch of a cube and a press of a plane into the palm and fingers:
//!
//! - **object–tissue**: the force and torque the hand reports on an object from its tissue
//!   (`ObjectLoad::force` less the bones' share `bone_force`, and the same for the torque)
//!   are, to 1e-9 relative, minus the sum of the contact forces the object's nodes took in
//!   their integration, recomputed here node by node from the tissue's own state;
//! - **bone–object**: the bones' share of that load (`bone_force` less its friction, and
//!   `bone_push`) is, to 1e-9 relative, the sum of the barrier pushes of the bones on the
//!   object at the angles the step solved — the forces whose negatives the equilibrium
//!   balanced on the bones;
//! - **each push**: the pushes the hand reports one by one on the object
//!   (`TissueSystem::object_pushes`: each tissue contact and bone barrier, at its point) sum
//!   to its load's force and torque to 1e-9 relative, so a body the object stands for can take
//!   them where they act;
//! - **tissue–bone at rest**: once the scene has settled, what the object feels from the
//!   tissue and what the bones feel through it (the quasi-static contact force, minus the
//!   elastic force at each contact node, which the reaction on the joints is made of) agree
//!   within the solver's tolerance: the tissue in between carries no momentum.

use bevy_hand::anatomy::{Digit, HandModel};
use bevy_hand::contact::ContactObject;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{
    AngleTable, BonePose, OppositionGoal, OppositionSite, PINCH_ROLL, Preset, SolverOptions,
    digit_angles, opposition_at,
};
use bevy_hand::tissue::{TissueConfig, TissueStepOptions, elastic_forces};
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;

mod common;

const DT: f64 = 0.01;

/// The tissue's force and torque (about the object's origin) on object `k`, summed node by
/// node from the contact forces of the nodes resting on it (N, N·m, hand frame); with
/// `quasi_static`, from minus the elastic force at those nodes instead.
fn tissue_on_object(sim: &HandSimulation, k: usize, quasi_static: bool) -> (DVec3, DVec3) {
    let tissue = sim.tissue.as_ref().unwrap();
    let origin = tissue.objects()[k].pose().translation;
    let (mut force, mut torque) = (DVec3::ZERO, DVec3::ZERO);
    for (part, surface) in tissue.parts.iter().zip(&tissue.collision.surfaces) {
        let pose = surface.pose(&sim.poses);
        let mesh = &part.mesh;
        let mut elastic = vec![DVec3::ZERO; mesh.node_count()];
        if quasi_static {
            elastic_forces(mesh, &mesh.positions, &mut elastic);
        }
        for (i, elastic) in elastic.iter().enumerate().take(mesh.surface_count) {
            if surface.resting_object(i) != Some(k) || !part.constraints[i].is_contact() {
                continue;
            }
            // The object pushes the node with the contact force; the node pushes back.
            let on_node = if quasi_static {
                -*elastic
            } else {
                part.contact_forces[i]
            };
            let on_object = -(pose.rotation * on_node);
            let at = pose.transform_point(mesh.positions[i]);
            force += on_object;
            torque += (at - origin).cross(on_object);
        }
    }
    (force, torque)
}

/// The hand's reported tissue load on object `k` (N, N·m): its whole load less the bones'.
fn reported(sim: &HandSimulation, k: usize) -> (DVec3, DVec3) {
    let o = &sim.tissue.as_ref().unwrap().object_loads()[k];
    (o.force - o.bone_force, o.torque - o.bone_torque)
}

/// The bones' barrier pushes on object `k` at the angles of the last equilibrium, from the
/// loads it balanced: their sum (N, hand frame) and the sum of their magnitudes (N).
fn bone_pushes(sim: &HandSimulation, k: usize) -> (DVec3, f64) {
    let (mut force, mut push) = (DVec3::ZERO, 0.0);
    for (digit, load) in sim.model.digits.iter().zip(&sim.loads) {
        for p in load.barrier_forces(&digit_angles(digit, &sim.angles)) {
            if p.push > 0.0 && p.object == k {
                force += sim.model.side.mirror(p.force);
                push += p.push;
            }
        }
    }
    (force, push)
}

/// Steps `sim` for `steps` steps, calling `drive(step, sim)` before each, and checks the
/// object–tissue balance of object 0 every step; then the tissue–bone balance at rest.
/// Returns the largest tissue force on the object (N).
fn run(
    label: &str,
    sim: &mut HandSimulation,
    steps: usize,
    mut drive: impl FnMut(usize, &mut HandSimulation),
) -> f64 {
    let options = TissueStepOptions::default();
    let mut largest: f64 = 0.0;
    let (mut worst, mut worst_bones, mut largest_push): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut worst_pushes: f64 = 0.0;
    for step in 0..steps {
        drive(step, sim);
        // The stages one by one, as `step` runs them, to read the pushes the reaction applies.
        sim.drive(DT);
        sim.equilibrium();
        sim.tissue(DT, &options);
        let (pushes, push) = bone_pushes(sim, 0);
        sim.contact_reaction();
        sim.skin();
        let load = sim.tissue.as_ref().unwrap().object_loads()[0];
        let bones = load.bone_force - load.bone_friction;
        let gap = ((bones - pushes).length() / bones.length().max(pushes.length()).max(1e-6))
            .max((load.bone_push - push).abs() / push.max(1e-6));
        worst_bones = worst_bones.max(gap);
        largest_push = largest_push.max(push);
        assert!(
            gap <= 1e-9,
            "{label}, step {step}: the bones' share {bones} N ({} N pushed), their barriers {pushes} N ({push} N)",
            load.bone_push
        );
        // The pushes the load sums, each at its point, give its force and torque.
        let tissue = sim.tissue.as_ref().unwrap();
        let origin = tissue.objects()[0].pose().translation;
        let (pf, pt) = tissue
            .object_pushes()
            .iter()
            .filter(|p| p.object == 0)
            .fold((DVec3::ZERO, DVec3::ZERO), |(f, t), p| {
                (f + p.force, t + (p.point - origin).cross(p.force))
            });
        let sums = ((pf - load.force).length() / load.force.length().max(1e-6))
            .max((pt - load.torque).length() / load.torque.length().max(1e-9));
        worst_pushes = worst_pushes.max(sums);
        assert!(
            sums <= 1e-9,
            "{label}, step {step}: pushes sum to {pf} N, {pt} N·m; the load is {} N, {} N·m",
            load.force,
            load.torque
        );
        let (f, t) = tissue_on_object(sim, 0, false);
        let (rf, rt) = reported(sim, 0);
        let scale_f = f.length().max(rf.length()).max(1e-6);
        let scale_t = t.length().max(rt.length()).max(1e-9);
        let gap = ((f - rf).length() / scale_f).max((t - rt).length() / scale_t);
        worst = worst.max(gap);
        assert!(
            gap <= 1e-9,
            "{label}, step {step}: tissue on object {f} N, {t} N·m; reported {rf} N, {rt} N·m"
        );
        largest = largest.max(f.length());
    }
    let (f, _) = tissue_on_object(sim, 0, false);
    let (q, _) = tissue_on_object(sim, 0, true);
    let rest_gap = (f - q).length() / f.length().max(1e-6);
    println!(
        "{label}: object–tissue balance to {worst:.1e} relative over {steps} steps; largest \
         tissue force {largest:.3} N; bone–object balance to {worst_bones:.1e}, pushes sum to the load to \
         {worst_pushes:.1e}, largest push \
         {largest_push:.3} N; at rest the object feels {:.4} N, the bones {:.4} N through the \
         tissue ({rest_gap:.1e} relative)",
        f.length(),
        q.length()
    );
    assert!(largest > 0.05, "{label}: the tissue pressed the object");
    assert!(
        rest_gap <= 1e-2,
        "{label}: at rest {f} N on the object, {q} N on the bones"
    );
    largest
}

fn at(translation: DVec3) -> BonePose {
    BonePose {
        rotation: DQuat::IDENTITY,
        translation,
    }
}

fn hand() -> HandSimulation {
    HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()))
}

#[test]
fn a_power_grasp_of_a_ball_is_balanced_at_every_interface() {
    let mut sim = hand();
    let ball = ContactObject::new(SharedShape::ball(0.03), at(DVec3::new(0.08, -0.055, 0.005)));
    sim.tissue.as_mut().unwrap().add_object(ball.unwrap());
    sim.drive.retarget(&Preset::Grasp.forces(), 0.4).unwrap();
    run("power grasp", &mut sim, 100, |_, _| {});
}

#[test]
fn a_tip_pinch_of_a_cube_is_balanced_at_every_interface() {
    let model = HandModel::generic();
    let mut prefer = AngleTable::default();
    {
        use bevy_hand::anatomy::DofKind::*;
        let row = &mut prefer[Digit::Index.index()];
        row[McpFlexion.index()] = 60f64.to_radians();
        row[Pip.index()] = 75f64.to_radians();
        row[Dip.index()] = 35f64.to_radians();
    }
    let goal = OppositionGoal {
        finger: Digit::Index,
        site: OppositionSite::Pad,
        gap: 0.02,
        prefer: Some(prefer),
        roll: PINCH_ROLL,
    };
    let found = opposition_at(&model, &goal).unwrap();
    let mut cube = found.between(&model);
    cube.translation += cube.rotation * DVec3::Y * 6e-3;
    let solver = SolverOptions::default();
    let reach = found.grip_forces(&model, 0.0, &solver).unwrap().forces;
    let squeeze = found.grip_forces(&model, 2.0, &solver).unwrap().forces;
    let mut sim = hand();
    let object = ContactObject::new(SharedShape::cuboid(0.01, 0.01, 0.01), cube).unwrap();
    sim.tissue.as_mut().unwrap().add_object(object);
    sim.drive.retarget(&reach, 0.4).unwrap();
    run("tip pinch", &mut sim, 120, |step, sim| {
        if step == 60 {
            sim.drive.retarget(&squeeze, 0.3).unwrap();
        }
    });
}

#[test]
fn a_plate_pressed_into_the_fingers_is_balanced_at_every_interface() {
    let mut sim = hand();
    // The palmar surface of the fingers beyond the thumb's reach at rest, lowest point (m,
    // hand frame).
    let lowest = common::lowest_surface_y(&sim, 0.13);
    // A flat plate under the fingers (100 mm by 100 mm, 20 mm thick), raised 3 mm into their
    // tissue over 0.3 s, then held.
    let plate = SharedShape::cuboid(0.05, 0.01, 0.05);
    let from = lowest - 0.011;
    let centre = |y: f64| at(DVec3::new(0.18, y, 0.0));
    let k = sim
        .tissue
        .as_mut()
        .unwrap()
        .add_object(ContactObject::new(plate, centre(from)).unwrap());
    run("plate press", &mut sim, 80, |step, sim| {
        let s = (step as f64 / 30.0).min(1.0);
        sim.tissue
            .as_mut()
            .unwrap()
            .move_object(k, centre(from + 4e-3 * s))
            .unwrap();
    });
}
