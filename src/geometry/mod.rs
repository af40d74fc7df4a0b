//! Procedural meshes and mesh helpers, engine-neutral.
//!
//! ```
//! use bevy_hand::anatomy::HandModel;
//! use bevy_hand::geometry::bone_meshes;
//!
//! // One closed mesh per bone of the generic hand (29), in each bone's frame (m).
//! let meshes = bone_meshes(&HandModel::generic());
//! assert_eq!(meshes.len(), 29);
//! ```

mod bone_mesh;
mod closest;
mod drag;
mod mesh_data;
mod surface;

pub use bone_mesh::{BONE_RINGS, BONE_SEGMENTS, BONE_TRIANGLES, BoneProfile, bone_meshes};
pub use closest::closest_on_triangle;
pub use drag::{Drag, ray_sphere_entry};
pub use mesh_data::MeshData;
pub(crate) use surface::{mirror_points_z, reverse_winding, vertex_normals};
