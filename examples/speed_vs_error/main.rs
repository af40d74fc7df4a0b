//! Speed against error: every tissue integrator at several substep counts and resolutions,
//! against a converged reference of the same scenario.
//!
//! ```sh
//! cargo run --release --example speed_vs_error            # full sweep, several minutes
//! cargo run --release --example speed_vs_error -- --quick # resolution 1 only
//! cargo run --release --example speed_vs_error -- --plot-only # redraw from the CSV
//! ```
//!
//! Scenarios: a fist and release, and an index fingertip pressing into the palm. For each
//! configuration it measures the µs per step and, sampled every step against the reference,
//! the RMS and max node error (mm), the max volume error, the max penetration after
//! resolution (mm), the joint-angle error (rad) and the energy drift. It writes
//! `docs/speed_vs_error.csv`, `docs/speed_vs_error.md` and the plots
//! `docs/images/speed_vs_error.png` (error against µs, Pareto front marked) and
//! `docs/images/cost_vs_resolution.png` (log–log, with the fitted slope).
//!
//! The plots need a TrueType font: DejaVu Sans (`apt-get install -y fonts-dejavu-core`).

use std::fmt::Write as _;
use std::time::Instant;

use bevy_hand::anatomy::HandModel;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{ForceTable, Preset};
use bevy_hand::tissue::{Integrator, TissueConfig, TissueStepOptions};
use glam::DVec3;
use indicatif::{ProgressBar, ProgressStyle};

#[path = "../common/font.rs"]
mod font;
mod plot;
#[path = "../common/rng.rs"]
mod rng;

use font::register_font;
use plot::{plot_cost, plot_speed_vs_error};
use rng::Rng;

const DT: f64 = 0.01;

#[derive(Clone, Copy)]
enum Scenario {
    FistRelease,
    Press,
    /// The suite's `random_10n` motion, 1 s of it: every tendon uniform in [0, 10] N, a new
    /// target every 0.1 s reached over 0.1 s.
    Random10N,
    /// The suite's saturated motion, 0.5 s of it: every tendon uniform in [0, 120] N, a new
    /// target every 1/30 s with no transition (the hardest case for the default integrator).
    Random120N,
}

impl Scenario {
    fn name(self) -> &'static str {
        match self {
            Scenario::FistRelease => "fist-release",
            Scenario::Press => "press",
            Scenario::Random10N => "random-10n",
            Scenario::Random120N => "random-120n",
        }
    }

    fn steps(self) -> usize {
        match self {
            Scenario::FistRelease => 80,
            Scenario::Press => 50,
            Scenario::Random10N => 100,
            Scenario::Random120N => 50,
        }
    }

    /// Retargets the drive at the keyframes; the random ones draw from `rng`.
    fn drive(self, step: usize, sim: &mut HandSimulation, rng: &mut Rng) {
        let random = |rng: &mut Rng, model: &HandModel, max: f64| {
            let mut forces = ForceTable::default();
            for d in &model.digits {
                for t in &d.tendons {
                    forces[d.digit.index()][t.kind.index()] = max * rng.unit();
                }
            }
            forces
        };
        match (self, step) {
            (Scenario::FistRelease, 0) => sim.drive.retarget(&Preset::Fist.forces(), 0.3),
            (Scenario::FistRelease, 50) => sim.drive.retarget(&Preset::Rest.forces(), 0.3),
            (Scenario::Press, 0) => {
                // The index flexors pull hard: the pulp presses into the palm pad.
                let mut f: ForceTable = Preset::Rest.forces();
                f[1][3] = 20.0;
                f[1][4] = 15.0;
                sim.drive.retarget(&f, 0.2)
            }
            (Scenario::Random10N, k) if k % 10 == 0 => {
                let f = random(rng, &sim.model, 10.0);
                sim.drive.retarget(&f, 0.1)
            }
            (Scenario::Random120N, k) if k % 3 == 0 => {
                let f = random(rng, &sim.model, 120.0);
                sim.drive.retarget(&f, 0.0)
            }
            _ => Ok(()),
        }
        .unwrap();
    }
}

/// Tissue surface and inner nodes of every mesh in the hand frame (m), for comparison.
fn world_nodes(sim: &HandSimulation, out: &mut Vec<DVec3>) {
    out.clear();
    if let Some(t) = &sim.tissue {
        for part in &t.parts {
            let pose = part
                .bone
                .and_then(|b| sim.poses.get(b).copied())
                .unwrap_or_default();
            out.extend(part.mesh.positions.iter().map(|&p| pose.transform_point(p)));
        }
    }
}

fn tissue_energy(sim: &HandSimulation) -> f64 {
    sim.tissue.as_ref().map_or(0.0, |t| t.energy())
}

/// One run's trajectory and costs.
struct Run {
    nodes: Vec<Vec<DVec3>>,
    angles: Vec<[[f64; 4]; 5]>,
    energy: Vec<f64>,
    /// Mean, p95 and largest µs per whole step.
    us_per_step: (f64, f64, f64),
    max_volume: f64,
    max_penetration: f64,
    node_count: usize,
}

fn simulate(scenario: Scenario, resolution: usize, options: &TissueStepOptions) -> Run {
    let config = TissueConfig {
        resolution,
        ..Default::default()
    };
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&config));
    // The bones follow the tendons alone, the same in every run, so the node errors measure
    // the tissue's integration alone (with the reaction the bones' paths would differ too).
    sim.options.reaction = false;
    let node_count = sim.tissue.as_ref().map_or(0, |t| t.node_count());
    let mut run = Run {
        nodes: Vec::new(),
        angles: Vec::new(),
        energy: Vec::new(),
        us_per_step: (0.0, 0.0, 0.0),
        max_volume: 0.0,
        max_penetration: 0.0,
        node_count,
    };
    let mut times = Vec::new();
    let mut buf = Vec::new();
    // The same seed for every run: the reference and each configuration see one motion.
    let mut rng = Rng::new(7);
    for step in 0..scenario.steps() {
        scenario.drive(step, &mut sim, &mut rng);
        let start = Instant::now();
        let (_, s) = sim.step(DT, options);
        times.push(start.elapsed().as_secs_f64() * 1e6);
        run.max_volume = run.max_volume.max(s.max_volume_error);
        run.max_penetration = run.max_penetration.max(s.max_penetration_after);
        world_nodes(&sim, &mut buf);
        run.nodes.push(buf.clone());
        run.angles.push(std::array::from_fn(|d| {
            std::array::from_fn(|k| sim.angles[d][k])
        }));
        run.energy.push(tissue_energy(&sim));
    }
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    times.sort_by(f64::total_cmp);
    let p95 = times[(times.len() * 95 / 100).min(times.len() - 1)];
    run.us_per_step = (mean, p95, times[times.len() - 1]);
    run
}

/// Errors of `run` against `reference`: (RMS mm, max mm, joint-angle rad, energy drift,
/// peak displacement of the reference mm).
fn errors(run: &Run, reference: &Run) -> (f64, f64, f64, f64, f64) {
    let (mut sum, mut n, mut max) = (0.0, 0usize, 0.0f64);
    let rest = &reference.nodes[0];
    let mut peak = 0.0f64;
    for (a, b) in run.nodes.iter().zip(&reference.nodes) {
        for ((p, q), r) in a.iter().zip(b).zip(rest) {
            let d = p.distance(*q);
            sum += d * d;
            n += 1;
            max = max.max(d);
            peak = peak.max(q.distance(*r));
        }
    }
    let angle = run
        .angles
        .iter()
        .zip(&reference.angles)
        .flat_map(|(a, b)| a.iter().flatten().zip(b.iter().flatten()))
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let e_scale = reference.energy.iter().copied().fold(1e-12, f64::max);
    let drift = run
        .energy
        .iter()
        .zip(&reference.energy)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / e_scale;
    (
        (sum / n.max(1) as f64).sqrt() * 1e3,
        max * 1e3,
        angle,
        drift,
        peak * 1e3,
    )
}

struct Row {
    scenario: &'static str,
    integrator: &'static str,
    substeps: String,
    nodes: usize,
    /// Mean µs per whole step (what real time needs), then p95 and the largest.
    us: f64,
    us_p95: f64,
    us_max: f64,
    rms_mm: f64,
    max_mm: f64,
    rms_percent_of_peak: f64,
    volume: f64,
    penetration_mm: f64,
    angle_rad: f64,
    energy_drift: f64,
}

/// Rows read back from `docs/speed_vs_error.csv`, to redraw the plot without rerunning.
fn read_rows(path: &str) -> Vec<Row> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let leak = |s: &str| -> &'static str { Box::leak(s.to_string().into_boxed_str()) };
    text.lines()
        .skip(1)
        .filter_map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            let num = |i: usize| f.get(i)?.parse::<f64>().ok();
            let name = *f.get(1)?;
            Some(Row {
                scenario: leak(f.first()?),
                integrator: Integrator::ALL.iter().find(|i| i.name() == name)?.name(),
                substeps: f.get(2)?.to_string(),
                nodes: f.get(3)?.parse().ok()?,
                us: num(4)?,
                us_p95: num(5)?,
                us_max: num(6)?,
                rms_mm: num(7)?,
                max_mm: num(8)?,
                rms_percent_of_peak: num(9)?,
                volume: num(10)?,
                penetration_mm: num(11)?,
                angle_rad: num(12)?,
                energy_drift: num(13)?,
            })
        })
        .collect()
}

fn main() {
    if std::env::args().any(|a| a == "--plot-only") {
        let rows = read_rows("docs/speed_vs_error.csv");
        register_font().unwrap();
        plot_speed_vs_error(&rows, "docs/images/speed_vs_error.png").unwrap();
        println!("redrew docs/images/speed_vs_error.png from docs/speed_vs_error.csv");
        return;
    }
    let quick = std::env::args().any(|a| a == "--quick");
    let resolutions: &[usize] = if quick { &[1] } else { &[1, 2] };
    // Explicit schemes run at the smallest stable substep count (automatic): fewer is
    // unstable, more only costs. Implicit Euler is stable at any count, so it is swept.
    let mut configs: Vec<(Integrator, u32)> = Integrator::ALL
        .iter()
        .filter(|&&i| i != Integrator::ImplicitEuler)
        .map(|&i| (i, 0))
        .collect();
    configs.extend([0, 2, 4, 8, 16, 64].map(|n| (Integrator::ImplicitEuler, n)));
    let scenarios = [
        Scenario::FistRelease,
        Scenario::Press,
        Scenario::Random10N,
        Scenario::Random120N,
    ];
    let runs_total = scenarios.len() * resolutions.len() * (1 + configs.len());
    let bar = ProgressBar::new(runs_total as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} {msg} [{elapsed}, eta {eta}]").unwrap(),
    );
    let mut rows = Vec::new();
    for scenario in scenarios {
        for &resolution in resolutions {
            // The reference: RK4 (4th order) at its stable step, which the damped springs
            // make hundreds of substeps per collision substep: its time error is far below
            // every other configuration's (implicit Euler at 64 substeps shows the approach).
            bar.set_message(format!("{} level {resolution} reference", scenario.name()));
            let reference = simulate(
                scenario,
                resolution,
                &TissueStepOptions {
                    integrator: Integrator::Rk4,
                    ..Default::default()
                },
            );
            bar.inc(1);
            {
                for &(integrator, n) in &configs {
                    bar.set_message(format!(
                        "{} level {resolution} {} ×{n}",
                        scenario.name(),
                        integrator.name()
                    ));
                    let options = TissueStepOptions {
                        integrator,
                        substeps: n,
                        ..Default::default()
                    };
                    let run = simulate(scenario, resolution, &options);
                    let (rms, max, angle, drift, peak) = errors(&run, &reference);
                    rows.push(Row {
                        scenario: scenario.name(),
                        integrator: integrator.name(),
                        substeps: if n == 0 { "auto".into() } else { n.to_string() },
                        nodes: run.node_count,
                        us: run.us_per_step.0,
                        us_p95: run.us_per_step.1,
                        us_max: run.us_per_step.2,
                        rms_mm: rms,
                        max_mm: max,
                        rms_percent_of_peak: 100.0 * rms / peak.max(1e-9),
                        volume: run.max_volume,
                        penetration_mm: run.max_penetration * 1e3,
                        angle_rad: angle,
                        energy_drift: drift,
                    });
                    bar.inc(1);
                }
            }
        }
    }
    bar.finish_with_message("done");

    let mut csv = String::from(
        "scenario,integrator,substeps,nodes,us_per_step_mean,us_per_step_p95,us_per_step_max,rms_mm,max_mm,rms_percent_of_peak,max_volume_error,max_penetration_mm,joint_angle_error_rad,energy_drift\n",
    );
    let mut md = String::from(
        "| scenario | integrator | substeps | nodes | mean µs/step | p95 µs | max µs | RMS mm | max mm | RMS % of peak | volume err | penetration mm | angle err rad | energy drift |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in &rows {
        let _ = writeln!(
            csv,
            "{},{},{},{},{:.1},{:.1},{:.1},{:.4},{:.4},{:.2},{:.2e},{:.4},{:.1e},{:.3}",
            r.scenario,
            r.integrator,
            r.substeps,
            r.nodes,
            r.us,
            r.us_p95,
            r.us_max,
            r.rms_mm,
            r.max_mm,
            r.rms_percent_of_peak,
            r.volume,
            r.penetration_mm,
            r.angle_rad,
            r.energy_drift
        );
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.0} | {:.0} | {:.0} | {:.3} | {:.2} | {:.1} | {:.1e} | {:.3} | {:.0e} | {:.2} |",
            r.scenario,
            r.integrator,
            r.substeps,
            r.nodes,
            r.us,
            r.us_p95,
            r.us_max,
            r.rms_mm,
            r.max_mm,
            r.rms_percent_of_peak,
            r.volume,
            r.penetration_mm,
            r.angle_rad,
            r.energy_drift
        );
    }
    std::fs::create_dir_all("docs/images").unwrap();
    std::fs::write("docs/speed_vs_error.csv", &csv).unwrap();
    std::fs::write("docs/speed_vs_error.md", &md).unwrap();
    print!("{md}");

    // Cost against resolution: one step with every mesh awake in the rest pose.
    let mut cost = Vec::new();
    for level in [1usize, 2, 4, 8] {
        let config = TissueConfig {
            resolution: level,
            ..Default::default()
        };
        let mut sim = HandSimulation::new(HandModel::generic(), Some(&config));
        let poses = sim.poses.clone();
        let t = sim.tissue.as_mut().unwrap();
        let mut times = Vec::new();
        for _ in 0..7 {
            t.wake();
            let start = Instant::now();
            t.step(&poses, &poses, DT, &TissueStepOptions::default());
            times.push(start.elapsed().as_secs_f64() * 1e6);
        }
        times.sort_by(f64::total_cmp);
        cost.push((t.node_count() as f64, times[times.len() / 2]));
    }
    // Least-squares slope of log(cost) against log(nodes).
    let n = cost.len() as f64;
    let (sx, sy) = cost
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0.ln(), b + p.1.ln()));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = cost.iter().fold((0.0, 0.0), |(a, b), p| {
        (
            a + (p.0.ln() - mx) * (p.1.ln() - my),
            b + (p.0.ln() - mx).powi(2),
        )
    });
    let slope = num / den;
    println!("\ncost against resolution (all meshes awake, rest pose):");
    for (nodes, us) in &cost {
        println!("  {nodes:>6} nodes: {us:>9.0} µs");
    }
    println!("  log-log slope {slope:.2}");

    match register_font() {
        Ok(()) => {
            plot_speed_vs_error(&rows, "docs/images/speed_vs_error.png").unwrap();
            plot_cost(&cost, slope, "docs/images/cost_vs_resolution.png").unwrap();
            println!("wrote docs/images/speed_vs_error.png and docs/images/cost_vs_resolution.png");
        }
        Err(e) => eprintln!("plots skipped: {e}"),
    }
    println!("wrote docs/speed_vs_error.csv and docs/speed_vs_error.md");
}
