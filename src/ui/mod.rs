//! The egui control panel (feature `egui`): tendon sliders, presets, a scene object to press
//! the tissue with, the joint-angle readout and stage timings.
//!
//! ```no_run
//! use bevy::prelude::*;
//! use bevy_egui::EguiPlugin;
//! use bevy_hand::prelude::*;
//! use bevy_hand::ui::{HandPanelPlugin, PanelShown};
//!
//! App::new()
//!     .add_plugins((DefaultPlugins, EguiPlugin::default(), HandPlugin::default(), HandPanelPlugin))
//!     // Start with the panel hidden; set it to `true` to show it.
//!     .insert_resource(PanelShown(false))
//!     .run();
//! ```

mod objects;
mod poses;

pub use objects::{PanelObject, PanelShape};
pub use poses::PanelPoses;

use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};

use crate::anatomy::{Digit, TendonKind, WristDof, WristTendon};
use crate::geometry::BONE_TRIANGLES;
use crate::plugin::{
    Hand, HandSettings, HandStats, HandTimings, HandView, JointAngles, JointTargets, TendonForces,
};
use crate::skeleton::Preset;
use crate::tissue::{ContactModel, Integrator};

/// Most force a slider offers (N): the top of unresisted motion with headroom.
pub const SLIDER_MAX_NEWTONS: f64 = 50.0;

/// Adds the panel. Needs `bevy_egui::EguiPlugin`.
pub struct HandPanelPlugin;

/// Whether the panel is drawn (a resource; `true` by default). The scene object it places
/// stays either way: hide the panel for a clean picture of the scene.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq, Reflect)]
#[reflect(Resource)]
pub struct PanelShown(pub bool);

impl Default for PanelShown {
    fn default() -> Self {
        Self(true)
    }
}

impl Plugin for HandPanelPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<PanelObject>()
            .init_resource::<PanelPoses>()
            .init_resource::<PanelShown>()
            .register_type::<PanelObject>()
            .register_type::<PanelShown>()
            .add_systems(Startup, poses::load_library)
            .add_systems(
                EguiPrimaryContextPass,
                panel.run_if(|shown: Res<PanelShown>| shown.0),
            )
            .add_systems(
                Update,
                (
                    objects::move_object_with_keys,
                    objects::drag_object_with_mouse,
                    objects::place_object,
                )
                    .chain(),
            );
    }
}

/// What the panel reads and writes of the first hand.
type PanelHand = (
    Entity,
    &'static Hand,
    &'static mut TendonForces,
    &'static JointAngles,
    &'static HandStats,
    &'static HandTimings,
);

#[allow(clippy::too_many_arguments)]
fn panel(
    mut contexts: EguiContexts,
    mut hands: Query<PanelHand>,
    mut commands: Commands,
    mut poses: ResMut<PanelPoses>,
    libraries: Option<Res<Assets<crate::plugin::PoseLibraryAsset>>>,
    mut settings: ResMut<HandSettings>,
    mut view: ResMut<HandView>,
    mut object: ResMut<PanelObject>,
    loads: Query<&crate::plugin::HandObjectLoad>,
    #[cfg(feature = "debug")] mut gizmos: ResMut<crate::debug::HandGizmos>,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    let Some((entity, hand, mut forces, angles, stats, timings)) = hands.iter_mut().next() else {
        return Ok(());
    };
    let ctx = ctx.clone();
    // A full-height side panel, laid out in a background Ui over the whole viewport (the
    // pattern of bevy_egui's side_panel example).
    let mut root = egui::Ui::new(
        ctx.clone(),
        "bevy_hand_root".into(),
        egui::UiBuilder::new()
            .layer_id(egui::LayerId::background())
            .max_rect(ctx.viewport_rect()),
    );
    egui::Panel::left("bevy_hand_panel")
        .resizable(true)
        .default_size(330.0)
        .show(&mut root, |ui| {
            ui.heading("bevy_hand");
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.horizontal_wrapped(|ui| {
                    ui.label("Preset:");
                    for preset in Preset::ALL {
                        if ui.button(preset.name()).clicked() {
                            forces.target = preset.forces();
                            // Forces again, not angles.
                            commands.entity(entity).remove::<JointTargets>();
                        }
                    }
                });
                poses::pose_row(
                    ui,
                    &mut poses,
                    libraries.as_deref(),
                    (&hand.model, angles, stats),
                    forces.transition,
                    &mut commands.entity(entity),
                );
                let mut duration = forces.transition;
                ui.add(egui::Slider::new(&mut duration, 0.0..=2.0).text("transition (s)"));
                if duration != forces.transition {
                    forces.transition = duration;
                }
                egui::ComboBox::from_label("tissue integrator")
                    .selected_text(settings.integrator.name())
                    .show_ui(ui, |ui| {
                        for i in Integrator::ALL {
                            ui.selectable_value(&mut settings.integrator, i, i.name());
                        }
                    });
                egui::ComboBox::from_label("tissue contacts")
                    .selected_text(format!("{:?}", settings.tissue_contact_model))
                    .show_ui(ui, |ui| {
                        for m in [ContactModel::Pinned, ContactModel::Frictional] {
                            ui.selectable_value(
                                &mut settings.tissue_contact_model,
                                m,
                                format!("{m:?}"),
                            );
                        }
                    });
                ui.checkbox(
                    &mut settings.tissue_reaction,
                    "contacts push the joints (objects stop the bones)",
                );
                let mut v = *view;
                ui.horizontal(|ui| {
                    ui.label("show:");
                    ui.checkbox(&mut v.skin, "skin");
                    ui.checkbox(&mut v.tissue, "tissue");
                    ui.checkbox(&mut v.bones, "bones");
                });
                ui.add(egui::Slider::new(&mut v.skin_opacity, 0.1..=1.0).text("skin opacity"));
                if v != *view {
                    *view = v;
                }
                ui.label(format!(
                    "triangles: skin {}, tissue {}, bones {}",
                    stats.skin_triangles,
                    stats.tissue_triangles,
                    hand.model.bone_count() * BONE_TRIANGLES
                ));
                ui.horizontal(|ui| {
                    ui.checkbox(&mut settings.enabled, "simulate");
                    ui.checkbox(&mut settings.gravity_enabled, "gravity");
                });
                #[cfg(feature = "debug")]
                ui.horizontal(|ui| {
                    ui.checkbox(&mut gizmos.joints, "joint gizmos");
                    ui.checkbox(&mut gizmos.torques, "torque gizmos");
                });
                #[cfg(feature = "debug")]
                ui.horizontal_wrapped(|ui| {
                    ui.label("tissue:");
                    ui.checkbox(&mut gizmos.tissue_wireframe, "wireframe");
                    ui.checkbox(&mut gizmos.tissue_springs, "springs");
                    ui.checkbox(&mut gizmos.tissue_prisms, "prisms");
                    ui.checkbox(&mut gizmos.tissue_contacts, "contacts");
                });
                ui.separator();
                let load = object.entity.and_then(|e| loads.get(e).ok());
                let mut placed = object.clone();
                objects::object_section(ui, &mut placed, load);
                if placed != *object {
                    *object = placed;
                }
                ui.separator();
                for digit in Digit::ALL {
                    let model = hand.model.digit(digit);
                    egui::CollapsingHeader::new(format!("{} tendons (N)", digit.name()))
                        .default_open(digit == Digit::Index)
                        .show(ui, |ui| {
                            for tendon in TendonKind::of_digit(digit) {
                                if model.tendon_index(*tendon).is_none() {
                                    continue;
                                }
                                let mut f = forces.get(digit, *tendon);
                                ui.add(
                                    egui::Slider::new(&mut f, 0.0..=SLIDER_MAX_NEWTONS)
                                        .text(tendon.name()),
                                );
                                if f != forces.get(digit, *tendon) {
                                    forces.set(digit, *tendon, f);
                                }
                            }
                        });
                }
                if hand.model.wrist.is_some() {
                    egui::CollapsingHeader::new("wrist tendons (N)").show(ui, |ui| {
                        for tendon in WristTendon::ALL {
                            let mut f = forces.wrist[tendon.index()];
                            ui.add(
                                egui::Slider::new(&mut f, 0.0..=SLIDER_MAX_NEWTONS)
                                    .text(tendon.name()),
                            );
                            if f != forces.wrist[tendon.index()] {
                                forces.wrist[tendon.index()] = f;
                            }
                        }
                    });
                }
                ui.separator();
                ui.label("Joint angles (deg); * = held by a limit");
                egui::Grid::new("angles").striped(true).show(ui, |ui| {
                    for digit in Digit::ALL {
                        ui.label(digit.name());
                        for dof in &hand.model.digit(digit).dofs {
                            let k = dof.kind.index();
                            let limit = if angles.limit_torque[digit.index()][k] != 0.0 {
                                "*"
                            } else {
                                ""
                            };
                            ui.label(format!(
                                "{} {:.1}{limit}",
                                dof.kind.name(),
                                angles.angles[digit.index()][k].to_degrees()
                            ));
                        }
                        ui.end_row();
                    }
                    if hand.model.wrist.is_some() {
                        ui.label("wrist");
                        for (dof, label) in WristDof::ALL.into_iter().zip(["flexion", "ulnar"]) {
                            let limit = if angles.wrist_limit_torque[dof.index()] != 0.0 {
                                "*"
                            } else {
                                ""
                            };
                            ui.label(format!("{label} {:.1}{limit}", angles.wrist(dof).to_degrees()));
                        }
                        ui.end_row();
                    }
                });
                ui.separator();
                ui.label(format!(
                    "stage µs: drive {:.1}, equilibrium {:.1}, collision {:.0}, deformation {:.0}, skin {:.0}, upload {:.0}",
                    timings.drive_us,
                    timings.equilibrium_us,
                    timings.collision_us,
                    timings.deformation_us,
                    timings.skin_us,
                    timings.upload_us + timings.skin_upload_us
                ));
                let t = &stats.tissue;
                ui.label(format!(
                    "tissue: {} nodes integrated, {} pairs, {} new contacts, {} held, penetration {:.3} -> {:.3} mm, volume error {:.1e}, substeps {}×{}",
                    t.nodes_integrated,
                    t.pairs_tested,
                    t.contacts,
                    t.held_contacts,
                    t.max_penetration_before * 1e3,
                    t.max_penetration_after * 1e3,
                    t.max_volume_error,
                    t.collision_substeps,
                    t.integration_substeps
                ));
                ui.label(format!(
                    "solver: {} iterations, KKT residual {:.1e} N·m{}",
                    stats.solver_iterations,
                    stats.kkt_residual,
                    if stats.converged {
                        ""
                    } else {
                        " (not converged)"
                    }
                ));
                ui.label(format!(
                    "transition {:.0}% done",
                    100.0 * stats.transition_progress
                ));
            });
        });
    Ok(())
}
