//! Conversion of engine-neutral [`MeshData`] into Bevy meshes.

use bevy::asset::RenderAssetUsages;
use bevy::mesh::{Indices, Mesh, PrimitiveTopology};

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
