//! The index fingertip pad pressed by a rigid flat surface: normal force and contact area
//! against the pulp's compression, the experiment of Serina et al. (1997) and Pawluk & Howe
//! (1999). The finger is held still (its bones do not feel the surface yet) and a half-space
//! tilted at the loading angle (30° by default, as in Pawluk & Howe's 20–40°) rises into the
//! distal pad at a constant slow speed. Every step gives the surface's normal force, the
//! pad's compression (travel since first touch) and the contact area (the surface area of
//! the nodes resting on it). Two tissue variants run: the paper's (the inner shell free) and
//! one with the inner shell held by the bone.
//!
//! ```sh
//! cargo run --release --example press -- [--resolution 3] [--speed 1] [--angle 30] \
//!     [--friction 0.8] [--youngs-modulus 50000] [--bulk-modulus 0] [--septum-stiffness 0] [--volume-passes 3] [--verbose] \
//!     [--csv docs/perf/press.csv] [--plot docs/images/press.png]
//! ```
//!
//! `--verbose` prints, every tenth step, the pad's contact constraints that push and pull.

#[path = "common/font.rs"]
mod font;

use bevy_hand::anatomy::{Digit, HandModel};
use bevy_hand::contact::{ContactObject, Friction};
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{BoneId, BonePose, pose_of};
use bevy_hand::tissue::{NodeConstraint, TissueConfig, TissueStepOptions, TissueSystem};
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;
use plotters::prelude::*;

fn fail(message: String) -> ! {
    eprintln!("press: {message}");
    std::process::exit(2);
}

/// What one run is asked to do.
struct Settings {
    resolution: usize,
    /// Surface speed (m/s).
    speed: f64,
    /// Loading angle (degrees).
    angle: f64,
    friction: Option<f64>,
    verbose: bool,
    /// Young's modulus of the tissue (Pa), or the default.
    youngs_modulus: Option<f64>,
    /// Volume projection passes, or the default.
    volume_passes: Option<u32>,
    /// Bulk modulus of the tissue (Pa), or the default.
    bulk_modulus: Option<f64>,
    /// Septum stiffness of the tissue (N/m per kg), or the default.
    septum_stiffness: Option<f64>,
}

/// One step's reading.
struct Reading {
    /// Pulp compression (m).
    compression: f64,
    /// Normal force on the surface (N).
    force: f64,
    /// Contact area (m²).
    area: f64,
    contacts: usize,
    /// Deepest penetration left after the step (m).
    penetration: f64,
    /// Wall time of the step (µs).
    us: f64,
}

/// Area (m²) of the surface nodes of `part` held on object `k` in the last integration: a
/// third of each surrounding triangle's area per node.
fn contact_area(tissue: &TissueSystem, part: usize, k: usize) -> f64 {
    let mesh = &tissue.parts[part].mesh;
    let constraints = &tissue.parts[part].constraints;
    let surface = &tissue.collision.surfaces[part];
    let mut area = 0.0;
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| i as usize);
        let (pa, pb, pc) = (mesh.positions[a], mesh.positions[b], mesh.positions[c]);
        let third = 0.5 * (pb - pa).cross(pc - pa).length() / 3.0;
        for i in [a, b, c] {
            if surface.resting_object(i) == Some(k) && constraints[i].is_contact() {
                area += third;
            }
        }
    }
    area
}

/// The pad's contact constraints that pushed and pulled in the last integration (N).
fn push_and_pull(tissue: &TissueSystem, pad: usize) -> (f64, f64) {
    let part = &tissue.parts[pad];
    let (mut push, mut pull) = (0.0, 0.0);
    for (c, f) in part.constraints.iter().zip(&part.contact_forces) {
        if let NodeConstraint::Contact { normal, .. } = c {
            let g = f.dot(*normal);
            if g >= 0.0 {
                push += g;
            } else {
                pull += g;
            }
        }
    }
    (push, pull)
}

/// Presses the pad of a hand whose inner tissue shells are held by the bone or not.
fn run(settings: &Settings, inner_on_bone: bool) -> (usize, Vec<Reading>) {
    let config = TissueConfig {
        resolution: settings.resolution,
        digits: [false, true, false, false, false],
        palm: false,
        inner_shell_attached: inner_on_bone,
        material: bevy_hand::tissue::TissueMaterial {
            youngs_modulus: settings
                .youngs_modulus
                .unwrap_or(bevy_hand::tissue::TissueMaterial::default().youngs_modulus),
            bulk_modulus: settings
                .bulk_modulus
                .unwrap_or(bevy_hand::tissue::TissueMaterial::default().bulk_modulus),
            septum_stiffness: settings
                .septum_stiffness
                .unwrap_or(bevy_hand::tissue::TissueMaterial::default().septum_stiffness),
            ..Default::default()
        },
    };
    let mut sim = HandSimulation::new(HandModel::generic(), None);
    // The finger is held still, as in the published press rigs: the plane must not push it
    // away.
    sim.options.reaction = false;
    sim.set_tissue(Some(&config))
        .unwrap_or_else(|e| fail(format!("tissue: {e}")));
    let mut options = TissueStepOptions::default();
    if let Some(passes) = settings.volume_passes {
        options.volume_passes = passes;
    }
    let dt = 0.01;
    // The finger settles at rest first.
    for _ in 0..20 {
        sim.step(dt, &options);
    }
    let tissue = sim.tissue.as_ref().expect("tissue");
    let pad = tissue
        .parts
        .iter()
        .position(|p| p.id == Some(BoneId::Phalanx(Digit::Index, 2)))
        .unwrap_or_else(|| fail("no index distal pad".into()));
    let nodes = tissue.parts[pad].mesh.node_count();
    let pose = pose_of(&sim.poses, tissue.parts[pad].bone);
    // The surface's outward normal, turned from the dorsal +Y towards the wrist: the
    // surface rises distally and meets the distal pad alone.
    let tilt = DQuat::from_rotation_z(settings.angle.to_radians());
    let normal = tilt * DVec3::Y;
    let lowest = tissue.parts[pad]
        .mesh
        .positions
        .iter()
        .map(|&p| pose.transform_point(p))
        .min_by(|a, b| a.dot(normal).total_cmp(&b.dot(normal)))
        .expect("nodes");
    let start_gap = 0.5e-3;
    let surface_at = |travel: f64| BonePose {
        rotation: tilt,
        translation: lowest + normal * (travel - start_gap),
    };
    let shape = SharedShape::halfspace(parry3d::math::Vector::Y);
    let mut surface = ContactObject::new(shape, surface_at(0.0))
        .unwrap_or_else(|e| fail(format!("surface: {e}")));
    if let Some(mu) = settings.friction {
        surface
            .set_friction(Friction {
                static_coefficient: mu,
                dynamic_coefficient: mu,
            })
            .unwrap_or_else(|e| fail(format!("surface: {e}")));
    }
    let k = sim.tissue.as_mut().expect("tissue").add_object(surface);
    let travel_end = start_gap + 4.0e-3;
    let steps = (travel_end / settings.speed / dt).ceil() as usize;
    let mut touched: Option<f64> = None;
    let mut readings = Vec::with_capacity(steps);
    for step in 1..=steps {
        let travel = (step as f64 * dt * settings.speed).min(travel_end);
        let tissue = sim.tissue.as_mut().expect("tissue");
        tissue
            .move_object(k, surface_at(travel))
            .unwrap_or_else(|e| fail(format!("{e}")));
        let start = std::time::Instant::now();
        let (_, stats) = sim.step(dt, &options);
        let us = start.elapsed().as_secs_f64() * 1e6;
        let tissue = sim.tissue.as_ref().expect("tissue");
        let object = &tissue.object_loads()[k];
        if object.contacts > 0 && touched.is_none() {
            touched = Some(travel);
        }
        let reading = Reading {
            compression: touched.map_or(0.0, |t0| travel - t0),
            // The pad pushes the surface back along its normal.
            force: -object.force.dot(normal),
            area: contact_area(tissue, pad, k),
            contacts: object.contacts,
            penetration: stats.max_penetration_after,
            us,
        };
        if settings.verbose && step % 10 == 0 {
            let (push, pull) = push_and_pull(tissue, pad);
            println!(
                "#   {:.2} mm: contacts push {push:.4} N, pull {pull:.4} N",
                reading.compression * 1e3
            );
        }
        readings.push(reading);
    }
    (nodes, readings)
}

/// Force and contact area against compression, both variants.
fn plot(path: &str, runs: &[(&str, Vec<Reading>)]) -> Result<(), Box<dyn std::error::Error>> {
    font::register_font()?;
    let root = BitMapBackend::new(path, (1400, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(700);
    let colours = [RGBColor(40, 110, 200), RGBColor(230, 120, 30)];
    type Pick = fn(&Reading) -> f64;
    let panels: [(_, &str, &str, Pick); 2] = [
        (left, "Normal force", "force (N)", |r| r.force),
        (right, "Contact area", "area (mm²)", |r| r.area * 1e6),
    ];
    for (area, caption, y_desc, pick) in panels {
        let top = runs
            .iter()
            .flat_map(|(_, rs)| rs.iter().map(pick))
            .fold(0.1f64, f64::max)
            * 1.1;
        let bottom = runs
            .iter()
            .flat_map(|(_, rs)| rs.iter().map(pick))
            .fold(0.0f64, f64::min);
        let mut chart = ChartBuilder::on(&area)
            .caption(
                format!("{caption} against pulp compression"),
                ("sans-serif", 22),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0f64..4.0, bottom..top)?;
        chart
            .configure_mesh()
            .x_desc("compression (mm)")
            .y_desc(y_desc)
            .label_style(("sans-serif", 15))
            .draw()?;
        for (i, (label, readings)) in runs.iter().enumerate() {
            let colour = colours[i % colours.len()];
            chart
                .draw_series(LineSeries::new(
                    readings
                        .iter()
                        .filter(|r| r.compression > 0.0)
                        .map(|r| (r.compression * 1e3, pick(r))),
                    colour.stroke_width(2),
                ))?
                .label(*label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 14, y)], colour.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0), |(s, n), x| (s + x, n + 1));
    s / n.max(1) as f64
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut settings = Settings {
        resolution: 3,
        speed: 1e-3,
        angle: 30.0,
        friction: None,
        youngs_modulus: None,
        bulk_modulus: None,
        septum_stiffness: None,
        volume_passes: None,
        verbose: false,
    };
    let (mut csv_path, mut plot_path) = (None, None);
    while let Some(a) = args.next() {
        let mut value = || {
            args.next()
                .unwrap_or_else(|| fail(format!("{a} takes a value")))
        };
        let number = |v: String| -> f64 { v.parse().unwrap_or_else(|e| fail(format!("{v}: {e}"))) };
        match a.as_str() {
            "--resolution" => settings.resolution = number(value()) as usize,
            "--speed" => settings.speed = number(value()) * 1e-3,
            "--angle" => settings.angle = number(value()),
            "--friction" => settings.friction = Some(number(value())),
            "--verbose" => settings.verbose = true,
            "--youngs-modulus" => settings.youngs_modulus = Some(number(value())),
            "--bulk-modulus" => settings.bulk_modulus = Some(number(value())),
            "--septum-stiffness" => settings.septum_stiffness = Some(number(value())),
            "--volume-passes" => settings.volume_passes = Some(number(value()) as u32),
            "--csv" => csv_path = Some(value()),
            "--plot" => plot_path = Some(value()),
            other => fail(format!("unknown argument {other:?}")),
        }
    }
    if !(settings.speed.is_finite() && settings.speed > 0.0) {
        fail(format!(
            "--speed must be > 0 mm/s, got {}",
            settings.speed * 1e3
        ));
    }
    let mut runs = Vec::new();
    let mut csv = String::from(
        "variant,compression_mm,force_n,area_mm2,contact_nodes,penetration_mm,step_us\n",
    );
    for (label, inner_on_bone) in [
        ("paper's pulp (inner shell free)", false),
        ("inner shell held by the bone", true),
    ] {
        let (nodes, readings) = run(&settings, inner_on_bone);
        println!(
            "# {label}: resolution {}, {nodes} pad nodes, surface at {}° rising {} mm/s, δ = 10 ms",
            settings.resolution,
            settings.angle,
            settings.speed * 1e3
        );
        println!("| compression mm | force N | area mm² | contact nodes |");
        println!("|---|---|---|---|");
        for target in [0.5e-3, 1.0e-3, 1.5e-3, 2.0e-3, 2.5e-3, 3.0e-3, 3.5e-3] {
            if let Some(r) = readings.iter().find(|r| r.compression >= target) {
                println!(
                    "| {:.2} | {:.3} | {:.1} | {} |",
                    r.compression * 1e3,
                    r.force,
                    r.area * 1e6,
                    r.contacts
                );
            }
        }
        let deepest = readings.iter().map(|r| r.penetration).fold(0.0, f64::max);
        let mut us: Vec<f64> = readings.iter().map(|r| r.us).collect();
        us.sort_by(f64::total_cmp);
        println!(
            "# deepest penetration after any step {:.4} mm; µs per step: mean {:.0}, p95 {:.0}, max {:.0}",
            deepest * 1e3,
            mean(us.iter().copied()),
            us[us.len() * 95 / 100],
            us[us.len() - 1]
        );
        for r in &readings {
            csv.push_str(&format!(
                "{inner_on_bone},{:.4},{:.5},{:.3},{},{:.5},{:.0}\n",
                r.compression * 1e3,
                r.force,
                r.area * 1e6,
                r.contacts,
                r.penetration * 1e3,
                r.us
            ));
        }
        runs.push((label, readings));
    }
    if let Some(p) = csv_path
        && let Err(e) = std::fs::write(&p, csv)
    {
        fail(format!("{p}: {e}"));
    }
    if let Some(p) = plot_path {
        plot(&p, &runs).unwrap_or_else(|e| fail(format!("{p}: {e}")));
        println!("wrote {p}");
    }
}
