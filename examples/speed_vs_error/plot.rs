//! The two PNG plots of `speed_vs_error`: error against cost with the Pareto front, and cost
//! against resolution.

use plotters::prelude::*;

use bevy_hand::tissue::Integrator;

use super::{Row, Scenario};

fn pareto(points: &[(f64, f64)]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..points.len()).collect();
    idx.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0));
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for i in idx {
        if points[i].1 < best {
            best = points[i].1;
            front.push(i);
        }
    }
    front
}

/// A log axis's label with two significant digits: its ticks are floats like
/// 0.30000000000000004.
fn significant(v: f64) -> String {
    if v <= 0.0 {
        return "0".into();
    }
    let digits = (1 - v.log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

pub fn plot_speed_vs_error(rows: &[Row], path: &str) -> Result<(), Box<dyn std::error::Error>> {
    let root = BitMapBackend::new(path, (1400, 1300)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((2, 2));
    let scenarios = [
        Scenario::FistRelease,
        Scenario::Press,
        Scenario::Random10N,
        Scenario::Random120N,
    ];
    for (panel, scenario) in panels.iter().zip(scenarios) {
        // The reference itself (RK4 at its stable step) has zero error by definition.
        let rows: Vec<&Row> = rows
            .iter()
            .filter(|r| r.scenario == scenario.name())
            .filter(|r| !(r.integrator == Integrator::Rk4.name() && r.substeps == "auto"))
            .collect();
        let xs: Vec<f64> = rows.iter().map(|r| r.us).collect();
        let ys: Vec<f64> = rows.iter().map(|r| r.rms_mm.max(1e-4)).collect();
        // Whole decades: plotters' log axis crowds its labels on a range that is not.
        let decade_below = |v: f64| 10f64.powf(v.log10().floor());
        let decade_above = |v: f64| 10f64.powf(v.log10().ceil());
        let (x0, x1) = (
            decade_below(xs.iter().copied().fold(f64::INFINITY, f64::min) * 0.9),
            decade_above(xs.iter().copied().fold(0.0, f64::max) * 1.1),
        );
        let (y0, y1) = (
            decade_below(ys.iter().copied().fold(f64::INFINITY, f64::min) * 0.9),
            decade_above(ys.iter().copied().fold(0.0, f64::max) * 1.1),
        );
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!("{}: RMS node error against cost", scenario.name()),
                ("sans-serif", 22),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("mean µs per 10 ms step")
            .y_desc("RMS node error vs RK4 reference (mm)")
            .x_label_formatter(&|x| significant(*x))
            .y_label_formatter(&|y| significant(*y))
            .label_style(("sans-serif", 15))
            .draw()?;
        let colours = [RED, BLUE, GREEN, MAGENTA];
        let mut levels: Vec<usize> = rows.iter().map(|r| r.nodes).collect();
        levels.sort_unstable();
        levels.dedup();
        for (k, integrator) in Integrator::ALL.iter().enumerate() {
            let c = colours[k % colours.len()];
            let pts: Vec<(f64, f64, String, bool)> = rows
                .iter()
                .filter(|r| r.integrator == integrator.name())
                .map(|r| {
                    (
                        r.us,
                        r.rms_mm.max(1e-4),
                        r.substeps.clone(),
                        r.nodes == levels[0],
                    )
                })
                .collect();
            if pts.is_empty() {
                continue;
            }
            chart
                .draw_series(pts.iter().map(|p| {
                    // Filled: the coarsest resolution; hollow: finer ones.
                    let style = if p.3 { c.filled() } else { c.stroke_width(2) };
                    EmptyElement::at((p.0, p.1))
                        + Circle::new((0, 0), 5, style)
                        + Text::new(format!("×{}", p.2), (6, -14), ("sans-serif", 13))
                }))?
                .label(integrator.name())
                .legend(move |(x, y)| Circle::new((x, y), 5, c.filled()));
        }
        // A Pareto front per resolution: each is measured against its own reference.
        for (i, &nodes) in levels.iter().enumerate() {
            let points: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.nodes == nodes)
                .map(|r| (r.us, r.rms_mm.max(1e-4)))
                .collect();
            let front: Vec<(f64, f64)> = pareto(&points).into_iter().map(|i| points[i]).collect();
            let colour = if i == 0 {
                BLACK
            } else {
                RGBColor(150, 150, 150)
            };
            let fill = if i == 0 { "filled" } else { "hollow" };
            chart
                .draw_series(LineSeries::new(front, colour.stroke_width(2)))?
                .label(format!("Pareto front, {nodes} nodes ({fill})"))
                .legend(move |(x, y)| PathElement::new(vec![(x - 10, y), (x + 10, y)], colour));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

pub fn plot_cost(
    points: &[(f64, f64)],
    slope: f64,
    path: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let x0 = points.iter().map(|p| p.0).fold(f64::INFINITY, f64::min) * 0.7;
    let x1 = points.iter().map(|p| p.0).fold(0.0, f64::max) * 1.4;
    let y0 = points.iter().map(|p| p.1).fold(f64::INFINITY, f64::min) * 0.5;
    let y1 = points.iter().map(|p| p.1).fold(0.0, f64::max) * 2.0;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("Tissue step cost against nodes (log-log): slope {slope:.2}"),
            ("sans-serif", 24),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("tissue nodes")
        .y_desc("µs per step, all meshes awake (median)")
        .label_style(("sans-serif", 16))
        .draw()?;
    chart.draw_series(LineSeries::new(
        points.iter().copied(),
        BLUE.stroke_width(2),
    ))?;
    chart.draw_series(points.iter().map(|&p| Circle::new(p, 5, BLUE.filled())))?;
    root.present()?;
    Ok(())
}
