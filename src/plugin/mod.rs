//! The Bevy layer: thin glue over the numerical core.
//!
//! [`HandPlugin`] runs one simulation step per fixed tick as ordered [`HandSystems`] phases.
//!
//! | component / message | on | what |
//! |---|---|---|
//! | [`Hand`] | the hand's root entity (the forearm) | the model; spawning it builds the palm and bones |
//! | [`TendonForces`], [`JointTargets`] | the hand | what drives it: forces (N) or angles to reach (rad) |
//! | [`JointAngles`], [`HandStats`], [`HandTimings`] | the hand | what it did: angles and limit torques, residuals, µs per stage |
//! | [`HandTissue`], [`HandSkin`] | the hand | soft tissue and skin, each a child entity per mesh ([`SoftTissue`], [`Skin`]) |
//! | [`HandObject`], [`HandObjectLoad`] | any entity with a transform | a rigid object the hands touch, and their force on it |
//! | [`HandContacts`] | the hand | this step's contacts, per bone and object: point, normal, force (N) |
//! | [`HandContactStart`] / [`HandContactEnd`] | messages, and events on entities with [`HandContactEvents`] | a bone begins or stops pushing an object |
//! | [`ObjectContactStarted`] / [`ObjectContactEnded`], [`TissueContactStarted`] / [`TissueContactEnded`] | messages | tissue resting on an object, tissue meeting tissue, begins and ends |
//! | [`Grasp`], [`GraspState`] | the hand | close on an object until each digit pushes its force, hold, let go when removed |
//! | [`GraspHeld`], [`GraspFailed`], [`GraspReleased`] | messages | a grasp holds, misses (naming the digits), lets go |
//! | [`HandInputError`] | message | bad input, naming the field and value |
//!
//! ```
//! use bevy::prelude::*;
//! use bevy_hand::prelude::*;
//!
//! // A headless App: the hand closes into a fist, and its joints stay within their limits.
//! let mut app = App::new();
//! app.add_plugins((MinimalPlugins, HandPlugin::default()));
//! let fist = TendonForces::preset(Preset::Fist).with_transition(0.2);
//! let hand = app.world_mut().spawn((Hand::default(), fist)).id();
//! for _ in 0..30 {
//!     app.update();
//! }
//! let pip = app.world().get::<JointAngles>(hand).unwrap().degrees(Digit::Index, DofKind::Pip);
//! assert!((0.0..=100.0).contains(&pip), "the PIP's range is 0–100°: {pip}");
//! ```

mod asset;
#[cfg(feature = "avian")]
pub mod avian;
mod clock;
mod components;
mod contacts;
mod diagnostics;
mod error;
mod grasp;
mod hand_contacts;
mod mesh;
mod motion;
mod object_shapes;
mod objects;
mod pose_asset;
#[cfg(feature = "render")]
mod render;
mod rig;
mod sets;
mod settings;
mod skin;
mod soft_body;
mod stats;
mod substeps;
mod systems;
mod tissue;

use bevy::app::{PostUpdate, RunFixedMainLoop, RunFixedMainLoopSystems};
use bevy::asset::{AssetApp, AssetEventSystems, AssetPlugin};
use bevy::ecs::intern::Interned;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;

pub use asset::{HandModelAsset, HandModelHandle, HandModelLoader, HandModelLoaderError};
pub use clock::{HandClock, HandStep};
pub use components::{
    Bone, Hand, HandDrive, JointAngles, JointTargets, Palm, Phalanx, TendonForces,
};
pub use contacts::{TissueContactEnded, TissueContactStarted};
pub use diagnostics::HandDiagnostics;
pub use error::{HandError, HandInputError};
pub use grasp::{Grasp, GraspFailed, GraspHeld, GraspReleased, GraspState, RELEASE_TIME};
pub use hand_contacts::{
    HandContact, HandContactEnd, HandContactEvents, HandContactStart, HandContacts,
};
pub use mesh::{to_bevy_mesh, write_vertices};
pub use object_shapes::{MeshShape, MeshShapeError};
pub use objects::{
    HandObject, HandObjectLoad, ObjectContactEnded, ObjectContactStarted, ObjectShape,
};
pub use pose_asset::{PoseLibraryAsset, PoseLibraryLoader, PoseLibraryLoaderError};
#[cfg(feature = "render")]
pub use render::{HandMaterials, HandView};
#[cfg(feature = "debug")]
pub(crate) use rig::HandRig;
pub use sets::HandSystems;
pub use settings::HandSettings;
pub use skin::{HandSkin, Skin, skin_surface};
pub use soft_body::SoftBall;
pub use stats::{HandStats, HandTimings};
pub use substeps::{HandSubstep, HandSubstepSchedule};
pub use tissue::{HandTissue, SoftTissue, tissue_surface_positions};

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
/// **How δ is chosen.** By default the hands keep their own clock, `Time<HandClock>`, with the
/// paper's δ = 10 ms: [`HandStep`] runs once per 10 ms of virtual time — in each fixed step
/// (`FixedFirst`) up to the fixed clock's time, so it interleaves with fixed-step physics, and
/// from `RunFixedMainLoop` after `FixedMain` up to virtual time. This plugin leaves the app's
/// `Time<Fixed>` alone; `HandAvianPlugin` sets it to δ at startup so that avian (in
/// `FixedPostUpdate`) steps with the hands, unless its `step_avian_with_hands` is off. Change δ with
/// [`HandPlugin::with_timestep`]; or step the hands in a schedule of your own with
/// [`HandPlugin::new`] (for example `FixedUpdate`, to share avian's step), where δ is that
/// schedule's `Time` delta.
///
/// Add Bevy's `AssetPlugin` before this plugin to load `.hand.ron` models.
pub struct HandPlugin {
    /// The schedule the simulation stages run in: [`HandStep`] (the hands' own clock) by
    /// default.
    pub schedule: Interned<dyn ScheduleLabel>,
    /// δ of the hands' own clock (s), used when `schedule` is [`HandStep`]. The paper's is
    /// 10 ms.
    pub timestep: f64,
}

impl Default for HandPlugin {
    fn default() -> Self {
        Self {
            schedule: HandStep.intern(),
            timestep: 0.01,
        }
    }
}

impl HandPlugin {
    /// Runs the simulation in `schedule` instead of on the hands' own clock. The step is that
    /// schedule's `Time` delta.
    pub fn new(schedule: impl ScheduleLabel) -> Self {
        Self {
            schedule: schedule.intern(),
            ..default()
        }
    }

    /// Sets δ of the hands' own clock (s). `Time<Fixed>` is not touched.
    pub fn with_timestep(mut self, seconds: f64) -> Self {
        self.timestep = seconds;
        self
    }
}

/// The schedule [`HandPlugin`] runs the [`HandSystems`] stages in ([`HandStep`] unless set
/// with [`HandPlugin::new`]): a plugin of yours that orders systems among the stages adds them
/// to this schedule, read in its `finish`, when every plugin is built.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub struct HandStepSchedule(pub Interned<dyn ScheduleLabel>);

impl Plugin for HandPlugin {
    fn build(&self, app: &mut App) {
        substeps::add_substep_schedule(app);
        app.insert_resource(HandStepSchedule(self.schedule))
            .init_resource::<HandSettings>()
            .add_message::<HandInputError>()
            .add_message::<TissueContactStarted>()
            .add_message::<TissueContactEnded>()
            .add_message::<ObjectContactStarted>()
            .add_message::<ObjectContactEnded>()
            .add_message::<GraspHeld>()
            .add_message::<GraspFailed>()
            .add_message::<GraspReleased>()
            .register_type::<Grasp>()
            .register_type::<GraspState>()
            .add_message::<HandContactStart>()
            .add_message::<HandContactEnd>()
            .register_type::<HandContacts>()
            .register_type::<HandContactEvents>()
            .register_type::<HandObject>()
            .register_type::<HandObjectLoad>()
            .register_type::<HandSettings>()
            .register_type::<HandTimings>()
            .register_type::<Hand>()
            .register_type::<HandDrive>()
            .register_type::<HandTissue>()
            .register_type::<SoftBall>()
            .register_type::<HandSkin>()
            .register_type::<TendonForces>()
            .register_type::<Palm>()
            .register_type::<JointTargets>()
            .register_type::<JointAngles>()
            .register_type::<HandStats>()
            .register_type::<Bone>()
            .register_type::<Phalanx>()
            .register_type::<SoftTissue>()
            .register_type::<Skin>()
            .register_type::<Time<HandClock>>();
        diagnostics::register(app);
        if self.schedule == HandStep.intern() {
            let clock = HandClock::from_seconds(self.timestep);
            app.insert_resource(Time::new_with(clock))
                .init_schedule(HandStep)
                // The stages are chained (hands run in parallel inside them): the
                // multi-threaded executor only added its own cost, 348 against 66 µs mean for
                // the settled cup's step in one run on this 2-core machine
                // (`examples/avian_drop`, "the hand's step").
                .edit_schedule(HandStep, |schedule| {
                    schedule.set_executor(bevy::ecs::schedule::SingleThreadedExecutor::new());
                })
                .add_systems(FixedFirst, clock::run_hand_steps_in_fixed_step)
                .add_systems(
                    RunFixedMainLoop,
                    clock::run_hand_steps.in_set(RunFixedMainLoopSystems::AfterFixedMainLoop),
                );
        }
        // A hand moved by its transform moves smoothly through a frame's steps.
        app.add_systems(
            PreUpdate,
            motion::take_hand_motion.after(rig::rebuild_changed_hands),
        )
        .add_systems(
            RunFixedMainLoop,
            motion::end_hand_motion
                .in_set(RunFixedMainLoopSystems::AfterFixedMainLoop)
                .after(clock::run_hand_steps),
        );
        app.configure_sets(
            self.schedule,
            (
                HandSystems::Drive,
                HandSystems::Equilibrium,
                HandSystems::Tissue,
                HandSystems::ContactReaction,
                HandSystems::Skin,
                HandSystems::Diagnostics,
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
                (
                    motion::place_hands_at_step_time,
                    grasp::run_grasps,
                    systems::drive,
                )
                    .chain()
                    .in_set(HandSystems::Drive),
                // Objects first: the bones' barriers and the tissue both take them where
                // they are this step.
                (
                    objects::sync_objects,
                    systems::equilibrium,
                    systems::place_bones,
                )
                    .chain()
                    .in_set(HandSystems::Equilibrium),
                (
                    soft_body::hold_soft_balls_in_the_world,
                    substeps::begin_tissue_step,
                    substeps::run_tissue_substeps,
                    substeps::end_tissue_step,
                    tissue::place_tissue,
                    soft_body::place_soft_balls,
                    contacts::report_contacts,
                )
                    .chain()
                    .in_set(HandSystems::Tissue),
                (
                    substeps::contact_reaction,
                    objects::report_object_loads,
                    hand_contacts::report_hand_contacts,
                )
                    .chain()
                    .in_set(HandSystems::ContactReaction),
                skin::update_skin.in_set(HandSystems::Skin),
                diagnostics::publish.in_set(HandSystems::Diagnostics),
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
            (
                tissue::build_tissue,
                soft_body::remove_soft_balls,
                soft_body::add_soft_balls,
                skin::build_skin,
            )
                .chain()
                .after(rig::rebuild_changed_hands),
        )
        .add_systems(PreUpdate, rig::rebuild_changed_hands)
        .add_observer(rig::on_hand_inserted);

        #[cfg(feature = "render")]
        app.init_resource::<render::HandView>()
            .register_type::<render::HandView>()
            .register_type::<render::HandMaterials>()
            .add_systems(
                PostUpdate,
                render::apply_view.run_if(resource_exists::<Assets<StandardMaterial>>),
            );

        if app.is_plugin_added::<AssetPlugin>() {
            app.init_asset::<HandModelAsset>()
                .init_asset_loader::<HandModelLoader>()
                .init_asset::<PoseLibraryAsset>()
                .init_asset_loader::<PoseLibraryLoader>()
                .register_type::<HandModelHandle>()
                .add_systems(
                    PreUpdate,
                    asset::apply_model_assets.before(rig::rebuild_changed_hands),
                );
        }
    }
}
