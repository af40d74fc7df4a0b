//! The load the hand puts on one rigid object over a step: the tissue's contacts and the
//! bones' pushes through the pulp, and how fast it grows as the object moves into the hand.

use glam::DVec3;

use crate::skeleton::BoneId;

/// The hand's load on one [`ContactObject`](super::ContactObject) over the last step, the
/// other side of its contacts: what the tissue's nodes and the bones' barriers took from it,
/// with opposite sign.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ObjectLoad {
    /// Force the hand exerted on it over the last step (N, hand frame).
    pub force: DVec3,
    /// Torque the hand exerted on it about its origin over the last step (N·m, hand frame).
    pub torque: DVec3,
    /// Of that force, the bones' push through the pulp where they rest on it (N, hand frame;
    /// [`crate::skeleton::Barrier`]).
    pub bone_force: DVec3,
    /// Of that torque, the bones' (N·m, hand frame, about its origin).
    pub bone_torque: DVec3,
    /// Of the bones' force, their friction (N, hand frame; `bone_friction`): each pushing
    /// bone's at most μₛ times its push.
    pub bone_friction: DVec3,
    /// The bones' pushes on it, summed as magnitudes (N): what their friction cone is taken
    /// on.
    pub bone_push: f64,
    /// How fast that force grows as the object moves into the hand (N/m): the summed
    /// stiffness bounds of the tissue's contacts and the bones' barriers that carry it, an
    /// upper bound of the load's stiffness along any direction. An engine that applies the
    /// force to a free body divides by it to stay stable (`plugin::avian`'s linearly
    /// implicit step).
    pub stiffness: f64,
    /// The same for turning the object about its origin (N·m/rad): Σ kᵢ |rᵢ|², rᵢ each
    /// contact's lever from the origin.
    pub rotational_stiffness: f64,
    /// How much the tissue's contacts resist the object's motion against them (N·s/m): the
    /// summed damping of the springs at the contact nodes (the tissue's viscosity: what
    /// stops a ball rolling in a cupped hand).
    pub damping: f64,
    /// Tissue nodes whose contact with it held force in their last integration.
    pub contacts: usize,
    /// Tissue nodes resting on it after the last step, holding force or not (a contact the
    /// active set let go for one integration still rests while it stays on the surface).
    pub resting: usize,
}

/// One push of the hand on an object over the last step: a tissue node's contact force or a
/// bone's barrier push, where it acts. The pushes on an object sum to its [`ObjectLoad`]'s
/// force; a body the object stands for (another hand's pulp, an engine's rigid body) takes
/// each at its own point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ObjectPush {
    /// The object ([`crate::tissue::TissueSystem::objects`] index).
    pub object: usize,
    /// Where the force acts (m, hand frame).
    pub point: DVec3,
    /// The force on the object (N, hand frame).
    pub force: DVec3,
    /// How fast it grows as the object moves into the hand there (N/m).
    pub stiffness: f64,
    /// Whether a bone's barrier pushes (through the pulp) rather than a tissue node.
    pub bone: bool,
    /// The bone that pushes: the one its tissue rides on, or the barrier's own; `None` for
    /// tissue on no single bone (the palm pad).
    pub by: Option<BoneId>,
}
