//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod app;

use bevy_hand::tissue::{EllipsoidSpec, TissueMaterial, TissueMesh};
use glam::DVec3;

/// A pulp-sized test mesh (20 × 12 × 14 mm, resolution 1, attached above y = 3 mm) of the
/// default material with the given bulk modulus (Pa).
pub fn test_pulp(bulk_modulus: f64) -> TissueMesh {
    let spec = EllipsoidSpec {
        centre: DVec3::ZERO,
        radii: DVec3::new(0.01, 0.006, 0.007),
        rings: 3,
        segments: 6,
        attach_above_y: 0.003,
    };
    let material = TissueMaterial {
        bulk_modulus,
        ..Default::default()
    };
    TissueMesh::ellipsoid(&spec, &material)
}

/// A small deterministic generator (xorshift64*), so tests need no RNG crate and are repeatable.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

/// The lowest point (hand frame, m along Y) of the tissue surface of `sim` beyond `x` (m along
/// X): where an object brought up from the palmar side first meets it.
pub fn lowest_surface_y(sim: &bevy_hand::simulation::HandSimulation, x: f64) -> f64 {
    sim.tissue.as_ref().map_or(f64::INFINITY, |tissue| {
        tissue
            .parts
            .iter()
            .flat_map(|p| {
                let pose = p.bone.map_or(Default::default(), |b| sim.poses[b]);
                p.mesh.positions[..p.mesh.surface_count]
                    .iter()
                    .map(move |q| bevy_hand::skeleton::BonePose::transform_point(&pose, *q))
            })
            .filter(|q| q.x > x)
            .map(|q| q.y)
            .fold(f64::INFINITY, f64::min)
    })
}
