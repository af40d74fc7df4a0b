//! The grasp types a [`GraspControl`](super::GraspControl) closes, and the rule that picks
//! one for an object's size.

use glam::DVec3;

use crate::anatomy::Digit;
#[cfg(doc)]
use crate::skeleton::PoseLibrary;

/// The grasp types, each a pose of the built-in library and the digits that press.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, bevy_reflect::Reflect)]
pub enum GraspKind {
    /// All five digits around a ball ("power sphere").
    PowerSphere,
    /// The fingertips and the thumb around a ball ("precision sphere").
    PrecisionSphere,
    /// All five round a thick cylinder ("large diameter wrap").
    LargeDiameter,
    /// All five round a thin cylinder ("small diameter wrap").
    SmallDiameter,
    /// Thumb and index pads ("tip pinch").
    TipPinch,
    /// The thumb pad on the side of the index ("lateral pinch").
    LateralPinch,
    /// Thumb, index and middle tips ("tripod").
    Tripod,
    /// The four fingers curled under a handle, no thumb ("hook").
    Hook,
}

impl GraspKind {
    /// Every type.
    pub const ALL: [GraspKind; 8] = [
        GraspKind::PowerSphere,
        GraspKind::PrecisionSphere,
        GraspKind::LargeDiameter,
        GraspKind::SmallDiameter,
        GraspKind::TipPinch,
        GraspKind::LateralPinch,
        GraspKind::Tripod,
        GraspKind::Hook,
    ];

    /// Its pose's name in [`PoseLibrary::builtin`].
    pub fn pose_name(self) -> &'static str {
        match self {
            GraspKind::PowerSphere => "power sphere",
            GraspKind::PrecisionSphere => "precision sphere",
            GraspKind::LargeDiameter => "large diameter wrap",
            GraspKind::SmallDiameter => "small diameter wrap",
            GraspKind::TipPinch => "tip pinch",
            GraspKind::LateralPinch => "lateral pinch",
            GraspKind::Tripod => "tripod",
            GraspKind::Hook => "hook",
        }
    }

    /// The digits that press the object; the others hold the pose, out of the way.
    pub fn digits(self) -> &'static [Digit] {
        use Digit::*;
        match self {
            GraspKind::PowerSphere
            | GraspKind::PrecisionSphere
            | GraspKind::LargeDiameter
            | GraspKind::SmallDiameter => &[Thumb, Index, Middle, Ring, Little],
            GraspKind::TipPinch | GraspKind::LateralPinch => &[Thumb, Index],
            GraspKind::Tripod => &[Thumb, Index, Middle],
            GraspKind::Hook => &[Index, Middle, Ring, Little],
        }
    }

    /// The type for an object of box `size` (m, its full extents along its own axes), by
    /// these rules, first match: thinner than 8 mm with a side over 30 mm is a card (lateral
    /// pinch); no side over 25 mm is small (tip pinch); one side over twice the others is a
    /// bar, wrapped small up to 40 mm across and large above; otherwise a ball, held with the
    /// whole hand from 45 mm and by three digits below. A hook is never chosen: it is asked
    /// for.
    pub fn auto(size: DVec3) -> GraspKind {
        let mut s = [size.x.abs(), size.y.abs(), size.z.abs()];
        s.sort_by(f64::total_cmp);
        let [small, middle, large] = s;
        if small < 0.008 && large > 0.03 {
            GraspKind::LateralPinch
        } else if large <= 0.025 {
            GraspKind::TipPinch
        } else if large > 2.0 * middle {
            if middle <= 0.04 {
                GraspKind::SmallDiameter
            } else {
                GraspKind::LargeDiameter
            }
        } else if small >= 0.045 {
            GraspKind::PowerSphere
        } else {
            GraspKind::Tripod
        }
    }
}
