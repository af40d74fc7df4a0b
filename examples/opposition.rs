//! Kapandji's opposition test on the generic hand: the thumb and finger angles that bring the
//! thumb pad onto each fingertip pad, the gap left and how squarely the pads face, as pose
//! library lines (degrees); then the tip and lateral pinches of a 20 mm cube: the pose with
//! the pads on the cube's faces, where the cube's centre and orientation go (hand frame: m,
//! and a rotation vector in rad), and the tendon forces (N) that hold the pose pressing the
//! cube with 2 N: the pinch scenarios' numbers; and each pinch squeezed by 2 mm, the pose
//! library's. The tip pinch's contacts may roll over the pulps (`PINCH_ROLL`).
//!
//! ```sh
//! cargo run --example opposition
//! ```

use bevy_hand::anatomy::DofKind;
use bevy_hand::anatomy::{Digit, HandModel};
use bevy_hand::skeleton::{
    AngleTable, Opposition, OppositionGoal, OppositionSite, PINCH_ROLL, SolverOptions,
    opposition_at,
};

/// The cube's shift along the thumb's distal phalanx (m), clear of its IP (`tests/pinch.rs`).
const CLEAR_IP: f64 = 6e-3;

fn print(model: &HandModel, label: &str, finger: Digit, found: &Opposition, gap: f64) {
    let frame = found.between(model);
    let centre = frame.translation + frame.rotation * glam::DVec3::Y * CLEAR_IP;
    let turn = frame.rotation.to_scaled_axis();
    println!(
        "{label}: gap {:.2} mm (asked {:.1}), missed by {:.2} mm, pads {:.0}° from facing; \
         centre between ({:.4}, {:.4}, {:.4}) m, rotation ({:.4}, {:.4}, {:.4}) rad",
        found.gap * 1e3,
        gap * 1e3,
        found.miss * 1e3,
        found.facing.to_degrees(),
        centre.x,
        centre.y,
        centre.z,
        turn.x,
        turn.y,
        turn.z,
    );
    println!(
        "    contacts rolled over the pulps (towards the tip, to the side): thumb {:.0}° / {:.0}°, {finger:?} {:.0}° / {:.0}°",
        found.thumb_roll[0].to_degrees(),
        found.thumb_roll[1].to_degrees(),
        found.finger_roll[0].to_degrees(),
        found.finger_roll[1].to_degrees(),
    );
    for digit in [Digit::Thumb, finger] {
        let row = &found.angles[digit.index()];
        let dofs: Vec<String> = model
            .digit(digit)
            .dofs
            .iter()
            .map(|d| format!("{:?}: {:.1}", d.kind, row[d.kind.index()].to_degrees()))
            .collect();
        println!("    {digit:?}: {{{}}},", dofs.join(", "));
    }
}

fn main() {
    let model = HandModel::generic();
    for finger in [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little] {
        if let Some(found) = opposition_at(&model, &OppositionGoal::pad(finger)) {
            print(&model, finger.name(), finger, &found, 0.0);
        }
    }
    // The index as in a tip pinch, and curled for the lateral one (degrees).
    let index = |mcp: f64, pip: f64, dip: f64| {
        let mut t = AngleTable::default();
        let row = &mut t[Digit::Index.index()];
        row[DofKind::McpFlexion.index()] = mcp.to_radians();
        row[DofKind::Pip.index()] = pip.to_radians();
        row[DofKind::Dip.index()] = dip.to_radians();
        t
    };
    let cube = 0.02;
    let grip = 2.0;
    for (label, site, prefer, roll) in [
        (
            "tip pinch of a 20 mm cube",
            OppositionSite::Pad,
            index(60.0, 75.0, 35.0),
            PINCH_ROLL,
        ),
        (
            "lateral pinch of a 20 mm cube",
            OppositionSite::RadialSide,
            index(60.0, 70.0, 30.0),
            0.0,
        ),
    ] {
        let goal = OppositionGoal {
            finger: Digit::Index,
            site,
            gap: cube,
            prefer: Some(prefer),
            roll,
        };
        if let Some(found) = opposition_at(&model, &goal) {
            print(&model, label, Digit::Index, &found, cube);
            for grip in [0.0, grip] {
                let Ok(held) = found.grip_forces(&model, grip, &SolverOptions::default()) else {
                    continue;
                };
                println!("    forces for a {grip} N grip:");
                for digit in [Digit::Thumb, Digit::Index] {
                    let row = &held.forces[digit.index()];
                    let named: Vec<String> = model
                        .digit(digit)
                        .tendons
                        .iter()
                        .map(|t| format!("{:?}: {:.3}", t.kind, row[t.kind.index()]))
                        .collect();
                    println!("        {digit:?}: {{{}}},", named.join(", "));
                }
            }
        }
        // The pose library's pinch: the same cube squeezed by 2 mm.
        let squeezed = OppositionGoal {
            gap: cube - 2e-3,
            ..goal
        };
        if let Some(found) = opposition_at(&model, &squeezed) {
            print(
                &model,
                &format!("{label}, squeezed by 2 mm (the pose library's)"),
                Digit::Index,
                &found,
                squeezed.gap,
            );
        }
    }
}
