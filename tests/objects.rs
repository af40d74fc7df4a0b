//! Rigid objects in the scene against the tissue: bad shapes and poses are errors naming the
//! field, an object pressed into a fingertip pad leaves no node inside it, one withdrawn lets
//! every contact go, and one that touches nothing changes nothing.

use bevy_hand::anatomy::{Digit, HandModel};
use bevy_hand::contact::{ContactObject, Friction, ObjectError};
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{BoneId, BonePose, pose_of};
use bevy_hand::tissue::{ContactModel, TissueConfig, TissueStepOptions};
use glam::{DQuat, DVec3};
use parry3d::math::Vector;
use parry3d::shape::SharedShape;

fn at(translation: DVec3) -> BonePose {
    BonePose {
        rotation: DQuat::IDENTITY,
        translation,
    }
}

#[test]
fn degenerate_shapes_and_non_finite_poses_are_errors_that_name_the_field() {
    let origin = at(DVec3::ZERO);
    let cases: Vec<(SharedShape, &str)> = vec![
        (SharedShape::ball(0.0), "ball.radius"),
        (SharedShape::ball(f32::NAN), "ball.radius"),
        (
            SharedShape::cuboid(0.01, -0.01, 0.01),
            "cuboid.half_extents.y",
        ),
        (SharedShape::cylinder(0.01, 0.0), "cylinder.radius"),
        (
            SharedShape::capsule(Vector::ZERO, Vector::X, -1.0),
            "capsule.radius",
        ),
    ];
    for (shape, field) in cases {
        let e = ContactObject::new(shape, origin).err().expect("rejected");
        assert!(e.to_string().contains(field), "{e} names {field}");
    }
    let segment = SharedShape::segment(Vector::ZERO, Vector::X);
    assert!(matches!(
        ContactObject::new(segment, origin),
        Err(ObjectError::Unsupported(_))
    ));
    let nan = at(DVec3::new(0.0, f64::NAN, 0.0));
    let e = ContactObject::new(SharedShape::ball(0.01), nan)
        .err()
        .expect("rejected");
    assert!(e.to_string().contains("translation.y"), "{e}");
    let mut ball = ContactObject::new(SharedShape::ball(0.01), origin).unwrap();
    assert!(ball.set_pose(nan).is_err());
    assert_eq!(
        ball.pose(),
        origin,
        "a bad pose leaves the object where it was"
    );
    let bad = Friction {
        static_coefficient: 0.5,
        dynamic_coefficient: 0.9,
    };
    let e = ball.set_friction(bad).expect_err("kinetic above static");
    assert!(e.to_string().contains("dynamic_coefficient"), "{e}");
}

/// An index finger with tissue on it alone, settled at rest, and the hand-frame position of
/// its distal pad's most palmar node.
fn index_finger() -> (HandSimulation, DVec3) {
    let config = TissueConfig {
        digits: [false, true, false, false, false],
        palm: false,
        ..Default::default()
    };
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&config));
    // The finger is held where it is, as in a press rig: these tests are about the tissue on
    // the object. With the reaction on the plate would lift the finger off it (the pushes in
    // `tests/reaction.rs` check that).
    sim.options.reaction = false;
    for _ in 0..10 {
        sim.step(0.01, &TissueStepOptions::default());
    }
    let tissue = sim.tissue.as_ref().unwrap();
    let pad = tissue
        .parts
        .iter()
        .find(|p| p.id == Some(BoneId::Phalanx(Digit::Index, 2)))
        .unwrap();
    let pose = pose_of(&sim.poses, pad.bone);
    let lowest = pad
        .mesh
        .positions
        .iter()
        .map(|&p| pose.transform_point(p))
        .min_by(|a, b| a.y.total_cmp(&b.y))
        .unwrap();
    (sim, lowest)
}

#[test]
fn a_plate_pressed_into_the_pad_leaves_no_node_inside_and_lets_go_when_withdrawn() {
    for model in [ContactModel::Pinned, ContactModel::Frictional] {
        let (mut sim, lowest) = index_finger();
        let options = TissueStepOptions {
            contact_model: model,
            ..Default::default()
        };
        let half = [0.008f32, 0.0025, 0.012];
        let plate = |rise: f64| {
            at(DVec3::new(
                lowest.x,
                lowest.y - half[1] as f64 - 0.5e-3 + rise,
                lowest.z,
            ))
        };
        let shape = SharedShape::cuboid(half[0], half[1], half[2]);
        let tissue = sim.tissue.as_mut().unwrap();
        let k = tissue.add_object(ContactObject::new(shape, plate(0.0)).unwrap());
        // Up 2.5 mm at 5 mm/s (2 mm into the pad), then back down 4 mm.
        let (mut deepest, mut most_contacts): (f64, usize) = (0.0, 0);
        let mut pulling: f64 = 0.0;
        for step in 1..=130 {
            let rise = if step <= 50 {
                step as f64 * 0.05e-3
            } else {
                (2.5e-3 - (step - 50) as f64 * 0.05e-3).max(-1.5e-3)
            };
            sim.tissue
                .as_mut()
                .unwrap()
                .move_object(k, plate(rise))
                .unwrap();
            let (_, stats) = sim.step(0.01, &options);
            deepest = deepest.max(stats.max_penetration_after);
            most_contacts = most_contacts.max(stats.object_contacts);
            let t = sim.tissue.as_ref().unwrap();
            assert!(
                t.parts
                    .iter()
                    .all(|p| p.mesh.positions.iter().all(|x| x.is_finite())),
                "no NaN"
            );
            // The active set: no contact that held through an integration pulls.
            for p in &t.parts {
                for (c, f) in p.constraints.iter().zip(&p.contact_forces) {
                    pulling = pulling.max(if c.pulls(*f) { f.length() } else { 0.0 });
                }
            }
        }
        let t = sim.tissue.as_ref().unwrap();
        println!(
            "{model:?}: up to {most_contacts} nodes on the plate, deepest left {:.4} mm, {} after withdrawal",
            deepest * 1e3,
            t.object_loads()[k].contacts
        );
        // The paper's resolution has about 40 nodes a pulp: 2 mm in reaches several.
        assert!(
            most_contacts >= 4,
            "the plate pressed the pad: {most_contacts} nodes"
        );
        assert!(deepest <= 0.05e-3, "penetration {deepest} m");
        assert_eq!(
            t.object_loads()[k].contacts,
            0,
            "a withdrawn plate holds nothing"
        );
    }
}

#[test]
fn an_object_that_touches_nothing_changes_nothing() {
    let run = |with_object: bool| {
        let (mut sim, _) = index_finger();
        if with_object {
            let far = ContactObject::new(SharedShape::ball(0.02), at(DVec3::new(0.0, 0.5, 0.0)));
            sim.tissue.as_mut().unwrap().add_object(far.unwrap());
        }
        sim.drive
            .retarget(&bevy_hand::skeleton::Preset::Fist.forces(), 0.2)
            .unwrap();
        for _ in 0..30 {
            sim.step(0.01, &TissueStepOptions::default());
        }
        let t = sim.tissue.unwrap();
        t.parts
            .iter()
            .flat_map(|p| p.mesh.positions.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(run(false), run(true));
}

#[test]
fn a_ball_pushed_into_the_open_palm_at_half_a_metre_per_second_does_not_tunnel() {
    // 0.5 m/s is 5 mm per 10 ms step, ten times the pad's collision layer: the object's
    // motion must add collision substeps, or nodes end up inside the ball.
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()));
    let options = TissueStepOptions::default();
    sim.step(0.01, &options);
    let tissue = sim.tissue.as_ref().unwrap();
    let palm = tissue
        .parts
        .iter()
        .find(|p| p.id.is_none())
        .expect("palm pad");
    let lowest = palm
        .mesh
        .positions
        .iter()
        .min_by(|a, b| a.y.total_cmp(&b.y))
        .copied()
        .unwrap();
    let radius = 0.03;
    println!("palm pad's most palmar node (hand frame): {lowest:?} m");
    let start = lowest - DVec3::Y * (radius + 0.02);
    // 3 mm into the pad, then held there.
    let end = lowest - DVec3::Y * (radius - 0.003);
    let ball = ContactObject::new(SharedShape::ball(radius as f32), at(start)).unwrap();
    let k = sim.tissue.as_mut().unwrap().add_object(ball);
    let (mut deepest, mut most, mut substeps): (f64, usize, u32) = (0.0, 0, 0);
    for step in 1..=30 {
        let travelled = (step as f64 * 0.01 * 0.5).min(start.distance(end));
        let centre = start + (end - start).normalize() * travelled;
        sim.tissue
            .as_mut()
            .unwrap()
            .move_object(k, at(centre))
            .unwrap();
        let (_, stats) = sim.step(0.01, &options);
        deepest = deepest.max(stats.max_penetration_after);
        most = most.max(stats.object_contacts);
        substeps = substeps.max(stats.collision_substeps);
        assert!(
            sim.tissue.as_ref().unwrap().parts.iter().all(|p| p
                .mesh
                .positions
                .iter()
                .all(|x| x.is_finite())),
            "no NaN"
        );
    }
    let load = sim.tissue.as_ref().unwrap().object_loads()[k].force;
    println!(
        "ball at 0.5 m/s: {substeps} collision substeps at most, {most} nodes holding force, \
         deepest left {:.4} mm, load at rest {load:?} N",
        deepest * 1e3
    );
    assert!(substeps >= 5, "the ball's motion is substepped: {substeps}");
    assert!(most >= 1, "the ball reached the pad");
    assert!(deepest <= 0.05e-3, "penetration {deepest} m");
}

#[test]
fn an_object_turned_by_a_quaternion_of_either_sign_is_stepped_alike() {
    // A unit quaternion and its negation are one rotation, and engines hand either over
    // (avian's body rotations do). Read as it came, a turn of 0.001 rad with the sign flipped
    // counted as one of 2π − 0.001: the plate's far corner seemed to travel 10 cm, and the
    // step took every collision substep it may.
    let run = |sign: f64| {
        let (mut sim, lowest) = index_finger();
        let half = [0.008f32, 0.0025, 0.012];
        let centre = DVec3::new(lowest.x, lowest.y - half[1] as f64 - 0.2e-3, lowest.z);
        let shape = SharedShape::cuboid(half[0], half[1], half[2]);
        let tissue = sim.tissue.as_mut().unwrap();
        let k = tissue.add_object(ContactObject::new(shape, at(centre)).unwrap());
        sim.step(0.01, &TissueStepOptions::default());
        let turned = BonePose {
            rotation: DQuat::from_rotation_x(1e-3) * sign,
            translation: centre,
        };
        sim.tissue.as_mut().unwrap().move_object(k, turned).unwrap();
        let (_, stats) = sim.step(0.01, &TissueStepOptions::default());
        let t = sim.tissue.unwrap();
        let positions: Vec<DVec3> = t
            .parts
            .iter()
            .flat_map(|p| p.mesh.positions.clone())
            .collect();
        (stats.collision_substeps, positions)
    };
    let (plus, minus) = (run(1.0), run(-1.0));
    println!(
        "a 0.001 rad turn of the plate: {} collision substeps as q, {} as -q",
        plus.0, minus.0
    );
    assert_eq!(plus.0, minus.0, "collision substeps");
    assert!(plus.0 <= 2, "a 0.001 rad turn takes {} substeps", plus.0);
    assert_eq!(plus.1, minus.1, "the tissue ends alike");
}

/// A closed triangle mesh built oriented knows its inside: a point within it reads inside
/// (negative distance, outward normal) and one beyond reads outside; a point that is not
/// finite touches nothing.
#[test]
fn an_oriented_mesh_object_tells_inside_from_outside() {
    use parry3d::shape::TriMeshFlags;
    let h = 0.01_f32;
    let corners: Vec<Vector> = (0..8)
        .map(|c| {
            let s = |bit: u32| if c & bit == 0 { -h } else { h };
            Vector::new(s(1), s(2), s(4))
        })
        .collect();
    // Two triangles per face, counter-clockwise seen from outside.
    let faces: [[u32; 4]; 6] = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let triangles: Vec<[u32; 3]> = faces
        .iter()
        .flat_map(|f| [[f[0], f[1], f[2]], [f[0], f[2], f[3]]])
        .collect();
    let shape =
        SharedShape::trimesh_with_flags(corners, triangles, TriMeshFlags::ORIENTED).unwrap();
    let pose = BonePose::default();
    let cube = ContactObject::new(shape, pose).unwrap();
    let inside = cube
        .touch(&pose, DVec3::new(0.0, 0.008, 0.0), 0.005, None)
        .unwrap();
    assert!(
        (inside.distance + 0.002).abs() < 1e-6,
        "{}",
        inside.distance
    );
    assert!(
        (inside.normal - DVec3::Y).length() < 1e-6,
        "{}",
        inside.normal
    );
    let outside = cube
        .touch(&pose, DVec3::new(0.0, 0.012, 0.0), 0.005, None)
        .unwrap();
    assert!(
        (outside.distance - 0.002).abs() < 1e-6,
        "{}",
        outside.distance
    );
    assert!(
        (outside.normal - DVec3::Y).length() < 1e-6,
        "{}",
        outside.normal
    );
    assert!(
        cube.touch(&pose, DVec3::splat(f64::NAN), 0.005, None)
            .is_none()
    );
}
