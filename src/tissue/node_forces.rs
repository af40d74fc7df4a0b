//! Forces from outside on single tissue nodes: a body the tissue simulation does not see
//! (another hand's contact, an engine's soft contact, a user's poke) pressing the tissue.
//! They move the nodes but are not the springs' push: what a contact node presses an object
//! or another mesh with stays its springs' force alone.

use glam::DVec3;

use super::system::TissueSystem;

/// Why forces on a part's nodes were refused; the part keeps the forces it had.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NodeForceError {
    /// No such tissue part.
    #[error("node forces: part {0} does not exist")]
    Part(usize),
    /// More forces than the part has nodes.
    #[error("node forces on part {part}: {given} forces for {nodes} nodes")]
    Count {
        /// The part.
        part: usize,
        /// How many forces were given.
        given: usize,
        /// How many nodes it has.
        nodes: usize,
    },
    /// A force that is not finite (N).
    #[error("node forces on part {part}: force[{node}] = {value:?} N is not finite")]
    NotFinite {
        /// The part.
        part: usize,
        /// The node.
        node: usize,
        /// The force (N).
        value: [f64; 3],
    },
}

impl TissueSystem {
    /// Sets the forces from outside on part `k`'s nodes (N, the part's bone frame):
    /// `forces[i]` acts on node `i`, the nodes past the slice take none; an empty slice
    /// takes them all away. A part whose forces change wakes. Bad input is an error that
    /// names it, and the part keeps the forces it had.
    pub fn set_node_forces(&mut self, k: usize, forces: &[DVec3]) -> Result<(), NodeForceError> {
        let part = self.parts.get_mut(k).ok_or(NodeForceError::Part(k))?;
        let nodes = part.mesh.node_count();
        if forces.len() > nodes {
            return Err(NodeForceError::Count {
                part: k,
                given: forces.len(),
                nodes,
            });
        }
        if let Some((node, f)) = forces.iter().enumerate().find(|(_, f)| !f.is_finite()) {
            return Err(NodeForceError::NotFinite {
                part: k,
                node,
                value: f.to_array(),
            });
        }
        let current = &part.mesh.node_forces;
        let same = |i: usize| {
            forces.get(i).copied().unwrap_or_default()
                == current.get(i).copied().unwrap_or_default()
        };
        if (0..forces.len().max(current.len())).all(same) {
            return Ok(());
        }
        part.mesh.node_forces.clear();
        if forces.iter().any(|f| *f != DVec3::ZERO) {
            part.mesh.node_forces.extend_from_slice(forces);
        }
        part.sleeping = false;
        Ok(())
    }
}
