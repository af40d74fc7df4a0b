//! What a tissue system measures of itself: its size, energy and deepest dent, and the
//! statistics of a step at rest.

use crate::skeleton::BonePose;

use super::config::TissueStepStats;
use super::system::TissueSystem;

impl TissueSystem {
    /// Total nodes.
    pub fn node_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.node_count()).sum()
    }

    /// Total springs.
    pub fn spring_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.springs.len()).sum()
    }

    /// Mechanical energy of all tissue relative to its bones (J): kinetic energy of the node
    /// velocities in the bone frames plus the potential energy of the springs.
    pub fn energy(&self) -> f64 {
        let mut e = 0.0;
        for part in &self.parts {
            let m = &part.mesh;
            for (v, &mass) in m.velocities.iter().zip(&m.masses) {
                e += 0.5 * mass * v.length_squared();
            }
            for s in &m.springs {
                let l = m.positions[s.a as usize].distance(m.positions[s.b as usize]);
                e += 0.5 * s.stiffness * (l - s.rest_length).powi(2);
            }
        }
        e
    }

    /// The deepest dent in the tissue (m): the largest distance of a surface node from its
    /// rest place on its bone. The pulps' compression where they press on something.
    pub fn deepest_dent(&self) -> f64 {
        self.parts
            .iter()
            .filter(|p| !p.free)
            .flat_map(|p| {
                let m = &p.mesh;
                m.positions[..m.surface_count]
                    .iter()
                    .zip(&m.rest)
                    .map(|(x, r)| x.distance(*r))
            })
            .fold(0.0, f64::max)
    }

    /// Nodes held in contact now, over every mesh.
    pub(super) fn held_contacts(&self) -> usize {
        self.parts
            .iter()
            .map(|p| p.constraints.iter().filter(|c| c.is_contact()).count())
            .sum()
    }

    /// The statistics of a step [`at_rest`](Self::at_rest): no collision pass ran, so no
    /// substep; the meshes as the last step left them, and so the loads on the objects.
    pub(super) fn rest_stats(&mut self, poses: &[BonePose]) -> TissueStepStats {
        for part in &mut self.parts {
            part.last_displacement = 0.0;
        }
        // Summed afresh: the bones' push is added on top after each step.
        self.sum_object_loads(poses);
        TissueStepStats {
            object_contacts: self.collision.object_loads.iter().map(|o| o.contacts).sum(),
            held_contacts: self.held_contacts(),
            max_contact_force: self
                .parts
                .iter()
                .map(|p| p.net_contact_force().length())
                .fold(0.0, f64::max),
            max_volume_error: self
                .parts
                .iter()
                .map(|p| p.mesh.volume_error())
                .fold(0.0, f64::max),
            ..Default::default()
        }
    }
}
