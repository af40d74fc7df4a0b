//! The rest shapes of the tissue meshes: an ellipsoid pulp under every phalanx and a palm pad,
//! sized from the hand model.

use glam::DVec3;

use super::TissueConfig;
use super::mesh::EllipsoidSpec;
use crate::anatomy::HandModel;
use crate::skeleton::{
    BoneId, PAD_ALONG, PULP_CENTRE, PULP_HALF_HEIGHT, PULP_HALF_LENGTH, SIDE_DEPTH,
};

fn pulp_spec(length: f64, radius: f64, distal: bool, level: usize) -> EllipsoidSpec {
    // The distal pulp is the one the pinch planner's pads are on (`skeleton::opposition`).
    let half = if distal { PULP_HALF_LENGTH } else { 0.48 } * length;
    let along = if distal { PAD_ALONG } else { 0.5 };
    EllipsoidSpec {
        centre: DVec3::new(along * length, -PULP_CENTRE * radius, 0.0),
        radii: DVec3::new(half, PULP_HALF_HEIGHT * radius, SIDE_DEPTH * radius),
        rings: 3 * level,
        segments: 6 * level,
        attach_above_y: -0.5 * radius,
    }
}

/// The palm pad of the generic hand (m, hand frame), stretched by `size`
/// ([`HandModel::size_relative_to_generic`]).
fn palm_spec(level: usize, size: DVec3) -> EllipsoidSpec {
    EllipsoidSpec {
        centre: DVec3::new(0.063, -0.0105, 0.004) * size,
        radii: DVec3::new(0.032, 0.0075, 0.030) * size,
        rings: 6 * level,
        segments: 11 * level,
        attach_above_y: -0.0075 * size.y,
    }
}

/// The rest shape of one tissue mesh, before any mirroring.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TissueShape {
    /// The bone it rides on ([`crate::skeleton::bone_layout`] index), `None` for the palm.
    pub bone: Option<usize>,
    /// Which bone, for display.
    pub id: Option<BoneId>,
    /// Its ellipsoid in the bone frame of a right hand (m).
    pub spec: EllipsoidSpec,
}

/// The tissue meshes `config` asks for, in the order [`TissueSystem::for_hand`](super::TissueSystem::for_hand) builds them:
/// the phalanx pulps of the enabled digits, then the palm pad. Shapes are for a right hand; a
/// left hand mirrors them through the bone frame's XY plane.
pub fn tissue_shapes(
    model: &HandModel,
    layout: &[BoneId],
    config: &TissueConfig,
) -> Vec<TissueShape> {
    let level = config.resolution.max(1);
    let mut shapes = Vec::new();
    for (index, &id) in layout.iter().enumerate() {
        if let BoneId::Phalanx(digit, s) = id
            && config.digits[digit.index()]
        {
            let d = model.digit(digit);
            let seg = &d.phalanges[s];
            shapes.push(TissueShape {
                bone: Some(index),
                id: Some(id),
                spec: pulp_spec(seg.length, seg.radius, s + 1 == d.phalanges.len(), level),
            });
        }
    }
    if config.palm {
        shapes.push(TissueShape {
            bone: None,
            id: None,
            spec: palm_spec(level, model.size_relative_to_generic()),
        });
    }
    shapes
}
