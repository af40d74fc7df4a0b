//! What a hand's tissue is made of and how it is stepped: the config, the step options and
//! what a step reports.

use super::integrate::Integrator;
use super::mesh::TissueMaterial;
use crate::anatomy::Digit;

/// Which parts of the hand carry tissue and how finely it is resolved.
#[derive(Clone, Debug, PartialEq, bevy_reflect::Reflect)]
pub struct TissueConfig {
    /// Resolution level: 1 is the paper's (40 nodes per phalanx, about 700 in all); level n
    /// has about n² times as many nodes.
    pub resolution: usize,
    /// Tissue on the phalanxes of each digit, indexed by [`Digit::index`].
    pub digits: [bool; Digit::COUNT],
    /// Tissue on the palm.
    pub palm: bool,
    /// The material.
    pub material: TissueMaterial,
    /// Hold every inner-shell node on the bone, as the bone's surface would hold the pulp.
    /// Off by default (the paper attaches only the nodes near the bone): pressed by a flat
    /// surface, the paper's pulp carries at most 0.17 N over 3.5 mm, this one 0.35 N at 1 mm
    /// and 1.77 N at 2.5 mm (`cargo run --release --example press`).
    pub inner_shell_attached: bool,
}

impl Default for TissueConfig {
    fn default() -> Self {
        Self {
            resolution: 1,
            digits: [true; Digit::COUNT],
            palm: true,
            material: TissueMaterial::default(),
            inner_shell_attached: false,
        }
    }
}

/// How a step schedules collision and deformation between the bones' poses at its start
/// and end.
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    Hash,
    serde::Serialize,
    serde::Deserialize,
    bevy_reflect::Reflect,
)]
pub enum CollisionSchedule {
    /// Every surface pair at every substep, substeps from each bone's own rigid motion, each
    /// bone interpolated on its own, every awake mesh integrated at every substep: the
    /// paper's schedule. Its cost grows with finger speed (2–12× the swept schedule's mean
    /// step on the scenario suite).
    Global,
    /// Only the pairs whose swept boxes meet, each at substeps from the nodes' motion
    /// *relative* to the other surface, bones interpolated joint by joint, and a mesh
    /// integrated once a step unless contact projections dent it by more than its layer
    /// thickness first. The default: its cost follows contact, not finger speed, and it
    /// keeps the penetration and volume bounds on the suite, its hard variants and the
    /// object scenarios (`docs/accuracy.md`).
    #[default]
    Swept,
}

/// How a node resting on another surface is held.
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    Hash,
    serde::Serialize,
    serde::Deserialize,
    bevy_reflect::Reflect,
)]
pub enum ContactModel {
    /// The paper's: held where it is in all three coordinates for the step, let go when its
    /// springs pull it off or the other surface has slid [`crate::contact::CONTACT_SLIP`]
    /// under it. The default: the suite's penetration and volume bounds were met with it.
    #[default]
    Pinned,
    /// Coulomb friction (`Friction` of each surface): a sticking node follows the point of
    /// the other surface it rests on, a sliding one is constrained along the contact normal
    /// only, with kinetic friction; let go when its contact force would pull. The
    /// constraints are enforced inside the implicit solve. Opt-in: it meets the suite's
    /// bounds, at 0.7–1.5× the pinned model's step, but at μ 0.8 / 0.6 a held power grasp
    /// slides on its ball and never rests (README, "Soft tissue").
    Frictional,
}

/// How each step is integrated.
#[derive(Clone, Copy, Debug, PartialEq, bevy_reflect::Reflect)]
pub struct TissueStepOptions {
    /// The integrator.
    pub integrator: Integrator,
    /// Fixed number of integration substeps per collision substep, or 0 to choose it from the
    /// stiffest-mode estimate so the integrator is stable.
    pub substeps: u32,
    /// Relative volume tolerance of the incompressibility projection.
    pub volume_tolerance: f64,
    /// Most volume projection passes.
    pub volume_passes: u32,
    /// Most detect-and-project passes per collision substep. Passes stop as soon as nothing
    /// penetrates; 16 (was 8) resolves the dents of held contacts in the 10⁴ steps of fist and
    /// extension of `tests/stability.rs` (with 8 it prints up to 0.06 mm after resolution).
    pub collision_passes: u32,
    /// A mesh sleeps when no node moves faster than this relative to its bone (m/s).
    pub sleep_speed: f64,
    /// How collision and deformation are scheduled within a step.
    pub schedule: CollisionSchedule,
    /// How resting contacts hold their nodes.
    pub contact_model: ContactModel,
}

impl Default for TissueStepOptions {
    fn default() -> Self {
        Self {
            integrator: Integrator::default(),
            substeps: 0,
            volume_tolerance: 1e-4,
            volume_passes: 3,
            collision_passes: 16,
            sleep_speed: 1e-4,
            schedule: CollisionSchedule::Swept,
            contact_model: ContactModel::Pinned,
        }
    }
}

/// What one tissue step did.
#[derive(Clone, Copy, Debug, Default, PartialEq, bevy_reflect::Reflect)]
pub struct TissueStepStats {
    /// Node updates integrated, summed over meshes and substeps divided by substeps: the nodes
    /// of awake meshes.
    pub nodes_integrated: usize,
    /// Mesh pairs whose boxes overlapped and were tested node by node.
    pub pairs_tested: usize,
    /// Nodes found inside another mesh this step (none in a step at rest).
    pub contacts: usize,
    /// Nodes held in contact, on another mesh or an object, at the end of the step (a step
    /// at rest keeps the last step's).
    pub held_contacts: usize,
    /// Deepest penetration before resolution (m).
    pub max_penetration_before: f64,
    /// Deepest penetration after the whole step (m).
    pub max_penetration_after: f64,
    /// Largest |V − V₀|/V₀ over meshes after the step.
    pub max_volume_error: f64,
    /// Collision substeps (so that no node moves more than the layer thickness in one).
    pub collision_substeps: u32,
    /// Integration substeps per collision substep (the largest over meshes).
    pub integration_substeps: u32,
    /// Most conjugate-gradient iterations of one implicit solve.
    pub solver_iterations: u32,
    /// Implicit (or explicit) integration substeps taken, over all meshes.
    pub solves: u32,
    /// Conjugate-gradient iterations over all solves.
    pub solver_iterations_total: u64,
    /// Tissue nodes resting on the scene's objects after the step.
    pub object_contacts: usize,
    /// Largest net contact force on one mesh in its last integration (N): the sum of the
    /// forces its contact constraints took.
    pub max_contact_force: f64,
    /// Microseconds in contact with the scene's objects (part of `collision_us`).
    pub objects_us: f64,
    /// Microseconds in collision.
    pub collision_us: f64,
    /// Microseconds in deformation and volume restoration.
    pub deformation_us: f64,
}
