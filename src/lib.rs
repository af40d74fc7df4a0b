//! A Bevy plugin that simulates the human hand, after Sibille, Teschner, Srivastava and
//! Latombe, *Interactive simulation of the human hand* (2002): 29 bones posed by tendon forces
//! or joint-angle targets through a quasi-static equilibrium with exact joint limits, damped
//! mass-spring soft tissue that deforms where it touches, and one closed skin over both. The
//! hand grasps rigid and soft objects and reports its forces on them. SI units throughout (m,
//! kg, s, N, N·m, rad).
//!
//! ```
//! use bevy::prelude::*;
//! use bevy_hand::prelude::*;
//!
//! let mut app = App::new();
//! app.add_plugins((MinimalPlugins, HandPlugin::default()))
//!     // One 10 ms hand step per update, however fast the machine.
//!     .insert_resource(bevy::time::TimeUpdateStrategy::ManualDuration(
//!         std::time::Duration::from_millis(10),
//!     ));
//! // A hand with soft tissue, holding the library's tip pinch.
//! let pinch = JointTargets::from_pose(PoseLibrary::builtin(), "tip pinch").unwrap();
//! let hand = app.world_mut().spawn((Hand::default(), HandTissue::default(), pinch)).id();
//! for _ in 0..20 {
//!     app.update();
//! }
//! let stats = app.world().get::<HandStats>(hand).unwrap();
//! assert!(stats.target_residual < 0.05, "within 3° of the pose: {} rad", stats.target_residual);
//! ```
//!
//! In a game, `DefaultPlugins` and the `render` feature give the hand meshes; the `viewer`
//! feature adds gizmos and an egui panel; `avian` puts it in avian3d's scenes. The README is the
//! user's guide; `docs/model.md` describes the model, `docs/performance.md` and
//! `docs/accuracy.md` give the measured figures with their commands.
//!
//! # Map
//!
//! The numerical core is plain Rust with no ECS; the Bevy layer is thin glue over it.
//!
//! | module | what it holds |
//! |---|---|
//! | [`anatomy`] | what a hand is: digits, bones, joints, limits, tendons, moment arms; [`anatomy::HandModel`], its RON form, scaling and mirroring |
//! | [`skeleton`] | forward kinematics, the tendon-to-torque map, the equilibrium solver, force transitions, the inverse (joint targets), the wrist, named poses, thumb opposition |
//! | [`tissue`] | mass-spring meshes, integrators, incompressibility, and the tissue step's pipeline |
//! | [`collision`] | prism layers and their trees, detection, whether resting contacts still hold, separating-plane resolution |
//! | [`contact`] | what a contact is: rigid objects ([`contact::ContactObject`]) and the hand's load on each ([`contact::ObjectLoad`]), Coulomb friction, resting contacts and their verdicts, what a node rests on ([`contact::Obstacle`]) |
//! | [`skin`] | the skin surface: built once per model, placed each step over bones and tissue |
//! | [`geometry`] | bone meshes and the mesh helpers the layers share |
//! | [`simulation`] | [`simulation::HandSimulation`]: **the** stepping code of one hand, as stage methods; [`simulation::GraspControl`], a grasp closed on an object |
//! | [`plugin`] | Bevy: components (the `Hand` entity is the forearm, its [`plugin::Palm`] child the hand frame), [`plugin::HandSystems`] sets, the hands' clock, [`plugin::Grasp`], [`plugin::HandContacts`] and contact messages, mesh upload, diagnostics |
//! | `debug` | gizmos (feature `debug`) |
//! | `ui` | the egui panel (feature `egui`) |
//!
//! # Features
//!
//! | feature | what it adds |
//! |---|---|
//! | *(none)* | the simulation, headless: [`plugin::HandPlugin`], components, `.hand.ron` assets |
//! | `render` | meshes and materials for bones, tissue and skin; `HandView` toggles each layer |
//! | `debug` | `HandDebugPlugin`: gizmos for joints, torques, tissue, prisms and contacts |
//! | `egui` | `HandPanelPlugin`: tendon sliders, presets, joint angles, stage timings |
//! | `viewer` | all of the above plus a window, keyboard and mouse (the `hand` example) |
//! | `wayland` | a native Wayland window besides X11 |
//! | `avian` | avian3d 0.7 in the same App with `plugin::avian::HandAvianPlugin`: colliders are objects for the hands, bones are kinematic capsules for avian |
//!
//! # Plugins and phases
//!
//! [`plugin::HandPlugin`] steps every hand on its own clock (`Time<HandClock>`, δ = 10 ms,
//! the paper's) in the [`plugin::HandStep`] schedule, leaving the app's `Time<Fixed>` alone;
//! `HandPlugin::new(schedule)` steps in a schedule of yours instead. One step runs the chained
//! [`plugin::HandSystems`] phases, each one stage method of the hand's `HandSimulation`:
//!
//! | set | stage |
//! |---|---|
//! | `Drive` | sample the tendon-force transition |
//! | `Equilibrium` | joint angles and bone poses; bone `Transform`s |
//! | `Tissue` | follow; then [`plugin::HandSubstepSchedule`] once per collision substep, its sets `Collision` then `Deformation` (with volume); the last separation; contact messages |
//! | `ContactReaction` | the contacts' reaction on the joints; each object's load |
//! | `Skin` | place the skin |
//! | `Diagnostics` | publish timings and statistics |
//! | `MeshUpload` | (`PostUpdate`) write tissue and skin vertices into `Assets<Mesh>` in place |
//!
//! Hands step in parallel on Bevy's compute pool; rest skins build on the async compute pool.
//! `HandDebugPlugin` (feature `debug`) and `HandPanelPlugin` (feature `egui`) add the gizmos
//! and the panel; with the feature `avian`, `plugin::avian` couples the hands to avian3d.
#![warn(missing_docs)]

pub mod anatomy;
pub mod collision;
pub mod contact;
pub mod geometry;
pub mod plugin;
pub mod simulation;
pub mod skeleton;
pub mod skin;
pub mod tissue;

/// parry3d, the shape library behind [`contact::ContactObject`] and
/// [`plugin::HandObject::new`], at the version this crate (and avian3d 0.7) uses.
pub use parry3d;

/// The types most users need.
pub mod prelude {
    pub use crate::anatomy::{Digit, DofKind, HandModel, Side, TendonKind, WristDof, WristTendon};
    pub use crate::contact::Friction;
    pub use crate::plugin::PoseLibraryAsset;
    #[cfg(feature = "avian")]
    pub use crate::plugin::avian::HandAvianPlugin;
    pub use crate::plugin::{
        Bone, Grasp, GraspFailed, GraspHeld, GraspReleased, GraspState, Hand, HandClock,
        HandContact, HandContactEnd, HandContactEvents, HandContactStart, HandContacts, HandDrive,
        HandInputError, HandModelAsset, HandModelHandle, HandObject, HandObjectLoad, HandPlugin,
        HandSettings, HandSkin, HandStats, HandStep, HandSystems, HandTimings, HandTissue,
        JointAngles, JointTargets, ObjectContactEnded, ObjectContactStarted, Palm, Phalanx, Skin,
        SoftBall, SoftTissue, TendonForces, TissueContactEnded, TissueContactStarted,
    };
    pub use crate::simulation::{GraspKind, GraspPhase};
    pub use crate::skeleton::{PoseError, PoseLibrary, Preset};
    pub use crate::skin::SkinConfig;
    pub use crate::tissue::{ContactModel, Integrator, TissueConfig};
}
#[cfg(feature = "debug")]
pub mod debug;
#[cfg(feature = "egui")]
pub mod ui;

/// The README's examples, compiled and run as doctests so they stay true. Its avian scene
/// needs the `avian` feature, so the README is tested with it: `cargo test --features avian
/// --doc` (`.ci/run` adds `viewer`).
#[doc = include_str!("../README.md")]
#[cfg(all(doctest, feature = "avian"))]
pub struct ReadmeDoctests;
