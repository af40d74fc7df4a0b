//! Forces from outside on single tissue nodes ([`TissueSystem::set_node_forces`]) and
//! objects that change shape ([`TissueSystem::reshape_object`]): the tissue takes both like
//! its own forces and contacts, and lets go of them when they end.

use bevy_hand::anatomy::HandModel;
use bevy_hand::contact::ContactObject;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{BonePose, Preset};
use bevy_hand::tissue::{NodeForceError, TissueConfig, TissueStepOptions, elastic_forces};
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;

const DT: f64 = 0.01;

/// A hand with default tissue, settled at the rest preset's forces.
fn hand() -> HandSimulation {
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()));
    sim.drive.retarget(&Preset::Rest.forces(), 0.0).unwrap();
    for _ in 0..20 {
        sim.step(DT, &TissueStepOptions::default());
    }
    sim
}

/// The palm's tissue part and its most palmar surface node (the palm's frame is the hand's).
fn palm_node(sim: &HandSimulation) -> (usize, usize) {
    let tissue = sim.tissue.as_ref().unwrap();
    let k = tissue.parts.iter().position(|p| p.id.is_none()).unwrap();
    let mesh = &tissue.parts[k].mesh;
    let i = (0..mesh.surface_count)
        .min_by(|&a, &b| mesh.positions[a].y.total_cmp(&mesh.positions[b].y))
        .unwrap();
    (k, i)
}

/// A 0.2 N push into the palm on one node: the node sinks until its springs hold the push
/// (at rest the two sum to zero, the node's static equilibrium), and once the push is taken
/// away the palm comes back to the shape it had before.
#[test]
fn a_push_on_one_node_is_held_by_its_springs_and_let_go() {
    let mut sim = hand();
    let options = TissueStepOptions::default();
    let (k, i) = palm_node(&sim);
    let before = sim.tissue.as_ref().unwrap().parts[k].mesh.positions.clone();
    let rest = before[i];
    let mut forces = vec![DVec3::ZERO; i + 1];
    let push = DVec3::Y * 0.2;
    forces[i] = push;
    sim.tissue
        .as_mut()
        .unwrap()
        .set_node_forces(k, &forces)
        .unwrap();
    for _ in 0..100 {
        sim.step(DT, &options);
    }
    let mesh = &sim.tissue.as_ref().unwrap().parts[k].mesh;
    let sunk = mesh.positions[i].y - rest.y;
    let mut elastic = vec![DVec3::ZERO; mesh.node_count()];
    elastic_forces(mesh, &mesh.positions, &mut elastic);
    let residual = (elastic[i] + push).length() / push.length();
    println!(
        "sunk {:.3} mm, residual {residual:.2e} of the push",
        sunk * 1e3
    );
    assert!(sunk > 1e-4, "the node sank {sunk} m");
    assert!(residual < 1e-2, "springs against the push: {residual}");

    sim.tissue
        .as_mut()
        .unwrap()
        .set_node_forces(k, &[])
        .unwrap();
    for _ in 0..100 {
        sim.step(DT, &options);
    }
    let mesh = &sim.tissue.as_ref().unwrap().parts[k].mesh;
    let left = mesh
        .positions
        .iter()
        .zip(&before)
        .map(|(p, r)| p.distance(*r))
        .fold(0.0, f64::max);
    println!(
        "after release: largest distance from before {:.4} mm",
        left * 1e3
    );
    assert!(left < 1e-5, "the palm stayed dented by {left} m");
}

/// Forces on nodes that do not exist or are not finite are refused with the field named,
/// and the part keeps the forces it had.
#[test]
fn bad_node_forces_are_refused() {
    let mut sim = hand();
    let (k, i) = palm_node(&sim);
    let tissue = sim.tissue.as_mut().unwrap();
    let nodes = tissue.parts[k].mesh.node_count();
    let mut good = vec![DVec3::ZERO; i + 1];
    good[i] = DVec3::Y * 0.1;
    tissue.set_node_forces(k, &good).unwrap();
    let parts = tissue.parts.len();
    assert_eq!(
        tissue.set_node_forces(parts, &good),
        Err(NodeForceError::Part(parts))
    );
    let mut nan = good.clone();
    nan[0] = DVec3::new(0.0, f64::NAN, 0.0);
    let err = tissue.set_node_forces(k, &nan).unwrap_err();
    assert!(
        matches!(err, NodeForceError::NotFinite { node: 0, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("force[0]"), "{err}");
    let too_many = vec![DVec3::ZERO; nodes + 1];
    assert!(matches!(
        tissue.set_node_forces(k, &too_many),
        Err(NodeForceError::Count { .. })
    ));
    assert_eq!(tissue.parts[k].mesh.node_forces, good);
}

/// A ball under the palm that grows into it pushes the palm's tissue in, as far as it grew;
/// a degenerate shape or an unknown object is refused and nothing changes.
#[test]
fn an_object_that_grows_pushes_the_tissue() {
    let mut sim = hand();
    let options = TissueStepOptions::default();
    let (k, i) = palm_node(&sim);
    let below = sim.tissue.as_ref().unwrap().parts[k].mesh.positions[i];
    let radius = 0.02;
    // The ball's top 1 mm below the palm's lowest node.
    let centre = below - DVec3::Y * (radius + 1e-3);
    let pose = BonePose {
        rotation: DQuat::IDENTITY,
        translation: centre,
    };
    let tissue = sim.tissue.as_mut().unwrap();
    let b = tissue.add_object(ContactObject::new(SharedShape::ball(radius as f32), pose).unwrap());
    for _ in 0..20 {
        sim.step(DT, &options);
    }
    let untouched = sim.tissue.as_ref().unwrap().parts[k].mesh.positions[i];
    let tissue = sim.tissue.as_mut().unwrap();
    assert!(tissue.reshape_object(b, SharedShape::ball(0.0)).is_err());
    assert!(
        tissue
            .reshape_object(b + 1, SharedShape::ball(0.03))
            .is_err()
    );
    tissue
        .reshape_object(b, SharedShape::ball((radius + 3e-3) as f32))
        .unwrap();
    for _ in 0..50 {
        sim.step(DT, &options);
    }
    let pushed = sim.tissue.as_ref().unwrap().parts[k].mesh.positions[i];
    let lift = pushed.y - untouched.y;
    println!(
        "untouched moved {:.4} mm, pushed {:.3} mm",
        (untouched - below).length() * 1e3,
        lift * 1e3
    );
    assert!(
        (untouched - below).length() < 1e-5,
        "the small ball touched"
    );
    // It grew 3 mm into a palm it stood 1 mm off: 2 mm in, less what the tissue around
    // gives.
    assert!(lift > 1e-3 && lift < 2.1e-3, "pushed {lift} m");
}
