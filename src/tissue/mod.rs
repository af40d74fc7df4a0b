//! Soft tissue: damped mass-spring meshes attached to the bones (paper §3), their
//! integrators and incompressibility. Plain Rust, no ECS.
//!
//! ```
//! use bevy_hand::tissue::TissueConfig;
//!
//! // The default tissue (the paper's resolution, implicit Euler, the pressure on), and a finer
//! // one: resolution n multiplies the nodes by about n².
//! let fine = TissueConfig { resolution: 2, ..Default::default() };
//! assert!(fine.validate().is_ok());
//! assert!(TissueConfig { resolution: 0, ..Default::default() }.validate().is_err());
//! ```
//!
//! The same machinery builds free soft bodies ([`SoftBodySpec`], attached to no bone), which
//! the scene's rigid objects, the hand's pulps and the bones themselves stop: every bone is
//! also a capsule that only free bodies' nodes rest on (`bone_obstacles`), since a free body
//! has no attached nodes to keep it out of the hand.

mod bone_obstacles;
mod config;
mod constraint;
mod deform;
mod hands;
mod integrate;
mod measures;
mod mesh;
mod node_forces;
mod objects;
mod part;
mod schedule;
mod scratch;
mod separate;
mod shapes;
mod soft_body;
mod springs;
mod substeps;
mod system;
mod validate;
mod verdicts;
mod volume;

pub use config::{
    CollisionSchedule, ContactModel, TissueConfig, TissueStepOptions, TissueStepStats,
};
pub use constraint::NodeConstraint;
pub use hands::HandSlot;
pub use integrate::{Integrator, IntegratorWorkspace, substep};
pub use mesh::{
    EllipsoidSpec, INNER_SHELL_SCALE, Spring, TissueMaterial, TissueMesh, enclosed_volume,
};
pub use node_forces::NodeForceError;
pub use part::TissuePart;
pub use shapes::{TissueShape, tissue_shapes};
pub use soft_body::SoftBodySpec;
pub use springs::{elastic_forces, spring_forces};
pub use system::{MAX_COLLISION_SUBSTEPS, TissueSystem};
pub use validate::{MAX_RESOLUTION, TissueError};
pub use volume::{VolumeWorkspace, restore_volume, restore_volume_and_velocity};
