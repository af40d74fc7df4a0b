//! The light cup the avian examples' hand starts in (`#[path]`-included).

use bevy_hand::prelude::*;

/// The fingers half-curled (FDP 1.5, FDS 1, extensor 0.5 N) over 0.3 s, so that what is
/// dropped onto the palm stays in it.
pub fn cup() -> TendonForces {
    let mut f = TendonForces::default().with_transition(0.3);
    for d in [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little] {
        f = f
            .with(d, TendonKind::Ext, 0.5)
            .with(d, TendonKind::Fdp, 1.5)
            .with(d, TendonKind::Fds, 1.0);
    }
    f
}
