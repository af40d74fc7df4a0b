//! Objects of the scene in the app: any entity with a [`HandObject`] and a `GlobalTransform`
//! is a rigid object every hand's tissue touches, moved by its transform (kinematic). Each
//! step the hands' load on it lands in its [`HandObjectLoad`], and contact start and end are
//! messages, like avian's `CollisionStart` / `CollisionEnd`.

use bevy::prelude::*;
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;

use crate::contact::{ContactObject, Friction};
use crate::skeleton::BonePose;

use super::rig::HandRig;

/// A parry3d shape, in the object entity's frame (m).
#[derive(Clone)]
pub struct ObjectShape(pub SharedShape);

impl Default for ObjectShape {
    /// A 20 mm ball.
    fn default() -> Self {
        Self(SharedShape::ball(0.01))
    }
}

impl std::fmt::Debug for ObjectShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ObjectShape({:?})", self.0.shape_type())
    }
}

/// Put this on any entity with a `GlobalTransform` to make it an object the hands' tissue
/// cannot enter. A degenerate shape is reported once as a warning and the object is left out.
///
/// Kinematic: it goes where its transform puts it, and after each step its
/// [`HandObjectLoad`] holds the hands' force on it. Make one of a parry shape
/// ([`HandObject::new`], parry re-exported as [`crate::parry3d`]), of a Bevy primitive
/// (`HandObject::from(Sphere::new(0.02))`: `Sphere`, `Cuboid`, `Cylinder`, `Capsule3d`,
/// `Cone`) or of a `Mesh` ([`HandObject::from_mesh`]). With `HandAvianPlugin` (feature
/// `avian`) every avian `Collider` gets one by itself.
///
/// ```
/// use bevy::prelude::*;
/// use bevy_hand::prelude::*;
///
/// let mut world = World::new();
/// // A 30 mm × 80 mm cylinder across the palm, its axis along the hand frame's Z.
/// world.spawn((
///     HandObject::cylinder(0.015, 0.04),
///     Transform::from_xyz(0.105, -0.045, 0.01).with_rotation(Quat::from_rotation_x(1.5708)),
/// ));
/// ```
#[derive(Component, Clone, Debug, Default, Reflect)]
#[reflect(Component)]
pub struct HandObject {
    /// The shape (m, in the entity's frame; the entity's scale is not applied).
    #[reflect(ignore)]
    pub shape: ObjectShape,
    /// Its Coulomb friction against skin.
    pub friction: Friction,
}

impl HandObject {
    /// An object of `shape` with skin-like friction.
    pub fn new(shape: SharedShape) -> Self {
        Self {
            shape: ObjectShape(shape),
            friction: Friction::default(),
        }
    }

    /// A ball of `radius` (m) about the entity's origin.
    ///
    /// ```
    /// use bevy::prelude::*;
    /// use bevy_hand::prelude::*;
    ///
    /// // A 60 mm ball 5 cm along the fingers and 4 cm palmar of a hand at the origin.
    /// let mut world = World::new();
    /// world.spawn((HandObject::sphere(0.03), Transform::from_xyz(0.05, -0.04, 0.0)));
    /// ```
    pub fn sphere(radius: f32) -> Self {
        Self::new(SharedShape::ball(radius))
    }

    /// A box of `half_size` (m, half its edge along each axis of the entity's frame).
    pub fn cuboid(half_size: Vec3) -> Self {
        Self::new(SharedShape::cuboid(half_size.x, half_size.y, half_size.z))
    }

    /// A cylinder of `radius` (m) along the entity's Y axis, `half_height` (m) either side
    /// of its origin, as Bevy's `Cylinder`.
    pub fn cylinder(radius: f32, half_height: f32) -> Self {
        Self::new(SharedShape::cylinder(half_height, radius))
    }

    /// A capsule of `radius` (m) along the entity's Y axis, its segment `half_length` (m)
    /// either side of its origin, as Bevy's `Capsule3d`.
    pub fn capsule(radius: f32, half_length: f32) -> Self {
        Self::new(SharedShape::capsule_y(half_length, radius))
    }

    /// Builder: its friction against skin.
    pub fn with_friction(mut self, friction: Friction) -> Self {
        self.friction = friction;
        self
    }
}

/// What the hands did to an object in the last step, world frame.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Reflect)]
#[reflect(Component)]
pub struct HandObjectLoad {
    /// Force the hands exert on it (N).
    pub force: Vec3,
    /// Torque the hands exert on it about its origin (N·m).
    pub torque: Vec3,
    /// Of the force, the bones' push through the pulp (N): the equilibrium's barriers where
    /// the bones rest on it.
    pub bone_force: Vec3,
    /// Of the torque, the bones' (N·m).
    pub bone_torque: Vec3,
    /// Of the bones' force, their friction (N): each pushing bone's at most μₛ times its push.
    pub bone_friction: Vec3,
    /// How fast the force grows as the object moves into the hands (N/m): an upper bound,
    /// the summed stiffness of the tissue's contacts and the bones' barriers that carry it.
    pub stiffness: f32,
    /// How fast the torque grows as the object turns into the hands (N·m/rad), likewise.
    pub rotational_stiffness: f32,
    /// How much the tissue resists the object's motion against it (N·s/m).
    pub damping: f32,
    /// Tissue nodes resting on it.
    pub contacts: usize,
    /// The hand with the most contacts on it, if any: the frame the load moves with.
    pub hand: Option<Entity>,
}

impl HandObjectLoad {
    /// Adds another hand's load on the same object; `hand` becomes the one with the most
    /// contacts.
    fn add(&mut self, other: &HandObjectLoad) {
        if other.contacts > self.contacts {
            self.hand = other.hand;
        }
        self.force += other.force;
        self.torque += other.torque;
        self.bone_force += other.bone_force;
        self.bone_torque += other.bone_torque;
        self.bone_friction += other.bone_friction;
        self.stiffness += other.stiffness;
        self.rotational_stiffness += other.rotational_stiffness;
        self.damping += other.damping;
        self.contacts += other.contacts;
    }
}

/// A hand's tissue started touching an object this step: a node came to rest on it.
///
/// ```
/// use bevy::prelude::*;
/// use bevy_hand::prelude::*;
///
/// // Logs each touch, and the force the hands then put on the object.
/// fn touches(mut started: MessageReader<ObjectContactStarted>, loads: Query<&HandObjectLoad>) {
///     for touch in started.read() {
///         let force = loads.get(touch.object).map_or(0.0, |l| l.force.length());
///         info!("hand {} touched {} ({force:.2} N)", touch.hand, touch.object);
///     }
/// }
/// App::new().add_plugins((MinimalPlugins, HandPlugin::default())).add_systems(Update, touches);
/// ```
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub struct ObjectContactStarted {
    /// The hand.
    pub hand: Entity,
    /// The object entity.
    pub object: Entity,
}

/// A hand's tissue stopped touching an object this step: no node rests on it any more.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub struct ObjectContactEnded {
    /// The hand.
    pub hand: Entity,
    /// The object entity.
    pub object: Entity,
}

/// Per hand, the object entities in the order of its tissue's objects, and whether each
/// touched after the last step. Internal.
#[derive(Component, Default)]
pub(crate) struct ObjectLinks {
    entities: Vec<Entity>,
    touching: Vec<bool>,
    /// Entities whose shape was rejected, so the warning is given once.
    rejected: Vec<Entity>,
}

impl ObjectLinks {
    /// The entity of the hand's object `k`.
    pub(crate) fn entity(&self, k: usize) -> Option<Entity> {
        self.entities.get(k).copied()
    }

    /// The index among the hand's objects of `entity`.
    pub(crate) fn index_of(&self, entity: Entity) -> Option<usize> {
        self.entities.iter().position(|&e| e == entity)
    }
}

/// `child` (world frame) in `parent`'s frame, as a pose.
fn relative_pose(parent: &GlobalTransform, child: &GlobalTransform) -> BonePose {
    let (_, pr, pt) = parent.to_scale_rotation_translation();
    let (_, cr, ct) = child.to_scale_rotation_translation();
    let inverse = pr.inverse();
    let rotation = (inverse * cr).normalize();
    let translation = inverse * (ct - pt);
    BonePose {
        rotation: DQuat::from_xyzw(
            rotation.x as f64,
            rotation.y as f64,
            rotation.z as f64,
            rotation.w as f64,
        )
        .normalize(),
        translation: DVec3::new(
            translation.x as f64,
            translation.y as f64,
            translation.z as f64,
        ),
    }
}

/// Stage 2, before the equilibrium: every hand's tissue takes the objects' poses in its frame
/// (so the bones' barriers and the tissue step both see them where they are now); new objects
/// are added, despawned ones removed.
pub(crate) fn sync_objects(
    mut commands: Commands,
    mut hands: Query<(
        Entity,
        &mut HandRig,
        &GlobalTransform,
        Option<&mut ObjectLinks>,
    )>,
    objects: Query<(Entity, &HandObject, Ref<GlobalTransform>)>,
) {
    for (hand, mut rig, hand_transform, links) in &mut hands {
        let Some(tissue) = rig.sim.tissue.as_mut() else {
            continue;
        };
        let Some(mut links) = links else {
            commands.entity(hand).insert(ObjectLinks::default());
            continue;
        };
        // A rebuilt tissue has no objects: link them all again.
        if links.entities.len() != tissue.objects().len() {
            links.entities.clear();
            links.touching.clear();
        }
        // Despawned objects (or ones that lost the component) leave, last first.
        for k in (0..links.entities.len()).rev() {
            if objects.get(links.entities[k]).is_err() {
                tissue.remove_object(k);
                links.entities.remove(k);
                links.touching.remove(k);
            }
        }
        let hand_frame = rig.hand_frame(hand_transform);
        let Some(tissue) = rig.sim.tissue.as_mut() else {
            continue;
        };
        for (entity, object, transform) in &objects {
            let pose = relative_pose(&hand_frame, &transform);
            match links.entities.iter().position(|&e| e == entity) {
                Some(k) => {
                    if let Err(e) = tissue.move_object(k, pose) {
                        warn!("object {entity}: {e}; it stays where it was");
                    }
                }
                None if links.rejected.contains(&entity) => {}
                // Spawned since the last step: its global transform is propagated only after
                // this stage, and taking the default would sweep the object in from the
                // hand's origin through the tissue (it caught a pulp node with 490 N).
                None if transform.is_added() => {}
                None => {
                    let made = ContactObject::new(object.shape.0.clone(), pose)
                        .and_then(|mut o| o.set_friction(object.friction).map(|_| o));
                    match made {
                        Ok(o) => {
                            tissue.add_object(o);
                            links.entities.push(entity);
                            links.touching.push(false);
                        }
                        Err(e) => {
                            warn!("object {entity}: {e}; left out");
                            links.rejected.push(entity);
                        }
                    }
                }
            }
        }
    }
}

/// Stage 3, after the tissue step: the hands' loads on the objects, world frame, and contact
/// start and end messages.
pub(crate) fn report_object_loads(
    mut hands: Query<(Entity, &HandRig, &GlobalTransform, &mut ObjectLinks)>,
    mut loads: Query<(Entity, &HandObject, Option<&mut HandObjectLoad>)>,
    mut commands: Commands,
    mut started: MessageWriter<ObjectContactStarted>,
    mut ended: MessageWriter<ObjectContactEnded>,
) {
    for (_, _, load) in &mut loads {
        if let Some(mut load) = load {
            *load = HandObjectLoad::default();
        }
    }
    let mut fresh: Vec<(Entity, HandObjectLoad)> = Vec::new();
    for (hand, rig, hand_transform, mut links) in &mut hands {
        let Some(tissue) = rig.sim.tissue.as_ref() else {
            continue;
        };
        let rotation = rig
            .hand_frame(hand_transform)
            .to_scale_rotation_translation()
            .1;
        let links = &mut *links;
        for (k, object) in tissue.object_loads().iter().enumerate() {
            let (Some(&entity), Some(touching)) =
                (links.entities.get(k), links.touching.get_mut(k))
            else {
                continue;
            };
            let now = object.resting > 0;
            if now && !*touching {
                started.write(ObjectContactStarted {
                    hand,
                    object: entity,
                });
            } else if !now && *touching {
                ended.write(ObjectContactEnded {
                    hand,
                    object: entity,
                });
            }
            *touching = now;
            let add = HandObjectLoad {
                force: rotation * object.force.as_vec3(),
                torque: rotation * object.torque.as_vec3(),
                bone_force: rotation * object.bone_force.as_vec3(),
                bone_torque: rotation * object.bone_torque.as_vec3(),
                bone_friction: rotation * object.bone_friction.as_vec3(),
                stiffness: object.stiffness as f32,
                rotational_stiffness: object.rotational_stiffness as f32,
                damping: object.damping as f32,
                contacts: object.contacts,
                hand: (object.contacts > 0).then_some(hand),
            };
            match loads.get_mut(entity) {
                Ok((_, _, Some(mut load))) => load.add(&add),
                Ok((_, _, None)) => match fresh.iter_mut().find(|(e, _)| *e == entity) {
                    Some((_, l)) => l.add(&add),
                    None => fresh.push((entity, add)),
                },
                Err(_) => {}
            }
        }
    }
    for (entity, load) in fresh {
        commands.entity(entity).insert(load);
    }
}
