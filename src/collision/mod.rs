//! Collision between soft-tissue meshes (paper §3.3): two-layer prisms, a bounding-volume tree
//! per mesh, and resolution by projection onto a separating plane.

mod layer;
mod prism;

pub use layer::CollisionLayer;
pub use prism::Prism;
