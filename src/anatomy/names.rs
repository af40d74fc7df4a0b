//! Names of the digits, degrees of freedom and tendons, with their fixed indices.

use bevy_reflect::Reflect;
use serde::{Deserialize, Serialize};

/// Which hand a model describes. A left hand is the mirror image of a right hand through the
/// hand frame's XY plane (Z flips sign).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize, Reflect)]
pub enum Side {
    /// A right hand: +Z points from the thumb towards the little finger.
    #[default]
    Right,
    /// A left hand: the mirror of [`Side::Right`].
    Left,
}

impl Side {
    /// The sign applied to hand-frame Z coordinates: +1 for a right hand, −1 for a left one.
    pub fn z_sign(self) -> f64 {
        match self {
            Side::Right => 1.0,
            Side::Left => -1.0,
        }
    }

    /// A vector of this hand's frame in the right-hand frame the models are written in, and
    /// back (the map is its own inverse): Z mirrored for a left hand, unchanged for a right.
    /// Every left-hand mirror of a direction, point or force in the crate is this one.
    pub fn mirror(self, v: glam::DVec3) -> glam::DVec3 {
        match self {
            Side::Right => v,
            Side::Left => glam::DVec3::new(v.x, v.y, -v.z),
        }
    }
}

/// One of the five digits, in the fixed order used by every per-digit array of the crate.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, Reflect,
)]
pub enum Digit {
    /// The thumb (pollex): a metacarpal that turns at the CMC (2 DOF) and two phalanxes.
    Thumb,
    /// The index finger.
    Index,
    /// The middle finger.
    Middle,
    /// The ring finger.
    Ring,
    /// The little finger.
    Little,
}

impl Digit {
    /// Number of digits.
    pub const COUNT: usize = 5;
    /// All digits, in index order.
    pub const ALL: [Digit; Digit::COUNT] = [
        Digit::Thumb,
        Digit::Index,
        Digit::Middle,
        Digit::Ring,
        Digit::Little,
    ];

    /// Position of this digit in per-digit arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Lower-case English name.
    pub fn name(self) -> &'static str {
        match self {
            Digit::Thumb => "thumb",
            Digit::Index => "index",
            Digit::Middle => "middle",
            Digit::Ring => "ring",
            Digit::Little => "little",
        }
    }

    /// `true` for the thumb, which has no middle phalanx and whose metacarpal moves.
    pub fn is_thumb(self) -> bool {
        self == Digit::Thumb
    }
}

/// The axis a degree of freedom turns about, in the frame of the bone before it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DofAxis {
    /// Flexion–extension: a positive angle moves the fingertip towards −Y (palmar).
    Flexion,
    /// Abduction–adduction: a positive angle moves the fingertip towards +Z of a right hand
    /// (ulnar, towards the little finger).
    Abduction,
    /// Palmar abduction of the thumb at the CMC: a positive angle moves the thumb tip away
    /// from the palm, towards the bone's local −Z.
    PalmarAbduction,
}

/// The joint a degree of freedom belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Carpometacarpal: it turns the metacarpal about its base (the thumb's only).
    Cmc,
    /// Metacarpophalangeal, interphalangeal: it turns a phalanx about its proximal joint.
    Phalangeal,
}

/// A named joint degree of freedom. Angles are in rad; 0 is the straight, flat hand.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, Reflect,
)]
pub enum DofKind {
    /// Metacarpophalangeal flexion (positive = flexion).
    McpFlexion,
    /// Metacarpophalangeal abduction (positive = towards the little finger of a right hand).
    McpAbduction,
    /// Proximal interphalangeal flexion.
    Pip,
    /// Distal interphalangeal flexion.
    Dip,
    /// Interphalangeal flexion of the thumb.
    Ip,
    /// Carpometacarpal flexion of the thumb, in the plane of the palm (positive = across the
    /// palm towards the little finger; negative = radial abduction, "extension").
    CmcFlexion,
    /// Carpometacarpal palmar abduction of the thumb, out of the plane of the palm (positive
    /// = away from the palm; negative = adduction onto it).
    CmcAbduction,
}

impl DofKind {
    /// Number of DOF kinds; per-digit angle arrays have this many slots.
    pub const COUNT: usize = 7;
    /// All kinds, in index order (new kinds are added at the end, so the indices of the
    /// older ones never change).
    pub const ALL: [DofKind; DofKind::COUNT] = [
        DofKind::McpFlexion,
        DofKind::McpAbduction,
        DofKind::Pip,
        DofKind::Dip,
        DofKind::Ip,
        DofKind::CmcFlexion,
        DofKind::CmcAbduction,
    ];

    /// Position in per-digit angle arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The axis this DOF turns about.
    pub fn axis(self) -> DofAxis {
        match self {
            DofKind::McpAbduction => DofAxis::Abduction,
            DofKind::CmcAbduction => DofAxis::PalmarAbduction,
            _ => DofAxis::Flexion,
        }
    }

    /// The joint this DOF belongs to.
    pub fn joint(self) -> JointKind {
        match self {
            DofKind::CmcFlexion | DofKind::CmcAbduction => JointKind::Cmc,
            _ => JointKind::Phalangeal,
        }
    }

    /// Short anatomical label.
    pub fn name(self) -> &'static str {
        match self {
            DofKind::McpFlexion => "MCP",
            DofKind::McpAbduction => "MCP abd",
            DofKind::Pip => "PIP",
            DofKind::Dip => "DIP",
            DofKind::Ip => "IP",
            DofKind::CmcFlexion => "CMC",
            DofKind::CmcAbduction => "CMC abd",
        }
    }
}

/// A tendon. The fingers have EXT, INL, INR, FDP and FDS (paper §2.1); the thumb has
/// MyoHand 0.1's reduced set of its muscles: the extrinsic FPL, EPL, EPB and APL and the
/// thenar OP (the other three thenar muscles, APB, FPB and ADP, are left out there too).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, Reflect,
)]
pub enum TendonKind {
    /// Extensor (digitorum): extends all three finger joints.
    Ext,
    /// Interosseus on the thumb side (−Z of a right hand): flexes MCP, abducts towards −Z,
    /// extends PIP and DIP.
    Inl,
    /// Interosseus on the little-finger side (+Z of a right hand).
    Inr,
    /// Flexor digitorum profundus: flexes MCP, PIP and DIP.
    Fdp,
    /// Flexor digitorum superficialis: flexes MCP and PIP.
    Fds,
    /// Flexor pollicis longus (thumb flexor).
    Fpl,
    /// Extensor pollicis longus (thumb extensor).
    Epl,
    /// Extensor pollicis brevis: extends CMC and MCP, mildly abducts.
    Epb,
    /// Abductor pollicis longus: abducts and extends the CMC.
    Apl,
    /// Opponens pollicis: flexes and abducts the CMC (it inserts on the metacarpal).
    Op,
}

impl TendonKind {
    /// Number of tendon kinds; per-digit force arrays have this many slots.
    pub const COUNT: usize = 10;
    /// All kinds, in index order (new kinds are added at the end).
    pub const ALL: [TendonKind; TendonKind::COUNT] = [
        TendonKind::Ext,
        TendonKind::Inl,
        TendonKind::Inr,
        TendonKind::Fdp,
        TendonKind::Fds,
        TendonKind::Fpl,
        TendonKind::Epl,
        TendonKind::Epb,
        TendonKind::Apl,
        TendonKind::Op,
    ];
    /// The finger tendons, in the paper's order.
    pub const FINGER: [TendonKind; 5] = [
        TendonKind::Ext,
        TendonKind::Inl,
        TendonKind::Inr,
        TendonKind::Fdp,
        TendonKind::Fds,
    ];
    /// The thumb tendons.
    pub const THUMB: [TendonKind; 5] = [
        TendonKind::Fpl,
        TendonKind::Epl,
        TendonKind::Epb,
        TendonKind::Apl,
        TendonKind::Op,
    ];

    /// Position in per-digit force arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Upper-case abbreviation, as in the paper.
    pub fn name(self) -> &'static str {
        match self {
            TendonKind::Ext => "EXT",
            TendonKind::Inl => "INL",
            TendonKind::Inr => "INR",
            TendonKind::Fdp => "FDP",
            TendonKind::Fds => "FDS",
            TendonKind::Fpl => "FPL",
            TendonKind::Epl => "EPL",
            TendonKind::Epb => "EPB",
            TendonKind::Apl => "APL",
            TendonKind::Op => "OP",
        }
    }

    /// The tendons a digit has in the generic model.
    pub fn of_digit(digit: Digit) -> &'static [TendonKind] {
        if digit.is_thumb() {
            &TendonKind::THUMB
        } else {
            &TendonKind::FINGER
        }
    }
}

/// One of the wrist's two degrees of freedom, in the fixed order of the wrist's arrays.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, Reflect,
)]
pub enum WristDof {
    /// Flexion (positive, palmar) and extension (negative, dorsal), about the radio-ulnar
    /// axis of the forearm.
    Flexion,
    /// Ulnar (positive, towards the little finger) and radial (negative) deviation, about the
    /// hand's dorsal axis.
    Deviation,
}

impl WristDof {
    /// Number of wrist DOFs.
    pub const COUNT: usize = 2;
    /// Both, in index order.
    pub const ALL: [WristDof; WristDof::COUNT] = [WristDof::Flexion, WristDof::Deviation];

    /// Position in the wrist's arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Short label.
    pub fn name(self) -> &'static str {
        match self {
            WristDof::Flexion => "wrist flexion",
            WristDof::Deviation => "wrist ulnar deviation",
        }
    }
}

/// A prime mover of the wrist: the two carpal flexors and three carpal extensors, which insert
/// on the metacarpal bases and so cross the wrist only.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, Reflect,
)]
pub enum WristTendon {
    /// Flexor carpi radialis: flexes, deviates radially a little.
    Fcr,
    /// Flexor carpi ulnaris: flexes and deviates ulnarly.
    Fcu,
    /// Extensor carpi radialis longus: deviates radially and extends.
    Ecrl,
    /// Extensor carpi radialis brevis: extends, deviates radially.
    Ecrb,
    /// Extensor carpi ulnaris: deviates ulnarly, extends a little.
    Ecu,
}

impl WristTendon {
    /// Number of wrist tendons; wrist force arrays have this many slots.
    pub const COUNT: usize = 5;
    /// All, in index order.
    pub const ALL: [WristTendon; WristTendon::COUNT] = [
        WristTendon::Fcr,
        WristTendon::Fcu,
        WristTendon::Ecrl,
        WristTendon::Ecrb,
        WristTendon::Ecu,
    ];

    /// Position in wrist force arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Upper-case abbreviation.
    pub fn name(self) -> &'static str {
        match self {
            WristTendon::Fcr => "FCR",
            WristTendon::Fcu => "FCU",
            WristTendon::Ecrl => "ECRL",
            WristTendon::Ecrb => "ECRB",
            WristTendon::Ecu => "ECU",
        }
    }
}
