//! Tendon forces for the avian tests' grasps and pinches, set by hand or found by the
//! opposition search (`#[path]`-included by `tests/avian.rs`): the fixed forces those tests
//! check the coupling under, apart from what `Grasp` would do.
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

/// Thumb (FPL, EPL, EPB, OP) and index (INL, FDP, FDS) forces (N), over `transition` (s).
fn thumb_and_index(thumb: [f64; 4], [inl, fdp, fds]: [f64; 3], transition: f64) -> TendonForces {
    thumb_and_index_all(thumb, [0.0, inl, 0.0, fdp, fds], transition)
}

/// The tip pinch of `assets/scenarios/objects/tip_pinch_cube.ron` (`cargo run --example
/// opposition`'s, its contacts rolled over the pulps by up to `PINCH_ROLL`): the forces that
/// close the thumb and index pulps onto a 20 mm cube with no grip, over 0.4 s.
pub fn tip_pinch_close() -> TendonForces {
    thumb_and_index_all(
        [7.081, 10.901, 0.0, 5.033],
        [7.941, 0.0, 2.793, 6.332, 1.218],
        0.4,
    )
}

/// The same pinch pressing the cube with 2 N per digit, over 0.3 s.
pub fn tip_pinch_grip() -> TendonForces {
    thumb_and_index_all(
        [30.113, 34.596, 0.0, 22.232],
        [1.753, 0.0, 0.0, 4.158, 4.647],
        0.3,
    )
}

/// Where the tip pinch holds its cube in the hand frame: centre (m) and rotation (the
/// scenario's rotation vector, rad).
pub const TIP_PINCH_CUBE: ([f32; 3], [f32; 3]) =
    ([0.1196, -0.0511, -0.0347], [1.3498, 1.6016, -1.8763]);

/// Thumb (FPL, EPL, EPB, OP) and index (EXT, INL, INR, FDP, FDS) forces (N), over
/// `transition` (s).
fn thumb_and_index_all(thumb: [f64; 4], index: [f64; 5], transition: f64) -> TendonForces {
    let mut f = TendonForces::default().with_transition(transition);
    for (kind, n) in [
        TendonKind::Fpl,
        TendonKind::Epl,
        TendonKind::Epb,
        TendonKind::Op,
    ]
    .into_iter()
    .zip(thumb)
    {
        f = f.with(Digit::Thumb, kind, n);
    }
    for (kind, n) in [
        TendonKind::Ext,
        TendonKind::Inl,
        TendonKind::Inr,
        TendonKind::Fdp,
        TendonKind::Fds,
    ]
    .into_iter()
    .zip(index)
    {
        f = f.with(Digit::Index, kind, n);
    }
    f
}

/// The lateral ("key") pinch of `assets/scenarios/objects/lateral_pinch_cube.ron` (`cargo
/// run --example opposition`'s): the thumb's pad closing onto a 20 mm cube on the radial
/// side of the index's middle phalanx with no grip, over 0.4 s.
pub fn lateral_pinch_close() -> TendonForces {
    thumb_and_index_all(
        [9.924, 10.216, 4.310, 3.129],
        [0.304, 0.0, 0.535, 1.998, 2.333],
        0.4,
    )
}

/// The same pinch pressing the cube with 2 N per digit, over 0.3 s.
pub fn lateral_pinch_grip() -> TendonForces {
    thumb_and_index_all(
        [49.677, 52.838, 10.899, 27.298],
        [0.139, 0.457, 0.0, 1.886, 2.349],
        0.3,
    )
}

/// Where the lateral pinch holds its cube in the hand frame: centre (m) and rotation (rad).
pub const LATERAL_PINCH_CUBE: ([f32; 3], [f32; 3]) =
    ([0.1063, -0.0449, -0.0400], [-2.4007, -1.6615, 2.5808]);

/// Joint targets that bring the thumb and index to the lateral pinch's pose
/// (`skeleton::opposition_at`, as `cargo run --example opposition` finds it) over 0.4 s: the
/// pinch closed by position rather than by force.
pub fn lateral_pinch_targets() -> JointTargets {
    use bevy_hand::skeleton::{OppositionGoal, OppositionSite, TargetAngles, opposition_at};
    let model = HandModel::generic();
    let prefer = index_bent([60.0, 70.0, 30.0]);
    let goal = OppositionGoal {
        finger: Digit::Index,
        site: OppositionSite::RadialSide,
        gap: 0.02,
        prefer: Some(prefer),
        roll: 0.0,
    };
    let found = opposition_at(&model, &goal).expect("the generic hand has a thumb");
    let mut angles = TargetAngles::default();
    for digit in [Digit::Thumb, Digit::Index] {
        for dof in &model.digit(digit).dofs {
            angles.set(
                digit,
                dof.kind,
                Some(found.angles[digit.index()][dof.kind.index()]),
            );
        }
    }
    JointTargets {
        angles,
        transition: 0.4,
    }
}

/// Angles (rad) with only the index bent: its MCP, PIP and DIP flexion `degrees`, the pose an
/// opposition search prefers.
pub fn index_bent(degrees: [f64; 3]) -> bevy_hand::skeleton::AngleTable {
    let mut angles = bevy_hand::skeleton::AngleTable::default();
    for (kind, d) in [DofKind::McpFlexion, DofKind::Pip, DofKind::Dip]
        .into_iter()
        .zip(degrees)
    {
        angles[Digit::Index.index()][kind.index()] = d.to_radians();
    }
    angles
}
