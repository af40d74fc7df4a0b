//! The two collision schedules, each rule answered in one place: how far a projection pushes,
//! how the bones move between substeps, which pairs a substep tests and which surfaces it
//! syncs, when the next integration ends, and what deforms after each substep. The step
//! ([`TissueSystem::step`](super::TissueSystem::step)) asks these and branches nowhere else
//! but on the substep count.

use crate::collision::Collision;

use super::config::CollisionSchedule;

/// Pushes out of the other surface's prisms per projection under the swept schedule: one
/// left single nodes 0.03–0.25 mm deep in sheared layers beside a joint on the suite.
const SWEPT_PUSH_OUT_TRIES: usize = 8;

/// What deforms after a substep's collision.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Deformation {
    /// Every awake mesh, over the substep.
    Substep,
    /// The meshes the projections dented by more than their layer thickness, up to now.
    Dented,
    /// Every awake mesh, up to the step's end, once.
    ToEnd,
}

impl CollisionSchedule {
    /// Most pushes out of the other surface's prisms for one node in one projection.
    pub(super) fn push_out_tries(self) -> usize {
        match self {
            CollisionSchedule::Global => 1,
            CollisionSchedule::Swept => SWEPT_PUSH_OUT_TRIES,
        }
    }

    /// Whether the bones are interpolated joint by joint between substeps (else each bone's
    /// hand-frame pose on its own).
    pub(super) fn by_joint(self) -> bool {
        self == CollisionSchedule::Swept
    }

    /// Selects the surface pairs collision tests at substep `s` of `substeps`.
    pub(super) fn select(self, collision: &mut Collision, s: u32, substeps: u32) {
        match self {
            CollisionSchedule::Global => collision.select_all(),
            CollisionSchedule::Swept => collision.select_due(s, substeps),
        }
    }

    /// Whether a substep syncs only the surfaces it tests and reuses a pinned-contact mesh's
    /// spring forces between integrations (between them only projections move its nodes).
    pub(super) fn lazy(self) -> bool {
        self == CollisionSchedule::Swept
    }

    /// The integration that follows the collision at fraction `t` of a step of `dt` (s) in
    /// `substeps`: the fraction it ends at and its length (s). Objects hold their nodes to
    /// where they will be then.
    pub(super) fn next_integration(self, t: f64, dt: f64, substeps: u32) -> (f64, f64) {
        let n = substeps as f64;
        match self {
            CollisionSchedule::Global => (t + 1.0 / n, dt / n),
            CollisionSchedule::Swept => (1.0, (1.0 - t).max(1.0 / n) * dt),
        }
    }

    /// What deforms after the collision of substep `s` of `substeps`.
    pub(super) fn deformation(self, s: u32, substeps: u32) -> Deformation {
        match self {
            CollisionSchedule::Global => Deformation::Substep,
            CollisionSchedule::Swept if s < substeps => Deformation::Dented,
            CollisionSchedule::Swept => Deformation::ToEnd,
        }
    }
}
