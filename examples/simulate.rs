//! Runs a scenario file headless and reports speed and error.
//!
//! ```sh
//! cargo run --release --example simulate -- assets/scenarios/fist_release.ron [--csv out.csv]
//! ```
//!
//! A scenario (RON) sets the model, the settings and timed keyframes of tendon forces or
//! presets. The runner drives the numerical core directly, one fixed step at a time, writes a
//! per-step CSV if asked, and prints a one-line JSON summary as its last line. A malformed file
//! is reported with its line, column and field, and the exit code is 2.

use std::fmt::Write as _;
use std::time::Instant;

use bevy_hand::anatomy::{Digit, HandModel, Side};
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{ForceTable, Preset};
use bevy_hand::skin::SkinConfig;
use bevy_hand::tissue::{Integrator, TissueConfig, TissueStepOptions};
use serde::Deserialize;

/// One timed change of the tendon forces.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Keyframe {
    /// When the transition starts (s).
    time: f64,
    /// A named pose...
    #[serde(default)]
    preset: Option<Preset>,
    /// ...or an explicit force table (N), `[digit][tendon]`.
    #[serde(default)]
    forces: Option<ForceTable>,
    /// Transition duration (s).
    #[serde(default)]
    transition: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, default)]
struct Settings {
    integrator: Integrator,
    /// Integration substeps per collision substep; 0 = automatic.
    substeps: u32,
    /// Tissue resolution level (1 = the paper's ~700 nodes).
    resolution: usize,
    /// Soft tissue on or off.
    tissue: bool,
    /// Tissue on the palm.
    palm: bool,
    /// Tissue per digit, thumb first.
    digits: [bool; 5],
    /// The skin on or off.
    skin: bool,
    /// Skin triangle budget.
    skin_triangles: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            integrator: Integrator::default(),
            substeps: 0,
            resolution: 1,
            tissue: true,
            palm: true,
            digits: [true; 5],
            skin: true,
            skin_triangles: 2000,
        }
    }
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
struct ModelOverrides {
    side: Option<Side>,
    /// Hand length and breadth (m) to scale the generic hand to.
    hand_length: Option<f64>,
    hand_breadth: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Scenario {
    /// Simulated time (s).
    duration: f64,
    /// Fixed step δ (s).
    #[serde(default = "default_dt")]
    dt: f64,
    #[serde(default)]
    model: ModelOverrides,
    #[serde(default)]
    settings: Settings,
    keyframes: Vec<Keyframe>,
}

fn default_dt() -> f64 {
    0.01
}

fn fail(message: String) -> ! {
    eprintln!("error: {message}");
    std::process::exit(2);
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| fail("usage: simulate SCENARIO.ron [--csv FILE]".into()));
    let mut csv_path = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--csv" => csv_path = args.next(),
            other => fail(format!("unknown argument {other:?}")),
        }
    }
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| fail(format!("{path}: {e}")));
    let scenario: Scenario = ron::from_str(&text).unwrap_or_else(|e| fail(format!("{path}:{e}")));
    if !(scenario.dt.is_finite() && scenario.dt > 0.0) {
        fail(format!("{path}: dt must be > 0 s, got {}", scenario.dt));
    }
    if !(scenario.duration.is_finite() && scenario.duration >= 0.0) {
        fail(format!(
            "{path}: duration must be ≥ 0 s, got {}",
            scenario.duration
        ));
    }
    let mut model = HandModel::generic();
    if let (Some(l), Some(b)) = (scenario.model.hand_length, scenario.model.hand_breadth) {
        model = model
            .scaled(l, b)
            .unwrap_or_else(|e| fail(format!("{path}: model: {e}")));
    }
    if let Some(side) = scenario.model.side {
        model.side = side;
    }
    let mut keyframes = scenario.keyframes;
    keyframes.sort_by(|a, b| a.time.total_cmp(&b.time));
    let s = &scenario.settings;
    let tissue = s.tissue.then(|| TissueConfig {
        resolution: s.resolution,
        digits: s.digits,
        palm: s.palm,
        ..Default::default()
    });
    let mut sim = HandSimulation::new(model, None);
    if let Err(e) = sim.set_tissue(tissue.as_ref()) {
        fail(format!("{path}: settings: {e}"));
    }
    if s.skin {
        sim = sim
            .with_skin(&SkinConfig {
                triangles: s.skin_triangles,
                ..Default::default()
            })
            .unwrap_or_else(|e| fail(format!("{path}: settings: {e}")));
    }
    let options = TissueStepOptions {
        integrator: s.integrator,
        substeps: s.substeps,
        ..Default::default()
    };
    let (nodes, springs) = sim
        .tissue
        .as_ref()
        .map_or((0, 0), |t| (t.node_count(), t.spring_count()));
    let skin_triangles = sim.skin.as_ref().map_or(0, |k| k.triangle_count());
    let model = sim.model.clone();
    let steps = (scenario.duration / scenario.dt).round() as usize;
    let mut next_key = 0;
    let (mut t_total, mut t_eq, mut t_col, mut t_def, mut t_skin) =
        (vec![], vec![], vec![], vec![], vec![]);
    let (mut max_pen, mut max_vol, mut max_violation): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut nan = false;
    let mut csv = String::new();
    csv.push_str("step,time_s,total_us,equilibrium_us,collision_us,deformation_us,skin_us,contacts,penetration_mm,volume_error");
    for d in &model.digits {
        for dof in &d.dofs {
            let _ = write!(
                csv,
                ",{}_{}_deg",
                d.digit.name(),
                dof.kind.name().replace(' ', "_")
            );
        }
    }
    csv.push('\n');
    for step in 0..steps {
        let time = step as f64 * scenario.dt;
        while next_key < keyframes.len() && keyframes[next_key].time <= time + 1e-12 {
            let k = &keyframes[next_key];
            let target = match (k.preset, k.forces) {
                (Some(p), None) => p.forces(),
                (None, Some(f)) => f,
                _ => fail(format!(
                    "{path}: keyframes[{next_key}]: give exactly one of preset or forces"
                )),
            };
            if let Err(e) = sim.drive.retarget(&target, k.transition) {
                fail(format!("{path}: keyframes[{next_key}]: {e}"));
            }
            next_key += 1;
        }
        let start = Instant::now();
        let (_, stats) = sim.step(scenario.dt, &options);
        let eq_us = sim.timings.drive_us + sim.timings.equilibrium_us;
        let skin_us = sim.timings.skin_us;
        let angles = sim.angles;
        let total = start.elapsed().as_secs_f64() * 1e6;
        t_total.push(total);
        t_eq.push(eq_us);
        t_col.push(stats.collision_us);
        t_def.push(stats.deformation_us);
        t_skin.push(skin_us);
        max_pen = max_pen.max(stats.max_penetration_after);
        max_vol = max_vol.max(stats.max_volume_error);
        for d in &model.digits {
            for dof in &d.dofs {
                let a = angles[d.digit.index()][dof.kind.index()];
                nan |= !a.is_finite();
                max_violation = max_violation
                    .max(dof.limits.min - a)
                    .max(a - dof.limits.max);
            }
        }
        nan |= sim.tissue.as_ref().is_some_and(|t| {
            t.parts
                .iter()
                .any(|p| p.mesh.positions.iter().any(|x| !x.is_finite()))
        });
        nan |= sim
            .skin
            .as_ref()
            .is_some_and(|k| k.positions.iter().flatten().any(|x| !x.is_finite()));
        if csv_path.is_some() {
            let _ = write!(
                csv,
                "{step},{time:.4},{total:.2},{eq_us:.2},{:.2},{:.2},{skin_us:.2},{},{:.5},{:.3e}",
                stats.collision_us,
                stats.deformation_us,
                stats.contacts,
                stats.max_penetration_after * 1e3,
                stats.max_volume_error
            );
            for d in &model.digits {
                for dof in &d.dofs {
                    let _ = write!(
                        csv,
                        ",{:.3}",
                        angles[d.digit.index()][dof.kind.index()].to_degrees()
                    );
                }
            }
            csv.push('\n');
        }
    }
    if let Some(p) = &csv_path
        && let Err(e) = std::fs::write(p, &csv)
    {
        fail(format!("{p}: {e}"));
    }
    let angles = sim.angles;
    let mut final_angles = serde_json::Map::new();
    for d in &model.digits {
        let mut joints = serde_json::Map::new();
        for dof in &d.dofs {
            joints.insert(
                dof.kind.name().to_string(),
                serde_json::json!(angles[d.digit.index()][dof.kind.index()].to_degrees()),
            );
        }
        final_angles.insert(
            Digit::ALL[d.digit.index()].name().to_string(),
            joints.into(),
        );
    }
    let summary = serde_json::json!({
        "scenario": path,
        "nodes": nodes,
        "springs": springs,
        "skin_triangles": skin_triangles,
        "bone_triangles": bevy_hand::geometry::BONE_TRIANGLES * model.bone_count(),
        "steps": steps,
        "dt_s": scenario.dt,
        "integrator": s.integrator.name(),
        "us_per_step": {
            "total": median(&mut t_total),
            "equilibrium": median(&mut t_eq),
            "collision": median(&mut t_col),
            "deformation": median(&mut t_def),
            "skin": median(&mut t_skin),
        },
        "max_penetration_mm": max_pen * 1e3,
        "max_volume_error": max_vol,
        "max_limit_violation_rad": max_violation.max(0.0),
        "nan_detected": nan,
        "final_angles_deg": final_angles,
    });
    println!("{summary}");
}
