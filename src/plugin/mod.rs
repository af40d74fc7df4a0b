//! The Bevy layer: thin glue over the numerical core.
//!
//! [`HandPlugin`] runs one simulation step per fixed tick as ordered [`HandSystems`] phases.

mod asset;
mod components;
mod diagnostics;
mod error;
mod mesh;
#[cfg(feature = "render")]
mod render;
mod rig;
mod settings;
mod skin;
mod stats;
mod systems;
mod tissue;

use bevy::app::PostUpdate;
use bevy::asset::{AssetApp, AssetEventSystems, AssetPlugin};
use bevy::ecs::intern::Interned;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;

pub use asset::{HandModelAsset, HandModelHandle, HandModelLoader, HandModelLoaderError};
pub use components::{Bone, Hand, HandDrive, JointAngles, Phalanx, TendonForces};
pub use diagnostics::HandDiagnostics;
pub use error::{HandError, HandInputError};
pub use mesh::{to_bevy_mesh, write_vertices};
#[cfg(feature = "render")]
pub use render::{HandMaterials, HandView};
pub use settings::HandSettings;
pub use skin::{HandSkin, Skin, skin_surface};
pub use stats::{HandStats, HandTimings};
pub use tissue::{HandTissue, SoftTissue, tissue_surface_positions};
#[cfg(feature = "debug")]
pub(crate) use {rig::HandRig, tissue::TissueState};

/// The phases of one simulation step, in order. Stages 1 to 6 run chained in the plugin's
/// schedule (`FixedUpdate` by default); [`HandSystems::MeshUpload`] runs in `PostUpdate`.
///
/// | phase | what it does |
/// |---|---|
/// | `Drive` | samples the tendon-force transition for this step (paper §2.3) |
/// | `Equilibrium` | solves the joint angles, then forward kinematics places the bones |
/// | `Follow` | soft tissue follows its bone rigidly (paper §3.2): free, as tissue lives in its bone's frame |
/// | `Collision` | the tissue step: collision (§3.3), deformation and incompressibility (§3.4), substepped together |
/// | `Deformation` | reserved: deformation runs inside the tissue step, interleaved with collision substeps |
/// | `Skin` | places the skin over the bones and the deformed tissue (§4) |
/// | `MeshUpload` | writes deformed tissue and skin vertices and normals into `Assets<Mesh>` in place |
///
/// Order your own systems against these sets, e.g. write [`TendonForces`] `.before(HandSystems::Drive)`
/// and read [`JointAngles`] `.after(HandSystems::Equilibrium)`.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum HandSystems {
    /// Stage 1: force transitions.
    Drive,
    /// Stage 2: equilibrium and forward kinematics.
    Equilibrium,
    /// Stage 3: rigid follow of soft tissue.
    Follow,
    /// Stage 4: collision detection and resolution.
    Collision,
    /// Stage 5: soft-tissue deformation and incompressibility.
    Deformation,
    /// Stage 6: skin update.
    Skin,
    /// Stage 7, in `PostUpdate` before asset events: mesh upload.
    MeshUpload,
}

/// Simulates every [`Hand`] in the app.
///
/// ```no_run
/// use bevy::prelude::*;
/// use bevy_hand::prelude::*;
///
/// App::new()
///     .add_plugins((MinimalPlugins, HandPlugin::default()))
///     .run();
/// ```
///
/// Add Bevy's `AssetPlugin` before this plugin to load `.hand.ron` models.
pub struct HandPlugin {
    /// The schedule the simulation stages run in.
    pub schedule: Interned<dyn ScheduleLabel>,
    /// If set, the plugin sets `Time<Fixed>` to this step (s). The paper's δ is 10 ms.
    pub timestep: Option<f64>,
}

impl Default for HandPlugin {
    fn default() -> Self {
        Self {
            schedule: FixedUpdate.intern(),
            timestep: Some(0.01),
        }
    }
}

impl HandPlugin {
    /// Runs the simulation in `schedule` instead of `FixedUpdate`. The step is that
    /// schedule's `Time` delta.
    pub fn new(schedule: impl ScheduleLabel) -> Self {
        Self {
            schedule: schedule.intern(),
            ..default()
        }
    }

    /// Sets the fixed step δ (s), or `None` to leave `Time<Fixed>` as the app has it.
    pub fn with_timestep(mut self, seconds: Option<f64>) -> Self {
        self.timestep = seconds;
        self
    }
}

impl Plugin for HandPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<HandSettings>()
            .init_resource::<HandTimings>()
            .add_message::<HandInputError>()
            .register_type::<HandSettings>()
            .register_type::<HandTimings>()
            .register_type::<Hand>()
            .register_type::<TendonForces>()
            .register_type::<JointAngles>()
            .register_type::<HandStats>()
            .register_type::<Bone>()
            .register_type::<SoftTissue>()
            .register_type::<Skin>();
        diagnostics::register(app);
        if let Some(dt) = self.timestep {
            app.insert_resource(Time::<Fixed>::from_seconds(dt));
        }
        app.configure_sets(
            self.schedule,
            (
                HandSystems::Drive,
                HandSystems::Equilibrium,
                HandSystems::Follow,
                HandSystems::Collision,
                HandSystems::Deformation,
                HandSystems::Skin,
            )
                .chain()
                .run_if(|s: Res<HandSettings>| s.enabled),
        )
        .configure_sets(
            PostUpdate,
            HandSystems::MeshUpload.before(AssetEventSystems),
        )
        .add_systems(
            self.schedule,
            (
                systems::drive.in_set(HandSystems::Drive),
                systems::equilibrium.in_set(HandSystems::Equilibrium),
                tissue::step_tissue.in_set(HandSystems::Collision),
                skin::update_skin.in_set(HandSystems::Skin),
            ),
        )
        .add_systems(
            PostUpdate,
            (tissue::upload_tissue_meshes, skin::upload_skin_meshes)
                .in_set(HandSystems::MeshUpload)
                .run_if(resource_exists::<Assets<bevy::mesh::Mesh>>),
        )
        .add_systems(
            PreUpdate,
            (tissue::build_tissue, skin::build_skin)
                .chain()
                .after(rig::rebuild_changed_hands),
        )
        .add_systems(PreUpdate, rig::rebuild_changed_hands)
        .add_systems(self.schedule, diagnostics::publish.after(HandSystems::Skin))
        .add_observer(rig::on_hand_inserted);

        #[cfg(feature = "render")]
        app.init_resource::<render::HandView>()
            .register_type::<render::HandView>()
            .add_systems(
                PostUpdate,
                render::apply_view.run_if(resource_exists::<Assets<StandardMaterial>>),
            );

        if app.is_plugin_added::<AssetPlugin>() {
            app.init_asset::<HandModelAsset>()
                .init_asset_loader::<HandModelLoader>()
                .register_type::<HandModelHandle>()
                .add_systems(
                    PreUpdate,
                    asset::apply_model_assets.before(rig::rebuild_changed_hands),
                );
        }
    }
}
