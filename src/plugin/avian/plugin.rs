//! [`HandAvianPlugin`]: the coupling's systems, added beside avian's `PhysicsPlugins` and
//! [`HandPlugin`](crate::plugin::HandPlugin).

use avian3d::prelude::PhysicsSystems;
use bevy::prelude::*;

use super::super::objects::sync_objects;
use super::super::rig::rebuild_changed_hands;
use super::super::{HandStepSchedule, HandSystems, motion};
use super::{
    AvianStepTime, BoneCollider, BoneColliders, FromAvianCollider, HandAvianFrame,
    HandAvianSettings, apply_hand_loads, bodies_back_to_avian_poses, bodies_to_global_transforms,
    bone_colliders, capsule_loads_to_hands, colliders_to_objects, drive_bone_colliders,
    gather_capsule_impulses, gravity_from_avian, note_avian_step, step_avian_with_hands,
    track_hand_frames,
};

/// Couples the hands to avian3d 0.7 in the same App: avian's colliders become objects for the
/// hands, the bones kinematic capsules for avian, and the hands' loads act on dynamic bodies
/// (the [module](super) says which system does what, and when). Add it beside avian's
/// `PhysicsPlugins` and [`HandPlugin`](crate::plugin::HandPlugin), in any order; without it
/// the hands and avian's bodies do not meet.
///
/// ```
/// use avian3d::prelude::*;
/// use bevy::prelude::*;
/// use bevy_hand::prelude::*;
///
/// let mut app = App::new();
/// app.add_plugins((MinimalPlugins, TransformPlugin, bevy::asset::AssetPlugin::default()))
///     .add_plugins((PhysicsPlugins::default(), HandPlugin::default(), HandAvianPlugin));
/// app.finish();
/// app.cleanup();
/// // A collider is an object for the hands once the plugins' first update has seen it.
/// let ball = app.world_mut().spawn(Collider::sphere(0.02)).id();
/// app.update();
/// assert!(app.world().get::<HandObject>(ball).is_some());
/// ```
#[derive(Clone, Copy, Debug, Default)]
pub struct HandAvianPlugin;

impl Plugin for HandAvianPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<HandAvianSettings>()
            .init_resource::<AvianStepTime>()
            .register_type::<HandAvianSettings>()
            .register_type::<AvianStepTime>()
            .register_type::<FromAvianCollider>()
            .register_type::<BoneCollider>()
            .register_type::<BoneColliders>()
            .register_type::<HandAvianFrame>()
            .add_systems(Startup, step_avian_with_hands)
            .add_systems(
                PreUpdate,
                (gravity_from_avian, colliders_to_objects, bone_colliders)
                    .after(rebuild_changed_hands),
            )
            .add_systems(
                FixedPostUpdate,
                (
                    bodies_back_to_avian_poses,
                    motion::place_hands_at_fixed_time,
                    track_hand_frames,
                    (drive_bone_colliders, apply_hand_loads),
                )
                    .chain()
                    .in_set(PhysicsSystems::First),
            )
            .add_systems(
                FixedPostUpdate,
                (gather_capsule_impulses, note_avian_step).in_set(PhysicsSystems::Last),
            );
    }

    /// The hands' own schedule is known once every plugin is built, whatever their order.
    fn finish(&self, app: &mut App) {
        let Some(HandStepSchedule(schedule)) = app.world().get_resource().copied() else {
            panic!("HandAvianPlugin needs HandPlugin: add both (with avian's PhysicsPlugins)");
        };
        app.add_systems(
            schedule,
            (
                bodies_to_global_transforms
                    .before(sync_objects)
                    .in_set(HandSystems::Equilibrium),
                capsule_loads_to_hands.in_set(HandSystems::Drive),
            ),
        );
    }
}
