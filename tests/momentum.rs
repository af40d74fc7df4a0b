//! The tissue's momentum balance between an object and the bones.
//!
//! What an object feels from the tissue (the contact constraint forces, which the hand reports as
//! the object's load: `tests/newton.rs` checks the two agree to 1e-9) and what the bones feel
//! through it (the forces of the springs that tie the pulp to the bone: to its held nodes, and
//! its septa) are the two interfaces of one body. With the bones held still (an inertial frame),
//! over every awake part touching something,
//!
//! Σ m·Δv/δ = (object on tissue) + (bones on tissue) + (other contacts on tissue),
//!
//! where the bones' share is Σ f(x, v) over the free nodes (the springs between free nodes
//! cancel) and the other contacts are pulps resting on each other. A plate pressed slowly into
//! the fingers checks it at six step lengths: the balance holds up to a splitting error of the
//! step's position projections (the volume restore and the contact projection move nodes with no
//! force of their own, and the springs to the bone answer them a step later), which falls as δ²;
//! at the finest step the object's and the bones' loads differ by the tissue's momentum change.
//! At rest the two are equal (`tests/newton.rs`).

use bevy_hand::anatomy::HandModel;
use bevy_hand::contact::ContactObject;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::BonePose;
use bevy_hand::tissue::{TissueConfig, TissueStepOptions, spring_forces};
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;

mod common;

fn at(translation: DVec3) -> BonePose {
    BonePose {
        rotation: DQuat::IDENTITY,
        translation,
    }
}

/// One step's balance over the awake parts (N, hand frame).
#[derive(Default, Debug)]
struct Balance {
    /// Σ m·Δv/δ of the parts' nodes.
    inertia: DVec3,
    /// The object's contact forces on the tissue.
    object: DVec3,
    /// The bones' forces on the tissue: Σ f(x, v) over the free nodes.
    bones: DVec3,
    /// Contacts with other tissue surfaces.
    other: DVec3,
    /// Parts counted.
    parts: usize,
}

/// Each part's momentum (kg·m/s, its bone frame) and whether it is asleep.
fn momenta(sim: &HandSimulation) -> Vec<(DVec3, bool)> {
    sim.tissue
        .as_ref()
        .unwrap()
        .parts
        .iter()
        .map(|p| {
            let m = &p.mesh;
            let momentum = m
                .velocities
                .iter()
                .zip(&m.masses)
                .map(|(v, mass)| *v * *mass)
                .sum();
            (momentum, p.sleeping)
        })
        .collect()
}

/// The balance of the step that took the parts from `before` to now, over the parts awake at
/// both ends and touching something.
fn balance(sim: &HandSimulation, before: &[(DVec3, bool)], k: usize, dt: f64) -> Balance {
    let tissue = sim.tissue.as_ref().unwrap();
    let mut b = Balance::default();
    for ((part, surface), (p0, slept)) in tissue
        .parts
        .iter()
        .zip(&tissue.collision.surfaces)
        .zip(before)
    {
        if *slept || part.sleeping || !part.constraints.iter().any(|c| c.is_contact()) {
            continue;
        }
        let turn = surface.pose(&sim.poses).rotation;
        let mesh = &part.mesh;
        let p1: DVec3 = mesh
            .velocities
            .iter()
            .zip(&mesh.masses)
            .map(|(v, m)| *v * *m)
            .sum();
        b.inertia += turn * ((p1 - *p0) / dt);
        let mut f = vec![DVec3::ZERO; mesh.node_count()];
        spring_forces(mesh, &mesh.positions, &mesh.velocities, &mut f);
        for (i, f) in f.iter().enumerate() {
            if mesh.attached[i] {
                continue;
            }
            b.bones += turn * *f;
            if !part.constraints[i].is_contact() {
                continue;
            }
            let c = turn * part.contact_forces[i];
            if surface.resting_object(i) == Some(k) {
                b.object += c;
            } else {
                b.other += c;
            }
        }
        b.parts += 1;
    }
    b
}

/// A plate under the fingers pushed up into their pulps along `height(step)` (m above its
/// start) with the bones held (no reaction, no tendon forces); returns each step's balance.
fn press(dt: f64, duration: f64, height: impl Fn(f64) -> f64) -> Vec<(f64, Balance)> {
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()));
    sim.options.reaction = false;
    let lowest = common::lowest_surface_y(&sim, 0.13);
    let plate = SharedShape::cuboid(0.05, 0.01, 0.05);
    let from = lowest - 0.0105;
    let centre = |y: f64| at(DVec3::new(0.18, y, 0.0));
    let k = sim
        .tissue
        .as_mut()
        .unwrap()
        .add_object(ContactObject::new(plate, centre(from)).unwrap());
    let options = TissueStepOptions::default();
    let mut out = Vec::new();
    for step in 0..(duration / dt).round() as usize {
        let time = (step + 1) as f64 * dt;
        sim.tissue
            .as_mut()
            .unwrap()
            .move_object(k, centre(from + height(time)))
            .unwrap();
        let before = momenta(&sim);
        let bones = sim.poses.clone();
        // The stages one by one: the balance is of the integration, before the step's last
        // separation moves contact nodes back onto the surfaces without a force.
        sim.drive(dt);
        sim.equilibrium();
        let substeps = sim.begin_tissue(dt, &options);
        for s in 1..=substeps {
            sim.collision_substep(s);
            sim.deformation_substep(s);
        }
        assert_eq!(bones, sim.poses, "the bones stay where they are");
        out.push((time, balance(&sim, &before, k, dt)));
        sim.end_tissue();
        sim.contact_reaction();
    }
    out
}

/// The plate's rise (m) at time `t` (s): 3 mm over 0.4 s, smoothly (zero speed at both ends),
/// then held.
fn rise(t: f64) -> f64 {
    let s = (t / 0.4).min(1.0);
    3e-3 * (1.0 - (std::f64::consts::PI * s).cos()) / 2.0
}

#[test]
fn the_object_and_the_bones_differ_by_the_tissues_momentum_change() {
    let mut rows = Vec::new();
    for dt in [0.01, 0.005, 0.0025, 0.00125, 0.000625, 0.0003125] {
        let steps = press(dt, 0.5, rise);
        let (mut gap, mut inertia, mut load, mut counted) = (0.0_f64, 0.0_f64, 0.0_f64, 0);
        for (_, b) in steps.iter().filter(|(_, b)| b.parts > 0) {
            gap = gap.max((b.inertia - (b.object + b.bones + b.other)).length());
            inertia = inertia.max(b.inertia.length());
            load = load.max(b.object.length());
            counted += 1;
        }
        println!(
            "δ = {:.4} ms: over {counted} steps in contact, |Σ m·a − (object + bones + other \
             contacts)| ≤ {gap:.3e} N; Σ m·a up to {inertia:.2e} N; the object's load up to \
             {load:.3} N",
            dt * 1e3
        );
        assert!(counted >= 5, "δ = {dt}: the plate pressed the pulps");
        assert!(load > 0.3, "δ = {dt}: the press loads the pulps: {load} N");
        rows.push((gap, inertia));
    }
    // The splitting error is second order in δ: each halving divides it by about four
    // (measured 3.9–4.0).
    for pair in rows.windows(2) {
        assert!(pair[1].0 < pair[0].0 / 3.0, "the gap falls as δ²: {rows:?}");
    }
    // At the finest step the tissue's momentum change is resolved: the object's and the bones'
    // loads differ by it, within a sixth of it (measured 5.9e-5 N of 3.7e-4 N).
    let (gap, inertia) = rows[rows.len() - 1];
    assert!(
        gap < inertia / 4.0,
        "Σ m·a {inertia} N against a gap of {gap} N"
    );
}
