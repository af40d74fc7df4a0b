//! Summary figures of per-update wall times for the measuring examples (`#[path]`-included).

/// Mean, median, p95 and worst of a run's times (µs), and their total.
pub struct Summary {
    pub mean: f64,
    pub median: f64,
    pub p95: f64,
    pub max: f64,
    pub total: f64,
}

/// The summary of `times` (µs; at least one).
pub fn summarize(times: &[f64]) -> Summary {
    let total: f64 = times.iter().sum();
    let mut sorted = times.to_vec();
    sorted.sort_by(f64::total_cmp);
    Summary {
        mean: total / times.len() as f64,
        median: sorted[sorted.len() / 2],
        p95: sorted[(0.95 * sorted.len() as f64).ceil() as usize - 1],
        max: sorted[sorted.len() - 1],
        total,
    }
}

impl Summary {
    /// "µs per update mean …, median …, p95 …, max …; real-time factor …" for `steps`
    /// simulated steps of `dt` (s) in these updates.
    pub fn describe(&self, steps: u64, dt: f64) -> String {
        format!(
            "µs per update mean {:.0}, median {:.0}, p95 {:.0}, max {:.0}; real-time factor {:.2}",
            self.mean,
            self.median,
            self.p95,
            self.max,
            steps as f64 * dt / (self.total * 1e-6)
        )
    }
}
