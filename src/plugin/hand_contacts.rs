//! What each bone of a hand touches this step, with the force: [`HandContacts`] on the hand,
//! and [`HandContactStart`] / [`HandContactEnd`] as messages and as observable entity events
//! (opt-in with [`HandContactEvents`], like avian's `CollisionEventsEnabled`). A contact is a
//! bone and an object between which force passes this step: through the tissue riding on the
//! bone, or by the bone's own barrier when it presses the object through the pulp.

use bevy::prelude::*;

use crate::skeleton::BoneId;

use super::objects::ObjectLinks;
use super::rig::HandRig;

/// One bone of a hand against one object over the last step, world frame.
#[derive(Clone, Copy, Debug, PartialEq, Reflect)]
pub struct HandContact {
    /// The bone whose tissue or barrier pushes; `None` for the palm pad, which rides on no
    /// single bone.
    pub bone: Option<BoneId>,
    /// The object entity (with avian, the collider's).
    pub object: Entity,
    /// Where the force acts (m): the pushes' points, weighted by their force.
    pub point: Vec3,
    /// The object's outward surface normal nearest that point (unit).
    pub normal: Vec3,
    /// The force the bone puts on the object (N): its tissue's contacts and its barrier.
    pub force: Vec3,
    /// Of that force, the barrier's (N): the bone pressing through the pulp.
    pub barrier_force: Vec3,
}

/// This step's contacts of a hand, one per bone and object, sorted by object then bone.
/// Inserted on every hand with tissue; empty while it touches nothing.
///
/// ```
/// use bevy::prelude::*;
/// use bevy_hand::plugin::HandContacts;
///
/// // The force on each object through each of the hand's bones.
/// fn forces(hands: Query<&HandContacts>) {
///     for contacts in &hands {
///         for c in &contacts.contacts {
///             info!("{:?} pushes {} with {:.2} N", c.bone, c.object, c.force.length());
///         }
///     }
/// }
/// # App::new().add_systems(Update, forces);
/// ```
#[derive(Component, Clone, Debug, Default, Reflect)]
#[reflect(Component)]
pub struct HandContacts {
    /// The contacts.
    pub contacts: Vec<HandContact>,
}

/// Put on a hand or an object to have [`HandContactStart`] and [`HandContactEnd`] triggered on
/// it as entity events, for observers. The messages are written for every contact either way.
#[derive(Component, Clone, Copy, Debug, Default, Reflect)]
#[reflect(Component)]
pub struct HandContactEvents;

/// A bone of a hand began to push an object this step. A message for every contact, and an
/// entity event on the hand and on the object if they have [`HandContactEvents`].
///
/// ```
/// use bevy::prelude::*;
/// use bevy_hand::plugin::{HandContactEvents, HandContactStart, HandObject};
///
/// // Hear when anything of a hand begins to push this ball, and how hard.
/// fn spawn_ball(mut commands: Commands) {
///     commands
///         .spawn((HandObject::sphere(0.02), HandContactEvents, Transform::default()))
///         .observe(|touch: On<HandContactStart>| {
///             info!("{:?} pushes with {:.2} N", touch.bone, touch.force.length());
///         });
/// }
/// # App::new().add_systems(Startup, spawn_ball);
/// ```
#[derive(EntityEvent, Message, Clone, Copy, Debug, PartialEq)]
pub struct HandContactStart {
    /// The entity the event is triggered on, the hand or the object; the message's is the
    /// object.
    #[event_target]
    pub entity: Entity,
    /// The hand.
    pub hand: Entity,
    /// The object.
    pub object: Entity,
    /// The bone that pushes (`None` for the palm pad).
    pub bone: Option<BoneId>,
    /// Where (m, world frame).
    pub point: Vec3,
    /// The object's outward normal there (world frame).
    pub normal: Vec3,
    /// The force on the object (N, world frame).
    pub force: Vec3,
}

/// A bone of a hand stopped pushing an object this step (or the object or the hand's tissue
/// went away). A message, and an entity event like [`HandContactStart`].
#[derive(EntityEvent, Message, Clone, Copy, Debug, PartialEq)]
pub struct HandContactEnd {
    /// The entity the event is triggered on, the hand or the object; the message's is the
    /// object.
    #[event_target]
    pub entity: Entity,
    /// The hand.
    pub hand: Entity,
    /// The object.
    pub object: Entity,
    /// The bone that pushed.
    pub bone: Option<BoneId>,
}

/// The order contacts are kept in, to compare two steps' lists by one merge walk.
fn key(c: &HandContact) -> (Entity, Option<BoneId>) {
    (c.object, c.bone)
}

/// What [`report_hand_contacts`] reads of a hand: its simulation, forearm, objects, last
/// contacts and whether it asked for events.
type ReportingHand = (
    Entity,
    &'static HandRig,
    &'static GlobalTransform,
    Option<&'static ObjectLinks>,
    Option<&'static mut HandContacts>,
    Has<HandContactEvents>,
);

/// After the contact reaction stage: each hand's pushes on its objects summed by bone and
/// object into [`HandContacts`], and the contacts that began and ended since the last step as
/// messages and events. The lists are reused, so a step allocates only when a hand touches
/// more than it ever has.
pub(crate) fn report_hand_contacts(
    mut commands: Commands,
    mut hands: Query<ReportingHand>,
    observed: Query<(), With<HandContactEvents>>,
    mut started: MessageWriter<HandContactStart>,
    mut ended: MessageWriter<HandContactEnd>,
    mut before: Local<Vec<HandContact>>,
    mut weights: Local<Vec<f32>>,
) {
    for (hand, rig, forearm, links, contacts, hand_observed) in &mut hands {
        let Some(mut contacts) = contacts else {
            if rig.sim.tissue.is_some() {
                commands.entity(hand).insert(HandContacts::default());
            }
            continue;
        };
        // A hand whose tissue went away touches nothing: its contacts end.
        let pushes = rig
            .sim
            .tissue
            .as_ref()
            .map_or(&[][..], |t| t.object_pushes());
        let frame = rig.hand_frame(forearm);
        let (_, rotation, _) = frame.to_scale_rotation_translation();
        before.clone_from(&contacts.contacts);
        let now = &mut contacts.contacts;
        now.clear();
        // Each contact's summed push magnitudes (N), its point's weight; in `now`'s order.
        weights.clear();
        for push in pushes {
            let Some(object) = links.and_then(|l| l.entity(push.object)) else {
                continue;
            };
            let force = push.force.as_vec3();
            // The point is summed with the force's magnitude as weight, divided out below.
            let weight = force.length();
            if weight == 0.0 || !weight.is_finite() {
                continue;
            }
            let barrier = if push.bone { force } else { Vec3::ZERO };
            let point = push.point.as_vec3() * weight;
            match now
                .iter()
                .position(|c| c.object == object && c.bone == push.by)
            {
                Some(i) => {
                    let c = &mut now[i];
                    c.force += force;
                    c.barrier_force += barrier;
                    c.point += point;
                    weights[i] += weight;
                }
                None => {
                    now.push(HandContact {
                        bone: push.by,
                        object,
                        point,
                        normal: Vec3::ZERO,
                        force,
                        barrier_force: barrier,
                    });
                    weights.push(weight);
                }
            }
        }
        for (c, weight) in now.iter_mut().zip(weights.iter()) {
            let in_hand = c.point / *weight;
            let index = links.and_then(|l| l.index_of(c.object));
            let surface = index.and_then(|k| {
                let o = rig.sim.tissue.as_ref()?.objects().get(k)?;
                o.touch(&o.pose(), in_hand.as_dvec3(), 0.01, None)
            });
            c.normal = surface.map_or(-c.force.normalize_or_zero(), |t| t.normal.as_vec3());
            c.normal = rotation * c.normal;
            c.point = frame.transform_point(in_hand);
            c.force = rotation * c.force;
            c.barrier_force = rotation * c.barrier_force;
        }
        now.sort_by_key(key);
        let (mut i, mut j) = (0, 0);
        loop {
            let (old, new) = (before.get(i), now.get(j));
            let starts = match (old, new) {
                (Some(o), Some(n)) if key(o) == key(n) => {
                    i += 1;
                    j += 1;
                    continue;
                }
                (Some(o), Some(n)) => key(n) < key(o),
                (Some(_), None) => false,
                (None, Some(_)) => true,
                (None, None) => break,
            };
            if starts {
                let c = now[j];
                let event = |entity| HandContactStart {
                    entity,
                    hand,
                    object: c.object,
                    bone: c.bone,
                    point: c.point,
                    normal: c.normal,
                    force: c.force,
                };
                started.write(event(c.object));
                trigger(
                    &mut commands,
                    hand_observed,
                    &observed,
                    hand,
                    c.object,
                    event,
                );
                j += 1;
            } else {
                let c = before[i];
                let event = |entity| HandContactEnd {
                    entity,
                    hand,
                    object: c.object,
                    bone: c.bone,
                };
                ended.write(event(c.object));
                trigger(
                    &mut commands,
                    hand_observed,
                    &observed,
                    hand,
                    c.object,
                    event,
                );
                i += 1;
            }
        }
    }
}

/// Triggers `event` on the hand and on the object, each if it asked for contact events.
fn trigger<E: for<'a> EntityEvent<Trigger<'a>: Default>>(
    commands: &mut Commands,
    hand_observed: bool,
    observed: &Query<(), With<HandContactEvents>>,
    hand: Entity,
    object: Entity,
    event: impl Fn(Entity) -> E,
) {
    if hand_observed {
        commands.trigger(event(hand));
    }
    if observed.contains(object) {
        commands.trigger(event(object));
    }
}
