//! [`HandObject`]s in Bevy's terms: from its 3D primitives and from a triangle `Mesh`, as a
//! convex hull or as the closed mesh itself.

use bevy::math::primitives::{Capsule3d, Cone, Cuboid, Cylinder, Sphere};
use bevy::mesh::{Indices, Mesh, PrimitiveTopology, VertexAttributeValues};
use bevy::prelude::*;
use parry3d::math::Vector;
use parry3d::shape::{SharedShape, TriMeshFlags};

use super::objects::HandObject;

impl From<Sphere> for HandObject {
    fn from(s: Sphere) -> Self {
        Self::sphere(s.radius)
    }
}

impl From<Cuboid> for HandObject {
    fn from(c: Cuboid) -> Self {
        Self::cuboid(c.half_size)
    }
}

impl From<Cylinder> for HandObject {
    fn from(c: Cylinder) -> Self {
        Self::cylinder(c.radius, c.half_height)
    }
}

impl From<Capsule3d> for HandObject {
    fn from(c: Capsule3d) -> Self {
        Self::capsule(c.radius, c.half_length)
    }
}

impl From<Cone> for HandObject {
    fn from(c: Cone) -> Self {
        Self::cone(c.radius, c.height)
    }
}

/// How [`HandObject::from_mesh`] turns a `Mesh` into a shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Reflect)]
pub enum MeshShape {
    /// The convex hull of its vertices: any mesh, closed or not, at the cost of its hollows.
    ConvexHull,
    /// The triangles themselves, as a closed surface with outward normals (the winding Bevy
    /// renders as the front): a point is inside where the surface's pseudo-normals say, so
    /// hollows and handles stay. Vertices that coincide are merged and degenerate triangles
    /// dropped, so a mesh split along its seams (per-face normals, UV seams) is closed again.
    TriMesh,
}

/// Why a `Mesh` gives no [`HandObject`], naming the attribute or vertex.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshShapeError {
    /// It has no `Mesh::ATTRIBUTE_POSITION`.
    NoPositions,
    /// Its positions are not `Float32x3`.
    PositionFormat,
    /// A position is not finite.
    NonFinite {
        /// The vertex's index.
        vertex: usize,
        /// Its position (m).
        position: Vec3,
    },
    /// It is not a triangle list (a [`MeshShape::TriMesh`] needs triangles).
    Topology(PrimitiveTopology),
    /// An index names no vertex.
    Index {
        /// The index's place in the index buffer.
        at: usize,
        /// Its value.
        index: u32,
        /// The mesh's vertex count.
        vertices: usize,
    },
    /// Its vertices span no volume (fewer than four, or all in a plane), or its triangles
    /// make no mesh.
    Degenerate(String),
}

impl std::fmt::Display for MeshShapeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoPositions => write!(f, "mesh: no ATTRIBUTE_POSITION"),
            Self::PositionFormat => write!(f, "mesh: ATTRIBUTE_POSITION is not Float32x3"),
            Self::NonFinite { vertex, position } => {
                write!(f, "mesh: position[{vertex}] = {position} is not finite")
            }
            Self::Topology(t) => write!(f, "mesh: topology {t:?} is not a TriangleList"),
            Self::Index {
                at,
                index,
                vertices,
            } => write!(
                f,
                "mesh: indices[{at}] = {index} is no vertex (the mesh has {vertices})"
            ),
            Self::Degenerate(why) => write!(f, "mesh: {why}"),
        }
    }
}

impl std::error::Error for MeshShapeError {}

impl HandObject {
    /// A cone of base `radius` (m) and `height` (m) along the entity's Y axis, its base
    /// `height / 2` below the origin and its apex as far above, as Bevy's `Cone`.
    pub fn cone(radius: f32, height: f32) -> Self {
        Self::new(SharedShape::cone(0.5 * height, radius))
    }

    /// An object of a Bevy `Mesh`'s shape (its positions in m, in the entity's frame), as
    /// its convex hull or as the mesh itself ([`MeshShape`]). A mesh with no usable
    /// positions or triangles is an error naming what is wrong.
    ///
    /// ```
    /// use bevy::prelude::*;
    /// use bevy_hand::plugin::MeshShape;
    /// use bevy_hand::prelude::*;
    ///
    /// // A 40 mm ball as a rendered icosphere, and the same mesh as a shape for the hands.
    /// let mesh = Sphere::new(0.02).mesh().ico(3).unwrap();
    /// let hull = HandObject::from_mesh(&mesh, MeshShape::ConvexHull).unwrap();
    /// let closed = HandObject::from_mesh(&mesh, MeshShape::TriMesh).unwrap();
    /// let mut world = World::new();
    /// world.spawn((hull, Transform::from_xyz(0.05, -0.04, 0.0)));
    /// world.spawn((closed, Transform::from_xyz(0.05, -0.04, 0.1)));
    /// ```
    pub fn from_mesh(mesh: &Mesh, shape: MeshShape) -> Result<Self, MeshShapeError> {
        let points = mesh_points(mesh)?;
        let shape = match shape {
            MeshShape::ConvexHull => SharedShape::convex_hull(&points)
                .filter(spans_volume)
                .ok_or_else(|| {
                    MeshShapeError::Degenerate(format!(
                        "the convex hull of {} vertices spans no volume",
                        points.len()
                    ))
                })?,
            MeshShape::TriMesh => {
                let triangles = mesh_triangles(mesh, points.len())?;
                let flags = TriMeshFlags::ORIENTED
                    | TriMeshFlags::MERGE_DUPLICATE_VERTICES
                    | TriMeshFlags::DELETE_DEGENERATE_TRIANGLES;
                SharedShape::trimesh_with_flags(points, triangles, flags)
                    .map_err(|e| MeshShapeError::Degenerate(format!("{e:?}")))?
            }
        };
        Ok(Self::new(shape))
    }
}

/// Whether `shape` encloses a volume: parry builds a hull of points in a plane, flat.
fn spans_volume(shape: &SharedShape) -> bool {
    let extents = shape.compute_local_aabb().extents();
    let size = extents.max_element();
    // Thinner than a millionth of its size is a plane to f32 rounding.
    size > 0.0 && extents.min_element() > 1e-6 * size
}

/// The mesh's positions, each finite.
fn mesh_points(mesh: &Mesh) -> Result<Vec<Vector>, MeshShapeError> {
    let Some(values) = mesh.attribute(Mesh::ATTRIBUTE_POSITION) else {
        return Err(MeshShapeError::NoPositions);
    };
    let VertexAttributeValues::Float32x3(positions) = values else {
        return Err(MeshShapeError::PositionFormat);
    };
    positions
        .iter()
        .enumerate()
        .map(|(vertex, p)| {
            let position = Vec3::from_array(*p);
            if position.is_finite() {
                Ok(Vector::new(p[0], p[1], p[2]))
            } else {
                Err(MeshShapeError::NonFinite { vertex, position })
            }
        })
        .collect()
}

/// The mesh's triangles: its indices in threes, or its vertices in threes without indices.
fn mesh_triangles(mesh: &Mesh, vertices: usize) -> Result<Vec<[u32; 3]>, MeshShapeError> {
    let topology = mesh.primitive_topology();
    if topology != PrimitiveTopology::TriangleList {
        return Err(MeshShapeError::Topology(topology));
    }
    let indices: Vec<u32> = match mesh.indices() {
        Some(Indices::U16(i)) => i.iter().map(|&i| u32::from(i)).collect(),
        Some(Indices::U32(i)) => i.clone(),
        None => (0..vertices as u32).collect(),
    };
    if let Some((at, &index)) = indices
        .iter()
        .enumerate()
        .find(|(_, i)| **i as usize >= vertices)
    {
        return Err(MeshShapeError::Index {
            at,
            index,
            vertices,
        });
    }
    Ok(indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect())
}
