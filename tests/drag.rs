//! The pointer drag's ray geometry: an object is picked only where the ray meets its bounding
//! sphere, and then follows the pointer in the plane facing the viewer at the depth it was
//! picked, keeping the grab offset.

use bevy_hand::geometry::{Drag, ray_sphere_entry};
use glam::Vec3;

#[test]
fn a_ray_enters_a_sphere_on_its_near_side_and_misses_beside_it() {
    let eye = Vec3::new(0.0, 0.0, 1.0);
    let ahead = Vec3::NEG_Z;
    let hit = ray_sphere_entry(eye, ahead, Vec3::ZERO, 0.1).unwrap();
    assert!(hit.distance(Vec3::new(0.0, 0.0, 0.1)) < 1e-6, "{hit}");
    // 0.11 m to the side of a 0.1 m sphere: a miss; behind the eye: a miss.
    assert!(ray_sphere_entry(eye, ahead, Vec3::new(0.11, 0.0, 0.0), 0.1).is_none());
    assert!(ray_sphere_entry(eye, Vec3::Z, Vec3::ZERO, 0.1).is_none());
    // From inside, the grab is where the pointer is.
    assert_eq!(
        ray_sphere_entry(Vec3::ZERO, ahead, Vec3::ZERO, 0.1),
        Some(Vec3::ZERO)
    );
    // A degenerate radius picks nothing.
    assert!(ray_sphere_entry(eye, ahead, Vec3::ZERO, f32::NAN).is_none());
}

#[test]
fn a_dragged_object_stays_under_the_pointer_at_its_depth() {
    let eye = Vec3::new(0.0, 0.0, 1.0);
    let centre = Vec3::new(0.02, 0.0, 0.0);
    let to = |p: Vec3| (p - eye).normalize();
    let drag = Drag::start(eye, to(Vec3::ZERO), centre, 0.03).expect("picked");
    // The pointer moves to aim at a point 5 cm up in the object's plane.
    let aim = Vec3::new(0.0, 0.05, drag.plane_point.z);
    let moved = drag.centre_for(eye, to(aim)).unwrap();
    // The grab point is at the new aim, the centre keeps its offset from it.
    assert!(moved.distance(aim + drag.offset) < 1e-5, "{moved}");
    assert!((moved.z - centre.z).abs() < 1e-5, "depth kept: {moved}");
    // Aiming back where it was picked puts the object back.
    let back = drag.centre_for(eye, to(Vec3::ZERO)).unwrap();
    assert!(back.distance(centre) < 1e-5, "{back}");
    // A ray parallel to the plane gives no position.
    assert!(drag.centre_for(eye, Vec3::X).is_none());
}
