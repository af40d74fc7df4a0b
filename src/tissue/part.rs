//! One tissue mesh riding on its bone, with the state a step keeps for it.

use glam::DVec3;

use crate::skeleton::BoneId;

use super::TissueStepOptions;
use super::mesh::TissueMesh;
use super::volume::{VolumeWorkspace, restore_volume_and_velocity};

/// One mesh and the bone it rides on.
pub struct TissuePart {
    /// The bone it is attached to, or `None` for the palm (the hand frame itself).
    pub bone: Option<usize>,
    /// Which bone, for display.
    pub id: Option<BoneId>,
    /// The mesh, in the bone frame.
    pub mesh: TissueMesh,
    /// Skips integration while nothing touches it and it is at rest.
    pub sleeping: bool,
    /// Nodes held this step: attached, or on a contact plane.
    pub pinned: Vec<bool>,
    /// Positions at the start of the step, for the displacement bound (m).
    pub(crate) start: Vec<DVec3>,
    /// Largest node displacement in the bone frame over the last step (m).
    pub last_displacement: f64,
    /// Fraction of the current step the mesh has been integrated to.
    pub(crate) integrated_to: f64,
    /// Largest move of a node by a contact projection since the mesh was last integrated (m).
    pub(crate) dent: f64,
    /// Farthest push of a node by the last resolution (m).
    pub(crate) pushed: f64,
    /// Spring forces on its nodes for the contact release test (N, bone frame).
    pub(crate) hold_forces: Vec<DVec3>,
    /// `hold_forces` are those of the current state.
    pub(crate) hold_forces_fresh: bool,
    /// Scratch: the surface nodes the volume projection may move.
    movable: Vec<bool>,
}

impl TissuePart {
    pub(crate) fn new(bone: Option<usize>, id: Option<BoneId>, mesh: TissueMesh) -> Self {
        Self {
            bone,
            id,
            sleeping: true,
            pinned: mesh.attached.clone(),
            start: Vec::new(),
            last_displacement: 0.0,
            integrated_to: 0.0,
            dent: 0.0,
            pushed: 0.0,
            hold_forces: Vec::new(),
            hold_forces_fresh: false,
            movable: Vec::new(),
            mesh,
        }
    }

    /// Projects the volume back to V₀ moving only the free surface nodes (not attached, not
    /// held on a contact plane), as the paper prescribes.
    /// `h` (s) is the integration step the projection corrects, or 0 to leave the velocities.
    pub(crate) fn restore_free_volume(
        &mut self,
        options: &TissueStepOptions,
        h: f64,
        ws: &mut VolumeWorkspace,
    ) {
        self.movable.clear();
        self.movable
            .extend((0..self.mesh.surface_count).map(|i| !self.pinned[i]));
        restore_volume_and_velocity(
            &mut self.mesh,
            &self.movable,
            options.volume_tolerance,
            options.volume_passes,
            h,
            ws,
        );
    }

    /// Re-asserts the attachment: a contact may have pushed an attached node last step.
    pub(crate) fn reattach(&mut self) {
        for (i, &a) in self.mesh.attached.iter().enumerate() {
            if a && self.mesh.positions[i] != self.mesh.rest[i] {
                self.mesh.positions[i] = self.mesh.rest[i];
                self.sleeping = false;
            }
        }
    }
}
