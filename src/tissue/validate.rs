//! Checks of tissue meshes and materials: a degenerate mesh or a non-physical material is an
//! error naming the field and the value, never a NaN later.

use super::TissueConfig;
use super::mesh::{TissueMaterial, TissueMesh};

/// A tissue mesh or material that cannot be simulated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TissueError {
    /// A material constant out of range.
    #[error("material.{field} = {value}: must be finite and {rule}")]
    Material {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        rule: &'static str,
    },
    /// A [`TissueConfig`] setting out of range.
    #[error("tissue.{field} = {value}: must be {rule}")]
    Config {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        rule: &'static str,
    },
    /// A soft body's setting out of range.
    #[error("soft_body.{field} = {value}: must be {rule}")]
    SoftBody {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        rule: &'static str,
    },
    /// A node position that is not finite (m).
    #[error("positions[{node}] = {value:?} m: must be finite")]
    NonFinitePosition {
        /// The node.
        node: usize,
        /// Its position (m).
        value: [f64; 3],
    },
    /// A node mass that is not finite and positive (kg).
    #[error("masses[{node}] = {value} kg: must be finite and > 0")]
    Mass {
        /// The node.
        node: usize,
        /// Its mass (kg).
        value: f64,
    },
    /// Two nodes at the same rest position.
    #[error("rest[{a}] and rest[{b}] coincide at {position:?} m")]
    CoincidentNodes {
        /// First node.
        a: usize,
        /// Second node.
        b: usize,
        /// Where (m).
        position: [f64; 3],
    },
    /// A spring whose rest length is zero or not finite (m).
    #[error("springs[{spring}].rest_length = {value} m: must be finite and > 0")]
    ZeroLengthSpring {
        /// The spring.
        spring: usize,
        /// Its rest length (m).
        value: f64,
    },
    /// A spring with negative or non-finite stiffness (N/m) or damping (N·s/m).
    #[error("springs[{spring}].{field} = {value}: must be finite and ≥ 0")]
    SpringConstant {
        /// The spring.
        spring: usize,
        /// `stiffness` or `damping`.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A spring or triangle naming a node that does not exist.
    #[error("{what}[{index}] names node {node}, but the mesh has {count} nodes")]
    BadIndex {
        /// `springs` or `triangles`.
        what: &'static str,
        /// Which one.
        index: usize,
        /// The node named.
        node: u32,
        /// Nodes in the mesh.
        count: usize,
    },
    /// A surface triangle of (nearly) zero rest area (m²).
    #[error("triangles[{triangle}] has rest area {area:e} m²: degenerate")]
    ZeroAreaTriangle {
        /// The triangle.
        triangle: usize,
        /// Its area (m²).
        area: f64,
    },
}

impl TissueMaterial {
    /// Checks every constant: E > 0 (Pa), density > 0 (kg/m³), damping ratio ≥ 0, bulk
    /// modulus ≥ 0 (Pa), septum stiffness ≥ 0 (N/m per kg).
    pub fn validate(&self) -> Result<(), TissueError> {
        let check = |field, value: f64, ok: bool, rule| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(TissueError::Material { field, value, rule })
            }
        };
        check(
            "youngs_modulus",
            self.youngs_modulus,
            self.youngs_modulus > 0.0,
            "> 0 Pa",
        )?;
        check("density", self.density, self.density > 0.0, "> 0 kg/m³")?;
        check(
            "damping_ratio",
            self.damping_ratio,
            self.damping_ratio >= 0.0,
            "≥ 0",
        )?;
        check(
            "bulk_modulus",
            self.bulk_modulus,
            self.bulk_modulus >= 0.0,
            "≥ 0 Pa",
        )?;
        check(
            "septum_stiffness",
            self.septum_stiffness,
            self.septum_stiffness >= 0.0,
            "≥ 0 N/m per kg",
        )
    }
}

/// Finest resolution level a [`TissueConfig`] may ask for: level n has about 700·n² nodes, so
/// 12 is about 100k nodes, twice the largest the benches measure.
pub const MAX_RESOLUTION: usize = 12;

impl TissueConfig {
    /// Checks the resolution level (1 to [`MAX_RESOLUTION`]) and the material.
    pub fn validate(&self) -> Result<(), TissueError> {
        if !(1..=MAX_RESOLUTION).contains(&self.resolution) {
            return Err(TissueError::Config {
                field: "resolution",
                value: self.resolution as f64,
                rule: "an integer from 1 to 12 (about 700·n² nodes)",
            });
        }
        self.material.validate()
    }
}

/// Rest distance (m) under which two nodes count as coincident.
const COINCIDENT: f64 = 1e-9;

impl TissueMesh {
    /// Checks the mesh: finite positions, positive masses, no coincident nodes, springs of
    /// positive length and non-negative constants, valid indices, no zero-area triangle.
    pub fn validate(&self) -> Result<(), TissueError> {
        let n = self.rest.len();
        for (node, p) in self.positions.iter().chain(&self.rest).enumerate() {
            if !p.is_finite() {
                return Err(TissueError::NonFinitePosition {
                    node: node % n.max(1),
                    value: p.to_array(),
                });
            }
        }
        for (node, &m) in self.masses.iter().enumerate() {
            if !(m.is_finite() && m > 0.0) {
                return Err(TissueError::Mass { node, value: m });
            }
        }
        let bad_index = |what, index, node: u32| TissueError::BadIndex {
            what,
            index,
            node,
            count: n,
        };
        for (i, s) in self.springs.iter().enumerate() {
            for v in [s.a, s.b] {
                if v as usize >= n {
                    return Err(bad_index("springs", i, v));
                }
            }
            let d = self.rest[s.a as usize].distance(self.rest[s.b as usize]);
            if d <= COINCIDENT {
                return Err(TissueError::CoincidentNodes {
                    a: s.a as usize,
                    b: s.b as usize,
                    position: self.rest[s.a as usize].to_array(),
                });
            }
            if !(s.rest_length.is_finite() && s.rest_length > COINCIDENT) {
                return Err(TissueError::ZeroLengthSpring {
                    spring: i,
                    value: s.rest_length,
                });
            }
            for (field, value) in [("stiffness", s.stiffness), ("damping", s.damping)] {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(TissueError::SpringConstant {
                        spring: i,
                        field,
                        value,
                    });
                }
            }
        }
        for (i, t) in self.triangles.iter().enumerate() {
            for &v in t {
                if v as usize >= n {
                    return Err(bad_index("triangles", i, v));
                }
            }
            let [a, b, c] = t.map(|v| self.rest[v as usize]);
            let area = 0.5 * (b - a).cross(c - a).length();
            let scale = (b - a).length_squared().max((c - a).length_squared());
            if area.is_nan() || area <= 1e-6 * scale {
                return Err(TissueError::ZeroAreaTriangle { triangle: i, area });
            }
        }
        Ok(())
    }
}
