//! Contact constraints inside the integration: the force each contact takes, checked against
//! the springs it balances at rest, with and without friction, for every integrator.

use bevy_hand::tissue::{
    EllipsoidSpec, Integrator, IntegratorWorkspace, NodeConstraint, TissueMaterial, TissueMesh,
    substep,
};
use glam::DVec3;

/// A pulp-sized mesh hanging from its attached top, its lowest surface node pushed up by
/// 1 mm onto a "floor": the node the tests constrain.
fn pressed_mesh() -> (TissueMesh, usize, DVec3) {
    let spec = EllipsoidSpec {
        centre: DVec3::ZERO,
        radii: DVec3::new(0.01, 0.006, 0.007),
        rings: 4,
        segments: 8,
        attach_above_y: 0.003,
    };
    // Without the pressure: its volume mode (about 8 kHz at the default bulk modulus) is
    // past the explicit integrators' stable range at the fixed steps below, and the balance
    // checked here is the springs'.
    let material = TissueMaterial {
        bulk_modulus: 0.0,
        ..Default::default()
    };
    let mesh = TissueMesh::ellipsoid(&spec, &material);
    let lowest = (0..mesh.surface_count)
        .min_by(|&a, &b| mesh.positions[a].y.total_cmp(&mesh.positions[b].y))
        .unwrap();
    let floor = mesh.positions[lowest] + DVec3::new(0.0005, 0.001, 0.0);
    (mesh, lowest, floor)
}

fn constraints(mesh: &TissueMesh, node: usize, contact: NodeConstraint) -> Vec<NodeConstraint> {
    let mut c: Vec<NodeConstraint> = mesh
        .attached
        .iter()
        .map(|&a| NodeConstraint::attachment(a))
        .collect();
    c[node] = contact;
    c
}

/// Integrates until the mesh is at rest; returns the constrained node's contact force (N)
/// and the spring force on it (N).
fn settle(
    mesh: &mut TissueMesh,
    constraints: &[NodeConstraint],
    node: usize,
    integrator: Integrator,
    h: f64,
    steps: usize,
) -> (DVec3, DVec3) {
    let mut ws = IntegratorWorkspace::default();
    let mut forces = vec![DVec3::ZERO; mesh.node_count()];
    for _ in 0..steps {
        substep(mesh, constraints, integrator, h, &mut ws, &mut forces);
    }
    let mut springs = vec![DVec3::ZERO; mesh.node_count()];
    bevy_hand::tissue::spring_forces(mesh, &mesh.positions, &mesh.velocities, &mut springs);
    (forces[node], springs[node])
}

#[test]
fn a_sticking_contact_at_rest_takes_the_force_its_springs_press_with() {
    for integrator in Integrator::ALL {
        let (mut mesh, node, floor) = pressed_mesh();
        let contact = NodeConstraint::Contact {
            normal: DVec3::Y,
            anchor: floor,
            stick: true,
            friction: DVec3::ZERO,
        };
        let c = constraints(&mesh, node, contact);
        // Explicit schemes need steps inside their stable range.
        let (h, steps) = match integrator {
            Integrator::ImplicitEuler => (1e-3, 400),
            _ => (2e-5, 20_000),
        };
        let (force, springs) = settle(&mut mesh, &c, node, integrator, h, steps);
        let fastest = mesh
            .velocities
            .iter()
            .map(|v| v.length())
            .fold(0.0, f64::max);
        println!(
            "{}: contact force {force:?} N, springs {springs:?} N, fastest node {fastest:.1e} m/s",
            integrator.name()
        );
        assert!(
            mesh.positions[node].distance(floor) < 1e-9,
            "the node reached its anchor"
        );
        assert!(fastest < 1e-5, "at rest");
        // Static balance on the node: contact + springs = 0.
        assert!(
            (force + springs).length() < 1e-3 * springs.length(),
            "{}: contact {force:?} does not balance springs {springs:?}",
            integrator.name()
        );
        // The compressed pulp pushes the floor down, so the floor pushes it up.
        assert!(force.y > 0.0, "the contact pushes: {force:?}");
    }
}

#[test]
fn a_frictionless_sliding_contact_takes_only_a_normal_force_and_slides_to_balance() {
    let (mut mesh, node, floor) = pressed_mesh();
    let contact = NodeConstraint::Contact {
        normal: DVec3::Y,
        anchor: floor,
        stick: false,
        friction: DVec3::ZERO,
    };
    let c = constraints(&mesh, node, contact);
    let (force, springs) = settle(&mut mesh, &c, node, Integrator::ImplicitEuler, 1e-3, 400);
    println!("sliding: contact force {force:?} N, springs {springs:?} N");
    assert!(
        (mesh.positions[node].y - floor.y).abs() < 1e-9,
        "on the floor's plane"
    );
    let tangential = DVec3::new(force.x, 0.0, force.z);
    assert!(
        tangential.length() < 1e-6 * force.length(),
        "frictionless: no tangential force, got {tangential:?}"
    );
    // The node slid until the springs press straight down.
    let springs_tangential = DVec3::new(springs.x, 0.0, springs.z);
    assert!(springs_tangential.length() < 1e-3 * springs.length());
    assert!((force.y + springs.y).abs() < 1e-3 * springs.length());
    assert!(force.y > 0.0);
}

#[test]
fn kinetic_friction_on_a_sliding_contact_is_part_of_its_reported_force() {
    let (mut mesh, node, floor) = pressed_mesh();
    let friction = DVec3::new(-0.02, 0.0, 0.01);
    let contact = NodeConstraint::Contact {
        normal: DVec3::Y,
        anchor: floor,
        stick: false,
        friction,
    };
    let c = constraints(&mesh, node, contact);
    let (force, springs) = settle(&mut mesh, &c, node, Integrator::ImplicitEuler, 1e-3, 400);
    println!("sliding with friction {friction:?} N: contact force {force:?} N");
    let tangential = DVec3::new(force.x, 0.0, force.z);
    assert!(
        (tangential - friction).length() < 1e-4 * friction.length(),
        "the tangential force is the friction applied: {tangential:?}"
    );
    // At rest the springs balance reaction and friction together.
    assert!((force + springs).length() < 1e-3 * springs.length());
}

#[test]
fn a_contact_the_springs_pull_away_from_reports_a_pulling_force() {
    // The floor below the node's rest position: the springs pull the node up, off it. The
    // constraint must then pull (force along −normal), which is what lets a contact go.
    let (mut mesh, node, floor) = pressed_mesh();
    let below = floor - DVec3::new(0.0, 0.002, 0.0);
    let contact = NodeConstraint::Contact {
        normal: DVec3::Y,
        anchor: below,
        stick: true,
        friction: DVec3::ZERO,
    };
    let c = constraints(&mesh, node, contact);
    let (force, _) = settle(&mut mesh, &c, node, Integrator::ImplicitEuler, 1e-3, 400);
    assert!(
        force.y < 0.0,
        "a stretched pulp pulls on its contact: {force:?}"
    );
}
