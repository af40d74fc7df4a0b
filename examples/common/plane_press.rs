//! The index pad pressed by a rigid plane rising at a constant speed, at a chosen step: the
//! run behind `examples/contact_convergence.rs` and the convergence test in
//! `tests/contact_convergence.rs` (one copy for both).

use std::time::Instant;

use bevy_hand::anatomy::{Digit, HandModel};
use bevy_hand::contact::{ContactObject, Friction};
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{BoneId, BonePose, pose_of};
use bevy_hand::tissue::{Integrator, TissueConfig, TissueMaterial, TissueStepOptions};
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;

/// The coarsest step and the sampling interval (s).
pub const SAMPLE: f64 = 0.01;
/// Length of the press (s).
pub const DURATION: f64 = 0.3;
/// Gap between the plane and the pad at the start (m).
const START_GAP: f64 = 0.5e-3;

/// What a press run is asked to do.
pub struct PlanePress {
    pub volume_passes: u32,
    /// Friction coefficient of both the plane and the skin, or the defaults.
    pub friction: Option<f64>,
    pub inner_shell_attached: bool,
    /// Tissue bulk modulus (Pa).
    pub bulk_modulus: f64,
    /// Plane speed (m/s).
    pub speed: f64,
}

impl Default for PlanePress {
    fn default() -> Self {
        Self {
            volume_passes: TissueStepOptions::default().volume_passes,
            friction: None,
            inner_shell_attached: false,
            bulk_modulus: TissueMaterial::default().bulk_modulus,
            speed: 0.01,
        }
    }
}

/// One run at step `dt` (s): the pad's nodes (hand frame) every SAMPLE, and the mean µs per
/// step.
pub fn run(dt: f64, settings: &PlanePress) -> (Vec<Vec<DVec3>>, f64) {
    let config = TissueConfig {
        digits: [false, true, false, false, false],
        palm: false,
        inner_shell_attached: settings.inner_shell_attached,
        material: TissueMaterial {
            bulk_modulus: settings.bulk_modulus,
            ..Default::default()
        },
        ..Default::default()
    };
    let options = TissueStepOptions {
        integrator: Integrator::ImplicitEuler,
        substeps: 1,
        volume_passes: settings.volume_passes,
        // Sleeping is a decision by speed, not by time: off, so every step integrates.
        sleep_speed: 0.0,
        ..Default::default()
    };
    let mut sim = HandSimulation::new(HandModel::generic(), None);
    // The finger is held still, as in a press rig: the plane must not push it away.
    sim.options.reaction = false;
    sim.set_tissue(Some(&config))
        .unwrap_or_else(|e| panic!("tissue: {e}"));
    let tissue = sim.tissue.as_ref().expect("tissue");
    let pad = tissue
        .parts
        .iter()
        .position(|p| p.id == Some(BoneId::Phalanx(Digit::Index, 2)))
        .expect("no index distal pad");
    let pose = pose_of(&sim.poses, tissue.parts[pad].bone);
    // As in the press: a plane tilted 30° towards the wrist meets the distal pad alone.
    let tilt = DQuat::from_rotation_z(30f64.to_radians());
    let normal = tilt * DVec3::Y;
    let lowest = tissue.parts[pad]
        .mesh
        .positions
        .iter()
        .map(|&p| pose.transform_point(p))
        .min_by(|a, b| a.dot(normal).total_cmp(&b.dot(normal)))
        .expect("nodes");
    let surface_at = |travel: f64| BonePose {
        rotation: tilt,
        translation: lowest + normal * (travel - START_GAP),
    };
    let mut surface = ContactObject::new(
        SharedShape::halfspace(parry3d::math::Vector::Y),
        surface_at(0.0),
    )
    .unwrap_or_else(|e| panic!("surface: {e}"));
    let tissue = sim.tissue.as_mut().expect("tissue");
    if let Some(mu) = settings.friction {
        // A contact's coefficient is the mean of the two surfaces': set both.
        let friction = Friction {
            static_coefficient: mu,
            dynamic_coefficient: mu,
        };
        surface
            .set_friction(friction)
            .unwrap_or_else(|e| panic!("surface: {e}"));
        tissue.collision.surfaces[pad].friction = friction;
    }
    let k = tissue.add_object(surface);
    let steps = (DURATION / dt).round() as usize;
    let every = (SAMPLE / dt).round() as usize;
    let mut samples = Vec::with_capacity(steps / every);
    let mut wall = 0.0;
    for step in 1..=steps {
        let travel = step as f64 * dt * settings.speed;
        let tissue = sim.tissue.as_mut().expect("tissue");
        tissue
            .move_object(k, surface_at(travel))
            .unwrap_or_else(|e| panic!("{e}"));
        let start = Instant::now();
        sim.step(dt, &options);
        wall += start.elapsed().as_secs_f64();
        if step % every == 0 {
            let tissue = sim.tissue.as_ref().expect("tissue");
            let pose = pose_of(&sim.poses, tissue.parts[pad].bone);
            let part = &tissue.parts[pad];
            samples.push(
                part.mesh
                    .positions
                    .iter()
                    .map(|&p| pose.transform_point(p))
                    .collect(),
            );
        }
    }
    (samples, wall * 1e6 / steps as f64)
}

/// RMS and largest node distance (mm) between two runs' samples.
pub fn error(a: &[Vec<DVec3>], b: &[Vec<DVec3>]) -> (f64, f64) {
    let (mut sum, mut n, mut max) = (0.0, 0usize, 0.0f64);
    for (x, y) in a.iter().zip(b) {
        for (p, q) in x.iter().zip(y) {
            let d = p.distance(*q);
            sum += d * d;
            n += 1;
            max = max.max(d);
        }
    }
    ((sum / n.max(1) as f64).sqrt() * 1e3, max * 1e3)
}
