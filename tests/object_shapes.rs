//! Objects in Bevy's terms: a `HandObject` made from a Bevy primitive or a rendered `Mesh` is
//! the solid it looks like to the tissue (a point's signed distance from its surface is the
//! primitive's, to the mesh's chord error), a closed mesh keeps its hollows where its convex
//! hull fills them, and a mesh that makes no shape is an error naming what is wrong.

use bevy::asset::RenderAssetUsages;
use bevy::mesh::{Indices, Mesh, PrimitiveTopology};
use bevy::prelude::*;
use bevy_hand::contact::ContactObject;
use bevy_hand::plugin::{MeshShape, MeshShapeError};
use bevy_hand::prelude::*;
use bevy_hand::skeleton::BonePose;
use glam::DVec3;

/// The signed distance (m) of `p` (m, the object's frame) from the object's surface, if within
/// 10 mm of it or inside.
fn distance(object: &HandObject, p: DVec3) -> Option<f64> {
    let contact = ContactObject::new(object.shape.0.clone(), BonePose::default()).unwrap();
    contact
        .touch(&BonePose::default(), p, 0.01, None)
        .map(|t| t.distance)
}

fn close(got: Option<f64>, want: f64, tolerance: f64, what: &str) {
    let got = got.unwrap_or_else(|| panic!("{what}: touches nothing"));
    assert!(
        (got - want).abs() <= tolerance,
        "{what}: {:.4} mm, want {:.4} mm",
        got * 1e3,
        want * 1e3
    );
}

#[test]
fn bevy_primitives_give_the_solids_they_name() {
    let ball = HandObject::from(Sphere::new(0.02));
    close(
        distance(&ball, DVec3::new(0.0, 0.015, 0.0)),
        -0.005,
        1e-7,
        "ball",
    );
    let cuboid = HandObject::from(Cuboid::new(0.02, 0.04, 0.06));
    close(
        distance(&cuboid, DVec3::new(0.0, 0.0, 0.032)),
        0.002,
        1e-7,
        "box, past its z face",
    );
    close(
        distance(&cuboid, DVec3::new(0.009, 0.0, 0.0)),
        -0.001,
        1e-7,
        "box, inside its x face",
    );
    // Bevy's Cylinder and Capsule3d stand along Y, their radius first.
    let cylinder = HandObject::from(Cylinder::new(0.015, 0.08));
    close(
        distance(&cylinder, DVec3::new(0.014, 0.03, 0.0)),
        -0.001,
        1e-7,
        "cylinder side",
    );
    close(
        distance(&cylinder, DVec3::new(0.0, 0.042, 0.0)),
        0.002,
        1e-7,
        "cylinder cap",
    );
    let capsule = HandObject::from(Capsule3d::new(0.01, 0.04));
    close(
        distance(&capsule, DVec3::new(0.0, 0.029, 0.0)),
        -0.001,
        1e-7,
        "capsule end",
    );
    // A cone stands on its base at −height/2, its apex at +height/2.
    let cone = HandObject::from(Cone::new(0.02, 0.06));
    close(
        distance(&cone, DVec3::new(0.0, -0.029, 0.0)),
        -0.001,
        1e-7,
        "cone, over its base",
    );
    close(
        distance(&cone, DVec3::new(0.0, 0.032, 0.0)),
        0.002,
        1e-7,
        "cone, past its apex",
    );
    let beside = distance(&cone, DVec3::new(0.006, 0.025, 0.0));
    assert!(
        beside.is_some_and(|d| d > 0.0),
        "beside the apex: {beside:?}"
    );
}

/// An icosphere of 20 mm radius with 20 subdivisions (4412 vertices, edges of about 1 mm): its
/// flat faces sag less than 0.015 mm inside the sphere, so either shape made of it is the
/// ball to that.
#[test]
fn a_rendered_sphere_mesh_is_the_ball_as_a_hull_and_as_a_closed_mesh() {
    let mesh = Sphere::new(0.02).mesh().ico(20).unwrap();
    for how in [MeshShape::ConvexHull, MeshShape::TriMesh] {
        let object = HandObject::from_mesh(&mesh, how).unwrap();
        for dir in [DVec3::X, DVec3::new(1.0, 2.0, -3.0).normalize(), -DVec3::Y] {
            for (r, want) in [(0.015, -0.005), (0.019, -0.001), (0.022, 0.002)] {
                close(
                    distance(&object, dir * r),
                    want,
                    1.5e-5,
                    &format!("{how:?} at {r} m"),
                );
            }
        }
    }
}

/// Bevy's cuboid mesh has four vertices of its own per face (for its normals): the closed
/// mesh merges them back into one surface, which tells inside from outside.
#[test]
fn a_box_mesh_split_at_its_edges_is_one_closed_solid() {
    let mesh = Cuboid::new(0.02, 0.02, 0.02).mesh().build();
    let object = HandObject::from_mesh(&mesh, MeshShape::TriMesh).unwrap();
    close(
        distance(&object, DVec3::new(0.0, 0.008, 0.0)),
        -0.002,
        1e-6,
        "inside +y",
    );
    close(
        distance(&object, DVec3::new(-0.012, 0.0, 0.0)),
        0.002,
        1e-6,
        "outside −x",
    );
    close(distance(&object, DVec3::ZERO), -0.01, 1e-6, "centre");
}

/// A torus ring (minor radius 5 mm about a 20 mm circle in the XZ plane): its hole is empty as
/// a closed mesh and filled as a hull.
#[test]
fn a_closed_mesh_keeps_the_hole_its_hull_fills() {
    let mesh = Torus::new(0.015, 0.025).mesh().build();
    let closed = HandObject::from_mesh(&mesh, MeshShape::TriMesh).unwrap();
    let hull = HandObject::from_mesh(&mesh, MeshShape::ConvexHull).unwrap();
    let centre = DVec3::ZERO;
    assert!(
        distance(&closed, centre).is_none_or(|d| d > 0.0),
        "the hole of the closed mesh is outside it: {:?}",
        distance(&closed, centre)
    );
    let inside = distance(&hull, centre);
    assert!(
        inside.is_some_and(|d| d < -0.004),
        "the hull's centre is inside it: {inside:?}"
    );
    // In the ring's tube, both are solid.
    for object in [&closed, &hull] {
        assert!(distance(object, DVec3::new(0.02, 0.0, 0.0)).unwrap() < -0.004);
    }
}

#[test]
fn a_mesh_that_makes_no_shape_is_an_error_naming_what_is_wrong() {
    let usage = RenderAssetUsages::default();
    let triangle = [[0.0, 0.0, 0.0], [0.01, 0.0, 0.0], [0.0, 0.01, 0.0f32]];

    let empty = Mesh::new(PrimitiveTopology::TriangleList, usage);
    let e = HandObject::from_mesh(&empty, MeshShape::ConvexHull).unwrap_err();
    assert_eq!(e, MeshShapeError::NoPositions);

    let mut nan = Sphere::new(0.02).mesh().ico(1).unwrap();
    if let Some(bevy::mesh::VertexAttributeValues::Float32x3(p)) =
        nan.attribute_mut(Mesh::ATTRIBUTE_POSITION)
    {
        p[7][1] = f32::NAN;
    }
    let e = HandObject::from_mesh(&nan, MeshShape::TriMesh).unwrap_err();
    assert!(e.to_string().contains("position[7]"), "{e}");

    let lines = Mesh::new(PrimitiveTopology::LineList, usage)
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, triangle.to_vec());
    let e = HandObject::from_mesh(&lines, MeshShape::TriMesh).unwrap_err();
    assert!(e.to_string().contains("LineList"), "{e}");

    let bad_index = Mesh::new(PrimitiveTopology::TriangleList, usage)
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, triangle.to_vec())
        .with_inserted_indices(Indices::U32(vec![0, 1, 9]));
    let e = HandObject::from_mesh(&bad_index, MeshShape::TriMesh).unwrap_err();
    assert!(e.to_string().contains("indices[2] = 9"), "{e}");

    // A flat square spans no volume: no hull.
    let flat = Plane3d::default().mesh().size(0.05, 0.05).build();
    let e = HandObject::from_mesh(&flat, MeshShape::ConvexHull).unwrap_err();
    assert!(matches!(e, MeshShapeError::Degenerate(_)), "{e}");
}
