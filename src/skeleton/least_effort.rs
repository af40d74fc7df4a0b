//! The least-effort tendon forces of one joint chain's targeted rows: the bound-constrained
//! convex quadratic of [`forces_for_targets`](super::forces_for_targets) and the wrist's
//! targets, solved by a primal active-set method on stack-allocated matrices.

use nalgebra::{SMatrix, SVector};

use crate::anatomy::TendonKind;

use super::kinematics::MAX_DOFS;

/// Tendon slots of one chain's problem.
pub(super) const T: usize = TendonKind::COUNT;
pub(super) type VecT = SVector<f64, T>;
type MatT = SMatrix<f64, T, T>;

/// How much a squared angle residual (rad²) costs against a squared activation: 1e-5 rad of
/// residual weighs as much as 1 % of a maximum force.
const RESIDUAL_WEIGHT: f64 = 1e6;

/// Most active-set changes per solve (each frees or fixes one tendon).
const MAX_ACTIVE_SET_STEPS: usize = 64;

/// How a targeted DOF constrains the tendon torque.
#[derive(Clone, Copy, PartialEq)]
pub(super) enum Row {
    /// Inside the limits: the torque must balance exactly.
    Equal,
    /// At the upper limit: the tendons may push further into it.
    AtLeast,
    /// At the lower limit.
    AtMost,
}

/// A target taken into the limits (rad), and how it constrains the torque there.
pub(super) fn target_row(target: f64, limits: &crate::anatomy::JointLimits) -> (f64, Row) {
    let (lo, hi) = (limits.min, limits.max);
    let a = target.clamp(lo, hi);
    let row = if a >= hi {
        Row::AtLeast
    } else if a <= lo {
        Row::AtMost
    } else {
        Row::Equal
    };
    (a, row)
}

/// The targeted rows of one joint chain, scaled so each residual is an angle (rad).
pub(super) struct TorqueRows<'a> {
    /// Moment arms at the targets over the stiffness, per DOF and tendon slot (m·rad/(N·m)).
    pub arms: &'a [[f64; T]; MAX_DOFS],
    /// The torque each DOF asks of the tendons, over its stiffness (rad).
    pub need: &'a [f64; MAX_DOFS],
    /// How each DOF constrains the torque; `None` is untargeted.
    pub rows: &'a [Option<Row>; MAX_DOFS],
    /// Number of DOFs.
    pub n: usize,
}

/// The least-effort forces (N) for `rows`, each tendon slot `t` with `has(t)` weighted by
/// `effort[t]` (1/N²) and held in `[0, upper[t]]`; returns them, the largest residual
/// (rad) and the active-set steps. The one-sided rows count only while violated: decide
/// which, solve, repeat.
pub(super) fn least_effort(
    rows: &TorqueRows,
    effort: &[f64; T],
    upper: &VecT,
    has: &impl Fn(usize) -> bool,
) -> ([f64; T], f64, usize) {
    let TorqueRows {
        arms,
        need: scaled_need,
        rows,
        n,
    } = *rows;
    let mut counted = [false; MAX_DOFS];
    for j in 0..n {
        counted[j] = rows[j] == Some(Row::Equal);
    }
    let mut f = VecT::zeros();
    let mut steps = 0;
    for _ in 0..=MAX_DOFS {
        let (h, c) = normal_equations(arms, scaled_need, &counted, (n, effort), has);
        let (solved, s) = bounded_quadratic(&h, &c, upper, has);
        f = solved;
        steps += s;
        let mut changed = false;
        for j in 0..n {
            let violation = row_residual(&arms[j], scaled_need[j], &f);
            let want = match rows[j] {
                Some(Row::Equal) => true,
                // Tendons short of the push the limit needs: the joint leaves the limit.
                Some(Row::AtLeast) => violation < 0.0 || counted[j] && violation <= 0.0,
                Some(Row::AtMost) => violation > 0.0 || counted[j] && violation >= 0.0,
                None => false,
            };
            if want != counted[j] {
                counted[j] = want;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let mut residual: f64 = 0.0;
    for j in 0..n {
        let r = row_residual(&arms[j], scaled_need[j], &f);
        let off = match rows[j] {
            Some(Row::Equal) => r.abs(),
            Some(Row::AtLeast) => (-r).max(0.0),
            Some(Row::AtMost) => r.max(0.0),
            None => 0.0,
        };
        residual = residual.max(off);
    }
    let mut forces = [0.0; T];
    for (t, out) in forces.iter_mut().enumerate() {
        *out = if has(t) { f[t].max(0.0) } else { 0.0 };
    }
    (forces, residual, steps)
}

/// (R f − b)ⱼ for one scaled row (rad).
fn row_residual(arms: &[f64; T], need: f64, f: &VecT) -> f64 {
    arms.iter().zip(f.iter()).map(|(a, x)| a * x).sum::<f64>() - need
}

/// `H = ρ RᵀR + diag(effort)` and `c = ρ Rᵀb` over the counted rows; tendons the digit lacks
/// are decoupled (no drive, so they stay at zero).
fn normal_equations(
    arms: &[[f64; T]; MAX_DOFS],
    need: &[f64; MAX_DOFS],
    counted: &[bool; MAX_DOFS],
    (n, effort): (usize, &[f64; T]),
    has: &impl Fn(usize) -> bool,
) -> (MatT, VecT) {
    let mut h = MatT::from_diagonal(&VecT::from_column_slice(effort));
    let mut c = VecT::zeros();
    for j in (0..n).filter(|&j| counted[j]) {
        for s in (0..T).filter(|&s| has(s)) {
            c[s] += RESIDUAL_WEIGHT * arms[j][s] * need[j];
            for t in (0..T).filter(|&t| has(t)) {
                h[(s, t)] += RESIDUAL_WEIGHT * arms[j][s] * arms[j][t];
            }
        }
    }
    (h, c)
}

/// Where a tendon's force stands in the active-set method.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Bound {
    /// Slack at zero: tendons only pull.
    Zero,
    /// Between its bounds.
    Free,
    /// At its muscle's maximum force.
    Max,
}

/// Minimises `½ fᵀHf − cᵀf` subject to `0 ≤ f ≤ upper` (H symmetric positive definite) by
/// the primal active-set method: start at zero, solve on the free tendons with the bound ones
/// held at their bounds, step back to the first bound a free force would cross, free the
/// bound tendon whose multiplier is most negative. Returns the minimiser and the number of
/// steps.
fn bounded_quadratic(
    h: &MatT,
    c: &VecT,
    upper: &VecT,
    has: &impl Fn(usize) -> bool,
) -> (VecT, usize) {
    let mut f = VecT::zeros();
    let mut state = [Bound::Zero; T];
    let mut steps = 0;
    while steps < MAX_ACTIVE_SET_STEPS {
        steps += 1;
        // Stationary point on the free set, the bound forces where they are.
        let mut hr = MatT::identity();
        let mut cr = VecT::zeros();
        for s in (0..T).filter(|&s| state[s] == Bound::Free) {
            cr[s] = c[s];
            for t in 0..T {
                match state[t] {
                    Bound::Free => hr[(s, t)] = h[(s, t)],
                    Bound::Max => cr[s] -= h[(s, t)] * upper[t],
                    Bound::Zero => {}
                }
            }
        }
        let Some(chol) = hr.cholesky() else {
            break;
        };
        let mut target = chol.solve(&cr);
        for t in (0..T).filter(|&t| state[t] != Bound::Free) {
            target[t] = f[t];
        }
        // Walk from f towards it until a free force would leave [0, upper].
        let mut alpha: f64 = 1.0;
        let mut blocking = None;
        for s in (0..T).filter(|&s| state[s] == Bound::Free) {
            if target[s] < 0.0 {
                let reach = f[s] / (f[s] - target[s]);
                if reach < alpha {
                    alpha = reach;
                    blocking = Some((s, Bound::Zero));
                }
            } else if target[s] > upper[s] {
                let reach = (upper[s] - f[s]) / (target[s] - f[s]);
                if reach < alpha {
                    alpha = reach;
                    blocking = Some((s, Bound::Max));
                }
            }
        }
        f += (target - f) * alpha;
        if let Some((s, bound)) = blocking {
            f[s] = if bound == Bound::Zero { 0.0 } else { upper[s] };
            state[s] = bound;
            continue;
        }
        // At the free set's optimum: a bound tendon whose gradient points inside frees.
        let gradient = h * f - c;
        let tolerance = |t: usize| 1e-12 * (1.0 + c[t].abs());
        let entering = (0..T)
            .filter(|&t| has(t))
            .filter_map(|t| match state[t] {
                Bound::Zero if gradient[t] < -tolerance(t) => Some((t, -gradient[t])),
                Bound::Max if gradient[t] > tolerance(t) => Some((t, gradient[t])),
                _ => None,
            })
            .max_by(|a, b| a.1.total_cmp(&b.1));
        match entering {
            Some((t, _)) => state[t] = Bound::Free,
            None => break,
        }
    }
    (f, steps)
}
