//! What a contact is: the rigid obstacles the tissue touches ([`ContactObject`], a parry shape
//! and a pose, kinematic), Coulomb [`Friction`] and the step that decides whether a contact
//! sticks or slides, the resting contacts that persist from step to step and how they
//! [`Hold`], and the bones' friction where they push an object through the pulp
//! ([`BoneSite`]).
//!
//! ```
//! use bevy_hand::contact::ContactObject;
//! use bevy_hand::skeleton::BonePose;
//! use parry3d::shape::SharedShape;
//!
//! // A 30 mm ball posed in the hand frame; a ball of no size is refused, naming the field.
//! let ball = ContactObject::new(SharedShape::ball(0.015), BonePose::default());
//! assert!(ball.is_ok());
//! assert!(ContactObject::new(SharedShape::ball(0.0), BonePose::default()).is_err());
//! ```
//!
//! [`collision`](crate::collision) finds the contacts and judges whether resting ones still
//! hold; [`tissue`](crate::tissue) constrains its nodes by them and sums the loads on the
//! objects; [`simulation`](crate::simulation) carries them to the joints.

mod bone_anchor;
mod bone_friction;
mod friction;
mod load;
mod object;
mod resting;

pub use bone_anchor::BoneSite;
pub use bone_friction::BONE_STICK_STIFFNESS;
pub use friction::Friction;
pub use load::{ObjectLoad, ObjectPush};
pub(crate) use object::ObjectAt;
pub use object::{BONE_CLEARANCE, ContactObject, ObjectError, Touch, validate_pose};
pub use resting::{CONTACT_MARGIN, CONTACT_SLIP, Hold, Obstacle};
pub(crate) use resting::{NO_CONTACT, RestingContacts};
