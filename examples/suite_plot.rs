//! Mean µs per step of each scenario of the suite, for several runs side by side, against
//! real time (one 10 ms step per 10 ms) and the target of ten times real time (1 ms):
//!
//! ```sh
//! cargo run --release --example simulate -- assets/scenarios/*.ron | grep '^{' > now.jsonl
//! cargo run --release --example suite_plot -- docs/images/suite_means.png \
//!     "reaction off=docs/perf/suite_reaction_off.txt" "default=now.jsonl"
//! ```
//!
//! Each run is a file of the scenario runner's JSON lines, one per scenario.

#[path = "common/font.rs"]
mod font;

use plotters::prelude::*;

struct Run {
    label: String,
    /// (scenario, mean µs per whole step)
    means: Vec<(String, f64)>,
}

fn fail(message: String) -> ! {
    eprintln!("suite_plot: {message}");
    std::process::exit(2)
}

fn read_run(arg: &str) -> Run {
    let Some((label, path)) = arg.split_once('=') else {
        fail(format!("{arg:?}: expected LABEL=FILE.jsonl"))
    };
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| fail(format!("{path}: {e}")));
    let means = text
        .lines()
        .filter(|l| l.starts_with('{'))
        .map(|l| {
            let v: serde_json::Value =
                serde_json::from_str(l).unwrap_or_else(|e| fail(format!("{path}: {e}")));
            let name = v["scenario"].as_str().unwrap_or("?");
            let name = name
                .rsplit('/')
                .next()
                .unwrap_or(name)
                .trim_end_matches(".ron");
            let mean = v["us_per_step_mean"]["total"]
                .as_f64()
                .unwrap_or_else(|| fail(format!("{path}: a line without us_per_step_mean")));
            (name.to_string(), mean)
        })
        .collect();
    Run {
        label: label.to_string(),
        means,
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = args
        .next()
        .unwrap_or_else(|| fail("usage: suite_plot OUT.png LABEL=FILE.jsonl ...".into()));
    let runs: Vec<Run> = args.map(|a| read_run(&a)).collect();
    if runs.is_empty() {
        fail("no runs given".into());
    }
    font::register_font()?;
    let scenarios: Vec<String> = runs[0].means.iter().map(|(s, _)| s.clone()).collect();
    let root = BitMapBackend::new(&out, (1400, 650)).into_drawing_area();
    root.fill(&WHITE)?;
    let (lo, hi) = (100.0, 1e7);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Mean µs per whole step (δ = 10 ms, one thread, --release)",
            ("sans-serif", 26),
        )
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(80)
        .build_cartesian_2d(-0.5f64..scenarios.len() as f64 - 0.5, (lo..hi).log_scale())?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(scenarios.len())
        .x_label_formatter(&|x| {
            let i = x.round();
            match scenarios.get(i as usize) {
                Some(s) if (x - i).abs() < 1e-6 && i >= 0.0 => s.clone(),
                _ => String::new(),
            }
        })
        .y_label_formatter(&|y| format!("{y:.0}"))
        .y_desc("mean µs per step (log)")
        .label_style(("sans-serif", 16))
        .draw()?;
    let colours = [
        RGBColor(150, 150, 150),
        RGBColor(40, 110, 200),
        RGBColor(230, 120, 30),
        RGBColor(120, 60, 160),
        RGBColor(30, 150, 90),
        RGBColor(200, 50, 90),
    ];
    let width = 0.8 / runs.len() as f64;
    for (r, run) in runs.iter().enumerate() {
        let colour = colours[r % colours.len()];
        chart
            .draw_series(scenarios.iter().enumerate().filter_map(|(i, s)| {
                let mean = run.means.iter().find(|(n, _)| n == s)?.1;
                let x0 = i as f64 - 0.4 + r as f64 * width;
                Some(Rectangle::new(
                    [(x0, lo), (x0 + width * 0.9, mean.max(lo))],
                    colour.filled(),
                ))
            }))?
            .label(run.label.clone())
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], colour.filled()));
    }
    for (level, name, colour) in [
        (10_000.0, "real time (10 ms per 10 ms step)", RED),
        (1_000.0, "target: 10× real time (1 ms)", GREEN),
    ] {
        chart
            .draw_series(LineSeries::new(
                [(-0.5, level), (scenarios.len() as f64 - 0.5, level)],
                colour.stroke_width(2),
            ))?
            .label(name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 14, y)], colour.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .draw()?;
    root.present()?;
    println!("wrote {out}");
    Ok(())
}
