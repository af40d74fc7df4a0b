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
