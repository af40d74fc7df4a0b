//! [`Grasp`]: put it on a hand to close it on an object ([`GraspControl`] drives the
//! tendons), remove it to let go. [`GraspState`] says where the grasp stands; [`GraspHeld`],
//! [`GraspFailed`] and [`GraspReleased`] are messages.

use bevy::prelude::*;

use crate::anatomy::Digit;
use crate::simulation::{GraspControl, GraspKind, GraspPhase};

use super::components::{JointTargets, TendonForces};
use super::error::{HandError, HandInputError};
use super::objects::{HandObject, ObjectLinks};
use super::rig::{HandRig, pose_to_transform};

/// How long the hand takes to open to the pre-shape when a grasp is removed (s).
pub const RELEASE_TIME: f64 = 0.3;

/// Close this hand on `object` (an entity with a [`HandObject`]; with avian, any collider):
/// pre-shape, close until each pressing digit pushes the object with `force`, then hold the
/// digits where they stand. The grasp drives the hand's [`TendonForces`] each step while it
/// closes (a hand's [`JointTargets`] would override them: remove those), and puts
/// [`JointTargets`] at the reached angles on the hand once it holds. Removing the component
/// lets go: the targets are removed and the hand opens to the pre-shape over
/// [`RELEASE_TIME`].
///
/// ```
/// use bevy::prelude::*;
/// use bevy_hand::prelude::*;
///
/// let mut app = App::new();
/// app.add_plugins((MinimalPlugins, TransformPlugin, HandPlugin::default()))
///     .insert_resource(bevy::time::TimeUpdateStrategy::ManualDuration(
///         std::time::Duration::from_millis(10),
///     ));
/// // A 60 mm ball held in the palm: the type is chosen by its size (a power sphere).
/// let ball = app
///     .world_mut()
///     .spawn((HandObject::sphere(0.03), Transform::from_xyz(0.08, -0.055, 0.005)))
///     .id();
/// let hand = app
///     .world_mut()
///     .spawn((Hand::default(), HandTissue::default(), Grasp::new(ball).with_force(1.0)))
///     .id();
/// for _ in 0..150 {
///     app.update();
/// }
/// let state = app.world().get::<GraspState>(hand).unwrap();
/// assert_eq!(state.kind, GraspKind::PowerSphere);
/// assert_eq!(state.phase, GraspPhase::Holding);
/// ```
#[derive(Component, Clone, Copy, Debug, PartialEq, Reflect)]
#[reflect(Component)]
pub struct Grasp {
    /// The object to close on.
    pub object: Entity,
    /// The grasp type, or `None` to choose it by the object's size ([`GraspKind::auto`]).
    pub kind: Option<GraspKind>,
    /// Each pressing digit's target push on the object (N).
    pub force: f64,
}

impl Grasp {
    /// A grasp of `object`, its type chosen by its size, pressing 1 N a digit.
    pub fn new(object: Entity) -> Self {
        Self {
            object,
            kind: None,
            force: 1.0,
        }
    }

    /// Builder: the grasp type.
    pub fn with_kind(mut self, kind: GraspKind) -> Self {
        self.kind = Some(kind);
        self
    }

    /// Builder: each pressing digit's target push (N).
    pub fn with_force(mut self, newtons: f64) -> Self {
        self.force = newtons;
        self
    }
}

/// Where a hand's [`Grasp`] stands, written each step while it has one.
#[derive(Component, Clone, Debug, PartialEq, Reflect)]
#[reflect(Component)]
pub struct GraspState {
    /// The object.
    pub object: Entity,
    /// The type, as asked for or as chosen.
    pub kind: GraspKind,
    /// Closing, holding, or failed with the digits that missed.
    pub phase: GraspPhase,
    /// Each digit's push on the object at the last step (N, by [`Digit::index`]).
    pub force: [f64; Digit::COUNT],
    /// Where a pinch or a hook holds its object, in the hand's frame (m): the object's pose
    /// for the grasp to close on it ([`GraspControl::placement`]); `None` for the others.
    /// The hand's transform times this is where the object should be.
    pub placement: Option<Transform>,
}

/// A hand's grasp came to hold its object: every pressing digit pushes at least
/// [`HOLD_SHARE`](crate::simulation::HOLD_SHARE) of its target.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct GraspHeld {
    /// The hand.
    pub hand: Entity,
    /// The object.
    pub object: Entity,
    /// The grasp type.
    pub kind: GraspKind,
}

/// A hand's grasp failed: `digits` closed all the way without pushing the object. The hand
/// keeps its forces until the grasp is removed or changed. A grasp of an entity that is no
/// object for the hands (or has stopped being one) fails with no digits and is removed, as
/// is one with a bad force (a [`HandInputError`] too).
#[derive(Message, Clone, Debug, PartialEq)]
pub struct GraspFailed {
    /// The hand.
    pub hand: Entity,
    /// The object.
    pub object: Entity,
    /// The digits that missed.
    pub digits: Vec<Digit>,
}

/// A hand let go of its object: its [`Grasp`] was removed.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct GraspReleased {
    /// The hand.
    pub hand: Entity,
    /// The object.
    pub object: Entity,
}

/// A grasp under way: its controller, and the grasp it was made for.
#[derive(Component)]
pub(crate) struct GraspDriver {
    control: GraspControl,
    made_for: Grasp,
}

/// What [`run_grasps`] reads and writes of a hand.
type GraspingHand = (
    Entity,
    &'static HandRig,
    Option<&'static Grasp>,
    Option<&'static mut GraspDriver>,
    Option<&'static ObjectLinks>,
    Option<&'static mut TendonForces>,
    Option<&'static mut GraspState>,
);

/// What [`run_grasps`] tells: the grasps' messages and bad input.
#[derive(bevy::ecs::system::SystemParam)]
pub(crate) struct GraspMessages<'w> {
    held: MessageWriter<'w, GraspHeld>,
    failed: MessageWriter<'w, GraspFailed>,
    released: MessageWriter<'w, GraspReleased>,
    errors: MessageWriter<'w, HandInputError>,
}

/// Stage 1, before the drive: each grasp's controller reads the last step's pushes on its
/// object and sets the hand's tendon forces; a removed grasp opens the hand.
pub(crate) fn run_grasps(
    time: Res<Time>,
    mut commands: Commands,
    mut hands: Query<GraspingHand>,
    objects: Query<&HandObject>,
    mut heard: GraspMessages,
) {
    let GraspMessages {
        held,
        failed,
        released,
        errors,
    } = &mut heard;
    let dt = time.delta_secs_f64();
    for (hand, rig, grasp, driver, links, forces, state) in &mut hands {
        let Some(grasp) = grasp else {
            if let Some(driver) = driver {
                let open = TendonForces {
                    target: driver.control.open_forces(),
                    transition: RELEASE_TIME,
                    ..forces.as_deref().cloned().unwrap_or_default()
                };
                commands
                    .entity(hand)
                    .insert(open)
                    .remove::<(GraspDriver, GraspState, JointTargets)>();
                released.write(GraspReleased {
                    hand,
                    object: driver.made_for.object,
                });
            }
            continue;
        };
        let Ok(object) = objects.get(grasp.object) else {
            // Heard once: the grasp is taken off the hand.
            warn!("hand {hand}: grasp of {}: not a hand object", grasp.object);
            failed.write(GraspFailed {
                hand,
                object: grasp.object,
                digits: Vec::new(),
            });
            commands
                .entity(hand)
                .remove::<(Grasp, GraspDriver, GraspState)>();
            continue;
        };
        // The object joins the hand's tissue a step after it appears.
        let Some(index) = links.and_then(|l| l.index_of(grasp.object)) else {
            continue;
        };
        let mut driver = match driver {
            Some(d) if d.made_for == *grasp => d,
            stale => {
                let size = object.shape.0.compute_local_aabb().extents().as_dvec3();
                let kind = grasp.kind.unwrap_or_else(|| GraspKind::auto(size));
                match GraspControl::new(
                    &rig.sim.model,
                    kind,
                    index,
                    [grasp.force; Digit::COUNT],
                    size,
                    &rig.sim.digit_solver(),
                ) {
                    Ok(control) => match stale {
                        Some(mut d) => {
                            d.control = control;
                            d.made_for = *grasp;
                        }
                        None => {
                            commands.entity(hand).insert(GraspDriver {
                                control,
                                made_for: *grasp,
                            });
                        }
                    },
                    Err(error) => {
                        warn!("hand {hand}: {error}");
                        errors.write(HandInputError {
                            hand,
                            error: HandError::Grasp(error),
                        });
                        commands
                            .entity(hand)
                            .remove::<(Grasp, GraspDriver, GraspState)>();
                    }
                }
                continue;
            }
        };
        let control = &mut driver.control;
        control.object = index;
        let before = control.phase.clone();
        control.update(&rig.sim, dt);
        match (&before, &control.phase) {
            (GraspPhase::Closing, GraspPhase::Holding) => {
                held.write(GraspHeld {
                    hand,
                    object: grasp.object,
                    kind: control.kind,
                });
            }
            (GraspPhase::Failed(_), _) => {}
            (_, GraspPhase::Failed(digits)) => {
                failed.write(GraspFailed {
                    hand,
                    object: grasp.object,
                    digits: digits.clone(),
                });
            }
            _ => {}
        }
        if let Some(hold) = control.hold_targets()
            && !matches!(before, GraspPhase::Holding)
            && control.phase == GraspPhase::Holding
        {
            commands.entity(hand).insert(JointTargets {
                angles: *hold,
                transition: 0.0,
            });
        }
        let target = control.forces();
        match forces {
            Some(mut f) => {
                if f.target != target || f.transition != 0.0 {
                    f.target = target;
                    f.transition = 0.0;
                }
            }
            None => {
                commands.entity(hand).insert(TendonForces {
                    target,
                    transition: 0.0,
                    ..default()
                });
            }
        }
        match state {
            Some(mut s) => {
                s.object = grasp.object;
                s.kind = control.kind;
                if s.phase != control.phase {
                    s.phase.clone_from(&control.phase);
                }
                s.force = control.force;
                s.placement = control.placement().as_ref().map(pose_to_transform);
            }
            None => {
                commands.entity(hand).insert(GraspState {
                    object: grasp.object,
                    kind: control.kind,
                    phase: control.phase.clone(),
                    force: control.force,
                    placement: control.placement().as_ref().map(pose_to_transform),
                });
            }
        }
    }
}
