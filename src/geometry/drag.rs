//! Dragging an object with a pointer: the object is picked where the pointer's ray meets its
//! bounding sphere and then slides in the plane through its grab point that faces the viewer,
//! so it stays under the pointer at the depth it was picked at. Pure ray geometry (m, any
//! frame), used by the viewer's mouse drag.

use glam::Vec3;

/// A drag in progress: the plane it slides in and where on the object it was grabbed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drag {
    /// A point of the drag plane: where the pointer's ray met the object (m).
    pub plane_point: Vec3,
    /// The plane's unit normal: the view direction when the drag started.
    pub plane_normal: Vec3,
    /// The object's centre minus the grab point (m), kept through the drag.
    pub offset: Vec3,
}

/// Where the ray from `origin` along unit `direction` first enters the sphere of `radius`
/// (m) about `centre`, if it does (a ray starting inside it counts at its origin).
pub fn ray_sphere_entry(origin: Vec3, direction: Vec3, centre: Vec3, radius: f32) -> Option<Vec3> {
    let to_centre = centre - origin;
    let along = to_centre.dot(direction);
    let miss_squared = to_centre.length_squared() - along * along;
    let r2 = radius * radius;
    if radius.is_nan() || radius <= 0.0 || miss_squared > r2 {
        return None;
    }
    let half_chord = (r2 - miss_squared).sqrt();
    let (near, far) = (along - half_chord, along + half_chord);
    if far < 0.0 {
        return None;
    }
    Some(origin + direction * near.max(0.0))
}

impl Drag {
    /// Starts a drag of the object centred at `centre` with bounding `radius` (m) if the
    /// pointer's ray (`origin`, unit `direction`) hits it.
    pub fn start(origin: Vec3, direction: Vec3, centre: Vec3, radius: f32) -> Option<Drag> {
        let grab = ray_sphere_entry(origin, direction, centre, radius)?;
        Some(Drag {
            plane_point: grab,
            plane_normal: direction,
            offset: centre - grab,
        })
    }

    /// The object's centre (m) for the pointer's ray now, or `None` if the ray runs parallel
    /// to the drag plane or away from it.
    pub fn centre_for(&self, origin: Vec3, direction: Vec3) -> Option<Vec3> {
        let denominator = self.plane_normal.dot(direction);
        if denominator.abs() < 1e-6 {
            return None;
        }
        let t = self.plane_normal.dot(self.plane_point - origin) / denominator;
        (t >= 0.0 && t.is_finite()).then(|| origin + direction * t + self.offset)
    }
}
