//! The plugin's system sets: the phases of one step, in order.

use bevy::prelude::*;

/// The phases of one simulation step, in order. `Drive`, `Equilibrium`, `Tissue`,
/// `ContactReaction`, `Skin` and `Diagnostics` run chained in the plugin's
/// step schedule ([`HandStep`](crate::plugin::HandStep) by default, once per δ of the hands' own clock);
/// [`HandSystems::MeshUpload`] runs in `PostUpdate`. Each phase calls one stage method of the
/// core's [`HandSimulation`](crate::simulation::HandSimulation), hands in parallel where the
/// stage is heavy.
///
/// | phase | what it does |
/// |---|---|
/// | `Drive` | places each hand where its frame's motion has it at this step's time (a hand moved by its `Transform` moves through a frame's steps, not in one jump); samples the tendon-force transition for this step (paper §2.3) |
/// | `Equilibrium` | the scene's [`HandObject`](crate::plugin::HandObject)s into each hand's frame; solves the joint angles (with the objects' barriers where they are now, reaction on), then forward kinematics places the bones (§2.2) |
/// | `Tissue` | the tissue step: rigid follow (§3.2), then [`HandSubstepSchedule`](crate::plugin::HandSubstepSchedule) once per collision substep — `Collision` (§3.3), then `Deformation` and incompressibility (§3.4) — then the last separation; [`TissueContactStarted`](crate::plugin::TissueContactStarted) / [`TissueContactEnded`](crate::plugin::TissueContactEnded) and [`ObjectContactStarted`](crate::plugin::ObjectContactStarted) / [`ObjectContactEnded`](crate::plugin::ObjectContactEnded) messages |
/// | `ContactReaction` | the contacts' reaction on the joints for the next equilibrium; each object's [`HandObjectLoad`](crate::plugin::HandObjectLoad) |
/// | `Skin` | places the skin over the bones and the deformed tissue (§4) |
/// | `Diagnostics` | publishes the step's timings and tissue statistics to Bevy's diagnostics |
/// | `MeshUpload` | writes deformed tissue and skin vertices and normals into `Assets<Mesh>` in place |
///
/// Order your own systems against these sets in the step schedule, e.g. write
/// [`TendonForces`](crate::plugin::TendonForces) `.before(HandSystems::Drive)` and read [`JointAngles`](crate::plugin::JointAngles)
/// `.after(HandSystems::Equilibrium)`; or simply write in `Update` and read the result the
/// next frame.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum HandSystems {
    /// Stage 1: force transitions.
    Drive,
    /// Stage 2: equilibrium and forward kinematics.
    Equilibrium,
    /// Stage 3: soft tissue: follow, then the collision substeps of
    /// [`HandSubstepSchedule`](crate::plugin::HandSubstepSchedule), each [`Collision`](HandSystems::Collision) then
    /// [`Deformation`](HandSystems::Deformation), then separation; contact messages.
    Tissue,
    /// In [`HandSubstepSchedule`](crate::plugin::HandSubstepSchedule): collision at one substep's bone poses (§3.3).
    Collision,
    /// In [`HandSubstepSchedule`](crate::plugin::HandSubstepSchedule), after [`Collision`](HandSystems::Collision): deformation
    /// and incompressibility up to that substep (§3.4).
    Deformation,
    /// Stage 4: the contacts' reaction on the joints for the next equilibrium, and each
    /// object's [`HandObjectLoad`](crate::plugin::HandObjectLoad).
    ContactReaction,
    /// Stage 5: skin update.
    Skin,
    /// After the stages: diagnostics.
    Diagnostics,
    /// In `PostUpdate` before asset events: mesh upload.
    MeshUpload,
}
