//! The skin's implicit surface at rest: a smooth union of tapered, flattened capsules around
//! the bones and inflated ellipsoids over the soft tissue.
//!
//! A smooth union joins the fingers to the palm with webs and fillets that a union of
//! extruded parts (the paper's skin) cannot have, and its zero set is one closed surface.

use glam::{DQuat, DVec3};

use crate::anatomy::{Digit, HandModel, Side};
use crate::skeleton::{AngleTable, BoneId, BonePose, bone_layout, pose_hand, pose_of};
use crate::tissue::{TissueConfig, tissue_shapes};

use crate::geometry::closest_on_triangle;

/// The shape of one primitive, in its own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A capsule from the origin to `length`·X whose radius tapers from `r0` to `r1` (m);
    /// its Y extent is scaled by `flatten`.
    RoundCone {
        /// Axis length (m).
        length: f64,
        /// Radius at the origin (m).
        r0: f64,
        /// Radius at the far end (m).
        r1: f64,
        /// Dorsal–palmar (Y) thickness relative to the width.
        flatten: f64,
    },
    /// The points within `radius` (m) of the triangle `corners` (m, in the primitive frame).
    Slab {
        /// Triangle corners (m).
        corners: [DVec3; 3],
        /// Half thickness (m).
        radius: f64,
    },
    /// An ellipsoid about `centre` (m) with semi-axes `radii` (m), grown outward by `inflate` (m).
    Ellipsoid {
        /// Centre (m).
        centre: DVec3,
        /// Semi-axes (m).
        radii: DVec3,
        /// Outward growth (m).
        inflate: f64,
    },
}

/// One primitive of the skin field: a shape placed in the hand frame, bound to a bone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Primitive {
    /// Placement of the shape's frame in the hand frame (rest pose).
    pub pose: BonePose,
    /// The shape.
    pub shape: Shape,
    /// The bone that carries it ([`bone_layout`] index), or `None` for the hand frame.
    pub bone: Option<usize>,
}

/// Approximate signed distance (m) of a round cone (Quílez's exact formula) in its frame.
fn round_cone(p: DVec3, length: f64, r0: f64, r1: f64) -> f64 {
    let ba = DVec3::X * length;
    let l2 = length * length;
    let rr = r0 - r1;
    let a2 = l2 - rr * rr;
    let il2 = 1.0 / l2;
    let y = p.dot(ba);
    let z = y - l2;
    let x2 = (p * l2 - ba * y).length_squared();
    let y2 = y * y * l2;
    let z2 = z * z * l2;
    let k = rr.signum() * rr * rr * x2;
    if z.signum() * a2 * z2 > k {
        return (x2 + z2).sqrt() * il2 - r1;
    }
    if y.signum() * a2 * y2 < k {
        return (x2 + y2).sqrt() * il2 - r0;
    }
    ((x2 * a2 * il2).sqrt() + y * rr) * il2 - r0
}

/// Approximate signed distance (m) of an ellipsoid about the origin (Quílez's bound).
fn ellipsoid(p: DVec3, radii: DVec3) -> f64 {
    let k0 = (p / radii).length();
    let k1 = (p / (radii * radii)).length();
    if k1 < 1e-12 {
        return -radii.min_element();
    }
    k0 * (k0 - 1.0) / k1
}

impl Primitive {
    /// Approximate signed distance (m) from `p` (hand frame) to this primitive.
    pub fn distance(&self, p: DVec3) -> f64 {
        let local = self.pose.rotation.inverse() * (p - self.pose.translation);
        match self.shape {
            Shape::RoundCone {
                length,
                r0,
                r1,
                flatten,
            } => {
                let q = DVec3::new(local.x, local.y / flatten, local.z);
                round_cone(q, length, r0, r1) * flatten.min(1.0)
            }
            Shape::Slab { corners, radius } => {
                let [a, b, c] = corners;
                let w = closest_on_triangle(local, a, b, c);
                local.distance(a * w[0] + b * w[1] + c * w[2]) - radius
            }
            Shape::Ellipsoid {
                centre,
                radii,
                inflate,
            } => ellipsoid(local - centre, radii) - inflate,
        }
    }
}

/// Polynomial smooth minimum with blend width `k` (m): equals `min(a, b)` when they differ by
/// more than `k`.
pub fn smooth_min(a: f64, b: f64, k: f64) -> f64 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// The skin's implicit function: negative inside, zero on the skin.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinField {
    /// The primitives.
    pub primitives: Vec<Primitive>,
    /// Blend width of the smooth union (m).
    pub blend: f64,
    /// The bone the forearm stub moves with (the radius, [`bone_layout`] index), if the hand
    /// has a wrist: the skin's weights blend across the wrist over a wider band.
    pub forearm: Option<usize>,
}

/// Skin radius (m) over a phalanx at its proximal and distal joints, from the bone radius.
fn finger_radii(bone_radius: f64, scale: f64, distal: bool) -> (f64, f64) {
    let r = (2.0 * bone_radius + 0.6e-3) * scale;
    if distal { (r, 0.88 * r) } else { (r, 0.92 * r) }
}

impl SkinField {
    /// The field of `model`'s hand at rest (all angles zero), in the hand frame of a **right**
    /// hand; the skin of a left hand is built from it and mirrored. `offset` (m) is how far the
    /// skin lies outside the soft tissue.
    pub fn at_rest(model: &HandModel, offset: f64) -> Self {
        let mut right = model.clone();
        right.side = Side::Right;
        let layout = bone_layout(&right);
        let mut poses = vec![BonePose::default(); layout.len()];
        pose_hand(&right, &AngleTable::default(), &mut poses);
        let mut primitives = Vec::new();
        // The palm, wrist and web constants below are the generic hand's (m): stretched by
        // the model's size, so a scaled hand gets a palm of its own size. Radii scale with
        // breadth, as `HandModel::scaled` scales bone radii.
        let size = model.size_relative_to_generic();
        let radius = size.z;
        let hand_frame = |rotation: DQuat, translation: DVec3| BonePose {
            rotation,
            translation,
        };
        for (index, id) in layout.iter().enumerate() {
            let pose = poses[index];
            match *id {
                BoneId::Metacarpal(digit) => {
                    let d = right.digit(digit);
                    let mc = &d.metacarpal;
                    let thumb = digit == Digit::Thumb;
                    // The palm: wide, flat capsules that merge into a slab; the thumb's one is
                    // the thenar eminence.
                    let (r0, r1, flatten) = if thumb {
                        (12.5e-3 * radius, 9.5e-3 * radius, 0.85)
                    } else {
                        (9.5e-3 * radius, 2.1 * mc.radius, 0.75)
                    };
                    primitives.push(Primitive {
                        pose,
                        shape: Shape::RoundCone {
                            length: mc.length,
                            r0,
                            r1,
                            flatten,
                        },
                        bone: Some(index),
                    });
                }
                BoneId::Phalanx(digit, s) => {
                    let d = right.digit(digit);
                    let seg = &d.phalanges[s];
                    let distal = s + 1 == d.phalanges.len();
                    let scale = (d.metacarpal.radius / 4.4e-3).clamp(0.7, 1.3);
                    let (r0, r1) = finger_radii(seg.radius, scale, distal);
                    // The fingertip's round end reaches just past the bone's end.
                    let length = if distal {
                        (seg.length - 0.55 * r1).max(0.2 * seg.length)
                    } else {
                        seg.length
                    };
                    primitives.push(Primitive {
                        pose,
                        shape: Shape::RoundCone {
                            length,
                            r0,
                            r1,
                            flatten: 0.82,
                        },
                        bone: Some(index),
                    });
                }
                BoneId::Fixed(_) => {}
            }
        }
        // Carpus and wrist: a flat block over the carpals, and a forearm stub that ends in a
        // rounded cap 45 mm proximal of the wrist.
        primitives.push(Primitive {
            pose: hand_frame(DQuat::IDENTITY, DVec3::new(14e-3, -3e-3, 0.0) * size),
            shape: Shape::Ellipsoid {
                centre: DVec3::ZERO,
                radii: DVec3::new(20e-3, 13e-3, 27e-3) * size,
                inflate: 0.0,
            },
            bone: None,
        });
        // The forearm stub moves with the first bone that stays on the forearm (the radius),
        // so the skin bends over the wrist: the carpus block stays with the hand.
        let forearm = right.wrist.as_ref().and_then(|_| {
            right
                .fixed_bones
                .iter()
                .position(|b| b.forearm_share >= 1.0)
        });
        primitives.push(Primitive {
            pose: hand_frame(DQuat::IDENTITY, DVec3::new(-45e-3, -1e-3, 1.5e-3) * size),
            shape: Shape::RoundCone {
                length: 45e-3 * size.x,
                r0: 25e-3 * radius,
                r1: 26e-3 * radius,
                flatten: 0.62,
            },
            bone: forearm,
        });
        // The first web space: a sheet between the thumb and index metacarpals. A rod there
        // would leave a tunnel under it (genus 1).
        let along = |digit: Digit, t: f64| {
            right.digits.iter().find(|d| d.digit == digit).map(|d| {
                crate::skeleton::metacarpal_pose(&d.metacarpal)
                    .transform_point(DVec3::X * (t * d.metacarpal.length))
            })
        };
        if let (Some(t0), Some(t1), Some(i0), Some(i1)) = (
            along(Digit::Thumb, 0.15),
            along(Digit::Thumb, 0.85),
            along(Digit::Index, 0.15),
            along(Digit::Index, 0.8),
        ) {
            for corners in [[t0, t1, i1], [t0, i1, i0]] {
                primitives.push(Primitive {
                    pose: BonePose::default(),
                    shape: Shape::Slab {
                        corners,
                        radius: 6.5e-3 * radius,
                    },
                    bone: None,
                });
            }
        }
        // Soft tissue, grown by the skin offset.
        let tissue = TissueConfig::default();
        for shape in tissue_shapes(&right, &layout, &tissue) {
            let pose = pose_of(&poses, shape.bone);
            primitives.push(Primitive {
                pose,
                shape: Shape::Ellipsoid {
                    centre: shape.spec.centre,
                    radii: shape.spec.radii,
                    inflate: offset,
                },
                bone: shape.bone,
            });
        }
        Self {
            primitives,
            blend: 6e-3,
            forearm,
        }
    }

    /// The field at `p` (hand frame): negative inside (m, approximately a distance).
    pub fn value(&self, p: DVec3) -> f64 {
        let mut d = f64::INFINITY;
        for prim in &self.primitives {
            let di = prim.distance(p);
            d = if d.is_finite() {
                smooth_min(d, di, self.blend)
            } else {
                di
            };
        }
        d
    }

    /// Central-difference gradient of the field at `p`.
    pub fn gradient(&self, p: DVec3) -> DVec3 {
        let e = 1e-5;
        DVec3::new(
            self.value(p + DVec3::X * e) - self.value(p - DVec3::X * e),
            self.value(p + DVec3::Y * e) - self.value(p - DVec3::Y * e),
            self.value(p + DVec3::Z * e) - self.value(p - DVec3::Z * e),
        ) / (2.0 * e)
    }

    /// Moves `p` onto the zero set along the gradient (a few Newton steps).
    pub fn project(&self, mut p: DVec3) -> DVec3 {
        for _ in 0..3 {
            let f = self.value(p);
            let g = self.gradient(p);
            let g2 = g.length_squared();
            if g2 < 1e-12 || f.abs() < 1e-7 {
                break;
            }
            let step = g * (f / g2);
            // Never jump far: the field is only approximately a distance.
            p -= step.clamp_length_max(1e-3);
        }
        p
    }

    /// An axis-aligned box (m) holding every primitive, grown by `margin` (m).
    pub fn bounds(&self, margin: f64) -> (DVec3, DVec3) {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for prim in &self.primitives {
            let (points, reach): (Vec<DVec3>, f64) = match prim.shape {
                Shape::RoundCone { length, r0, r1, .. } => {
                    (vec![DVec3::ZERO, DVec3::X * length], r0.max(r1))
                }
                Shape::Slab { corners, radius } => (corners.to_vec(), radius),
                Shape::Ellipsoid {
                    centre,
                    radii,
                    inflate,
                } => (vec![centre], radii.max_element() + inflate),
            };
            for q in points {
                let w = prim.pose.transform_point(q);
                lo = lo.min(w - DVec3::splat(reach));
                hi = hi.max(w + DVec3::splat(reach));
            }
        }
        (lo - DVec3::splat(margin), hi + DVec3::splat(margin))
    }
}
