//! Several hands in one world, touching each other: an actor's two hands, or two actors'.
//!
//! Each hand keeps its own stages ([`HandSimulation`]): its drive and its equilibrium in its
//! own frame. Their tissue is one [`TissueSystem`] in the world frame
//! ([`TissueSystem::for_hands`]), so a pulp of one hand rests on the other hand's surface
//! exactly as it rests on a neighbouring finger of its own, and the same bounds hold. The reaction stage then gives each hand its side of every contact: one force,
//! gathered with opposite signs by the two hands it joins.
//!
//! [`HandWorld::step`] is the pipeline, written once:
//!
//! 1. every hand's [`drive`](HandSimulation::drive) and
//!    [`equilibrium`](HandSimulation::equilibrium), in its own frame;
//! 2. [`place`](HandWorld::place): every hand's bones carried into the world by its root;
//! 3. the shared tissue's step ([`TissueSystem::step`]);
//! 4. every hand's contact reaction from its parts of the shared tissue;
//! 5. every hand's skin ([`set_skin`](HandWorld::set_skin)) over its bones and its part of the
//!    shared tissue, in its hand frame.
//!
//! The world's hands carry no tissue of their own. Rigid objects posed in the world
//! ([`add_object`](HandWorld::add_object)) are touched by every hand's tissue, and every hand's
//! bones stop at them, each seeing them in its own frame.
//!
//! ```
//! use bevy_hand::anatomy::HandModel;
//! use bevy_hand::simulation::HandWorld;
//! use bevy_hand::skeleton::BonePose;
//! use bevy_hand::tissue::{TissueConfig, TissueStepOptions};
//! use glam::{DQuat, DVec3};
//!
//! // A right hand, and a left hand turned palm up 6 cm below it.
//! let left = BonePose {
//!     rotation: DQuat::from_rotation_x(std::f64::consts::PI),
//!     translation: DVec3::new(0.0, -0.06, 0.0),
//! };
//! let mut world = HandWorld::new(
//!     &[(HandModel::generic(), BonePose::default()), (HandModel::generic().mirrored(), left)],
//!     &TissueConfig::default(),
//! )
//! .unwrap();
//! for _ in 0..5 {
//!     let stats = world.step(0.01, &TissueStepOptions::default());
//!     assert!(stats.max_penetration_after <= 5e-5);
//! }
//! ```

use glam::DVec3;

use crate::anatomy::HandModel;
use crate::contact::{ContactObject, ObjectError, ObjectLoad};
use crate::skeleton::{BonePose, HandSolution};
use crate::skin::SkinError;
use crate::tissue::{
    HandSlot, TissueConfig, TissueError, TissueStepOptions, TissueStepStats, TissueSystem,
};

use super::reaction::TissueView;
use super::world_skin::WorldSkin;
use super::{HandSimulation, is_step};

/// Several hands whose tissue touches, stepped together.
pub struct HandWorld {
    /// The hands, each with its own drive, targets and loads. Their `tissue` and `skin` stay
    /// `None`: the tissue is the world's, and so are the skins ([`skin`](Self::skin)).
    pub hands: Vec<HandSimulation>,
    /// The tissue of every hand, in the world frame.
    pub tissue: TissueSystem,
    /// Each hand's place in [`tissue`](Self::tissue).
    pub slots: Vec<HandSlot>,
    /// What each hand's last equilibrium found.
    pub solutions: Vec<HandSolution>,
    /// Each hand's frame in the world: maps its hand-frame points (m) to world points (m).
    roots: Vec<BonePose>,
    /// The tissue's pose list at the last step (world frame).
    poses: Vec<BonePose>,
    /// The tissue's pose list at the step before.
    previous: Vec<BonePose>,
    /// The tissue every hand was built with.
    pub(super) config: TissueConfig,
    /// Each hand's skin, if it has one ([`set_skin`](Self::set_skin)).
    pub(super) skins: Vec<Option<WorldSkin>>,
}

/// What [`HandWorld::new`] and [`HandWorld::set_root`] refuse.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WorldError {
    /// The tissue config does not validate.
    #[error("tissue: {0}")]
    Tissue(TissueError),
    /// A root pose that is not finite or whose rotation is not a unit quaternion.
    #[error("hands[{hand}].root = {pose:?} is not a finite pose with a unit rotation")]
    Root {
        /// Which hand.
        hand: usize,
        /// The pose given.
        pose: BonePose,
    },
    /// No hand of that index.
    #[error("hands[{0}] does not exist")]
    NoHand(usize),
    /// The skin config does not build.
    #[error("skin: {0}")]
    Skin(SkinError),
}

fn is_pose(pose: &BonePose) -> bool {
    pose.translation.is_finite()
        && pose.rotation.is_finite()
        && (pose.rotation.length() - 1.0).abs() < 1e-6
}

impl HandWorld {
    /// The `hands`, each a model at rest with its frame in the world, all with tissue built
    /// from `tissue`. A config that does not validate or a root that is not a pose is an
    /// error naming it.
    pub fn new(hands: &[(HandModel, BonePose)], tissue: &TissueConfig) -> Result<Self, WorldError> {
        tissue.validate().map_err(WorldError::Tissue)?;
        for (hand, (_, root)) in hands.iter().enumerate() {
            if !is_pose(root) {
                return Err(WorldError::Root { hand, pose: *root });
            }
        }
        let models: Vec<_> = hands.iter().map(|(m, _)| (m, tissue)).collect();
        let (system, slots) = TissueSystem::for_hands(&models);
        let count = slots.last().map_or(0, |s| s.bones.end);
        let mut world = Self {
            hands: hands
                .iter()
                .map(|(m, _)| HandSimulation::new(m.clone(), None))
                .collect(),
            tissue: system,
            slots,
            solutions: vec![HandSolution::default(); hands.len()],
            roots: hands.iter().map(|(_, r)| *r).collect(),
            poses: vec![BonePose::default(); count],
            previous: Vec::new(),
            config: tissue.clone(),
            skins: Vec::new(),
        };
        world.place();
        world.previous.clone_from(&world.poses);
        Ok(world)
    }

    /// Hand `hand`'s frame in the world.
    pub fn root(&self, hand: usize) -> Option<BonePose> {
        self.roots.get(hand).copied()
    }

    /// Moves hand `hand`'s frame in the world to `root`; the next step sweeps it there. A pose
    /// that is not finite or an unknown hand is an error, and the root is kept.
    pub fn set_root(&mut self, hand: usize, root: BonePose) -> Result<(), WorldError> {
        if !is_pose(&root) {
            return Err(WorldError::Root { hand, pose: root });
        }
        let slot = self.roots.get_mut(hand).ok_or(WorldError::NoHand(hand))?;
        *slot = root;
        Ok(())
    }

    /// The tissue's pose list at the last step (world frame): per hand its root, then its
    /// bones ([`HandSlot`]).
    pub fn poses(&self) -> &[BonePose] {
        &self.poses
    }

    /// A point of hand `hand`'s frame (m) in the world (m).
    pub fn to_world(&self, hand: usize, point: DVec3) -> DVec3 {
        self.root(hand).map_or(point, |r| r.transform_point(point))
    }

    /// Advances every hand by `dt` (s); returns the shared tissue's statistics. A `dt` that
    /// is not finite and positive changes nothing.
    pub fn step(&mut self, dt: f64, options: &TissueStepOptions) -> TissueStepStats {
        if !is_step(dt) {
            return TissueStepStats::default();
        }
        for (hand, solution) in self.hands.iter_mut().zip(&mut self.solutions) {
            hand.drive(dt);
            *solution = hand.equilibrium();
        }
        self.previous.clone_from(&self.poses);
        self.place();
        let stats = self.tissue.step(&self.previous, &self.poses, dt, options);
        for (h, ((hand, slot), root)) in self
            .hands
            .iter_mut()
            .zip(&self.slots)
            .zip(&self.roots)
            .enumerate()
        {
            let view = TissueView {
                poses: &self.poses,
                parts: slot.parts.clone(),
                to_hand: Some(root.inverse()),
            };
            hand.react(Some(&mut self.tissue), Some(&view), h as u8);
        }
        for hand in 0..self.skins.len() {
            self.place_skin(hand);
        }
        stats
    }

    /// How many surface nodes of hand `from` rest on a surface of hand `on` after the last
    /// step (zero for an unknown hand).
    pub fn contacts_between(&self, from: usize, on: usize) -> usize {
        let (Some(a), Some(b)) = (self.slots.get(from), self.slots.get(on)) else {
            return 0;
        };
        let surfaces = &self.tissue.collision.surfaces;
        a.parts
            .clone()
            .filter_map(|p| Some((self.tissue.parts.get(p)?, surfaces.get(p)?)))
            .map(|(part, surface)| {
                (0..part.constraints.len())
                    .filter(|&i| {
                        part.constraints[i].is_contact()
                            && surface
                                .resting_surface(i)
                                .is_some_and(|q| b.parts.contains(&q))
                    })
                    .count()
            })
            .sum()
    }

    /// Adds a rigid object (posed in the world) that every hand's tissue touches and every
    /// hand's bones stop at; returns its index.
    pub fn add_object(&mut self, object: ContactObject) -> usize {
        self.tissue.add_object(object)
    }

    /// Moves object `k` to `pose` (world frame) by the end of the next step. A pose that is
    /// not finite or an unknown object is an error, and the object stays.
    pub fn move_object(&mut self, k: usize, pose: BonePose) -> Result<(), ObjectError> {
        self.tissue.move_object(k, pose)
    }

    /// The world's rigid objects.
    pub fn objects(&self) -> &[ContactObject] {
        self.tissue.objects()
    }

    /// The hands' load on each object over the last step (world frame): both hands' tissue
    /// contacts and bones' pushes, one per object.
    pub fn object_loads(&self) -> &[ObjectLoad] {
        self.tissue.object_loads()
    }

    /// Carries every hand's bone poses into the world's pose list by its root.
    pub fn place(&mut self) {
        for ((slot, root), hand) in self.slots.iter().zip(&self.roots).zip(&self.hands) {
            slot.place(root, &hand.poses, &mut self.poses);
        }
    }
}
