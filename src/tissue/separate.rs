//! The step's last stage: the nodes deformation and the volume projection moved into
//! another surface or an object are put back on it, so the step ends without
//! interpenetration.

use bevy_platform::time::Instant;

use crate::skeleton::BonePose;

use super::config::TissueStepOptions;
use super::system::TissueSystem;

/// Most rounds of volume restore and push off the objects at the end of a step.
const OBJECT_VOLUME_ROUNDS: usize = 4;

impl TissueSystem {
    /// Stage: deformation and the volume projection moved free nodes near a contact; project
    /// once more at the final `poses` so the step ends without interpenetration, the objects last.
    /// Returns the deepest penetration left (m) and the µs spent on objects.
    pub(super) fn separate(
        &mut self,
        poses: &[BonePose],
        options: &TissueStepOptions,
    ) -> (f64, f64) {
        let mut objects_us = 0.0;
        self.collision.select_all();
        self.sync(poses, true);
        let mut after = 0.0;
        for _ in 0..options.collision_passes.max(1) {
            let found = self.collision.detect(poses);
            after = found.deepest;
            if found.contacts == 0 {
                break;
            }
            self.resolve(poses, options.contact_model);
            // This projection answers the contact projection, not an integration step: it
            // changes no velocity.
            for part in self.parts.iter_mut().filter(|p| !p.sleeping) {
                part.restore_free_volume(options, 0.0, &mut self.scratch.deform.volume);
            }
            self.sync(poses, true);
            after = self.collision.detect(poses).deepest;
        }
        for _ in 0..options.collision_passes.max(1) {
            if after <= 0.0 {
                break;
            }
            // Last projections without volume correction: contacts win over volume.
            self.resolve(poses, options.contact_model);
            self.sync(poses, true);
            after = self.collision.detect(poses).deepest;
        }
        if self.touches_objects() {
            // Off the objects last, then measure what is left.
            let start = Instant::now();
            self.touch_objects(poses, 1.0, None);
            // The push off the objects takes volume from the meshes it dents (2.9e-3 in the
            // power grasp, 3.5e-2 in the wrap): give it back to those alone, with the nodes on
            // an object held where they are (moved out with the rest they went back in, and
            // the second push took 4.9e-3 again in the wrap), then push off once more. The
            // restore can move free nodes into the object too (a push that took 6.6e-2 of a
            // pulp in the wrap test): alternate until the volume holds.
            for _ in 0..OBJECT_VOLUME_ROUNDS {
                let mut restored = false;
                for (part, surface) in self.parts.iter_mut().zip(&self.collision.surfaces) {
                    let on_object =
                        (0..part.mesh.node_count()).any(|i| surface.resting_obstacle(i).is_some());
                    if on_object
                        && !part.sleeping
                        && part.mesh.volume_error() >= options.volume_tolerance
                    {
                        part.restore_volume_holding(
                            options,
                            |i| surface.resting_obstacle(i).is_some(),
                            &mut self.scratch.deform.volume,
                        );
                        restored = true;
                    }
                }
                if !restored {
                    break;
                }
                self.sync(poses, true);
                self.touch_objects(poses, 1.0, None);
            }
            after = after.max(self.touch_objects(poses, 1.0, None));
            self.sync(poses, true);
            objects_us += start.elapsed().as_secs_f64() * 1e6;
        }
        (after, objects_us)
    }
}
