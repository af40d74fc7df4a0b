//! Collision substeps: how many a step needs so that no surface node moves more than a layer
//! thickness relative to what it can touch between two, under each collision schedule.

use crate::collision::MAX_COLLISION_SUBSTEPS;
use crate::skeleton::{BonePose, pose_of};

use super::system::TissueSystem;

/// Sweep samples per step: the relative path of a node is measured on this many chords.
const SWEEP_SAMPLES: usize = 4;

impl TissueSystem {
    /// Collision substeps for a step from `previous` to `poses`, from the sweep of the surface
    /// pairs ([`Collision::sweep`](crate::collision::Collision::sweep)): so that no surface node moves more than a layer thickness
    /// relative to a surface it can reach in one, counting the bones' motion and, for an
    /// awake mesh, the last step's deformation.
    pub fn collision_substeps(&mut self, previous: &[BonePose], poses: &[BonePose]) -> u32 {
        let mut samples = std::mem::take(&mut self.scratch.sweep_samples);
        samples.resize_with(SWEEP_SAMPLES + 1, Vec::new);
        for (k, sample) in samples.iter_mut().enumerate() {
            self.interpolate(
                previous,
                poses,
                k as f64 / SWEEP_SAMPLES as f64,
                true,
                sample,
            );
        }
        self.scratch.margins.clear();
        self.scratch.margins.extend(self.parts.iter().map(|p| {
            // Deformation this step is bounded by the last step's: tissue moves smoothly at
            // the scale of a step, its fast modes only jitter in place.
            if p.sleeping { 0.0 } else { p.last_displacement }
        }));
        let substeps = self.collision.sweep(&samples, &self.scratch.margins);
        self.scratch.sweep_samples = samples;
        substeps
    }

    /// Collision substeps of the [`CollisionSchedule::Global`](super::CollisionSchedule::Global) schedule: so that no surface
    /// node moves more than its layer thickness in one, counting its bone's rigid motion and,
    /// for an awake mesh, the last step's deformation.
    pub fn rigid_substeps(&self, previous: &[BonePose], poses: &[BonePose]) -> u32 {
        let mut ratio: f64 = 1.0;
        for (part, surface) in self.parts.iter().zip(&self.collision.surfaces) {
            let (a, b) = (pose_of(previous, part.bone), pose_of(poses, part.bone));
            let layer = &surface.layer;
            let reach = layer.bounds.0.length().max(layer.bounds.1.length());
            let angle = a.turn_to(&b);
            let rigid = (b.translation - a.translation).length() + angle * reach;
            let deform = if part.sleeping {
                0.0
            } else {
                part.last_displacement
            };
            ratio = ratio.max((rigid + deform) / layer.thickness);
        }
        (ratio.ceil() as u32).clamp(1, MAX_COLLISION_SUBSTEPS)
    }

    /// Collision substeps for the objects' motion: none moves more than the thinnest layer
    /// in one.
    pub(super) fn object_substeps(&self) -> u32 {
        let travel = self.object_travel();
        if travel <= 0.0 {
            return 1;
        }
        let thinnest = self
            .collision
            .surfaces
            .iter()
            .map(|s| s.layer.thickness)
            .fold(f64::INFINITY, f64::min);
        ((travel / thinnest).ceil() as u32).clamp(1, MAX_COLLISION_SUBSTEPS)
    }
}
