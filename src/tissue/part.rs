//! One tissue mesh riding on its bone, with the state a step keeps for it.

use glam::DVec3;

use crate::skeleton::BoneId;

use super::TissueStepOptions;
use super::constraint::NodeConstraint;
use super::mesh::{Spring, TissueMesh};
use super::volume::{VolumeWorkspace, projection_pressure, restore_volume_and_velocity};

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
    /// A free soft body ([`TissueSystem::add_soft_body`](super::TissueSystem::add_soft_body)),
    /// not the hand's tissue: the skin does not anchor on it.
    pub free: bool,
    /// How each node is held this substep: attached, or resting on another surface.
    pub constraints: Vec<NodeConstraint>,
    /// The force each contact took in the mesh's last integration (N, bone frame), zero on
    /// nodes not in contact: the reaction along the contact normal plus friction.
    pub contact_forces: Vec<DVec3>,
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
    /// Spring forces on its nodes for the pinned contacts' release test (N, bone frame).
    pub(crate) hold_forces: Vec<DVec3>,
    /// `hold_forces` are those of the current state.
    pub(crate) hold_forces_fresh: bool,
    /// Scratch: the surface nodes the volume projection may move.
    movable: Vec<bool>,
    /// Each node's stiffness bound (N/m): the sum of its springs' stiffnesses when the part
    /// was built, the stiffest a contact on it can push back.
    pub(crate) node_stiffness: Vec<f64>,
    /// Each node's damping (N·s/m): the sum of its springs' damping coefficients.
    pub(crate) node_damping: Vec<f64>,
    /// Per node, whether the active set of its last integration freed its contact (it
    /// pulled): the solve without it reads its force as zero, which says nothing of it.
    pub(crate) freed: Vec<bool>,
}

/// The sum over the springs at each node of `mesh` of `value`.
fn node_sums(mesh: &TissueMesh, value: impl Fn(&Spring) -> f64) -> Vec<f64> {
    let mut out = vec![0.0; mesh.node_count()];
    for s in &mesh.springs {
        for node in [s.a, s.b] {
            if let Some(k) = out.get_mut(node as usize) {
                *k += value(s);
            }
        }
    }
    out
}

impl TissuePart {
    pub(crate) fn new(bone: Option<usize>, id: Option<BoneId>, mesh: TissueMesh) -> Self {
        let mut part = Self {
            bone,
            id,
            sleeping: true,
            free: false,
            constraints: Vec::new(),
            contact_forces: vec![DVec3::ZERO; mesh.node_count()],
            start: Vec::new(),
            last_displacement: 0.0,
            integrated_to: 0.0,
            dent: 0.0,
            pushed: 0.0,
            hold_forces: Vec::new(),
            freed: Vec::new(),
            hold_forces_fresh: false,
            movable: Vec::new(),
            node_stiffness: node_sums(&mesh, |s| s.stiffness),
            node_damping: node_sums(&mesh, |s| s.damping),
            mesh,
        };
        part.attach_only();
        part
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
        self.restore_volume_moving(options, h, |_| false, ws);
        if h > 0.0 && self.constraints.iter().any(NodeConstraint::is_contact) {
            self.add_pressure_to_contacts(h, ws);
        }
    }

    /// [`Self::restore_free_volume`] without moving the surface nodes for which `held(i)`
    /// is true either, and without touching the velocities: the nodes just put on a rigid
    /// object's surface stay there while the rest of the mesh takes the volume back.
    pub(crate) fn restore_volume_holding(
        &mut self,
        options: &TissueStepOptions,
        held: impl Fn(usize) -> bool,
        ws: &mut VolumeWorkspace,
    ) {
        self.restore_volume_moving(options, 0.0, held, ws);
    }

    /// The projection of the free surface nodes that `held` does not hold.
    fn restore_volume_moving(
        &mut self,
        options: &TissueStepOptions,
        h: f64,
        held: impl Fn(usize) -> bool,
        ws: &mut VolumeWorkspace,
    ) {
        self.movable.clear();
        self.movable.extend(
            (0..self.mesh.surface_count).map(|i| self.constraints[i].is_free() && !held(i)),
        );
        restore_volume_and_velocity(
            &mut self.mesh,
            &self.movable,
            options.volume_tolerance,
            options.volume_passes,
            h,
            ws,
        );
    }

    /// The volume projection holds the tissue's incompressibility as a position constraint,
    /// with no force of its own: a contact patch carries the pressure it stands for
    /// ([`projection_pressure`]), p·∂V/∂xᵢ on each contact node, besides the springs.
    fn add_pressure_to_contacts(&mut self, h: f64, ws: &mut VolumeWorkspace) {
        let p = projection_pressure(&self.mesh, h, ws);
        if p == 0.0 {
            return;
        }
        // `projection_pressure` left ∂V/∂xᵢ in the workspace's gradient.
        let gradient = ws.gradient();
        let count = self.mesh.surface_count;
        for (i, g) in gradient.iter().enumerate().take(count) {
            if self.constraints[i].is_contact() {
                // The contact pushes back against the pressure pushing the node out.
                self.contact_forces[i] -= *g * p;
            }
        }
    }

    /// The net force its contacts exerted on it in its last integration (N, bone frame).
    pub fn net_contact_force(&self) -> DVec3 {
        self.contact_forces
            .iter()
            .zip(&self.constraints)
            .filter(|(_, c)| c.is_contact())
            .map(|(f, _)| *f)
            .sum()
    }

    /// Frees every contact whose last force pulled (the active set of the constrained
    /// solve) and marks it in [`freed`](Self::freed): the solve without it writes its force
    /// as zero, so the objects' contacts read the mark to let it go. Whether any was freed.
    pub(crate) fn release_pulling_contacts(&mut self) -> bool {
        let mut released = false;
        self.freed.resize(self.constraints.len(), false);
        for ((c, f), freed) in self
            .constraints
            .iter_mut()
            .zip(&self.contact_forces)
            .zip(&mut self.freed)
        {
            if c.pulls(*f) {
                *c = NodeConstraint::Free;
                *freed = true;
                released = true;
            }
        }
        released
    }

    /// Whether the active set of the last integration freed node `i`'s contact.
    pub(crate) fn was_freed(&self, i: usize) -> bool {
        self.freed.get(i).copied().unwrap_or(false)
    }

    /// Resets the constraints to the attachment alone: every contact is decided afresh.
    pub(crate) fn attach_only(&mut self) {
        // The mesh may have been replaced since the last step.
        self.contact_forces
            .resize(self.mesh.node_count(), DVec3::ZERO);
        self.constraints.clear();
        self.constraints.extend(
            self.mesh
                .attached
                .iter()
                .map(|&a| NodeConstraint::attachment(a)),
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
