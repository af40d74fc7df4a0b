//! Rigid objects in the scene that the tissue touches: a parry shape with a pose that the
//! caller moves (kinematic), its friction, and the load the hand puts on it.

use glam::DVec3;
use parry3d::math::Vector;
use parry3d::query::PointQueryWithLocation;
use parry3d::shape::{SharedShape, TriMeshFlags, TypedShape};
use parry3d::transformation::convex_hull;

use crate::skeleton::{BonePose, posed_box};

use super::friction::Friction;

/// An object that cannot be simulated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ObjectError {
    /// A size of the shape is not a positive finite length.
    #[error("object shape: {field} = {value}: must be finite and > 0 m")]
    Shape {
        /// Which size.
        field: &'static str,
        /// Its value (m).
        value: f64,
    },
    /// The shape kind cannot hold tissue out (a segment, a polyline, voxels…).
    #[error("object shape: a {0} has no inside to keep tissue out of")]
    Unsupported(&'static str),
    /// A pose component is not finite, or the rotation is not a unit quaternion.
    #[error("object pose: {field} = {value}: must be finite (and the rotation of unit length)")]
    Pose {
        /// Which component.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A friction coefficient out of range.
    #[error("object friction: {field} = {value}: must be finite, ≥ 0, and kinetic ≤ static")]
    Friction {
        /// Which coefficient.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

/// Where a point lies against an object's surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Touch {
    /// Signed distance to the surface (m): negative inside.
    pub distance: f64,
    /// The nearest surface point (m, hand frame).
    pub point: DVec3,
    /// The outward unit normal there (hand frame).
    pub normal: DVec3,
}

/// Tissue that stays between a bone and a rigid object however hard the finger presses (m):
/// the pulp squeezed to this is as far as the bone goes. Free soft bodies keep it from the
/// bones too (`tissue::bone_obstacles`).
pub const BONE_CLEARANCE: f64 = 1.5e-3;

/// A rigid shape the tissue cannot enter, posed in the hand frame. The hand's load on it is an
/// [`ObjectLoad`](super::ObjectLoad), kept beside it.
#[derive(Clone)]
pub struct ContactObject {
    shape: SharedShape,
    /// The shape points are projected on: `shape`, or for a convex hull the same solid as a
    /// closed triangle mesh ([`query_shape`]).
    queried: SharedShape,
    /// Local box of the shape (m), for a quick rejection.
    local_box: (DVec3, DVec3),
    /// Pose at the end of the current step (hand frame).
    pub(crate) pose: BonePose,
    /// Pose at the start of the current step (hand frame).
    pub(crate) previous: BonePose,
    /// Its Coulomb friction against skin.
    pub friction: Friction,
    /// Where the bones stick to it through the pulp (`bone_friction`).
    pub(crate) bone_anchors: Vec<super::bone_anchor::BoneAnchor>,
}

fn check_length(field: &'static str, value: f32) -> Result<(), ObjectError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ObjectError::Shape {
            field,
            value: value as f64,
        })
    }
}

/// Checks that `shape` has a non-degenerate inside.
fn validate_shape(shape: &SharedShape) -> Result<(), ObjectError> {
    match shape.as_typed_shape() {
        TypedShape::Ball(b) => check_length("ball.radius", b.radius),
        TypedShape::Cuboid(c) => {
            check_length("cuboid.half_extents.x", c.half_extents.x)?;
            check_length("cuboid.half_extents.y", c.half_extents.y)?;
            check_length("cuboid.half_extents.z", c.half_extents.z)
        }
        TypedShape::Capsule(c) => {
            check_length("capsule.radius", c.radius)?;
            let (a, b) = (c.segment.a, c.segment.b);
            if (a - b).is_finite() {
                Ok(())
            } else {
                Err(ObjectError::Shape {
                    field: "capsule.segment",
                    value: f64::NAN,
                })
            }
        }
        TypedShape::Cylinder(c) => {
            check_length("cylinder.half_height", c.half_height)?;
            check_length("cylinder.radius", c.radius)
        }
        TypedShape::Cone(c) => {
            check_length("cone.half_height", c.half_height)?;
            check_length("cone.radius", c.radius)
        }
        TypedShape::HalfSpace(h) => {
            let n = h.normal;
            check_length("half_space.normal (length)", n.length())
        }
        TypedShape::Compound(c) => c.shapes().iter().try_for_each(|(_, s)| validate_shape(s)),
        TypedShape::ConvexPolyhedron(_) | TypedShape::TriMesh(_) => {
            let b = shape.compute_local_aabb();
            let e = b.maxs - b.mins;
            check_length("convex/trimesh extent x", e.x)?;
            check_length("convex/trimesh extent y", e.y)?;
            check_length("convex/trimesh extent z", e.z)
        }
        TypedShape::Segment(_) => Err(ObjectError::Unsupported("segment")),
        TypedShape::Triangle(_) => Err(ObjectError::Unsupported("triangle")),
        TypedShape::Polyline(_) => Err(ObjectError::Unsupported("polyline")),
        TypedShape::HeightField(_) => Err(ObjectError::Unsupported("height field")),
        TypedShape::Voxels(_) => Err(ObjectError::Unsupported("voxel grid")),
        _ => Err(ObjectError::Unsupported("shape of this kind")),
    }
}

/// Checks that `pose` is finite with a unit rotation.
pub fn validate_pose(pose: &BonePose) -> Result<(), ObjectError> {
    let t = pose.translation;
    for (field, value) in [
        ("translation.x", t.x),
        ("translation.y", t.y),
        ("translation.z", t.z),
    ] {
        if !value.is_finite() {
            return Err(ObjectError::Pose { field, value });
        }
    }
    let length = pose.rotation.length();
    if !length.is_finite() || (length - 1.0).abs() > 1e-6 {
        return Err(ObjectError::Pose {
            field: "rotation (length)",
            value: length,
        });
    }
    Ok(())
}

fn to_f32(v: DVec3) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

fn to_f64(v: Vector) -> DVec3 {
    DVec3::new(v.x as f64, v.y as f64, v.z as f64)
}

impl ContactObject {
    /// An object of `shape` at `pose` (hand frame), with skin-like friction. A degenerate
    /// shape (a zero or NaN size, a segment or other shape with no inside) or a non-finite
    /// pose is an error that names the field.
    ///
    /// A trimesh keeps tissue out only if it is closed and built with
    /// `TriMeshFlags::ORIENTED`, so that parry can tell its inside.
    pub fn new(shape: SharedShape, pose: BonePose) -> Result<Self, ObjectError> {
        validate_shape(&shape)?;
        validate_pose(&pose)?;
        let b = shape.compute_local_aabb();
        Ok(Self {
            local_box: (to_f64(b.mins), to_f64(b.maxs)),
            queried: query_shape(&shape),
            shape,
            pose,
            previous: pose,
            friction: Friction::default(),
            bone_anchors: Vec::new(),
        })
    }

    /// The shape.
    pub fn shape(&self) -> &SharedShape {
        &self.shape
    }

    /// Replaces its shape (a body that deforms). A degenerate shape is an error that names the
    /// field, and the shape stays as it was.
    pub fn set_shape(&mut self, shape: SharedShape) -> Result<(), ObjectError> {
        validate_shape(&shape)?;
        let b = shape.compute_local_aabb();
        self.local_box = (to_f64(b.mins), to_f64(b.maxs));
        self.queried = query_shape(&shape);
        self.shape = shape;
        Ok(())
    }

    /// Its pose at the end of the current step (hand frame).
    pub fn pose(&self) -> BonePose {
        self.pose
    }

    /// Moves it to `pose` (hand frame) by the end of the next step; the step sweeps it there
    /// from where it is. A non-finite pose is an error and the object stays put.
    pub fn set_pose(&mut self, pose: BonePose) -> Result<(), ObjectError> {
        validate_pose(&pose)?;
        self.pose = pose;
        Ok(())
    }

    /// Sets its friction; coefficients out of range are an error naming the field.
    pub fn set_friction(&mut self, friction: Friction) -> Result<(), ObjectError> {
        friction
            .validate()
            .map_err(|(field, value)| ObjectError::Friction { field, value })?;
        self.friction = friction;
        Ok(())
    }

    /// Its pose at fraction `t` of the current step.
    pub(crate) fn pose_at(&self, t: f64) -> BonePose {
        BonePose {
            rotation: self.previous.rotation.slerp(self.pose.rotation, t),
            translation: self.previous.translation.lerp(self.pose.translation, t),
        }
    }

    /// Hand-frame box (m) of its bounding box at the step's start and end poses: what it can
    /// touch over the step (a box with an infinite side, a half-space's, is everywhere).
    pub(crate) fn swept_box(&self) -> (DVec3, DVec3) {
        let (lo, hi) = self.local_box;
        if !(lo.is_finite() && hi.is_finite()) {
            return (DVec3::NEG_INFINITY, DVec3::INFINITY);
        }
        let start = posed_box(
            lo,
            hi,
            &self.previous,
            (DVec3::INFINITY, DVec3::NEG_INFINITY),
        );
        posed_box(lo, hi, &self.pose, start)
    }

    /// How far (m) any point of it within `reach` (m) of its origin moves over the step.
    pub(crate) fn travel(&self, reach: f64) -> f64 {
        let angle = self.previous.turn_to(&self.pose);
        let extent = self
            .local_box
            .0
            .abs()
            .max(self.local_box.1.abs())
            .length()
            .min(reach);
        self.previous.translation.distance(self.pose.translation) + angle * extent
    }

    /// Where a point that moved from `from` to `to` (m, hand frame) over the step entered the
    /// object at `at`, if `from` was outside and `to` is inside: the point of the surface the
    /// segment crosses first, with that face's outward normal. For a fast free body the
    /// nearest surface point of a node deep in a thin object can lie on its far face, and
    /// projecting there would let the node through (a ball falling 6 mm a step through a
    /// 10 mm plate was).
    pub fn entry(&self, at: &BonePose, from: DVec3, to: DVec3) -> Option<Touch> {
        let back = at.rotation.inverse();
        let (a, b) = (back * (from - at.translation), back * (to - at.translation));
        if self.shape.contains_local_point(to_f32(a)) {
            return None;
        }
        let ray = parry3d::query::Ray::new(to_f32(a), to_f32(b - a));
        let hit = self.shape.cast_local_ray_and_get_normal(&ray, 1.0, true)?;
        let q = a + (b - a) * f64::from(hit.time_of_impact);
        let inside = b - q;
        let normal = to_f64(hit.normal).normalize_or_zero();
        if normal == DVec3::ZERO {
            return None;
        }
        Some(Touch {
            // How deep the end point lies behind the face it came through.
            distance: -inside.dot(normal).abs(),
            point: at.translation + at.rotation * q,
            normal: at.rotation * normal,
        })
    }

    /// Where the hand-frame point `p` (m) lies against the object at `at`, if it is inside or
    /// within `margin` (m) of the surface. A point on the surface to rounding has no normal of
    /// its own: it gets `hint` (hand frame), or `None` without one.
    pub fn touch(
        &self,
        at: &BonePose,
        p: DVec3,
        margin: f64,
        hint: Option<DVec3>,
    ) -> Option<Touch> {
        let q = at.rotation.inverse() * (p - at.translation);
        let (lo, hi) = self.local_box;
        let slack = DVec3::splat(margin);
        // A point that is not finite is outside every box (parry's queries panic on it).
        if !q.is_finite() || q.cmplt(lo - slack).any() || q.cmpgt(hi + slack).any() {
            return None;
        }
        let projection = match self.queried.as_trimesh() {
            // A closed, oriented mesh knows its inside only through its pseudo-normals,
            // which the plain projection does not consult. A point within the box grown by
            // the margin is nearer the surface than the box's diagonal; one farther from
            // every triangle touches nothing.
            Some(mesh) if mesh.pseudo_normals_if_oriented().is_some() => {
                let reach = ((hi - lo).length() + 2.0 * margin) as f32;
                match mesh.project_local_point_and_get_location_with_max_dist(
                    to_f32(q),
                    false,
                    reach,
                ) {
                    Some((projection, _)) => projection,
                    None => return None,
                }
            }
            _ => self.queried.project_local_point(to_f32(q), false),
        };
        let surface = to_f64(projection.point);
        let offset = q - surface;
        let gap = offset.length();
        // On the surface to f32 rounding: no direction of its own to push along.
        if gap < 1e-9 {
            return hint.map(|normal| Touch {
                distance: 0.0,
                point: p,
                normal,
            });
        }
        let (distance, normal) = if projection.is_inside {
            (-gap, -offset / gap)
        } else {
            (gap, offset / gap)
        };
        if distance > margin {
            return None;
        }
        Some(Touch {
            distance,
            point: at.translation + at.rotation * surface,
            normal: at.rotation * normal,
        })
    }
}

/// The shape [`ContactObject::touch`] projects on for `shape`. parry projects a point onto
/// a convex hull by GJK and EPA, whose tolerances are absolute: for a hull of a few
/// centimetres they stop at a vertex millimetres from the nearest face, or give up inside
/// and return the point itself. The same hull as a closed, oriented triangle mesh is
/// projected exactly, triangle by triangle.
fn query_shape(shape: &SharedShape) -> SharedShape {
    let Some(hull) = shape.as_convex_polyhedron() else {
        return shape.clone();
    };
    let (points, triangles) = convex_hull(hull.points());
    SharedShape::trimesh_with_flags(points, triangles, TriMeshFlags::ORIENTED)
        .unwrap_or_else(|_| shape.clone())
}

/// A scene object as one collision substep of the tissue sees it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ObjectAt {
    /// Its pose at the substep (hand frame).
    pub(crate) at: BonePose,
    /// Its pose where the next integration ends (hand frame).
    pub(crate) ahead: BonePose,
    /// Its box over the whole step (m, hand frame).
    pub(crate) swept: (DVec3, DVec3),
}
