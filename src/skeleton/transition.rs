//! Force transitions (paper §2.3): from forces F1 to F2 over a duration, sampled at the fixed
//! step by linear interpolation.

use super::tables::WristForces;
use super::tables::{ForceError, ForceTable, lerp_forces, validate_forces};
use super::wrist::validate_wrist_forces;

/// A linear ramp of tendon forces from one table to another, the wrist's forces beside the
/// digits' on the same clock.
///
/// A new target set mid-transition starts from the forces applied at that moment, so the
/// applied forces never jump.
#[derive(Clone, Debug, PartialEq, bevy_reflect::Reflect)]
pub struct ForceTransition {
    from: ForceTable,
    to: ForceTable,
    current: ForceTable,
    wrist_from: WristForces,
    wrist_to: WristForces,
    wrist_current: WristForces,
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
        Self::settled_with_wrist(forces, WristForces::default())
    }

    /// A transition that has already arrived at `forces` and the wrist's `wrist` (N).
    pub fn settled_with_wrist(forces: ForceTable, wrist: WristForces) -> Self {
        Self {
            from: forces,
            to: forces,
            current: forces,
            wrist_from: wrist,
            wrist_to: wrist,
            wrist_current: wrist,
            duration: 0.0,
            elapsed: 0.0,
        }
    }

    /// Starts a ramp from the current forces to `target` (N) over `duration` (s); the wrist's
    /// forces keep their target. Invalid input is rejected and the transition is left as it
    /// was.
    pub fn retarget(&mut self, target: &ForceTable, duration: f64) -> Result<(), ForceError> {
        let wrist = self.wrist_to;
        self.retarget_with_wrist(target, &wrist, duration)
    }

    /// Starts a ramp of both the digits' forces to `target` and the wrist's to `wrist` (N)
    /// over `duration` (s). Invalid input is rejected and the transition is left as it was.
    pub fn retarget_with_wrist(
        &mut self,
        target: &ForceTable,
        wrist: &WristForces,
        duration: f64,
    ) -> Result<(), ForceError> {
        validate_forces(target)?;
        validate_wrist_forces(wrist)?;
        if !duration.is_finite() || duration < 0.0 {
            return Err(ForceError::BadDuration { value: duration });
        }
        self.from = self.current;
        self.to = *target;
        self.wrist_from = self.wrist_current;
        self.wrist_to = *wrist;
        self.duration = duration;
        self.elapsed = 0.0;
        Ok(())
    }

    /// Advances by `dt` (s) and returns the forces for the new sample, `F1 + (t/T)(F2 − F1)`.
    pub fn advance(&mut self, dt: f64) -> &ForceTable {
        self.elapsed += dt.max(0.0);
        let s = self.progress();
        if s >= 1.0 {
            self.current = self.to;
            self.wrist_current = self.wrist_to;
        } else {
            self.current = lerp_forces(&self.from, &self.to, s);
            for ((now, a), b) in self
                .wrist_current
                .iter_mut()
                .zip(&self.wrist_from)
                .zip(&self.wrist_to)
            {
                *now = a + s * (b - a);
            }
        }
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

    /// The wrist's forces (N) applied at the last sample.
    pub fn wrist(&self) -> &WristForces {
        &self.wrist_current
    }

    /// The wrist's forces (N) the ramp ends at.
    pub fn wrist_target(&self) -> &WristForces {
        &self.wrist_to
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
