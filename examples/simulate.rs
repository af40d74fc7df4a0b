#![recursion_limit = "256"]
//! Runs a scenario file headless and reports speed and error.
//!
//! ```sh
//! cargo run --release --example simulate -- assets/scenarios/fist_release.ron [--csv out.csv] [--schedule swept] [--contacts frictional]
//! ```
//!
//! A scenario (RON) sets the model, the settings and timed keyframes of tendon forces or
//! presets. The runner drives the numerical core directly, one fixed step at a time, writes a
//! per-step CSV if asked (stage times, substep counts, contacts, errors, angles), and prints a
//! one-line JSON summary as its last line: per-stage median, mean, p95 and worst step (µs), the
//! real-time factor, the largest substep counts, and the error bounds. A malformed file
//! is reported with its line, column and field, and the exit code is 2.

#[path = "common/rng.rs"]
mod rng;
#[path = "common/scenario.rs"]
mod scenario;
#[path = "common/two_hand_run.rs"]
mod two_hand_run;
use scenario::{Keyframe, Scenario, Settings, timeline};

use std::fmt::Write as _;
use std::time::Instant;

use bevy_hand::anatomy::HandModel;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::AngleTable;
use bevy_hand::skin::SkinConfig;
use bevy_hand::tissue::{CollisionSchedule, ContactModel, TissueConfig, TissueStepOptions};

fn fail(message: String) -> ! {
    eprintln!("error: {message}");
    std::process::exit(2);
}

/// Per-step times of one stage (µs), for its median, mean, 95th percentile and worst step:
/// real time is decided by the mean and the worst step, not the median.
#[derive(Default)]
struct Series(Vec<f64>);

impl Series {
    fn push(&mut self, us: f64) {
        self.0.push(us);
    }

    fn sorted(&self) -> Vec<f64> {
        let mut v = self.0.clone();
        v.sort_by(f64::total_cmp);
        v
    }

    fn median(&self) -> f64 {
        let v = self.sorted();
        v.get(v.len() / 2).copied().unwrap_or(0.0)
    }

    fn mean(&self) -> f64 {
        if self.0.is_empty() {
            0.0
        } else {
            self.0.iter().sum::<f64>() / self.0.len() as f64
        }
    }

    /// The smallest time at least 95 % of the steps stay within.
    fn p95(&self) -> f64 {
        let v = self.sorted();
        let rank = ((0.95 * v.len() as f64).ceil() as usize).max(1);
        v.get(rank - 1).copied().unwrap_or(0.0)
    }

    fn max(&self) -> f64 {
        self.0.iter().copied().fold(0.0, f64::max)
    }

    fn sum(&self) -> f64 {
        self.0.iter().sum()
    }
}

/// The stage times of every step.
#[derive(Default)]
struct StageSeries {
    total: Series,
    equilibrium: Series,
    collision: Series,
    deformation: Series,
    skin: Series,
    /// Contact with the scene's objects (part of collision).
    objects: Series,
}

impl StageSeries {
    /// The summary's timing fields: each stage's median, mean, p95 and worst step (µs), and
    /// the real-time factor of `steps` steps of `dt` (s).
    fn summary(&self, steps: usize, dt: f64) -> serde_json::Map<String, serde_json::Value> {
        let mut out = serde_json::Map::new();
        out.insert("us_per_step".into(), self.json(Series::median));
        out.insert("us_per_step_mean".into(), self.json(Series::mean));
        out.insert("us_per_step_p95".into(), self.json(Series::p95));
        out.insert("us_per_step_max".into(), self.json(Series::max));
        // Simulated seconds per wall-clock second of stepping: above 1 is faster than real time.
        let factor = steps as f64 * dt / (self.total.sum() * 1e-6).max(1e-12);
        out.insert("realtime_factor".into(), factor.into());
        out
    }

    /// `{"total": …, "equilibrium": …, …}` of one statistic.
    fn json(&self, statistic: fn(&Series) -> f64) -> serde_json::Value {
        serde_json::json!({
            "total": statistic(&self.total),
            "equilibrium": statistic(&self.equilibrium),
            "collision": statistic(&self.collision),
            "deformation": statistic(&self.deformation),
            "skin": statistic(&self.skin),
            "objects": statistic(&self.objects),
        })
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let (mut paths, mut csv_path, mut schedule, mut contacts) = (Vec::new(), None, None, None);
    let mut inner_attached = false;
    let mut reaction = None;
    let mut volume_passes = None;
    let mut bulk_modulus = None;
    let mut septum_stiffness = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--csv" => csv_path = args.next(),
            "--schedule" => {
                schedule = Some(match args.next().as_deref() {
                    Some("global") => CollisionSchedule::Global,
                    Some("swept") => CollisionSchedule::Swept,
                    other => fail(format!("--schedule takes global or swept, not {other:?}")),
                })
            }
            "--contacts" => {
                contacts = Some(match args.next().as_deref() {
                    Some("pinned") => ContactModel::Pinned,
                    Some("frictional") => ContactModel::Frictional,
                    other => fail(format!(
                        "--contacts takes pinned or frictional, not {other:?}"
                    )),
                })
            }
            "--inner-shell-attached" => inner_attached = true,
            "--reaction" => {
                reaction = Some(match args.next().as_deref() {
                    Some("on") => true,
                    Some("off") => false,
                    other => fail(format!("--reaction takes on or off, not {other:?}")),
                })
            }
            "--volume-passes" => {
                volume_passes = Some(
                    args.next()
                        .and_then(|s| s.parse().ok())
                        .unwrap_or_else(|| fail("--volume-passes takes a whole number".into())),
                )
            }
            "--bulk-modulus" => {
                bulk_modulus = Some(
                    args.next()
                        .and_then(|s| s.parse::<f64>().ok())
                        .unwrap_or_else(|| fail("--bulk-modulus takes a number (Pa)".into())),
                )
            }
            "--septum-stiffness" => {
                septum_stiffness = Some(
                    args.next()
                        .and_then(|s| s.parse::<f64>().ok())
                        .unwrap_or_else(|| {
                            fail("--septum-stiffness takes a number (N/m per kg)".into())
                        }),
                )
            }
            other if other.starts_with("--") => fail(format!("unknown argument {other:?}")),
            path => paths.push(path.to_string()),
        }
    }
    if paths.is_empty() {
        fail(
            "usage: simulate SCENARIO.ron [MORE.ron …] [--csv FILE] [--schedule global|swept] [--contacts pinned|frictional] [--inner-shell-attached] [--reaction on|off] [--volume-passes N] [--bulk-modulus PA] [--septum-stiffness N_PER_M_PER_KG]"
                .into(),
        );
    }
    if paths.len() > 1 && csv_path.is_some() {
        fail("--csv takes one scenario".into());
    }
    let summaries: Vec<serde_json::Value> = paths
        .iter()
        .map(|p| {
            let flags = Flags {
                schedule,
                contacts,
                inner_attached,
                reaction,
                volume_passes,
                bulk_modulus,
                septum_stiffness,
            };
            run(p, csv_path.as_deref(), &flags)
        })
        .collect();
    if summaries.len() > 1 {
        print_table(&summaries);
    }
}

/// A markdown table of several summaries: the means and worst steps that decide real time.
fn print_table(summaries: &[serde_json::Value]) {
    println!();
    println!(
        "| scenario | steps | mean µs | p95 µs | max µs | median µs | real-time factor | substeps (collision × integration) | penetration mm | volume error |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for s in summaries {
        let name = s["scenario"].as_str().unwrap_or("?");
        let name = name.rsplit('/').next().unwrap_or(name);
        let total = |key: &str| s[key]["total"].as_f64().unwrap_or(f64::NAN);
        println!(
            "| {name} | {} | {:.0} | {:.0} | {:.0} | {:.0} | {:.2} | {} × {} | {:.3} | {:.1e} |",
            s["steps"],
            total("us_per_step_mean"),
            total("us_per_step_p95"),
            total("us_per_step_max"),
            total("us_per_step"),
            s["realtime_factor"].as_f64().unwrap_or(f64::NAN),
            s["collision_substeps"],
            s["integration_substeps"],
            s["max_penetration_mm"].as_f64().unwrap_or(f64::NAN),
            s["max_volume_error"].as_f64().unwrap_or(f64::NAN),
        );
    }
}

/// Command-line overrides of a scenario's settings.
struct Flags {
    schedule: Option<CollisionSchedule>,
    contacts: Option<ContactModel>,
    inner_attached: bool,
    reaction: Option<bool>,
    volume_passes: Option<u32>,
    /// Tissue bulk modulus (Pa), or the default.
    bulk_modulus: Option<f64>,
    /// Tissue septum stiffness (N/m per kg), or the default.
    septum_stiffness: Option<f64>,
}

/// Applies to `sim` the keyframes from `*next` on that are due by `time` (s); `field` names
/// the list in errors (`keyframes`, `second_hand.keyframes`).
fn apply_keyframes(
    sim: &mut HandSimulation,
    keyframes: &[Keyframe],
    next: &mut usize,
    time: f64,
    path: &str,
    field: &str,
) {
    scenario::apply_due(sim, keyframes, next, time, field)
        .unwrap_or_else(|e| fail(format!("{path}: {e}")));
}

/// The tissue a scenario's settings and the command line's overrides ask for.
fn tissue_config(s: &Settings, flags: &Flags) -> TissueConfig {
    let mut config = s.tissue_config();
    config.inner_shell_attached |= flags.inner_attached;
    if let Some(k) = flags.bulk_modulus {
        config.material.bulk_modulus = k;
    }
    if let Some(k) = flags.septum_stiffness {
        config.material.septum_stiffness = k;
    }
    config
}

/// The tissue step a scenario's settings and the command line's overrides ask for.
fn step_options(s: &Settings, flags: &Flags) -> TissueStepOptions {
    let mut options = s.step_options();
    options.volume_passes = flags.volume_passes.unwrap_or(s.volume_passes);
    options.schedule = flags.schedule.unwrap_or(s.schedule);
    options.contact_model = flags.contacts.unwrap_or(s.contact_model);
    options
}

/// `{"thumb": {"CMC flexion": …}, …}`: a hand's joint angles (°).
fn angles_json(model: &HandModel, angles: &AngleTable) -> serde_json::Value {
    let mut out = serde_json::Map::new();
    for d in &model.digits {
        let mut joints = serde_json::Map::new();
        for dof in &d.dofs {
            joints.insert(
                dof.kind.name().to_string(),
                serde_json::json!(angles[d.digit.index()][dof.kind.index()].to_degrees()),
            );
        }
        out.insert(d.digit.name().to_string(), joints.into());
    }
    out.into()
}

/// How far a hand's angles lie outside its joint limits (rad, 0 within), and whether one
/// is not finite.
fn limit_violation(model: &HandModel, angles: &AngleTable) -> (f64, bool) {
    let (mut violation, mut nan) = (0.0_f64, false);
    for d in &model.digits {
        for dof in &d.dofs {
            let a = angles[d.digit.index()][dof.kind.index()];
            nan |= !a.is_finite();
            violation = violation.max(dof.limits.min - a).max(a - dof.limits.max);
        }
    }
    (violation, nan)
}

/// Runs one scenario, prints its JSON summary line and returns it.
fn run(path: &str, csv_path: Option<&str>, flags: &Flags) -> serde_json::Value {
    let inner_attached = flags.inner_attached;
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| fail(format!("{path}: {e}")));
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
    let model = scenario
        .model
        .model()
        .unwrap_or_else(|e| fail(format!("{path}: {e}")));
    let keyframes = timeline(
        &scenario.keyframes,
        scenario.random.as_ref(),
        &model,
        scenario.duration,
    )
    .unwrap_or_else(|e| fail(format!("{path}: {e}")));
    let s = &scenario.settings;
    if let Some(second) = &scenario.second_hand {
        return two_hand_run::run(path, &scenario, second, model, csv_path, flags);
    }
    let tissue = s.tissue.then(|| tissue_config(s, flags));
    let mut sim = HandSimulation::new(model, None);
    sim.options.reaction = flags.reaction.unwrap_or(s.reaction);
    if let Err(e) = sim.set_tissue(tissue.as_ref()) {
        fail(format!("{path}: settings: {e}"));
    }
    for (i, spec) in scenario.objects.iter().enumerate() {
        let object = spec
            .object(i)
            .unwrap_or_else(|e| fail(format!("{path}: {e}")));
        let Some(tissue) = sim.tissue.as_mut() else {
            fail(format!(
                "{path}: objects[{i}]: objects need tissue to touch"
            ));
        };
        tissue.add_object(object);
    }
    if s.skin {
        sim = sim
            .with_skin(&SkinConfig {
                triangles: s.skin_triangles,
                ..Default::default()
            })
            .unwrap_or_else(|e| fail(format!("{path}: settings: {e}")));
    }
    let options = step_options(s, flags);
    let (nodes, springs) = sim
        .tissue
        .as_ref()
        .map_or((0, 0), |t| (t.node_count(), t.spring_count()));
    let skin_triangles = sim.skin.as_ref().map_or(0, |k| k.triangle_count());
    let model = sim.model.clone();
    let steps = (scenario.duration / scenario.dt).round() as usize;
    let mut next_key = 0;
    let mut times = StageSeries::default();
    let (mut max_collision_substeps, mut max_integration_substeps) = (0u32, 0u32);
    let (mut max_cg, mut solves, mut cg_total) = (0u32, 0u64, 0u64);
    let (mut max_pen, mut max_vol, mut max_violation): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut max_force: f64 = 0.0;
    let (mut max_dent, mut max_contact_torque, mut max_kkt): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut max_target_residual: f64 = 0.0;
    let mut residuals = Series::default();
    let (mut max_object_force, mut max_object_contacts): (f64, usize) = (0.0, 0);
    let mut nan = false;
    let mut csv = String::new();
    csv.push_str("step,time_s,total_us,equilibrium_us,collision_us,deformation_us,skin_us,collision_substeps,integration_substeps,contacts,penetration_mm,volume_error,contact_force_n,tissue_dent_mm,reaction_residual_nm,target_residual_deg,wrist_flexion_deg,wrist_ulnar_deg");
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
        apply_keyframes(&mut sim, &keyframes, &mut next_key, time, path, "keyframes");
        if let Some(tissue) = sim.tissue.as_mut() {
            for (k, spec) in scenario.objects.iter().enumerate() {
                // Where the object is at the end of this step.
                let pose = spec.pose(time + scenario.dt);
                tissue
                    .move_object(k, pose)
                    .unwrap_or_else(|e| fail(format!("{path}: objects[{k}]: {e}")));
            }
        }
        let start = Instant::now();
        let (solution, stats) = sim.step(scenario.dt, &options);
        max_kkt = max_kkt.max(solution.kkt_residual);
        max_target_residual = max_target_residual.max(sim.report.target_residual);
        residuals.push(sim.report.reaction_residual);
        max_contact_torque = solution
            .contact_torque
            .iter()
            .flatten()
            .fold(max_contact_torque, |m, t| m.max(t.abs()));
        if let Some(t) = &sim.tissue {
            max_dent = max_dent.max(t.deepest_dent());
        }
        times.objects.push(stats.objects_us);
        if let Some(tissue) = &sim.tissue {
            for o in tissue.object_loads() {
                max_object_force = max_object_force.max(o.force.length());
                max_object_contacts = max_object_contacts.max(o.contacts);
            }
        }
        let eq_us = sim.report.timings.drive_us + sim.report.timings.equilibrium_us;
        let skin_us = sim.report.timings.skin_us;
        let angles = sim.angles;
        let total = start.elapsed().as_secs_f64() * 1e6;
        times.total.push(total);
        times.equilibrium.push(eq_us);
        times.collision.push(stats.collision_us);
        times.deformation.push(stats.deformation_us);
        times.skin.push(skin_us);
        max_collision_substeps = max_collision_substeps.max(stats.collision_substeps);
        max_integration_substeps = max_integration_substeps.max(stats.integration_substeps);
        max_cg = max_cg.max(stats.solver_iterations);
        solves += stats.solves as u64;
        cg_total += stats.solver_iterations_total;
        max_pen = max_pen.max(stats.max_penetration_after);
        max_vol = max_vol.max(stats.max_volume_error);
        max_force = max_force.max(stats.max_contact_force);
        let (violation, bad_angle) = limit_violation(&model, &angles);
        max_violation = max_violation.max(violation);
        nan |= bad_angle;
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
                "{step},{time:.4},{total:.2},{eq_us:.2},{:.2},{:.2},{skin_us:.2},{},{},{},{:.5},{:.3e},{:.4},{:.4},{:.3e},{:.4}",
                stats.collision_us,
                stats.deformation_us,
                stats.collision_substeps,
                stats.integration_substeps,
                stats.contacts,
                stats.max_penetration_after * 1e3,
                stats.max_volume_error,
                stats.max_contact_force,
                sim.tissue.as_ref().map_or(0.0, |t| t.deepest_dent()) * 1e3,
                sim.report.reaction_residual,
                sim.report.target_residual.to_degrees()
            );
            for a in sim.wrist.angles {
                let _ = write!(csv, ",{:.3}", a.to_degrees());
            }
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
    let final_angles = angles_json(&model, &sim.angles);
    let mut summary = serde_json::json!({
        "scenario": path,
        "nodes": nodes,
        "springs": springs,
        "skin_triangles": skin_triangles,
        "bone_triangles": bevy_hand::geometry::BONE_TRIANGLES * model.bone_count(),
        "steps": steps,
        "dt_s": scenario.dt,
        "integrator": s.integrator.name(),
        "schedule": format!("{:?}", options.schedule),
        "contact_model": format!("{:?}", options.contact_model),
        "inner_shell_attached": s.inner_shell_attached || inner_attached,
        "volume_passes": options.volume_passes,
        "bulk_modulus_pa": tissue.as_ref().map_or(0.0, |t| t.material.bulk_modulus),
        "septum_stiffness_n_per_m_per_kg": tissue.as_ref().map_or(0.0, |t| t.material.septum_stiffness),
        "collision_substeps": max_collision_substeps,
        "integration_substeps": max_integration_substeps,
        // Mesh integrations per step, and the conjugate-gradient iterations of one (implicit).
        "solves_per_step_mean": solves as f64 / steps.max(1) as f64,
        "cg_iterations_mean": cg_total as f64 / solves.max(1) as f64,
        "cg_iterations_max": max_cg,
        "max_penetration_mm": max_pen * 1e3,
        "max_mesh_contact_force_n": max_force,
        "reaction": sim.options.reaction,
        // The deepest a tissue surface node was pushed from its rest place on its bone.
        "max_tissue_dent_mm": max_dent * 1e3,
        "final_tissue_dent_mm": sim.tissue.as_ref().map_or(0.0, |t| t.deepest_dent()) * 1e3,
        "max_contact_torque_nm": max_contact_torque,
        "max_kkt_residual_nm": max_kkt,
        "max_target_residual_deg": max_target_residual.to_degrees(),
        "final_target_residual_deg": sim.report.target_residual.to_degrees(),
        // Contact torque balanced vs measured after the tissue step (N·m): the coupling's
        // fixed-point residual, at the last step and its worst.
        "final_reaction_residual_nm": residuals.0.last().copied().unwrap_or(0.0),
        "max_reaction_residual_nm": residuals.max(),
        "objects": scenario.objects.len(),
        "max_object_force_n": max_object_force,
        "max_object_contacts": max_object_contacts,
        "max_volume_error": max_vol,
        "max_limit_violation_rad": max_violation.max(0.0),
        "nan_detected": nan,
        "final_angles_deg": final_angles,
        "final_wrist_deg": {
            "flexion": sim.wrist.angles[0].to_degrees(),
            "ulnar": sim.wrist.angles[1].to_degrees(),
        },
    });
    if let Some(fields) = summary.as_object_mut() {
        fields.extend(times.summary(steps, scenario.dt));
    }
    println!("{summary}");
    summary
}
