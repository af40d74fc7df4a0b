//! Collision between soft-tissue surfaces (paper §3.3) and against the scene's rigid objects:
//! two-layer prisms with a bounding-volume tree per surface, detection, resolution by
//! projection onto a separating plane, and whether the resting contacts that persist between
//! steps still hold (the paper's pins, or Coulomb friction). What a contact is — the objects,
//! friction, the resting state and its verdicts — is [`crate::contact`]'s.
//!
//! It knows surfaces (nodes, triangles, the bone each rides on), not tissue: the tissue step
//! calls it in named stages — [`ContactSurface::sync`] the nodes, [`Collision::hold_pinned`]
//! or [`Collision::hold_frictional`] the resting contacts, [`Collision::detect`],
//! [`Collision::resolve`] — and applies the [`Projection`]s and [`Hold`](crate::contact::Hold) verdicts to its own
//! meshes as node constraints.

mod bone_capsules;
mod contact;
mod layer;
mod narrow_phase;
mod prism;
mod resolve;
mod surface;
mod sweep;

use glam::DVec3;

use crate::contact::{ContactObject, ObjectLoad, ObjectPush};

pub(crate) use bone_capsules::bone_capsules;
pub use contact::Contact;
pub use layer::CollisionLayer;
pub use narrow_phase::Detection;
pub use prism::Prism;
pub use resolve::Projection;
pub use surface::ContactSurface;
pub use sweep::{MAX_COLLISION_SUBSTEPS, SweptPair};

/// Every collision surface of a hand, with the scratch of detection and resolution.
#[derive(Default)]
pub struct Collision {
    /// The surfaces, one per tissue mesh, in the tissue's order.
    pub surfaces: Vec<ContactSurface>,
    contacts: Vec<Contact>,
    projections: Vec<Projection>,
    /// Hand-frame boxes of the surfaces this pass (m).
    boxes: Vec<(DVec3, DVec3)>,
    /// Surface pairs in contact after the last step.
    touching: Vec<(usize, usize)>,
    /// The pairs the next detection tests, `a < b`.
    active: Vec<(usize, usize)>,
    /// Every pair is selected ([`select_all`](Collision::select_all)).
    all_pairs: bool,
    /// Per surface, whether it takes part in a selected pair.
    selected: Vec<bool>,
    /// Most pushes out of the other surface's prisms for one node in one projection: 1 is
    /// the paper's projection; more helps where the layer is sheared beside a joint.
    pub push_out_tries: usize,
    /// The pairs that can meet this step, from the sweep.
    swept: Vec<SweptPair>,
    /// Hand-frame boxes of the surfaces swept over the step (m).
    swept_boxes: Vec<(DVec3, DVec3)>,
    /// Scratch: one surface's pose in another's frame at each sweep sample.
    relative: Vec<crate::skeleton::BonePose>,
    /// Rigid objects of the scene the tissue touches.
    pub objects: Vec<ContactObject>,
    /// The hand's load on each object, in the same order.
    pub object_loads: Vec<ObjectLoad>,
    /// The pushes those loads sum, one per tissue contact and bone barrier.
    pub object_pushes: Vec<ObjectPush>,
    /// The bones as rigid capsules with the index of their pose, for free soft bodies only
    /// (the tissue's `bone_obstacles`): a free body has no attached nodes, and without them a
    /// ball on the palm pad sank through it and the hand.
    pub(crate) bones: Vec<(usize, ContactObject)>,
}

impl Collision {
    /// Collision between `surfaces`.
    pub fn new(surfaces: Vec<ContactSurface>) -> Self {
        let mut collision = Self {
            surfaces,
            push_out_tries: 1,
            ..Default::default()
        };
        collision.select_all();
        collision
    }
}

/// Whether two boxes (corners, m) overlap.
pub(crate) fn overlap(a: (DVec3, DVec3), b: (DVec3, DVec3)) -> bool {
    !(a.0.cmpgt(b.1).any() || b.0.cmpgt(a.1).any())
}
