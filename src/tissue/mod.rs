//! Soft tissue: damped mass-spring meshes attached to the bones (paper §3), their
//! integrators and incompressibility. Plain Rust, no ECS.

mod config;
mod integrate;
mod mesh;
mod part;
mod shapes;
mod springs;
mod system;
mod validate;
mod volume;

pub use config::{CollisionSchedule, TissueConfig, TissueStepOptions, TissueStepStats};
pub use integrate::{Integrator, IntegratorWorkspace, substep};
pub use mesh::{
    EllipsoidSpec, INNER_SHELL_SCALE, Spring, TissueMaterial, TissueMesh, enclosed_volume,
};
pub use part::TissuePart;
pub use shapes::{TissueShape, tissue_shapes};
pub use system::{MAX_COLLISION_SUBSTEPS, TissueSystem};
pub use validate::{MAX_RESOLUTION, TissueError};
pub use volume::{VolumeWorkspace, restore_volume, restore_volume_and_velocity};
