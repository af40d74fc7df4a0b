//! Named tendon-force sets for common poses of the generic hand.

use crate::anatomy::{Digit, TendonKind};

use super::tables::ForceTable;

/// A named pose, given as the tendon forces that produce it. The forces were worked out from
/// the generic model's moment arms and stiffness by solving τ = k·a for the wanted angles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Preset {
    /// Relaxed: a little tone in the flexors gives the natural resting curl (about 15–25°).
    Rest,
    /// Every finger flexor hard on: all finger joints at their flexion limits, and the
    /// thumb's MCP and IP; its CMC held at 0°.
    Fist,
    /// Index straight, the other fingers in a fist, the thumb half flexed.
    Point,
    /// Open hand: extensors on, fingers spread by the interossei.
    Extend,
    /// Index pad and thumb pad brought together: index MCP 54°, PIP 70°, DIP 20°, thumb CMC
    /// at 0°, MCP and IP 28.6° (0.5 rad).
    Pinch,
    /// A light power grasp: 3 N of FDP and 2 N of FDS on every finger, to close on an object
    /// (with the reaction on) rather than into a fist; the grasp scenarios' forces.
    Grasp,
}

impl Preset {
    /// Every preset, in menu order.
    pub const ALL: [Preset; 6] = [
        Preset::Rest,
        Preset::Fist,
        Preset::Point,
        Preset::Extend,
        Preset::Pinch,
        Preset::Grasp,
    ];

    /// Display name.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Rest => "rest",
            Preset::Fist => "fist",
            Preset::Point => "point",
            Preset::Extend => "extend",
            Preset::Pinch => "pinch",
            Preset::Grasp => "grasp",
        }
    }

    /// The tendon forces (N).
    pub fn forces(self) -> ForceTable {
        use TendonKind::*;
        let mut t = ForceTable::default();
        let mut set = |d: Digit, k: TendonKind, f: f64| t[d.index()][k.index()] = f;
        let fingers = [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little];
        let rest = |set: &mut dyn FnMut(Digit, TendonKind, f64), d: Digit| {
            set(d, Fdp, 1.0);
            set(d, Fds, 0.5);
            set(d, Ext, 0.5);
        };
        let fist = |set: &mut dyn FnMut(Digit, TendonKind, f64), d: Digit| {
            set(d, Fdp, 20.0);
            set(d, Fds, 15.0);
        };
        match self {
            Preset::Rest => {
                for d in fingers {
                    rest(&mut set, d);
                }
                set(Digit::Thumb, Fpl, 0.8);
                set(Digit::Thumb, Epl, 0.4);
            }
            Preset::Fist => {
                for d in fingers {
                    fist(&mut set, d);
                }
                // EPL and APL hold the CMC at 0° (FPL alone would flex it to its 40° limit and
                // press the thumb into the index), and FPL still drives the MCP and IP to
                // their limits: the thumb curls over the fingers, held there.
                set(Digit::Thumb, Fpl, 16.0);
                set(Digit::Thumb, Epl, 9.74);
                set(Digit::Thumb, Apl, 4.87);
            }
            Preset::Point => {
                for d in [Digit::Middle, Digit::Ring, Digit::Little] {
                    fist(&mut set, d);
                }
                set(Digit::Index, Ext, 1.5);
                set(Digit::Thumb, Fpl, 4.0);
            }
            Preset::Extend => {
                for d in fingers {
                    set(d, Ext, 1.5);
                }
                set(Digit::Index, Inl, 1.2);
                set(Digit::Ring, Inr, 0.8);
                set(Digit::Little, Inr, 1.5);
                set(Digit::Thumb, Epl, 2.0);
            }
            Preset::Pinch => {
                set(Digit::Index, Fdp, 2.0901);
                set(Digit::Index, Fds, 3.0091);
                set(Digit::Index, Ext, 2.2021);
                for d in [Digit::Middle, Digit::Ring, Digit::Little] {
                    rest(&mut set, d);
                }
                // The inverse's least-effort forces for CMC 0°, 0°, MCP and IP 0.5 rad.
                set(Digit::Thumb, Fpl, 3.5132);
                set(Digit::Thumb, Epl, 1.5988);
                set(Digit::Thumb, Epb, 1.1711);
                set(Digit::Thumb, Apl, 0.4481);
            }
            Preset::Grasp => {
                for d in fingers {
                    set(d, Ext, 0.5);
                    set(d, Fdp, 3.0);
                    set(d, Fds, 2.0);
                }
                // The thumb at CMC 0°, MCP and IP 0.16 rad (the inverse's forces): FPL 1 N
                // alone flexes the CMC 3° and its pulp sets the index jiggling in a held wrap.
                set(Digit::Thumb, Fpl, 1.1242);
                set(Digit::Thumb, Epl, 0.5116);
                set(Digit::Thumb, Epb, 0.3747);
                set(Digit::Thumb, Apl, 0.1434);
            }
        }
        t
    }
}
