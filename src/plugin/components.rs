//! The components a user reads and writes.

use bevy::prelude::*;

use crate::anatomy::{Digit, DofKind, HandModel, TendonKind, WristDof, WristTendon};
use crate::skeleton::{
    AngleTable, BoneId, ForceTable, ForceTransition, TargetAngles, WristAngles, WristForces,
};

use super::stats::{HandStats, HandTimings};

/// The root of a simulated hand. Its `Transform` places the forearm frame in the world: the
/// hand frame (+X towards the fingertips, +Y dorsal, m) at a straight wrist. The hand turns
/// from it at the wrist: a child [`Palm`] entity carries the hand frame.
///
/// Spawning it creates the palm and one child entity of it per bone (29 for the generic
/// hand). Replacing or
/// mutating `model` rebuilds them; an invalid model is rejected with a
/// [`HandInputError`](super::HandInputError) and the last good model is kept.
///
/// ```
/// use bevy::prelude::*;
/// use bevy_hand::prelude::*;
///
/// let mut app = App::new();
/// app.add_plugins((MinimalPlugins, HandPlugin::default()));
/// // A left hand 17 cm long and 8 cm broad, its forearm 1 m above the origin.
/// let model = HandModel::generic().mirrored().scaled(0.17, 0.08).unwrap();
/// app.world_mut().spawn((Hand::new(model), Transform::from_xyz(0.0, 1.0, 0.0)));
/// app.update();
/// let bones = app.world_mut().query::<&Bone>().iter(app.world()).count();
/// assert_eq!(bones, 29);
/// ```
#[derive(Component, Clone, Debug, Default, Reflect)]
#[reflect(Component)]
#[require(
    TendonForces,
    JointAngles,
    HandDrive,
    HandStats,
    HandTimings,
    Transform
)]
pub struct Hand {
    /// The anatomy being simulated.
    pub model: HandModel,
}

impl Hand {
    /// A hand of the given model.
    pub fn new(model: HandModel) -> Self {
        Self { model }
    }
}

/// The tendon forces the user asks for, on the [`Hand`] entity.
///
/// Changing `target` starts a linear transition from the forces applied at that moment to the
/// new target over `transition` seconds (paper §2.3). Tendons only pull: a negative or
/// non-finite entry is rejected with a [`HandInputError`](super::HandInputError), logged, and
/// `target` is restored to the previous valid value.
#[derive(Component, Clone, Debug, PartialEq, Reflect)]
#[reflect(Component)]
pub struct TendonForces {
    /// Target force per digit and tendon (N), indexed `[Digit::index()][TendonKind::index()]`.
    pub target: ForceTable,
    /// Target force of each wrist tendon (N), indexed by [`WristTendon::index`]; it ramps
    /// with the digits' over the same transition.
    pub wrist: WristForces,
    /// Duration of the transition to a new target (s).
    pub transition: f64,
}

impl Default for TendonForces {
    fn default() -> Self {
        Self {
            target: ForceTable::default(),
            wrist: WristForces::default(),
            transition: 0.5,
        }
    }
}

impl TendonForces {
    /// Target force of one tendon (N).
    pub fn get(&self, digit: Digit, tendon: TendonKind) -> f64 {
        self.target[digit.index()][tendon.index()]
    }

    /// Sets the target force of one tendon (N).
    pub fn set(&mut self, digit: Digit, tendon: TendonKind, newtons: f64) {
        self.target[digit.index()][tendon.index()] = newtons;
    }

    /// Builder form of [`TendonForces::set`].
    pub fn with(mut self, digit: Digit, tendon: TendonKind, newtons: f64) -> Self {
        self.set(digit, tendon, newtons);
        self
    }

    /// Builder: one wrist tendon's target force (N).
    pub fn with_wrist(mut self, tendon: WristTendon, newtons: f64) -> Self {
        self.wrist[tendon.index()] = newtons;
        self
    }

    /// Builder: the transition duration (s).
    pub fn with_transition(mut self, seconds: f64) -> Self {
        self.transition = seconds;
        self
    }

    /// The forces of a named [`Preset`](crate::skeleton::Preset), reached over the default
    /// 0.5 s transition.
    ///
    /// ```
    /// use bevy_hand::prelude::*;
    ///
    /// let fist = TendonForces::preset(Preset::Fist).with_transition(0.3);
    /// assert!(fist.get(Digit::Index, TendonKind::Fdp) > 0.0);
    /// ```
    pub fn preset(preset: crate::skeleton::Preset) -> Self {
        Self {
            target: preset.forces(),
            ..default()
        }
    }
}

/// Joint angles for the hand to reach (rad, any subset of DOFs), on the [`Hand`] entity:
/// while present, each step's tendon forces are the least-effort ones whose equilibrium
/// stands there ([`forces_for_targets`](crate::skeleton::forces_for_targets)), with the
/// contact load, and are written back to [`TendonForces::target`]; removed, the forces stay
/// where the targets left them. A non-finite target is rejected with a
/// [`HandInputError`](super::HandInputError) and the targets before are kept.
/// [`HandStats::target_residual`](super::HandStats) is how far the hand stands from them.
///
/// ```
/// use bevy::prelude::*;
/// use bevy_hand::prelude::*;
///
/// // Point: the index straight, the other fingers curled, reached over 0.3 s.
/// let mut point = JointTargets::default().with_transition(0.3);
/// for finger in [Digit::Middle, Digit::Ring, Digit::Little] {
///     for (dof, degrees) in [(DofKind::McpFlexion, 80.0), (DofKind::Pip, 95.0), (DofKind::Dip, 60.0)] {
///         point = point.with_degrees(finger, dof, degrees);
///     }
/// }
/// let mut world = World::new();
/// world.spawn((Hand::default(), point));
/// ```
#[derive(Component, Clone, Debug, Default, PartialEq, Reflect)]
#[reflect(Component)]
pub struct JointTargets {
    /// The target angles (rad).
    pub angles: TargetAngles,
    /// How long the joints take to move there from where they stand when the targets change
    /// (s, ≥ 0; 0 is at once): the targets move linearly, and the forces follow each step.
    pub transition: f64,
}

impl JointTargets {
    /// Builder: one DOF's target (rad).
    pub fn with(mut self, digit: Digit, dof: DofKind, radians: f64) -> Self {
        self.angles.set(digit, dof, Some(radians));
        self
    }

    /// Builder: one DOF's target (degrees).
    pub fn with_degrees(self, digit: Digit, dof: DofKind, degrees: f64) -> Self {
        self.with(digit, dof, degrees.to_radians())
    }

    /// Builder: one wrist DOF's target (rad).
    pub fn with_wrist(mut self, dof: WristDof, radians: f64) -> Self {
        self.angles.set_wrist(dof, Some(radians));
        self
    }

    /// Builder: one wrist DOF's target (degrees).
    pub fn with_wrist_degrees(self, dof: WristDof, degrees: f64) -> Self {
        self.with_wrist(dof, degrees.to_radians())
    }

    /// Builder: the transition (s).
    pub fn with_transition(mut self, seconds: f64) -> Self {
        self.transition = seconds;
        self
    }

    /// The targets of the pose called `name` in `library` (for the crate's own library,
    /// [`PoseLibrary::builtin`](crate::skeleton::PoseLibrary::builtin)), reached at once; an
    /// unknown name or a non-finite angle is an error naming it.
    ///
    /// ```
    /// use bevy_hand::prelude::*;
    ///
    /// let pinch = JointTargets::from_pose(PoseLibrary::builtin(), "tip pinch")
    ///     .unwrap()
    ///     .with_transition(0.4);
    /// assert!(pinch.angles.get(Digit::Thumb, DofKind::CmcAbduction).is_some());
    /// ```
    pub fn from_pose(
        library: &crate::skeleton::PoseLibrary,
        name: &str,
    ) -> Result<Self, crate::skeleton::PoseError> {
        Ok(Self {
            angles: library.targets(name)?,
            transition: 0.0,
        })
    }

    /// Targets that hold every DOF of `digits` at `angles` (rad; usually the hand's own
    /// [`JointAngles`] now), at once: a grasp closed by tendon forces, then held by position.
    ///
    /// Held by fixed forces, digits that press an object give way together wherever their
    /// pushes do not balance on it (a pinch's by 0.1–0.2 N), and only the joints' springs
    /// stop them: the held object creeps. Held at their angles, the drive stage finds each
    /// step the forces that keep them there against the contact load, as a grip's muscles
    /// stiffen (a pinched cube carried by the hand slides 2.3 mm held by force, 0.2 mm held
    /// this way; `tests/avian.rs`).
    pub fn holding(angles: &JointAngles, digits: &[Digit]) -> Self {
        let mut targets = Self::default();
        for &digit in digits {
            for dof in DofKind::ALL {
                targets = targets.with(digit, dof, angles.get(digit, dof));
            }
        }
        targets
    }
}

/// The solved joint angles, on the [`Hand`] entity. Written by
/// [`HandSystems::Equilibrium`](super::HandSystems::Equilibrium).
#[derive(Component, Clone, Debug, Default, PartialEq, Reflect)]
#[reflect(Component)]
pub struct JointAngles {
    /// Joint angle (rad), indexed `[Digit::index()][DofKind::index()]`.
    pub angles: AngleTable,
    /// Torque the joint limit carries (N·m): the KKT multiplier, positive when the lower
    /// limit holds the joint, negative for the upper limit, 0 when free.
    pub limit_torque: AngleTable,
    /// Net tendon (and gravity) torque about each DOF (N·m).
    pub drive_torque: AngleTable,
    /// Torque of the tissue's contacts and of the rigid objects the bones rest on, about each
    /// DOF (N·m); zero unless [`HandSettings::tissue_reaction`](super::HandSettings) is on.
    /// With the limit torque it balances the drive and the joint stiffness: the
    /// [`HandStats::kkt_residual`](super::HandStats) includes it.
    pub contact_torque: AngleTable,
    /// The wrist's angles (rad), indexed by [`WristDof::index`]; zero without a wrist.
    pub wrist: WristAngles,
    /// Torque the wrist's limits carry (N·m), signed as `limit_torque`.
    pub wrist_limit_torque: WristAngles,
    /// Net tendon and gravity torque at the wrist (N·m).
    pub wrist_drive_torque: WristAngles,
}

impl JointAngles {
    /// One angle (rad).
    pub fn get(&self, digit: Digit, dof: DofKind) -> f64 {
        self.angles[digit.index()][dof.index()]
    }

    /// One angle (degrees), for display.
    pub fn degrees(&self, digit: Digit, dof: DofKind) -> f64 {
        self.get(digit, dof).to_degrees()
    }

    /// One wrist angle (rad).
    pub fn wrist(&self, dof: WristDof) -> f64 {
        self.wrist[dof.index()]
    }
}

/// The palm: a child of the [`Hand`] entity whose `Transform` is the hand frame in the
/// forearm frame, turned at the wrist (the identity for a hand without one). The bones, the
/// tissue and the skin are its children.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Reflect)]
#[reflect(Component)]
pub struct Palm {
    /// The hand it belongs to.
    pub hand: Entity,
}

/// A bone of a hand: a child of the hand's [`Palm`] whose `Transform` is its pose in the
/// hand frame, named after the bone ("index middle phalanx").
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Reflect)]
#[reflect(Component)]
pub struct Bone {
    /// The hand this bone belongs to.
    pub hand: Entity,
    /// Index into the hand's bone layout ([`crate::skeleton::bone_layout`]).
    pub index: usize,
    /// Which bone it is.
    pub id: BoneId,
}

/// Marks a bone that moves: a phalanx.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Reflect)]
#[reflect(Component)]
pub struct Phalanx {
    /// Which digit.
    pub digit: Digit,
    /// 0 = proximal, then middle (fingers) and distal.
    pub segment: usize,
}

impl Phalanx {
    pub(crate) fn from_bone(id: BoneId) -> Option<Self> {
        match id {
            BoneId::Phalanx(digit, segment) => Some(Self { digit, segment }),
            _ => None,
        }
    }
}

/// The force transition in progress, on the [`Hand`] entity: a copy of the simulation's,
/// written by [`HandSystems::Drive`](super::HandSystems::Drive); read it for the forces
/// actually applied.
#[derive(Component, Clone, Debug, Default, Reflect)]
#[reflect(Component)]
pub struct HandDrive {
    pub(crate) transition: ForceTransition,
}

impl HandDrive {
    /// The forces applied at the last step (N).
    pub fn applied(&self) -> &ForceTable {
        self.transition.current()
    }

    /// Fraction of the current transition done, in [0, 1].
    pub fn progress(&self) -> f64 {
        self.transition.progress()
    }
}
