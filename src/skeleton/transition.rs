//! Force transitions (paper §2.3): from forces F1 to F2 over a duration, sampled at the fixed
//! step by linear interpolation.

use super::tables::{ForceError, ForceTable, lerp_forces, validate_forces};

/// A linear ramp of tendon forces from one table to another.
///
/// A new target set mid-transition starts from the forces applied at that moment, so the
/// applied forces never jump.
#[derive(Clone, Debug, PartialEq, bevy_reflect::Reflect)]
pub struct ForceTransition {
    from: ForceTable,
    to: ForceTable,
    current: ForceTable,
    /// Duration of the ramp (s).
    duration: f64,
    /// Time since the ramp started (s).
    elapsed: f64,
}

impl Default for ForceTransition {
    fn default() -> Self {
        Self::settled(ForceTable::default())
    }
}

impl ForceTransition {
    /// A transition that has already arrived at `forces` (N).
    pub fn settled(forces: ForceTable) -> Self {
        Self {
            from: forces,
            to: forces,
            current: forces,
            duration: 0.0,
            elapsed: 0.0,
        }
    }

    /// Starts a ramp from the current forces to `target` (N) over `duration` (s). Invalid
    /// input is rejected and the transition is left as it was.
    pub fn retarget(&mut self, target: &ForceTable, duration: f64) -> Result<(), ForceError> {
        validate_forces(target)?;
        if !duration.is_finite() || duration < 0.0 {
            return Err(ForceError::BadDuration { value: duration });
        }
        self.from = self.current;
        self.to = *target;
        self.duration = duration;
        self.elapsed = 0.0;
        Ok(())
    }

    /// Advances by `dt` (s) and returns the forces for the new sample, `F1 + (t/T)(F2 − F1)`.
    pub fn advance(&mut self, dt: f64) -> &ForceTable {
        self.elapsed += dt.max(0.0);
        let s = self.progress();
        self.current = if s >= 1.0 {
            self.to
        } else {
            lerp_forces(&self.from, &self.to, s)
        };
        &self.current
    }

    /// Fraction of the ramp done, in [0, 1].
    pub fn progress(&self) -> f64 {
        if self.duration <= 0.0 {
            1.0
        } else {
            (self.elapsed / self.duration).min(1.0)
        }
    }

    /// `true` once the applied forces equal the target.
    pub fn is_settled(&self) -> bool {
        self.progress() >= 1.0
    }

    /// The forces (N) applied at the last sample.
    pub fn current(&self) -> &ForceTable {
        &self.current
    }

    /// The forces (N) the ramp ends at.
    pub fn target(&self) -> &ForceTable {
        &self.to
    }

    /// Duration of the current ramp (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }
}
