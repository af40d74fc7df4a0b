//! Where a bone sticks to an object through the pulp: which barrier pushes, and its anchor.

use glam::DVec3;

/// Which barrier pushes: the hand, the digit, its phalanx and the sample along it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BoneSite {
    /// The hand among a world's ([`crate::simulation::HandWorld`]); 0 for a hand alone.
    pub hand: u8,
    /// `Digit::index`.
    pub digit: u8,
    /// The phalanx (0 = proximal).
    pub segment: u8,
    /// The sample along the phalanx's axis.
    pub sample: u8,
}

/// A bone's stick on an object.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoneAnchor {
    pub(super) site: BoneSite,
    /// The anchor in the object's frame (m).
    pub(super) local: DVec3,
    /// Prunes since the bone last pushed.
    pub(super) idle: u8,
}
