//! The generic adult right hand, with the sources of its numbers.
//!
//! - Bone lengths, joint centre to joint centre: Buryanov & Kotiuk (2010), "Proportions of hand
//!   segments", Int. J. Morphol. 28(3), Table I.
//! - Ranges of motion: Eaton, "Joint range of motion" tables (AAOS, *Joint Motion: Method of
//!   Measuring and Recording*).
//! - Flexor moment arms: Ketchum et al. (1978), J. Hand Surg. 3(6), as tabulated by Brand &
//!   Hollister, *Clinical Mechanics of the Hand*.
//! - Extensor and interosseus moment arms: estimates to be refined against An et al.
//!   (1983), J. Biomech. 16(6).
//! - The thumb: a CMC saddle of 2 DOF (flexion in the plane of the palm, palmar abduction out
//!   of it; Cooney et al. 1981, J. Bone Joint Surg. 63-A, ranges of 53° and 42° of arc), MCP
//!   and IP flexion. Its muscles are MyoHand 0.1's reduced thumb set, FPL, EPL, EPB, APL and
//!   OP (their F_max from there); the role of each at each joint, and so the sign of each
//!   moment arm, from Smutz et al. (1998), "Mechanical advantage of the thumb muscles",
//!   J. Biomech. 31(6); the magnitudes are this crate's estimates, chosen so the five
//!   tendons span every direction of the thumb's four DOFs (each DOF can move alone).
//! - Maximum muscle forces (the inverse's effort weights): MyoHand 0.1 (Caggiano et al. 2022,
//!   MyoSuite; `hand/assets/myohand_assets.xml`), converted from the MoBL-ARMS upper
//!   extremity model (Saul et al. 2015) and the 2nd-Hand model (McFarland et al. 2019) and
//!   tuned there to their force data. EXT is EDC; INL the radial interosseus (RI), INR the
//!   ulnar one with its band (UI_UB).
//! - Passive stiffness: about 0.04 N·m/rad at the MCP (measured); 0.03 at the PIP and 0.02 at
//!   the DIP are estimates.
//!
//! - The wrist: 2 DOF about a centre in the head of the capitate (Youm et al. 1978, J. Bone
//!   Joint Surg. 60-A); ranges flexion 80°, extension 70°, radial 20°, ulnar 30° (AAOS).
//!   Its five prime movers FCR, FCU, ECRL, ECRB and ECU, with F_max from MyoHand 0.1; each
//!   moment arm's sign is the muscle's measured role (Horii et al. 1993, J. Hand Surg. 18A,
//!   "Excursion of prime wrist tendons"), the magnitudes are this crate's estimates of the
//!   size reported there (6–20 mm), checked against the peak isometric moments Delp et al.
//!   (1996, J. Biomech. 29(10)) measured in 10 men: F_max × arm summed over the flexors gives
//!   13.3 N·m (measured 5.2–18.7), the extensors 7.2 (3.4–9.4), the radial deviators 10.3
//!   (7.9–15.3), the ulnar 11.1 (5.9–11.9) (`tests/wrist.rs`). Passive stiffness 0.5 N·m/rad in
//!   flexion (the secant of Delp et al.'s passive moments, 0.5 N·m at 90° of flexion and 1.2
//!   at 90° of extension, is 0.3–0.8) and 1.5 N·m/rad in deviation (0.9 N·m at full ulnar
//!   deviation). The hand's mass beyond the wrist, 0.42 kg, and its centre of mass, 50.6 % of
//!   the way from the wrist centre to the middle MCP, are Dempster's (Winter 2009, Table 4.1)
//!   for a 70 kg adult. The radius and ulna stay on the forearm; the proximal carpal row
//!   turns by half the wrist's angles.
//!
//! Positions of the metacarpal bases and the carpals are this crate's own layout, chosen so
//! the metacarpal heads form the distal transverse arch and the hand breadth is about 80 mm.

use super::model::{
    DigitModel, DofModel, FixedBoneModel, FixedBoneShape, HandModel, JointLimits, MetacarpalModel,
    MomentArm, SegmentModel, TendonModel,
};
use super::names::{Digit, DofKind, Side, TendonKind, WristTendon};
use super::wrist::{WristDofModel, WristModel, WristTendonModel};

/// Density of bulk soft tissue (kg/m³), used for segment masses.
pub const TISSUE_DENSITY: f64 = 1100.0;

const MM: f64 = 1e-3;

/// Bone lengths (mm) per digit: metacarpal, proximal, middle, distal (Buryanov & Kotiuk 2010,
/// Table I). The thumb has no middle phalanx (0 here).
const BONE_LENGTHS_MM: [[f64; 4]; 5] = [
    [46.22, 31.57, 0.0, 21.67],
    [68.12, 39.78, 22.38, 15.82],
    [64.60, 44.63, 26.33, 17.40],
    [58.00, 41.37, 25.65, 17.30],
    [53.69, 32.74, 18.11, 15.96],
];

/// Flexor moment arms (mm) for index, middle, ring, little: FDP at DIP, PIP, MCP, then FDS at
/// PIP, MCP (Ketchum 1978).
const FLEXOR_ARMS_MM: [[f64; 5]; 4] = [
    [6.5, 9.8, 10.1, 8.3, 12.1],
    [7.0, 10.7, 11.6, 8.7, 14.0],
    [6.8, 10.4, 10.4, 8.5, 13.0],
    [6.0, 8.5, 8.9, 7.4, 9.8],
];

/// Metacarpal base (mm), axis and bone radius (mm) per digit; the crate's own layout.
/// Base (mm), axis, dorsal direction and mid-shaft radius (mm) of one metacarpal.
type MetacarpalLayout = ([f64; 3], [f64; 3], [f64; 3], f64);

const METACARPAL_LAYOUT: [MetacarpalLayout; 5] = [
    // Thumb: points distally, palmarly (−Y) and radially (−Z), its nail facing radially, so
    // flexion curls it across the palm. This is the CMC's zero, in partial opposition (the
    // orientation was searched, when the metacarpal was fixed, so that a pinch brings the
    // thumb and index pads together).
    (
        [24.0, -8.0, -26.0],
        [0.788, -0.498, -0.363],
        [-0.328, 0.160, -0.931],
        4.8,
    ),
    ([32.0, 0.0, -15.0], [1.0, 0.0, -0.14], [0.0, 1.0, 0.0], 4.4),
    ([33.0, 0.0, -2.0], [1.0, 0.0, -0.02], [0.0, 1.0, 0.0], 4.4),
    ([32.0, -1.5, 10.0], [1.0, -0.02, 0.11], [0.0, 1.0, 0.0], 4.0),
    ([30.0, -3.0, 21.0], [1.0, -0.04, 0.3], [0.0, 1.0, 0.0], 3.8),
];

/// Mid-shaft phalanx bone radii (mm): proximal, middle, distal.
const PHALANX_RADII_MM: [f64; 3] = [4.4, 3.7, 3.1];

/// Passive rotational stiffness (N·m/rad).
const STIFFNESS_MCP: f64 = 0.04;
const STIFFNESS_MCP_ABDUCTION: f64 = 0.04;
const STIFFNESS_PIP: f64 = 0.03;
const STIFFNESS_DIP: f64 = 0.02;
const STIFFNESS_THUMB_IP: f64 = 0.03;
/// The thumb CMC's passive stiffness (N·m/rad), both DOFs: an estimate.
const STIFFNESS_CMC: f64 = 0.1;

impl HandModel {
    /// The generic adult right hand: 29 bones, 5 digits (4 DOF each: the thumb's CMC 2, MCP
    /// and IP), 5 tendons per finger and 5 for the thumb. Needs no asset files.
    pub fn generic() -> Self {
        let digits = Digit::ALL.iter().map(|&d| generic_digit(d)).collect();
        let mut hand = Self {
            side: Side::Right,
            digits,
            fixed_bones: generic_fixed_bones(),
            wrist: None,
        };
        hand.wrist = Some(generic_wrist(&hand));
        hand
    }
}

/// The wrist's centre of rotation (mm, hand frame): in the head of the capitate.
const WRIST_CENTRE_MM: [f64; 3] = [14.0, 0.0, -1.0];

/// The wrist's muscles: kind, moment arms (mm) about flexion (+ palmar) and ulnar deviation
/// (+ ulnar), and maximum force (N, MyoHand 0.1). See the module's sources.
const WRIST_TENDONS: [(WristTendon, [f64; 2], f64); 5] = [
    (WristTendon::Fcr, [15.0, -8.0], 407.9),
    (WristTendon::Fcu, [15.0, 15.0], 479.8),
    (WristTendon::Ecrl, [-9.0, -15.0], 337.3),
    (WristTendon::Ecrb, [-12.0, -8.0], 252.2),
    (WristTendon::Ecu, [-6.0, 20.0], 192.9),
];

fn generic_wrist(hand: &HandModel) -> WristModel {
    let centre = glam::DVec3::from_array(WRIST_CENTRE_MM) * MM;
    let mc = &hand.digit(Digit::Middle).metacarpal;
    let mcp =
        glam::DVec3::from_array(mc.base) + glam::DVec3::from_array(mc.axis).normalize() * mc.length;
    let dof = |min: f64, max: f64, stiffness: f64| WristDofModel {
        limits: JointLimits::degrees(min, max),
        stiffness,
        rest_angle: 0.0,
    };
    WristModel {
        centre: centre.to_array(),
        flexion: dof(-70.0, 80.0, 0.5),
        deviation: dof(-20.0, 30.0, 1.5),
        tendons: WRIST_TENDONS
            .iter()
            .map(
                |&(kind, [flexion, deviation], max_force)| WristTendonModel {
                    kind,
                    moment_arms: [
                        MomentArm::constant(flexion * MM),
                        MomentArm::constant(deviation * MM),
                    ],
                    max_force,
                },
            )
            .collect(),
        hand_mass: 0.42,
        centre_of_mass: (centre + 0.506 * (mcp - centre)).to_array(),
    }
}

impl Default for HandModel {
    /// The generic right hand.
    fn default() -> Self {
        HandModel::generic()
    }
}

fn segment(length_mm: f64, radius_mm: f64) -> SegmentModel {
    // Mass of bone plus soft tissue: a cylinder about twice the bone radius.
    let outer = 2.0 * radius_mm * MM;
    let length = length_mm * MM;
    SegmentModel {
        length,
        radius: radius_mm * MM,
        mass: TISSUE_DENSITY * std::f64::consts::PI * outer * outer * length,
    }
}

fn dof(kind: DofKind, segment: usize, limits_deg: (f64, f64), stiffness: f64) -> DofModel {
    DofModel {
        kind,
        segment,
        limits: JointLimits::degrees(limits_deg.0, limits_deg.1),
        stiffness,
        rest_angle: 0.0,
        axis_tilt: 0.0,
    }
}

/// Maximum muscle force (N) per finger, index to little: EXT (EDC), INL (RI), INR (UI_UB),
/// FDP, FDS (MyoHand 0.1's `force`).
const MAX_FORCE_N: [[f64; 5]; 4] = [
    [48.8, 61.2, 61.2, 197.3, 162.5],
    [94.4, 61.2, 98.0, 212.4, 258.8],
    [109.2, 97.0, 76.9, 172.9, 171.2],
    [139.4, 59.9, 47.9, 236.8, 75.3],
];

/// The thumb's tendons: kind, moment arms (mm) about CMC flexion, CMC palmar abduction, MCP
/// and IP, and maximum force (N, MyoHand 0.1). Signs from Smutz et al. (1998): FPL a pure
/// flexor; EPL an extensor and adductor; EPB an extensor and mild abductor; APL an extensor
/// of the CMC and abductor; OP a flexor and abductor of the CMC (it inserts on the
/// metacarpal, so it has no arm about the MCP or IP).
const THUMB_TENDONS: [(TendonKind, [f64; 4], f64); 5] = [
    (TendonKind::Fpl, [7.0, 0.0, 12.0, 7.0], 201.0),
    (TendonKind::Epl, [-7.0, -5.0, -8.0, -6.0], 88.3),
    (TendonKind::Epb, [-8.0, 3.0, -8.0, 0.0], 46.0),
    (TendonKind::Apl, [-9.0, 10.0, 0.0, 0.0], 116.7),
    (TendonKind::Op, [10.0, 8.0, 0.0, 0.0], 180.0),
];

fn tendon(kind: TendonKind, arms_mm: &[f64], max_force: f64) -> TendonModel {
    TendonModel {
        kind,
        moment_arms: arms_mm
            .iter()
            .map(|&r| MomentArm::constant(r * MM))
            .collect(),
        max_force: Some(max_force),
    }
}

fn generic_digit(digit: Digit) -> DigitModel {
    let i = digit.index();
    let lengths = BONE_LENGTHS_MM[i];
    let (base, axis, dorsal, mc_radius) = METACARPAL_LAYOUT[i];
    let metacarpal = MetacarpalModel {
        base: base.map(|v| v * MM),
        axis,
        dorsal,
        length: lengths[0] * MM,
        radius: mc_radius * MM,
    };
    if digit.is_thumb() {
        return DigitModel {
            digit,
            metacarpal,
            phalanges: vec![
                segment(lengths[1], PHALANX_RADII_MM[0] + 0.4),
                segment(lengths[3], PHALANX_RADII_MM[2] + 0.4),
            ],
            // The CMC DOFs turn the metacarpal; their segment is 0, the first phalanx they
            // carry. Their zero is the layout's partial opposition, so the arcs of Cooney et
            // al. (1981), 53 ± 11° and 42 ± 4°, are split around it: flexion −15°…40° (the
            // little finger's pad needs the 40°: at 28° the thumb meets its side, 108° from
            // facing), palmar abduction −17°…25°.
            dofs: vec![
                dof(DofKind::CmcFlexion, 0, (-15.0, 40.0), STIFFNESS_CMC),
                dof(DofKind::CmcAbduction, 0, (-17.0, 25.0), STIFFNESS_CMC),
                dof(DofKind::McpFlexion, 0, (-10.0, 60.0), STIFFNESS_MCP),
                dof(DofKind::Ip, 1, (-15.0, 80.0), STIFFNESS_THUMB_IP),
            ],
            tendons: THUMB_TENDONS
                .iter()
                .map(|(kind, arms, max_force)| tendon(*kind, arms, *max_force))
                .collect(),
        };
    }
    let [fdp_dip, fdp_pip, fdp_mcp, fds_pip, fds_mcp] = FLEXOR_ARMS_MM[i - 1];
    let max_force = MAX_FORCE_N[i - 1];
    DigitModel {
        digit,
        metacarpal,
        phalanges: vec![
            segment(lengths[1], PHALANX_RADII_MM[0]),
            segment(lengths[2], PHALANX_RADII_MM[1]),
            segment(lengths[3], PHALANX_RADII_MM[2]),
        ],
        dofs: vec![
            dof(DofKind::McpFlexion, 0, (-30.0, 90.0), STIFFNESS_MCP),
            dof(
                DofKind::McpAbduction,
                0,
                (-20.0, 20.0),
                STIFFNESS_MCP_ABDUCTION,
            ),
            dof(DofKind::Pip, 1, (0.0, 100.0), STIFFNESS_PIP),
            dof(DofKind::Dip, 2, (-10.0, 80.0), STIFFNESS_DIP),
        ],
        // DOF order: MCP flexion, MCP abduction, PIP, DIP.
        tendons: vec![
            tendon(TendonKind::Ext, &[-9.0, 0.0, -4.0, -3.0], max_force[0]),
            // INL pulls towards −Z (the thumb side of a right hand), INR towards +Z.
            tendon(TendonKind::Inl, &[7.0, -5.0, -4.0, -3.0], max_force[1]),
            tendon(TendonKind::Inr, &[7.0, 5.0, -4.0, -3.0], max_force[2]),
            tendon(
                TendonKind::Fdp,
                &[fdp_mcp, 0.0, fdp_pip, fdp_dip],
                max_force[3],
            ),
            tendon(TendonKind::Fds, &[fds_mcp, 0.0, fds_pip, 0.0], max_force[4]),
        ],
    }
}

fn ellipsoid(name: &str, centre_mm: [f64; 3], radii_mm: [f64; 3]) -> FixedBoneModel {
    FixedBoneModel {
        name: name.to_string(),
        position: centre_mm.map(|v| v * MM),
        axis: [1.0, 0.0, 0.0],
        shape: FixedBoneShape::Ellipsoid {
            radii: radii_mm.map(|v| v * MM),
        },
        forearm_share: 0.0,
    }
}

fn long_bone(name: &str, start_mm: [f64; 3], length_mm: f64, radius_mm: f64) -> FixedBoneModel {
    FixedBoneModel {
        name: name.to_string(),
        position: start_mm.map(|v| v * MM),
        axis: [1.0, 0.0, 0.0],
        shape: FixedBoneShape::Long {
            length: length_mm * MM,
            radius: radius_mm * MM,
        },
        forearm_share: 1.0,
    }
}

/// A bone of the proximal carpal row: it turns by half the wrist's angles.
fn proximal_row(mut bone: FixedBoneModel) -> FixedBoneModel {
    bone.forearm_share = 0.5;
    bone
}

fn generic_fixed_bones() -> Vec<FixedBoneModel> {
    vec![
        long_bone("radius", [-62.0, 0.0, -11.0], 60.0, 8.5),
        long_bone("ulna", [-64.0, 0.0, 14.0], 58.0, 6.5),
        // Proximal carpal row.
        proximal_row(ellipsoid("scaphoid", [8.0, 0.0, -13.0], [9.0, 6.0, 6.5])),
        proximal_row(ellipsoid("lunate", [7.0, 1.0, -1.0], [7.5, 6.0, 6.5])),
        proximal_row(ellipsoid("triquetrum", [8.0, 0.0, 10.5], [7.0, 5.0, 5.5])),
        proximal_row(ellipsoid("pisiform", [10.0, -8.0, 14.0], [4.5, 4.0, 4.0])),
        // Distal carpal row.
        ellipsoid("trapezium", [20.0, -3.5, -21.0], [7.5, 6.0, 6.0]),
        ellipsoid("trapezoid", [22.0, 0.0, -11.0], [7.0, 5.5, 5.0]),
        ellipsoid("capitate", [21.0, 0.0, -1.0], [10.5, 7.0, 6.5]),
        ellipsoid("hamate", [21.0, -0.5, 10.0], [9.5, 6.5, 6.0]),
    ]
}
