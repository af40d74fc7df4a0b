//! Digits that come to rest in a held grasp. A digit whose every joint would turn less than
//! [`STILL_ANGLE`] keeps its angles; and a digit under a contact load whose solved angles stay
//! within [`REST_BOX`] of one place for [`REST_STEPS`] steps is held there until a solve lands
//! farther than [`WAKE_ANGLE`] from it. The second rule is for a pulp whose contact set gains
//! and loses a node: its digit then cycles by about 1e-4 rad a step (10 µm at a fingertip)
//! and never turns less than `STILL_ANGLE`, so without this rule the tissue never rests (the
//! held power grasp: 0 of 50 steps free). A resting digit lags its equilibrium by at most
//! `WAKE_ANGLE`.

use crate::anatomy::DofKind;
use crate::skeleton::{AngleTable, DigitLoad};

/// With the reaction on, a digit whose every joint would turn less than this keeps its
/// angles (rad): a micrometre at a 10 cm lever.
pub const STILL_ANGLE: f64 = 1e-5;
/// Half-width (rad) of the box a loaded digit's solved angles must stay in to come to rest.
pub const REST_BOX: f64 = 2e-3;
/// Steps in that box before the digit rests.
pub const REST_STEPS: u32 = 8;
/// A resting digit moves again when a solve lands farther than this from its angles (rad):
/// 0.06°, 0.1 mm at a 10 cm lever.
pub const WAKE_ANGLE: f64 = 5e-3;

type Row = [f64; DofKind::COUNT];

fn distance(a: &Row, b: &Row) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

/// One digit's rest state.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct DigitRest {
    /// Where its solves have stayed lately (rad).
    anchor: Row,
    /// Steps they stayed within [`REST_BOX`] of it.
    steps: u32,
    /// Held at its last angles.
    resting: bool,
}

/// Applies the two rules to each digit of `solved` (rad), against `last` (rad), the digits'
/// contact `loads` (indexed by digit; missing is none) and their rest states. A digit comes
/// to rest, and stays at rest, only while the scene is `still`: the forces settled, the
/// targets not moving, no object moved (a slow ramp must not stick and slip).
pub(crate) fn settle_digits(
    solved: &mut AngleTable,
    last: &AngleTable,
    loads: &[DigitLoad],
    still: bool,
    rest: &mut [DigitRest],
) {
    for (k, ((new, old), r)) in solved.iter_mut().zip(last).zip(rest).enumerate() {
        let loaded = still && loads.get(k).is_some_and(|l| !l.is_empty());
        if r.resting {
            if loaded && distance(new, &r.anchor) <= WAKE_ANGLE {
                *new = *old;
                continue;
            }
            *r = DigitRest {
                anchor: *new,
                ..Default::default()
            };
            continue;
        }
        if distance(new, old) < STILL_ANGLE {
            *new = *old;
        }
        if !loaded {
            r.steps = 0;
            r.anchor = *new;
            continue;
        }
        if distance(new, &r.anchor) <= REST_BOX {
            r.steps += 1;
        } else {
            r.anchor = *new;
            r.steps = 0;
        }
        if r.steps >= REST_STEPS {
            // Rest where it stood last step: within the box, and what the tissue last saw.
            *new = *old;
            r.anchor = *old;
            r.resting = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loaded() -> Vec<DigitLoad> {
        let load = DigitLoad {
            contacts: 3,
            ..Default::default()
        };
        vec![load; 5]
    }

    /// Steps the rule with digit 0's solves `solve(step)` (rad on its first DOF); returns the
    /// angles it stood at.
    fn run(solve: impl Fn(usize) -> f64, still: bool, loads: &[DigitLoad], n: usize) -> Vec<f64> {
        let mut rest = [DigitRest::default(); 5];
        let mut angles = AngleTable::default();
        let mut out = Vec::new();
        for step in 0..n {
            let mut solved = angles;
            solved[0][0] = solve(step);
            settle_digits(&mut solved, &angles, loads, still, &mut rest);
            angles = solved;
            out.push(angles[0][0]);
        }
        out
    }

    #[test]
    fn a_loaded_digit_cycling_in_the_box_comes_to_rest_and_wakes_past_it() {
        // A contact flicker: the solve alternates by 1e-3 rad around 0.5 rad.
        let flicker = |s: usize| 0.5 + if s.is_multiple_of(2) { 5e-4 } else { -5e-4 };
        let stood = run(flicker, true, &loaded(), 40);
        let tail = &stood[REST_STEPS as usize + 2..];
        assert!(tail.iter().all(|&a| a == tail[0]), "{tail:?}");
        assert!((tail[0] - 0.5).abs() <= 5e-4 + 1e-15);
        // The solve moves away by more than the wake angle: the digit follows at once.
        let moved = |s: usize| {
            if s < 30 {
                flicker(s)
            } else {
                0.5 + 2.0 * WAKE_ANGLE
            }
        };
        let stood = run(moved, true, &loaded(), 32);
        assert_eq!(stood[30], 0.5 + 2.0 * WAKE_ANGLE);
    }

    #[test]
    fn nothing_rests_while_the_scene_moves_or_without_a_load() {
        let flicker = |s: usize| 0.5 + if s.is_multiple_of(2) { 5e-4 } else { -5e-4 };
        for (still, loads) in [(false, loaded()), (true, Vec::new())] {
            let stood = run(flicker, still, &loads, 40);
            for (s, a) in stood.iter().enumerate() {
                assert_eq!(*a, flicker(s), "still {still}, step {s}");
            }
        }
        // A slow ramp (1e-4 rad a step, inside the box over REST_STEPS) while the forces
        // move: followed exactly, no stick and slip.
        let ramp = |s: usize| 0.2 + 1e-4 * s as f64;
        let stood = run(ramp, false, &loaded(), 60);
        assert!(stood.iter().enumerate().all(|(s, a)| *a == ramp(s)));
    }

    #[test]
    fn a_turn_below_the_still_angle_keeps_the_angles_bit_for_bit() {
        let tiny = |s: usize| 0.3 + 1e-6 * s as f64;
        let stood = run(tiny, false, &[], 10);
        assert!(stood.iter().all(|&a| a == 0.3));
    }
}
