//! Relaxation of the staggered tissue–skeleton coupling.
//!
//! Each step the equilibrium balances the contact load the tissue measured after the step
//! before, and the tissue then measures it again at the new angles. Taken as it comes, that
//! fixed-point iteration can cycle: a pulp with one to three nodes in contact is measured 50×
//! stiffer one step than the next (0.007 … 4.3 N·m/rad), so the finger is pushed out, loses
//! the contact, closes on it again and never rests (measured: a five-step cycle of the ring's
//! pulp in the held power grasp, 2–6° a step). Each digit's load therefore moves only part of
//! the way toward each measurement, by Aitken's factor (Irons & Tuck 1969; Küttler & Wall
//! 2008 for partitioned coupling), which shrinks when successive residuals turn against each
//! other and grows back toward 1 when they agree. Where the measurement stops changing the
//! load is kept as it is, so a held grasp's bones stand exactly still and its tissue sleeps.
//! A fixed point of the relaxed iteration is one of the plain iteration: the residual there
//! is zero, whatever the factor.

use crate::skeleton::{DigitLoad, MAX_DOFS};

/// The factor a digit starts from, and comes back to when its contacts end.
const START_FACTOR: f64 = 0.5;

/// Smallest factor: a measurement always moves the load a little (a contact that appears
/// must be felt within a few steps).
const MIN_FACTOR: f64 = 0.1;

/// Contact torque change below which a measurement leaves the load as it is (N·m): 1e-4 N at
/// a 1 cm lever.
pub const SETTLED_TORQUE: f64 = 1e-6;

/// Contact torque below which a released contact's load is dropped (N·m): 0.01 N at a 1 cm
/// lever.
const RELEASED_TORQUE: f64 = 1e-4;

/// One digit's relaxation state.
#[derive(Clone, Copy, Debug)]
pub struct CouplingRelaxation {
    /// The factor of the next update, in [`MIN_FACTOR`, 1].
    factor: f64,
    /// The last update's residual, measured minus used torque (N·m), if there was one.
    last: Option<[f64; MAX_DOFS]>,
}

impl Default for CouplingRelaxation {
    fn default() -> Self {
        Self {
            factor: START_FACTOR,
            last: None,
        }
    }
}

impl CouplingRelaxation {
    /// Moves `used`, the load the last equilibrium balanced, toward `measured`, the load the
    /// tissue measured after it. Returns the residual's largest component (N·m).
    pub fn update(&mut self, used: &mut DigitLoad, measured: &DigitLoad) -> f64 {
        // The used load at the angles the tissue measured at: what the equilibrium balanced
        // there, less any sign it would turn to (a contact that pushed does not pull).
        let mut balanced = used.torque_at(&measured.at);
        for (b, t) in balanced.iter_mut().zip(used.torque) {
            if *b * t < 0.0 {
                *b = 0.0;
            }
        }
        let mut residual = [0.0; MAX_DOFS];
        for ((r, m), b) in residual.iter_mut().zip(measured.torque).zip(balanced) {
            *r = m - b;
        }
        let largest = residual.iter().fold(0.0_f64, |a, r| a.max(r.abs()));
        let fading = balanced.iter().all(|t| t.abs() <= RELEASED_TORQUE);
        if measured.contacts == 0 && fading {
            // Nothing touches the digit and what did has faded: no state to carry (the
            // barriers are exact).
            *self = Self::default();
            *used = *measured;
            return largest;
        }
        if largest <= SETTLED_TORQUE {
            // Keep the load bit for bit: the equilibrium then returns the same angles.
            used.barriers = measured.barriers;
            used.barrier_count = measured.barrier_count;
            return largest;
        }
        if let Some(last) = self.last {
            let mut dot = 0.0;
            let mut norm = 0.0;
            for (r, l) in residual.iter().zip(last) {
                let d = r - l;
                dot += l * d;
                norm += d * d;
            }
            if norm > 0.0 {
                self.factor = (-self.factor * dot / norm).clamp(MIN_FACTOR, 1.0);
            }
        }
        self.last = Some(residual);
        // A released contact fades at least as fast as the start factor lets it.
        let factor = if measured.contacts == 0 {
            self.factor.max(START_FACTOR)
        } else {
            self.factor
        };
        used.torque = balanced;
        used.relax_toward(measured, factor);
        largest
    }
}
