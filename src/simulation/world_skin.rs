//! The skins of a [`HandWorld`]'s hands: each placed, in its hand's frame, over its bones and
//! its part of the shared tissue, exactly as a lone hand's skin is placed over its own.

use std::sync::Arc;

use bevy_platform::time::Instant;

use crate::skeleton::bone_layout;
use crate::skin::{SkinConfig, SkinSurface, SkinTemplate};
use crate::tissue::TissueSystem;

use super::{HandWorld, WorldError};

/// One hand's skin in a world, and the hand's tissue in its own layout for it to follow: the
/// same parts as its slot of the shared tissue, their nodes copied from there every step.
pub(super) struct WorldSkin {
    pub(super) skin: SkinSurface,
    own: TissueSystem,
}

impl HandWorld {
    /// Gives hand `hand` a skin built from `config` (or takes it away with `None`), anchored
    /// over its tissue and placed at its current pose. An unknown hand or a config that does
    /// not build is an error naming it, and the hand keeps the skin it had.
    pub fn set_skin(&mut self, hand: usize, config: Option<&SkinConfig>) -> Result<(), WorldError> {
        let model = &self.hands.get(hand).ok_or(WorldError::NoHand(hand))?.model;
        let skin = match config {
            Some(config) => {
                let template = SkinTemplate::build(model, config).map_err(WorldError::Skin)?;
                let own = TissueSystem::for_hand(model, &bone_layout(model), &self.config);
                let mut skin = Arc::new(template).instance();
                skin.bind_tissue(&own);
                Some(WorldSkin { skin, own })
            }
            None => None,
        };
        self.skins.resize_with(self.hands.len(), || None);
        self.skins[hand] = skin;
        self.place_skin(hand);
        Ok(())
    }

    /// Hand `hand`'s skin, in its hand frame (carry it into the world by
    /// [`root`](Self::root)); `None` without one.
    pub fn skin(&self, hand: usize) -> Option<&SkinSurface> {
        self.skins.get(hand)?.as_ref().map(|s| &s.skin)
    }

    /// Places hand `hand`'s skin over its bones and its part of the shared tissue, and notes
    /// what it cost in the hand's [`report`](super::HandSimulation::report).
    pub(super) fn place_skin(&mut self, hand: usize) {
        let (Some(Some(world_skin)), Some(slot), Some(sim)) = (
            self.skins.get_mut(hand),
            self.slots.get(hand),
            self.hands.get_mut(hand),
        ) else {
            return;
        };
        let start = Instant::now();
        let shared = &self.tissue.parts[slot.parts.clone()];
        for (own, part) in world_skin.own.parts.iter_mut().zip(shared) {
            // The same mesh in the same bone frame: only the deformed positions differ.
            own.mesh.positions.copy_from_slice(&part.mesh.positions);
        }
        world_skin.skin.update(&sim.poses, Some(&world_skin.own));
        sim.report.timings.skin_us = start.elapsed().as_secs_f64() * 1e6;
    }
}
