//! The collision's verdicts turned into node constraints: a resting contact that holds
//! constrains its node to the other surface ([`ContactModel`]), a projection puts a node on
//! its separating plane, a contact that let go wakes its mesh.

use glam::DVec3;

use crate::contact::Hold;
use crate::skeleton::BonePose;

use super::config::ContactModel;
use super::constraint::NodeConstraint;
use super::part::TissuePart;
use super::springs::spring_forces;
use super::system::TissueSystem;

impl TissueSystem {
    /// Applies the collision's verdict on each resting contact: a held node is constrained to
    /// the other surface ([`ContactModel`]), a released one wakes its mesh.
    ///
    /// With `reuse_forces` a pinned-contact mesh's spring forces are computed once between
    /// integrations: between them only projections move its nodes, and the test only asks
    /// which way the springs press.
    pub(super) fn hold_contacts(
        &mut self,
        poses: &[BonePose],
        reuse_forces: bool,
        model: ContactModel,
    ) {
        let Self {
            parts, collision, ..
        } = self;
        for (a, part) in parts.iter_mut().enumerate() {
            if !collision.surfaces[a].has_resting_contacts() {
                continue;
            }
            let TissuePart {
                mesh,
                constraints,
                contact_forces,
                hold_forces,
                hold_forces_fresh,
                sleeping,
                ..
            } = part;
            // A sleeping mesh's springs are at rest: only an awake one can pull a node off.
            let springs = (model == ContactModel::Pinned && !*sleeping).then(|| {
                if !reuse_forces || !*hold_forces_fresh {
                    hold_forces.resize(mesh.node_count(), DVec3::ZERO);
                    spring_forces(mesh, &mesh.positions, &mesh.velocities, hold_forces);
                    *hold_forces_fresh = true;
                }
                &hold_forces[..]
            });
            let mut apply = |i: usize, verdict| match verdict {
                Hold::Pinned => {
                    constraints[i] = NodeConstraint::Contact {
                        normal: DVec3::ZERO,
                        anchor: mesh.positions[i],
                        stick: true,
                        friction: DVec3::ZERO,
                    };
                    mesh.velocities[i] = DVec3::ZERO;
                }
                Hold::Held {
                    normal,
                    anchor,
                    stick,
                    friction,
                } => {
                    constraints[i] = NodeConstraint::Contact {
                        normal,
                        anchor,
                        stick,
                        friction,
                    };
                }
                Hold::Released => *sleeping = false,
            };
            match model {
                ContactModel::Frictional => {
                    collision.hold_frictional(a, poses, contact_forces, &mut apply)
                }
                ContactModel::Pinned => collision.hold_pinned(a, poses, springs, &mut apply),
            }
        }
    }

    /// Projects the detected contacts and moves, stops and pins their nodes.
    pub(super) fn resolve(&mut self, poses: &[BonePose], model: ContactModel) {
        self.collision.resolve(poses);
        for part in &mut self.parts {
            part.pushed = 0.0;
        }
        for p in self.collision.projections() {
            let part = &mut self.parts[p.surface];
            let moved = part.mesh.positions[p.node].distance(p.local);
            part.pushed = part.pushed.max(moved);
            part.mesh.positions[p.node] = p.local;
            part.mesh.velocities[p.node] = DVec3::ZERO;
            part.constraints[p.node] = NodeConstraint::Contact {
                // A pin has no normal: the paper's rule, not the active set, lets it go.
                normal: match model {
                    ContactModel::Pinned => DVec3::ZERO,
                    ContactModel::Frictional => p.normal,
                },
                anchor: p.local,
                stick: true,
                friction: DVec3::ZERO,
            };
            if p.wakes {
                part.sleeping = false;
            }
        }
        // A node may be pushed again at every pass: the dent grows by the farthest push.
        for part in &mut self.parts {
            part.dent += part.pushed;
        }
    }
}
