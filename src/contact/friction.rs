//! Coulomb friction between two surfaces: the coefficients, and whether a resting contact
//! sticks or slides.

use glam::DVec3;

/// Coulomb friction coefficients of a surface (dimensionless), named as avian names them.
#[derive(Clone, Copy, Debug, PartialEq, bevy_reflect::Reflect)]
pub struct Friction {
    /// A contact sticks while its tangential force is at most this times its normal force.
    pub static_coefficient: f64,
    /// A sliding contact is resisted by this times its normal force.
    pub dynamic_coefficient: f64,
}

impl Default for Friction {
    /// Dry skin on skin. Measured coefficients of skin span about 0.2 to above 1 with
    /// moisture, load and the counter-surface (Derler & Gerhardt 2012, "Tribology of skin",
    /// Tribology Letters 45); 0.8 static and 0.6 kinetic sit inside that range for dry skin.
    fn default() -> Self {
        Self {
            static_coefficient: 0.8,
            dynamic_coefficient: 0.6,
        }
    }
}

impl Friction {
    /// The coefficients of a contact between `self` and `other`: their means (avian's
    /// default combine rule).
    pub fn combine(self, other: Friction) -> Friction {
        Friction {
            static_coefficient: 0.5 * (self.static_coefficient + other.static_coefficient),
            dynamic_coefficient: 0.5 * (self.dynamic_coefficient + other.dynamic_coefficient),
        }
    }

    /// Checks both coefficients: finite, ≥ 0, kinetic ≤ static. Names the bad field.
    pub fn validate(&self) -> Result<(), (&'static str, f64)> {
        for (field, value) in [
            ("static_coefficient", self.static_coefficient),
            ("dynamic_coefficient", self.dynamic_coefficient),
        ] {
            if !value.is_finite() || value < 0.0 {
                return Err((field, value));
            }
        }
        if self.dynamic_coefficient > self.static_coefficient {
            return Err(("dynamic_coefficient", self.dynamic_coefficient));
        }
        Ok(())
    }

    /// Whether a sticking contact that took `force` (N) with unit `normal` stays inside the
    /// friction cone.
    pub fn holds(&self, force: DVec3, normal: DVec3) -> bool {
        let along = force.dot(normal);
        (force - normal * along).length() <= self.static_coefficient * along.max(0.0)
    }

    /// The kinetic friction (N) on a node sliding along `slide` (tangent to the plane; any
    /// length) under the normal force `normal_force` (N): against the slide.
    pub fn kinetic(&self, normal_force: f64, slide: DVec3) -> DVec3 {
        -slide.normalize_or_zero() * self.dynamic_coefficient * normal_force.max(0.0)
    }
}
