//! Fitting the generic hand to a person from two measurements.
//!
//! Buryanov & Kotiuk (2010) find every bone length close to proportional to hand length, so
//! lengths along the digits scale with hand length and widths with hand breadth.

use glam::DVec3;

use super::checks::{HAND_BREADTH_RANGE, HAND_LENGTH_RANGE, ModelError, hand_size};
use super::model::{FixedBoneShape, HandModel};
use super::names::Digit;

impl HandModel {
    /// Hand length (m): from the wrist (the hand-frame origin) to the tip of the extended
    /// middle finger, measured along X, including the fingertip pad (one distal bone radius).
    pub fn hand_length(&self) -> f64 {
        let d = self.digit(Digit::Middle);
        let axis = DVec3::from_array(d.metacarpal.axis).normalize_or_zero();
        let reach = d.metacarpal.length + d.phalanges.iter().map(|p| p.length).sum::<f64>();
        let pad = d.phalanges.last().map_or(0.0, |p| p.radius);
        d.metacarpal.base[0] + axis.x * reach + pad
    }

    /// Hand breadth (m): across the MCP joints from index to little finger, plus the soft
    /// tissue on either side (taken as twice the proximal phalanx bone radius on each side).
    pub fn hand_breadth(&self) -> f64 {
        let mcp_z = |digit: Digit| {
            let mc = &self.digit(digit).metacarpal;
            mc.base[2] + DVec3::from_array(mc.axis).normalize_or_zero().z * mc.length
        };
        let outer = |digit: Digit| 2.0 * self.digit(digit).phalanges[0].radius;
        (mcp_z(Digit::Little) - mcp_z(Digit::Index)).abs()
            + outer(Digit::Index)
            + outer(Digit::Little)
    }

    /// This hand's size relative to the generic hand: (length ratio, length ratio, breadth
    /// ratio), as [`HandModel::scaled`] stretches X, Y and Z. Exactly 1 for the generic hand.
    /// Shapes authored in metres for the generic hand (the palm pad, the skin over the palm
    /// and wrist) scale by it, so a scaled or custom hand gets a palm of its own size.
    pub fn size_relative_to_generic(&self) -> DVec3 {
        let generic = HandModel::generic();
        let length = self.hand_length() / generic.hand_length();
        let breadth = self.hand_breadth() / generic.hand_breadth();
        DVec3::new(length, length, breadth)
    }

    /// This hand scaled to a person's hand `length` and `breadth` (both m; see
    /// [`HandModel::hand_length`] and [`HandModel::hand_breadth`] for what they measure, and
    /// [`HAND_LENGTH_RANGE`] and [`HAND_BREADTH_RANGE`] for the sizes allowed).
    ///
    /// X and Y coordinates and bone lengths scale with length; Z coordinates, radii and moment
    /// arms with breadth; masses with length × breadth². Stiffness and limits are unchanged.
    pub fn scaled(&self, length: f64, breadth: f64) -> Result<HandModel, ModelError> {
        for (field, value) in [("hand length", length), ("hand breadth", breadth)] {
            if !value.is_finite() {
                return Err(ModelError::NonFinite {
                    field: field.into(),
                    value,
                });
            }
            if value <= 0.0 {
                return Err(ModelError::NonPositiveLength {
                    field: field.into(),
                    value,
                });
            }
        }
        hand_size("hand length", length, HAND_LENGTH_RANGE)?;
        hand_size("hand breadth", breadth, HAND_BREADTH_RANGE)?;
        self.validate()?;
        let sl = length / self.hand_length();
        let sb = breadth / self.hand_breadth();
        let point = |p: [f64; 3]| [p[0] * sl, p[1] * sl, p[2] * sb];
        // Directions change with anisotropic scaling as the points on them do.
        let direction = |d: [f64; 3]| [d[0] * sl, d[1] * sl, d[2] * sb];
        let mut m = self.clone();
        for d in &mut m.digits {
            let mc = &mut d.metacarpal;
            let axis = DVec3::from_array(mc.axis).normalize();
            let stretched = DVec3::new(axis.x * sl, axis.y * sl, axis.z * sb);
            mc.length *= stretched.length();
            mc.base = point(mc.base);
            mc.axis = direction(mc.axis);
            mc.radius *= sb;
            for p in &mut d.phalanges {
                p.length *= sl;
                p.radius *= sb;
                p.mass *= sl * sb * sb;
            }
            for t in &mut d.tendons {
                for a in &mut t.moment_arms {
                    a.r0 *= sb;
                    a.r1 *= sb;
                }
            }
        }
        for b in &mut m.fixed_bones {
            b.position = point(b.position);
            match &mut b.shape {
                FixedBoneShape::Ellipsoid { radii } => {
                    radii[0] *= sl;
                    radii[1] *= sl;
                    radii[2] *= sb;
                }
                FixedBoneShape::Long { length, radius } => {
                    *length *= sl;
                    *radius *= sb;
                }
            }
        }
        if let Some(w) = &mut m.wrist {
            w.centre = point(w.centre);
            w.centre_of_mass = point(w.centre_of_mass);
            w.hand_mass *= sl * sb * sb;
            for t in &mut w.tendons {
                for a in &mut t.moment_arms {
                    a.r0 *= sb;
                    a.r1 *= sb;
                }
            }
        }
        m.validate()?;
        Ok(m)
    }
}
