//! How each node is held during one integration: free, fixed to its bone, or in contact,
//! constrained along the contact normal only (sliding) or in all three directions
//! (sticking). The integrators enforce these as velocity constraints (Baraff & Witkin 1998,
//! §5.3: the filtered conjugate gradient) and report the force each constraint took.

use glam::DVec3;

/// The constraint on one node for one integration.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum NodeConstraint {
    /// Moves with its springs.
    #[default]
    Free,
    /// Attached to its bone: does not move in the bone frame.
    Fixed,
    /// Rests on another surface.
    Contact {
        /// The other surface's outward unit normal, in this node's bone frame: the only
        /// direction the contact can push.
        normal: DVec3,
        /// Where the node must be at the end of the integration (m, bone frame): the point of
        /// the other surface it sticks to, or, sliding, any point of the contact plane.
        anchor: DVec3,
        /// Static friction holds it: it follows `anchor` in all three directions. Otherwise
        /// it slides: only its normal motion is prescribed and `friction` acts on it.
        stick: bool,
        /// Kinetic friction on a sliding node (N, bone frame, tangent to the plane).
        friction: DVec3,
    },
}

impl NodeConstraint {
    /// The constraint of a node by its attachment alone: fixed if attached to the bone, free
    /// otherwise.
    pub fn attachment(attached: bool) -> Self {
        if attached {
            NodeConstraint::Fixed
        } else {
            NodeConstraint::Free
        }
    }

    /// No constraint.
    pub fn is_free(&self) -> bool {
        matches!(self, NodeConstraint::Free)
    }

    /// A contact (not the attachment).
    pub fn is_contact(&self) -> bool {
        matches!(self, NodeConstraint::Contact { .. })
    }

    /// A contact with a normal, so its force can be told to push or pull (the pinned
    /// contacts of [`crate::tissue::ContactModel::Pinned`] have none).
    pub fn has_normal(&self) -> bool {
        matches!(self, NodeConstraint::Contact { normal, .. } if *normal != DVec3::ZERO)
    }

    /// Whether a contact that took `force` (N) pulls: its force points into the surface it
    /// rests on.
    pub fn pulls(&self, force: DVec3) -> bool {
        matches!(self, NodeConstraint::Contact { normal, .. } if force.dot(*normal) < 0.0)
    }

    /// The filter S of Baraff & Witkin: the part of `x` in the directions the node is free
    /// to move.
    pub fn filter(&self, x: DVec3) -> DVec3 {
        match *self {
            NodeConstraint::Free => x,
            NodeConstraint::Fixed => DVec3::ZERO,
            NodeConstraint::Contact { normal, stick, .. } => {
                if stick {
                    DVec3::ZERO
                } else {
                    x - normal * normal.dot(x)
                }
            }
        }
    }

    /// The velocity (m/s) a node at `position` (m) with velocity `velocity` must end an
    /// integration of `h` (s) with: its constrained part prescribed, its free part kept.
    pub fn constrain_velocity(&self, position: DVec3, velocity: DVec3, h: f64) -> DVec3 {
        match *self {
            NodeConstraint::Free => velocity,
            NodeConstraint::Fixed => DVec3::ZERO,
            NodeConstraint::Contact {
                normal,
                anchor,
                stick,
                ..
            } => {
                let reach = (anchor - position) / h;
                if stick {
                    reach
                } else {
                    velocity + normal * normal.dot(reach - velocity)
                }
            }
        }
    }

    /// External force on the node's free directions (N): kinetic friction when sliding.
    pub fn applied_force(&self) -> DVec3 {
        match *self {
            NodeConstraint::Contact {
                stick: false,
                friction,
                ..
            } => friction,
            _ => DVec3::ZERO,
        }
    }
}
