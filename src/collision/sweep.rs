//! The sweep: before a step's collision substeps, which surface pairs can meet during the
//! step and how finely each must be sampled so that no node crosses the other surface's
//! layer between two samples. A pair's samples follow the *relative* motion of the nodes that
//! can reach the other surface, so the cost follows contact, not how fast the fingers move.

use glam::DVec3;

use crate::skeleton::BonePose;

use super::{Collision, overlap};

/// Most collision substeps per step: enough for a joint to swing its full range in one step.
pub const MAX_COLLISION_SUBSTEPS: u32 = 256;

/// How far (in layer thicknesses) a node may move relative to another surface between two
/// collision substeps. A full thickness lets a node reach the bottom of the layer in one
/// substep, and on the suite (`cargo run --release --example simulate --
/// assets/scenarios/*.ron --schedule swept`) left up to 0.25 mm of penetration where the
/// layer is sheared beside a joint; half a thickness left none on five of its eight
/// scenarios (the README has the figures of the three others).
const STEP_PER_LAYER: f64 = 0.5;

/// Path length over chord, allowed for one segment between two sweep samples: a segment turns
/// by at most a quarter of the relative rotation, and an arc of 0.8 rad is 2.7 % longer than
/// its chord; the rest is margin.
const ARC_FACTOR: f64 = 1.1;

/// A surface pair that can meet this step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SweptPair {
    /// First surface (the smaller index).
    pub a: usize,
    /// Second surface.
    pub b: usize,
    /// Collision samples the pair needs this step.
    pub substeps: u32,
}

fn grow(a: (DVec3, DVec3), m: f64) -> (DVec3, DVec3) {
    (a.0 - DVec3::splat(m), a.1 + DVec3::splat(m))
}

impl Collision {
    /// Plans a step whose bone poses pass through `samples` (the poses at evenly spaced
    /// times from the step's start to its end, at least two): keeps the surface pairs whose
    /// swept boxes meet, with the substeps each needs, and returns the step's substeps (the
    /// largest, at least 1). `margins` (m, per surface) bounds how far each surface's nodes
    /// may move in their own bone frame during the step (deformation).
    pub fn sweep(&mut self, samples: &[Vec<BonePose>], margins: &[f64]) -> u32 {
        self.swept.clear();
        let count = self.surfaces.len();
        self.swept_boxes.clear();
        for (i, s) in self.surfaces.iter().enumerate() {
            let mut b = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            for poses in samples {
                let w = s.world_box(&s.pose(poses));
                b = (b.0.min(w.0), b.1.max(w.1));
            }
            self.swept_boxes
                .push(grow(b, margins.get(i).copied().unwrap_or(0.0)));
        }
        let mut most = 1;
        for a in 0..count {
            for b in a + 1..count {
                if !overlap(self.swept_boxes[a], self.swept_boxes[b]) {
                    continue;
                }
                let margin = |i: usize| margins.get(i).copied().unwrap_or(0.0);
                let deform = margin(a) + margin(b);
                let ab = self.relative_path(a, b, samples, deform);
                let ba = self.relative_path(b, a, samples, deform);
                let step_a = STEP_PER_LAYER * self.surfaces[a].layer.thickness;
                let step_b = STEP_PER_LAYER * self.surfaces[b].layer.thickness;
                let need = ((ab + deform) / step_b).max((ba + deform) / step_a);
                let substeps = (need.ceil() as u32).clamp(1, MAX_COLLISION_SUBSTEPS);
                most = most.max(substeps);
                self.swept.push(SweptPair { a, b, substeps });
            }
        }
        most
    }

    /// The longest path (m) that a node of surface `a` which can come near surface `b` travels
    /// in `b`'s frame through `samples`; nodes that stay clear of `b`'s box (grown by `margin`,
    /// m, and the layer thickness) do not count.
    fn relative_path(&mut self, a: usize, b: usize, samples: &[Vec<BonePose>], margin: f64) -> f64 {
        self.relative.clear();
        for poses in samples {
            let (pa, pb) = (self.surfaces[a].pose(poses), self.surfaces[b].pose(poses));
            let inv = pb.rotation.inverse();
            self.relative.push(BonePose {
                rotation: inv * pa.rotation,
                translation: inv * (pa.translation - pb.translation),
            });
        }
        let moved = self.relative.windows(2).any(|w| w[0] != w[1]);
        if !moved {
            return 0.0;
        }
        let target = grow(
            self.surfaces[b].layer.bounds,
            margin + self.surfaces[b].layer.thickness,
        );
        let mut longest: f64 = 0.0;
        for &x in &self.surfaces[a].layer_positions {
            let mut path = 0.0;
            let mut segment: f64 = 0.0;
            let mut bounds = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            let mut last = None;
            for p in &self.relative {
                let q = p.transform_point(x);
                bounds = (bounds.0.min(q), bounds.1.max(q));
                if let Some(l) = last {
                    let d = q.distance(l) * ARC_FACTOR;
                    path += d;
                    segment = segment.max(d);
                }
                last = Some(q);
            }
            // Between samples the node bulges off its chords by less than a quarter of one.
            if overlap(grow(bounds, 0.25 * segment), target) {
                longest = longest.max(path);
            }
        }
        longest
    }

    /// Selects the pairs to test at collision substep `s` of `substeps` (1-based): each swept
    /// pair at its own evenly spaced samples, and every one at the last substep.
    pub fn select_due(&mut self, s: u32, substeps: u32) {
        self.active.clear();
        self.all_pairs = false;
        for p in &self.swept {
            let before = (s - 1) as u64 * p.substeps as u64 / substeps as u64;
            let now = s as u64 * p.substeps as u64 / substeps as u64;
            if now > before {
                self.active.push((p.a, p.b));
            }
        }
        self.mark_selected();
    }

    /// Refreshes the per-surface flags of [`is_selected`](Self::is_selected).
    fn mark_selected(&mut self) {
        self.selected.clear();
        self.selected.resize(self.surfaces.len(), self.all_pairs);
        if !self.all_pairs {
            for &(a, b) in &self.active {
                self.selected[a] = true;
                self.selected[b] = true;
            }
        }
    }

    /// Selects every pair of surfaces, for a full detection.
    pub fn select_all(&mut self) {
        self.active.clear();
        self.all_pairs = true;
        let count = self.surfaces.len();
        for a in 0..count {
            for b in a + 1..count {
                self.active.push((a, b));
            }
        }
        self.mark_selected();
    }

    /// The pairs the last [`sweep`](Self::sweep) kept.
    pub fn swept_pairs(&self) -> &[SweptPair] {
        &self.swept
    }

    /// Whether any surface takes part in a selected pair (or, after
    /// [`select_all`](Self::select_all), whether there is any surface).
    pub fn any_selected(&self) -> bool {
        self.selected.contains(&true)
    }

    /// Whether surface `i` takes part in a selected pair.
    pub fn is_selected(&self, i: usize) -> bool {
        self.selected.get(i).copied().unwrap_or(false)
    }
}
