//! The tissue of several hands in one system, so that they touch each other through the same
//! contact that lets one hand's fingers touch: each hand's pulps rest on the other's surfaces
//! as on a neighbouring finger's, and the reaction stage gives each hand its side of every
//! contact.
//!
//! The system's frame is the world's. Its pose list holds, per hand, first the hand's own
//! frame in the world (its palm rides on it, and its bones on the hand frame take it as their
//! parent, so a moving hand's bones are interpolated joint by joint as in one hand), then the
//! hand's bones in [`bone_layout`] order, each posed in the world.

use std::ops::Range;

use crate::anatomy::HandModel;
use crate::collision::Collision;
use crate::skeleton::{BonePose, bone_layout, parent_index};

use super::config::TissueConfig;
use super::system::TissueSystem;

/// Where one hand sits in a [`TissueSystem`] of several hands.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HandSlot {
    /// Index in the system's pose list of the hand's own frame.
    pub root: usize,
    /// Its bones in the pose list: its bone `b` ([`bone_layout`] order) is at `root + 1 + b`.
    pub bones: Range<usize>,
    /// Its tissue parts in [`TissueSystem::parts`].
    pub parts: Range<usize>,
}

impl HandSlot {
    /// Writes the hand's poses into the system's pose list `out`: `root`, its frame in the
    /// world, then `poses` (its bones in its own frame) carried into the world.
    pub fn place(&self, root: &BonePose, poses: &[BonePose], out: &mut [BonePose]) {
        if let Some(slot) = out.get_mut(self.root) {
            *slot = *root;
        }
        // A list too short for the slot takes what fits.
        let end = self.bones.end.min(out.len());
        let start = self.bones.start.min(end);
        for (slot, pose) in out[start..end].iter_mut().zip(poses) {
            *slot = root.then(pose);
        }
    }
}

impl TissueSystem {
    /// The tissue of every hand in `hands`, each with its own config, in one system whose
    /// frame is the world's. Its pose list holds, per hand, the hand's frame in the world
    /// ([`HandSlot::root`]: its palm rides on it, and its bones on the hand frame take it as
    /// their parent) and then its bones ([`HandSlot::bones`]), so that each hand's pulps rest
    /// on the others' surfaces as on its own fingers'. Returns the system and each hand's slot,
    /// in the order given. [`crate::simulation::HandWorld`] steps such a system.
    pub fn for_hands(hands: &[(&HandModel, &TissueConfig)]) -> (Self, Vec<HandSlot>) {
        let mut parts = Vec::new();
        let mut surfaces = Vec::new();
        let mut capsules = Vec::new();
        let mut parents = Vec::new();
        let mut slots = Vec::new();
        for (model, config) in hands {
            let layout = bone_layout(model);
            let root = parents.len();
            let first = root + 1;
            let on_hand = |bone: Option<usize>| Some(bone.map_or(root, |b| first + b));
            let one = TissueSystem::for_hand(model, &layout, config);
            let start = parts.len();
            for mut part in one.parts {
                part.bone = on_hand(part.bone);
                parts.push(part);
            }
            for mut surface in one.collision.surfaces {
                surface.bone = on_hand(surface.bone);
                surfaces.push(surface);
            }
            capsules.extend(
                one.collision
                    .bones
                    .into_iter()
                    .map(|(b, capsule)| (first + b, capsule)),
            );
            parents.push(None);
            parents.extend(layout.iter().map(|id| on_hand(parent_index(&layout, *id))));
            slots.push(HandSlot {
                root,
                bones: first..first + layout.len(),
                parts: start..parts.len(),
            });
        }
        let mut collision = Collision::new(surfaces);
        collision.bones = capsules;
        (Self::assembled(parts, collision, parents), slots)
    }
}
