//! Soft tissue: generation, rigid follow, prisms, contact in a fist, volume, convergence.

use bevy_hand::anatomy::{Digit, HandModel, TendonKind};
use bevy_hand::collision::{CollisionLayer, Prism};
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{Preset, bone_layout};
use bevy_hand::tissue::{
    CollisionSchedule, Integrator, IntegratorWorkspace, NodeConstraint, TissueConfig,
    TissueMaterial, TissueMesh, TissueStepOptions, TissueSystem, substep,
};
use glam::DVec3;

mod common;

/// A hand with tissue, driven through the core's [`HandSimulation`].
fn rig(config: &TissueConfig) -> HandSimulation {
    HandSimulation::new(HandModel::generic(), Some(config))
}

fn tissue(sim: &HandSimulation) -> &TissueSystem {
    sim.tissue.as_ref().expect("the rig has tissue")
}

#[test]
fn the_default_hand_has_about_700_nodes() {
    let rig = rig(&TissueConfig::default());
    let nodes = tissue(&rig).node_count();
    assert!((650..=750).contains(&nodes), "{nodes} nodes");
    assert_eq!(tissue(&rig).parts.len(), 15, "14 pulps and the palm");
    for part in &tissue(&rig).parts {
        let m = &part.mesh;
        assert!(m.rest_volume > 0.0);
        assert!(
            m.attached.iter().any(|&a| a),
            "every mesh is attached to its bone"
        );
        assert!(m.attached.iter().any(|&a| !a));
    }
    println!("{nodes} nodes, {} springs", tissue(&rig).spring_count());
}

#[test]
fn resolution_scales_past_50k_nodes() {
    let config = TissueConfig {
        resolution: 9,
        ..Default::default()
    };
    let model = HandModel::generic();
    let tissue = TissueSystem::for_hand(&model, &bone_layout(&model), &config);
    assert!(tissue.node_count() >= 50_000, "{}", tissue.node_count());
}

#[test]
fn rigid_follow_keeps_the_shape_exactly_when_nothing_collides() {
    // Index tissue only: nothing to collide with, flexion within range.
    let mut config = TissueConfig {
        palm: false,
        ..Default::default()
    };
    config.digits = [false, true, false, false, false];
    let mut rig = rig(&config);
    // Only the proximal pulp: the middle one would touch it as the PIP flexes.
    rig.tissue.as_mut().unwrap().parts.truncate(1);
    let before: Vec<Vec<DVec3>> = tissue(&rig)
        .parts
        .iter()
        .map(|p| p.mesh.positions.clone())
        .collect();
    let mut target = Preset::Rest.forces();
    target[Digit::Index.index()] = [0.0; TendonKind::COUNT];
    target[Digit::Index.index()][3] = 0.6;
    rig.drive.retarget(&target, 0.1).unwrap();
    for _ in 0..20 {
        let (_, stats) = rig.step(0.01, &TissueStepOptions::default());
        assert_eq!(stats.contacts, 0);
    }
    for (part, old) in tissue(&rig).parts.iter().zip(&before) {
        assert_eq!(
            &part.mesh.positions, old,
            "shape in the bone frame is unchanged"
        );
        assert!(part.sleeping);
    }
}

#[test]
fn prism_contains_inside_points_and_rejects_outside_degenerate_and_inverted_cases() {
    let top = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
    ];
    let bottom = top.map(|p| p - DVec3::Z * 0.5);
    let prism = Prism { top, bottom };
    assert!(prism.normal().z > 0.99);
    assert!(prism.contains(DVec3::new(0.2, 0.2, -0.25)));
    assert!((prism.depth(DVec3::new(0.2, 0.2, -0.25)) - 0.25).abs() < 1e-12);
    assert!(!prism.contains(DVec3::new(0.2, 0.2, 0.1)), "above the top");
    assert!(
        !prism.contains(DVec3::new(0.2, 0.2, -0.6)),
        "below the bottom"
    );
    assert!(
        !prism.contains(DVec3::new(0.8, 0.8, -0.25)),
        "outside the side faces"
    );
    // Degenerate: a zero-area triangle, and a zero-thickness layer.
    let flat = Prism {
        top: [top[0], top[1], top[1] * 0.5],
        bottom: [bottom[0], bottom[1], bottom[1] * 0.5],
    };
    assert!(!flat.contains(DVec3::new(0.25, 0.0, -0.25)));
    let thin = Prism { top, bottom: top };
    assert!(!thin.contains(DVec3::new(0.2, 0.2, 0.0)));
    // Inverted: the inner layer crossed above the outer one still bounds the same slab.
    let inverted = Prism {
        top,
        bottom: top.map(|p| p + DVec3::Z * 0.5),
    };
    assert!(inverted.contains(DVec3::new(0.2, 0.2, 0.25)));
    assert!(!inverted.contains(DVec3::new(0.2, 0.2, -0.25)));
}

#[test]
fn a_node_on_a_sheet_thinner_than_its_layer_is_not_inside_the_far_side() {
    // A slab 0.1 m thick with a 0.5 m layer: the prisms of its lower face reach 0.4 m above
    // the upper one. A node of another surface facing down onto the slab, 0.05 m above it,
    // is outside; only the upper face's prisms (the ones facing it) may claim it.
    let w = 0.1;
    let square =
        |z: f64| [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(x, y)| DVec3::new(x, y, z));
    let positions: Vec<DVec3> = square(0.0).into_iter().chain(square(-w)).collect();
    let triangles = [[0, 1, 2], [0, 2, 3], [4, 6, 5], [4, 7, 6]];
    let normals: Vec<DVec3> = (0..8)
        .map(|i| if i < 4 { DVec3::Z } else { -DVec3::Z })
        .collect();
    let layer = CollisionLayer::new(&positions, &triangles, &normals, 0.5);
    let down = -DVec3::Z;
    let above = DVec3::new(0.3, 0.3, 0.05);
    assert_eq!(layer.penetration(above, down), None, "above the slab");
    let (depth, _) = layer.penetration(above, DVec3::ZERO).expect("any prism");
    assert!(
        (depth - (w + 0.05)).abs() < 1e-9,
        "without a facing the lower face's prism claims it: {depth}"
    );
    let (depth, normal) = layer
        .penetration(DVec3::new(0.3, 0.3, -0.04), down)
        .expect("inside the slab");
    assert!((depth - 0.04).abs() < 1e-9, "{depth}");
    assert!(
        normal.z > 0.999,
        "pushed out through the upper face: {normal}"
    );
}

#[test]
fn in_a_fist_penetration_stays_below_0_05_mm_and_volume_within_1e_3() {
    let mut rig = rig(&TissueConfig::default());
    rig.drive.retarget(&Preset::Fist.forces(), 0.4).unwrap();
    let options = TissueStepOptions::default();
    let mut max_before: f64 = 0.0;
    let mut contacts = 0;
    for step in 0..60 {
        let (_, s) = rig.step(0.01, &options);
        max_before = max_before.max(s.max_penetration_before);
        contacts = contacts.max(s.contacts);
        if step % 10 == 0 {
            println!(
                "step {step}: contacts {} before {:.4} mm after {:.4} mm vol {:.2e} sub {}x{}",
                s.contacts,
                s.max_penetration_before * 1e3,
                s.max_penetration_after * 1e3,
                s.max_volume_error,
                s.collision_substeps,
                s.integration_substeps
            );
        }
        assert!(
            s.max_penetration_after <= 0.05e-3,
            "step {step}: {} m after resolution",
            s.max_penetration_after
        );
        assert!(
            s.max_volume_error <= 1e-3,
            "step {step}: volume error {}",
            s.max_volume_error
        );
    }
    assert!(
        contacts > 10,
        "a fist presses tissue together: {contacts} contacts"
    );
    assert!(
        max_before > 0.1e-3,
        "there was real penetration to resolve: {max_before}"
    );
    println!(
        "fist: up to {contacts} contact nodes, {:.3} mm deepest before resolution",
        max_before * 1e3
    );
}

fn test_mesh(bulk_modulus: f64) -> TissueMesh {
    let mut mesh = common::test_pulp(bulk_modulus);
    // A smooth initial deformation: squash along y.
    for p in mesh.positions.iter_mut() {
        p.y *= 0.9;
    }
    for (i, a) in mesh.attached.iter().enumerate() {
        if *a {
            mesh.positions[i] = mesh.rest[i];
        }
    }
    mesh
}

fn run(integrator: Integrator, bulk_modulus: f64, h: f64, t_end: f64) -> Vec<DVec3> {
    let mut mesh = test_mesh(bulk_modulus);
    let constraints: Vec<NodeConstraint> = mesh
        .attached
        .iter()
        .map(|&a| NodeConstraint::attachment(a))
        .collect();
    let mut ws = IntegratorWorkspace::default();
    let mut forces = vec![DVec3::ZERO; mesh.node_count()];
    let steps = (t_end / h).round() as usize;
    for _ in 0..steps {
        substep(&mut mesh, &constraints, integrator, h, &mut ws, &mut forces);
    }
    mesh.positions
}

fn rms(a: &[DVec3], b: &[DVec3]) -> f64 {
    (a.iter()
        .zip(b)
        .map(|(x, y)| x.distance_squared(*y))
        .sum::<f64>()
        / a.len() as f64)
        .sqrt()
}

#[test]
fn every_integrator_converges_at_its_order_as_dt_halves() {
    // The springs alone (the paper's model) over 2 ms, then with the default pressure over
    // 0.2 ms: its volume mode (ω ≈ 5e4 rad/s) needs steps 32 times smaller to be inside the
    // explicit schemes' stable range, and the paper's strongly damping scheme reaches its
    // order only once h·ω²·t is small (at 8 times smaller steps over 2 ms it read 0.48).
    let stiff = TissueMaterial::default().bulk_modulus;
    for (bulk_modulus, scale, t_end) in [(0.0, 1.0, 2e-3), (stiff, 1.0 / 32.0, 2e-4)] {
        let reference = run(Integrator::Rk4, bulk_modulus, 2.5e-7 * scale, t_end);
        for integrator in Integrator::ALL {
            let p = integrator.order() as f64;
            let h0 = if p > 1.0 { 2e-5 } else { 1e-5 } * scale;
            let errors: Vec<f64> = (0..3)
                .map(|k| {
                    let h = h0 / 2f64.powi(k);
                    rms(&run(integrator, bulk_modulus, h, t_end), &reference)
                })
                .collect();
            for w in errors.windows(2) {
                let observed = (w[0] / w[1]).log2();
                assert!(
                    (observed - p).abs() < 0.35,
                    "{} (K = {bulk_modulus} Pa): observed order {observed:.2}, expected {p} \
                     (errors {errors:?})",
                    integrator.name()
                );
            }
        }
    }
}

#[test]
fn a_held_fist_comes_to_rest_and_its_meshes_sleep() {
    // Contacts persist between steps: a node pressed onto another mesh stays on its contact
    // plane instead of being let go, driven back in and projected out again every step.
    let mut rig = rig(&TissueConfig::default());
    rig.drive.retarget(&Preset::Fist.forces(), 0.3).unwrap();
    let options = TissueStepOptions::default();
    let mut held = 0;
    for step in 0..80 {
        let (_, s) = rig.step(0.01, &options);
        if step >= 60 {
            held = held.max(s.contacts);
        }
    }
    let t = tissue(&rig);
    let fastest = fastest_node(&rig);
    let pressed = t
        .parts
        .iter()
        .flat_map(|p| &p.constraints)
        .filter(|c| c.is_contact())
        .count();
    let asleep = t.parts.iter().filter(|p| p.sleeping).count();
    println!(
        "held fist at 0.8 s: fastest node {fastest:.2e} m/s, {pressed} nodes held in contact, \
         {asleep} of {} meshes asleep, at most {held} new contacts a step over the last 0.2 s",
        t.parts.len()
    );
    assert!(fastest < 0.01, "still moving at {fastest} m/s");
    assert!(pressed > 10, "the fist still presses: {pressed} nodes");
    assert!(asleep >= t.parts.len() / 2, "{asleep} meshes asleep");
    // Opening the hand lets the fist's contacts go and the tissue comes to rest again. A held
    // contact sticks (all three coordinates pinned, as in the paper), so pulps that still touch
    // once the hand is open keep a little of the fist's shear: measured 0.40 mm at the worst
    // node against a hand that never closed. Sliding contacts (a normal-only constraint in the
    // integrator) would remove it.
    let mut open = rig_at_rest();
    rig.drive.retarget(&Preset::Rest.forces(), 0.3).unwrap();
    for _ in 0..100 {
        rig.step(0.01, &options);
        open.step(0.01, &options);
    }
    let fastest = fastest_node(&rig);
    let offset = tissue(&rig)
        .parts
        .iter()
        .zip(&tissue(&open).parts)
        .flat_map(|(a, b)| a.mesh.positions.iter().zip(&b.mesh.positions))
        .map(|(x, y)| x.distance(*y))
        .fold(0.0, f64::max);
    println!(
        "opened: fastest node {fastest:.2e} m/s, largest node offset from the never-closed \
         hand {:.3} mm",
        offset * 1e3
    );
    assert!(fastest < 0.01, "still moving at {fastest} m/s");
    assert!(offset < 1e-3, "{} mm left behind", offset * 1e3);
}

/// Speed of the fastest tissue node relative to its bone (m/s).
fn fastest_node(sim: &HandSimulation) -> f64 {
    tissue(sim)
        .parts
        .iter()
        .flat_map(|p| &p.mesh.velocities)
        .map(|v| v.length())
        .fold(0.0, f64::max)
}

#[test]
fn a_hand_at_rest_steps_for_free_until_a_bone_moves() {
    // Once every mesh of a held fist sleeps and the bones stand still, a step can change
    // nothing: it runs no collision pass. It must wake again as soon as the hand moves.
    let mut sim = rig(&TissueConfig::default());
    sim.drive.retarget(&Preset::Fist.forces(), 0.3).unwrap();
    let options = TissueStepOptions::default();
    let mut free = 0;
    let mut held_at_rest = 0;
    for _ in 0..150 {
        let (_, s) = sim.step(0.01, &options);
        if s.collision_substeps == 0 {
            free += 1;
            held_at_rest = s.held_contacts;
        } else {
            assert_eq!(free, 0, "a step at rest was followed by one with work");
        }
    }
    let asleep = tissue(&sim).parts.iter().all(|p| p.sleeping);
    println!("held fist: {free} of the last steps free, every mesh asleep: {asleep}");
    assert!(
        free > 10,
        "the held fist never came to rest: {free} free steps"
    );
    // At rest nothing is detected anew, but the fist still holds its contacts: say so.
    println!("held at rest: {held_at_rest} nodes in contact");
    assert!(held_at_rest > 10, "{held_at_rest} contacts held at rest");
    let before: Vec<_> = tissue(&sim)
        .parts
        .iter()
        .map(|p| p.mesh.positions.clone())
        .collect();
    let (_, s) = sim.step(0.01, &options);
    assert_eq!(s.collision_substeps, 0);
    for (p, b) in tissue(&sim).parts.iter().zip(&before) {
        assert_eq!(&p.mesh.positions, b, "a free step moved a node");
    }
    // Opening the hand moves the bones (once the flexors have fallen enough to lift the
    // joints off their limits): from that step on, collision runs again.
    sim.drive.retarget(&Preset::Rest.forces(), 0.1).unwrap();
    let mut moved = false;
    for _ in 0..20 {
        let (_, s) = sim.step(0.01, &options);
        if sim.previous != sim.poses {
            moved = true;
            assert!(
                s.collision_substeps > 0,
                "the opening hand was not collided"
            );
        }
    }
    assert!(moved, "the hand never opened");
}

fn rig_at_rest() -> HandSimulation {
    let mut sim = rig(&TissueConfig::default());
    sim.drive.retarget(&Preset::Rest.forces(), 0.3).unwrap();
    sim
}

#[test]
fn replacing_a_mesh_in_contact_keeps_stepping() {
    // `TissuePart::mesh` is public: a mesh swapped for one of another size mid-contact must
    // not index the old contact memory.
    let mut rig = rig(&TissueConfig::default());
    rig.drive.retarget(&Preset::Fist.forces(), 0.2).unwrap();
    let options = TissueStepOptions::default();
    for _ in 0..30 {
        rig.step(0.01, &options);
    }
    let t = rig.tissue.as_mut().unwrap();
    // Each way round: a bigger mesh outgrows the contact memory, a smaller one leaves the
    // prism tree with leaves past its prisms.
    let last = t.parts.len() - 1;
    let (palm, pulp) = (t.parts[last].mesh.clone(), t.parts[0].mesh.clone());
    assert!(palm.surface_count > pulp.surface_count);
    t.parts[0].mesh = palm;
    t.parts[last].mesh = pulp;
    for _ in 0..5 {
        rig.step(0.01, &options);
    }
    let finite = tissue(&rig)
        .parts
        .iter()
        .flat_map(|p| &p.mesh.positions)
        .all(|p| p.is_finite());
    assert!(finite);
}

#[test]
fn under_the_swept_schedule_a_finger_that_touches_nothing_needs_no_collision_substeps() {
    // The index's proximal and distal pulps alone (the middle one, between them, removed):
    // the finger flexes fast, so the global schedule substeps by each bone's own motion,
    // while the sweep finds that the two can never meet.
    let mut config = TissueConfig {
        palm: false,
        ..Default::default()
    };
    config.digits = [false, true, false, false, false];
    let mut counts = Vec::new();
    for schedule in [CollisionSchedule::Global, CollisionSchedule::Swept] {
        let mut rig = rig(&config);
        let t = rig.tissue.as_mut().unwrap();
        t.parts.truncate(3);
        t.parts.remove(1);
        t.collision.surfaces.truncate(3);
        t.collision.surfaces.remove(1);
        let mut target = Preset::Rest.forces();
        target[Digit::Index.index()] = [0.0; TendonKind::COUNT];
        target[Digit::Index.index()][1] = 8.0;
        rig.drive.retarget(&target, 0.02).unwrap();
        let options = TissueStepOptions {
            schedule,
            ..Default::default()
        };
        let mut most = 0;
        for _ in 0..10 {
            let (_, s) = rig.step(0.01, &options);
            assert_eq!(s.contacts, 0);
            most = most.max(s.collision_substeps);
        }
        counts.push(most);
    }
    println!(
        "most collision substeps: global {}, swept {}",
        counts[0], counts[1]
    );
    assert!(counts[0] > 4, "the finger moved fast: {counts:?}");
    assert_eq!(
        counts[1], 1,
        "nothing moves relative to anything: {counts:?}"
    );
}

#[test]
fn the_swept_schedule_keeps_the_penetration_and_volume_bounds_in_fast_fists() {
    let mut rig = rig(&TissueConfig::default());
    let options = TissueStepOptions {
        schedule: CollisionSchedule::Swept,
        ..Default::default()
    };
    let (mut deepest, mut volume): (f64, f64) = (0.0, 0.0);
    for cycle in 0..3 {
        let preset = if cycle % 2 == 0 {
            Preset::Fist
        } else {
            Preset::Extend
        };
        rig.drive.retarget(&preset.forces(), 0.05).unwrap();
        for _ in 0..12 {
            let (_, s) = rig.step(0.01, &options);
            deepest = deepest.max(s.max_penetration_after);
            volume = volume.max(s.max_volume_error);
        }
    }
    println!(
        "swept, fist/extend in 0.05 s: penetration {:.4} mm, volume error {volume:.2e}",
        deepest * 1e3
    );
    assert!(deepest <= 0.05e-3, "penetration {deepest} m");
    assert!(volume <= 1e-3, "volume error {volume}");
}
