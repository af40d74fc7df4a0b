//! The tissue's pressure (`TissueMaterial::bulk_modulus`): its force is the gradient of its
//! energy ½·κ·(V − V₀)², the implicit solve holds the volume by it without the projection,
//! and a bad modulus is an error naming the field.

use bevy_hand::tissue::{
    Integrator, IntegratorWorkspace, NodeConstraint, TissueMaterial, TissueMesh, spring_forces,
    substep,
};
use glam::DVec3;

mod common;

fn pulp(bulk_modulus: f64) -> TissueMesh {
    common::test_pulp(bulk_modulus)
}

/// The pressure's energy ½·κ·(V − V₀)² at the mesh's positions (J).
fn pressure_energy(mesh: &TissueMesh) -> f64 {
    0.5 * mesh.volume_stiffness * (mesh.volume() - mesh.rest_volume).powi(2)
}

#[test]
fn the_pressure_force_is_minus_the_gradient_of_its_energy() {
    let mut mesh = pulp(1e6);
    assert!((mesh.volume_stiffness - 1e6 / mesh.rest_volume).abs() < 1e-6 * mesh.volume_stiffness);
    // Springs off: only the pressure acts. Squashed by 10 %, uneven so the gradient is too.
    mesh.springs.clear();
    for (i, p) in mesh.positions.iter_mut().enumerate() {
        p.y *= 0.9;
        p.x *= 1.0 + 0.01 * (i % 3) as f64;
    }
    let mut f = vec![DVec3::ZERO; mesh.node_count()];
    let v = vec![DVec3::ZERO; mesh.node_count()];
    spring_forces(&mesh, &mesh.positions.clone(), &v, &mut f);
    let eps = 1e-8;
    let mut worst: f64 = 0.0;
    let scale = f.iter().map(|x| x.length()).fold(0.0, f64::max);
    assert!(scale > 0.0, "a squashed mesh is pushed back");
    for (i, force) in f.iter().enumerate().take(mesh.surface_count) {
        for (axis, unit) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
            let mut e = [0.0; 2];
            for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
                mesh.positions[i] += unit * (sign * eps);
                e[k] = pressure_energy(&mesh);
                mesh.positions[i] -= unit * (sign * eps);
            }
            let numeric = -(e[0] - e[1]) / (2.0 * eps);
            worst = worst.max((numeric - force[axis]).abs());
        }
    }
    println!("pressure force against −∂E/∂x: worst {worst:.2e} N of {scale:.2e} N");
    assert!(worst < 1e-5 * scale, "worst {worst:e} N of {scale:e} N");
    // The inner shell is not part of the closed surface: no pressure on it.
    assert!(f[mesh.surface_count..].iter().all(|x| *x == DVec3::ZERO));
}

/// A squashed pulp, integrated for 0.2 s with implicit Euler and no volume projection:
/// the relative volume error left.
fn volume_error_after_release(bulk_modulus: f64) -> f64 {
    let mut mesh = pulp(bulk_modulus);
    for p in mesh.positions.iter_mut() {
        p.y *= 0.9;
    }
    for (i, a) in mesh.attached.iter().enumerate() {
        if *a {
            mesh.positions[i] = mesh.rest[i];
        }
    }
    // Held squashed: the lower half pinned where it is, as a pressing surface would.
    let constraints: Vec<NodeConstraint> = (0..mesh.node_count())
        .map(|i| NodeConstraint::attachment(mesh.attached[i] || mesh.positions[i].y < -0.002))
        .collect();
    let mut ws = IntegratorWorkspace::default();
    let mut forces = vec![DVec3::ZERO; mesh.node_count()];
    for _ in 0..20 {
        substep(
            &mut mesh,
            &constraints,
            Integrator::ImplicitEuler,
            0.01,
            &mut ws,
            &mut forces,
        );
        assert!(mesh.positions.iter().all(|p| p.is_finite()));
    }
    mesh.volume_error()
}

#[test]
fn the_implicit_solve_holds_the_volume_by_pressure_the_stiffer_the_closer() {
    let errors: Vec<f64> = [0.0, 1e6, 1e7, 1e8, 1e9]
        .iter()
        .map(|&k| volume_error_after_release(k))
        .collect();
    println!("volume error of a held squashed pulp for K = 0, 1e6 … 1e9 Pa: {errors:?}");
    // Without pressure the springs alone leave the squash's volume loss.
    assert!(errors[0] > 1e-2, "{errors:?}");
    for pair in errors.windows(2) {
        assert!(pair[1] < pair[0], "{errors:?}");
    }
    assert!(errors[3] < 1e-3, "{errors:?}");
}

#[test]
fn a_negative_or_nan_bulk_modulus_is_an_error_naming_it() {
    for value in [-1.0, f64::NAN, f64::INFINITY] {
        let bad = TissueMaterial {
            bulk_modulus: value,
            ..Default::default()
        };
        let message = bad.validate().unwrap_err().to_string();
        assert!(message.contains("bulk_modulus"), "{message}");
    }
}
