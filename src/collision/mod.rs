//! Collision between soft-tissue surfaces (paper §3.3): two-layer prisms with a
//! bounding-volume tree per surface, detection, resolution by projection onto a separating
//! plane, and the resting contacts that persist between steps.
//!
//! It knows surfaces (nodes, triangles, the bone each rides on), not tissue: the tissue step
//! calls it in named stages — [`ContactSurface::sync`] the nodes, [`Collision::hold`] the
//! resting contacts, [`Collision::detect`], [`Collision::resolve`] — and applies the
//! [`Projection`]s and [`Hold`] verdicts to its own meshes.

mod contact;
mod layer;
mod narrow_phase;
mod prism;
mod resolve;
mod surface;

use glam::DVec3;

pub use contact::{CONTACT_MARGIN, CONTACT_SLIP, Contact, Hold};
pub use layer::CollisionLayer;
pub use narrow_phase::Detection;
pub use prism::Prism;
pub use resolve::Projection;
pub use surface::ContactSurface;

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
}

impl Collision {
    /// Collision between `surfaces`.
    pub fn new(surfaces: Vec<ContactSurface>) -> Self {
        Self {
            surfaces,
            ..Default::default()
        }
    }
}
