//! Tendon forces for grasping dropped objects, shared by `tests/avian.rs` and
//! `examples/grasp.rs` (`#[path]`-included).
#![allow(dead_code)]

use bevy_hand::prelude::*;

/// The four fingers.
const FINGERS: [Digit; 4] = [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little];

/// A light cup: the fingers half-curled (FDP 1.5, FDS 1, extensor 0.5 N) over 0.3 s.
pub fn cup() -> TendonForces {
    let mut f = TendonForces::default().with_transition(0.3);
    for d in FINGERS {
        f = f
            .with(d, TendonKind::Ext, 0.5)
            .with(d, TendonKind::Fdp, 1.5)
            .with(d, TendonKind::Fds, 1.0);
    }
    f
}

/// A power grasp over 0.4 s: the fingers' flexors (FDP 8, FDS 5, extensor 1 N), the thumb's
/// FPL 4 N against EPL 1.5 N.
pub fn power_grasp() -> TendonForces {
    let mut f = TendonForces::default()
        .with(Digit::Thumb, TendonKind::Fpl, 4.0)
        .with(Digit::Thumb, TendonKind::Epl, 1.5)
        .with_transition(0.4);
    for d in FINGERS {
        f = f
            .with(d, TendonKind::Ext, 1.0)
            .with(d, TendonKind::Fdp, 8.0)
            .with(d, TendonKind::Fds, 5.0);
    }
    f
}
