//! Bevy diagnostics for the simulation: stage times and tissue statistics, summed over hands.
//! Published in [`HandSystems::Diagnostics`](super::HandSystems::Diagnostics), once per step.
//! Read them from `DiagnosticsStore`, or print them with `LogDiagnosticsPlugin`.

use bevy::diagnostic::{Diagnostic, DiagnosticPath, Diagnostics, RegisterDiagnostic};
use bevy::prelude::*;

use super::stats::{HandStats, HandTimings};

/// The diagnostic paths this crate publishes.
pub struct HandDiagnostics;

impl HandDiagnostics {
    /// Drive stage (µs per step).
    pub const DRIVE_US: DiagnosticPath = DiagnosticPath::const_new("bevy_hand/drive_us");
    /// Equilibrium and bone transforms (µs per step).
    pub const EQUILIBRIUM_US: DiagnosticPath =
        DiagnosticPath::const_new("bevy_hand/equilibrium_us");
    /// Tissue collision (µs per step).
    pub const COLLISION_US: DiagnosticPath = DiagnosticPath::const_new("bevy_hand/collision_us");
    /// Tissue deformation and volume (µs per step).
    pub const DEFORMATION_US: DiagnosticPath =
        DiagnosticPath::const_new("bevy_hand/deformation_us");
    /// Mesh upload (µs per frame).
    pub const UPLOAD_US: DiagnosticPath = DiagnosticPath::const_new("bevy_hand/upload_us");
    /// Nodes integrated in the last step.
    pub const NODES_INTEGRATED: DiagnosticPath =
        DiagnosticPath::const_new("bevy_hand/nodes_integrated");
    /// Tissue contact nodes in the last step.
    pub const CONTACTS: DiagnosticPath = DiagnosticPath::const_new("bevy_hand/contacts");
    /// Deepest penetration after resolution (mm).
    pub const PENETRATION_MM: DiagnosticPath =
        DiagnosticPath::const_new("bevy_hand/penetration_after_mm");
    /// Largest relative volume error.
    pub const VOLUME_ERROR: DiagnosticPath = DiagnosticPath::const_new("bevy_hand/volume_error");

    const ALL: [DiagnosticPath; 9] = [
        Self::DRIVE_US,
        Self::EQUILIBRIUM_US,
        Self::COLLISION_US,
        Self::DEFORMATION_US,
        Self::UPLOAD_US,
        Self::NODES_INTEGRATED,
        Self::CONTACTS,
        Self::PENETRATION_MM,
        Self::VOLUME_ERROR,
    ];
}

pub(crate) fn register(app: &mut App) {
    for path in HandDiagnostics::ALL {
        app.register_diagnostic(Diagnostic::new(path));
    }
}

/// Publishes the step's figures, summed (times, counts) or maxed (errors) over hands.
pub(crate) fn publish(mut diagnostics: Diagnostics, hands: Query<(&HandStats, &HandTimings)>) {
    let mut t = HandTimings::default();
    for (_, h) in &hands {
        t.drive_us += h.drive_us;
        t.equilibrium_us += h.equilibrium_us;
        t.collision_us += h.collision_us;
        t.deformation_us += h.deformation_us;
        t.upload_us += h.upload_us;
    }
    diagnostics.add_measurement(&HandDiagnostics::DRIVE_US, || t.drive_us);
    diagnostics.add_measurement(&HandDiagnostics::EQUILIBRIUM_US, || t.equilibrium_us);
    diagnostics.add_measurement(&HandDiagnostics::COLLISION_US, || t.collision_us);
    diagnostics.add_measurement(&HandDiagnostics::DEFORMATION_US, || t.deformation_us);
    diagnostics.add_measurement(&HandDiagnostics::UPLOAD_US, || t.upload_us);
    let (mut nodes, mut contacts, mut pen, mut vol) = (0usize, 0usize, 0.0f64, 0.0f64);
    for (s, _) in &hands {
        nodes += s.tissue.nodes_integrated;
        contacts += s.tissue.contacts;
        pen = pen.max(s.tissue.max_penetration_after);
        vol = vol.max(s.tissue.max_volume_error);
    }
    diagnostics.add_measurement(&HandDiagnostics::NODES_INTEGRATED, || nodes as f64);
    diagnostics.add_measurement(&HandDiagnostics::CONTACTS, || contacts as f64);
    diagnostics.add_measurement(&HandDiagnostics::PENETRATION_MM, || pen * 1e3);
    diagnostics.add_measurement(&HandDiagnostics::VOLUME_ERROR, || vol);
}
