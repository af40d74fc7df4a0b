//! The tissue step's reused buffers: nothing here outlives a step's meaning.

use crate::contact::ObjectAt;
use crate::skeleton::BonePose;

use super::deform::DeformScratch;

/// Buffers a [`TissueSystem`](super::TissueSystem) step reuses rather than allocates.
#[derive(Default)]
pub(crate) struct TissueScratch {
    /// The deformation stage's.
    pub(super) deform: DeformScratch,
    /// Bone poses of the current collision substep.
    pub(super) interpolated: Vec<BonePose>,
    /// Each scene object's pose at the substep and at the hold's end, and its swept box:
    /// taken once per substep, not once per node (`touch_objects`).
    pub(crate) object_poses: Vec<ObjectAt>,
    /// Bone poses at the sweep's sample times.
    pub(super) sweep_samples: Vec<Vec<BonePose>>,
    /// Per part, how far its nodes may deform this step (m), for the sweep.
    pub(super) margins: Vec<f64>,
}
