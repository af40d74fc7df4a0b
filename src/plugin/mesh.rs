//! Conversion of engine-neutral [`MeshData`] into Bevy meshes.

use bevy::asset::RenderAssetUsages;
use bevy::mesh::{Indices, Mesh, PrimitiveTopology, VertexAttributeValues};

use crate::geometry::MeshData;

/// A Bevy triangle-list mesh with positions, normals and `u32` indices. It keeps its data on
/// the CPU as well, so it can be updated in place.
pub fn to_bevy_mesh(data: &MeshData) -> Mesh {
    Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, data.positions.clone())
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, data.normals.clone())
    .with_inserted_indices(Indices::U32(data.indices.clone()))
}

/// Overwrites a mesh's positions and normals in place, vertex by vertex, without touching its
/// buffers' capacity: the one upload path of tissue and skin meshes. Extra source items are
/// ignored; a mesh without those attributes is left alone.
pub fn write_vertices(
    mesh: &mut Mesh,
    positions: impl Iterator<Item = [f32; 3]>,
    normals: impl Iterator<Item = [f32; 3]>,
) {
    if let Ok(VertexAttributeValues::Float32x3(p)) =
        mesh.try_attribute_mut(Mesh::ATTRIBUTE_POSITION)
    {
        for (dst, src) in p.iter_mut().zip(positions) {
            *dst = src;
        }
    }
    if let Ok(VertexAttributeValues::Float32x3(n)) = mesh.try_attribute_mut(Mesh::ATTRIBUTE_NORMAL)
    {
        for (dst, src) in n.iter_mut().zip(normals) {
            *dst = src;
        }
    }
}
