//! `[rates]`: the control rate and the integration substeps.

use serde::Deserialize;

use crate::scenario::error::Ck;
use crate::scenario::ScenarioError;

/// The most memory a run's recording may take [bytes]: every tick's row is
/// kept until the run ends.
const MAX_RECORDING_BYTES: f64 = 4.0 * 1024.0 * 1024.0 * 1024.0;

/// Columns a row holds beyond the standard ones, at most, for the estimate
/// (a controller's signals).
const SIGNAL_COLUMNS_ESTIMATE: usize = 64;

/// `[rates]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RatesFile {
    /// Control rate [Hz].
    pub control_hz: f64,
    /// RK4 steps per control period.
    pub substeps: i64,
}

impl Default for RatesFile {
    fn default() -> Self {
        RatesFile {
            // the sampling rate of Kim, Kim & Ryu's encoders and loop, 1 kHz
            control_hz: 1000.0,
            // one RK4 step a control period: the plant integrated at the
            // control rate
            substeps: 1,
        }
    }
}

impl RatesFile {
    /// The control rate [Hz] and the substeps, for a run of `duration_s`
    /// whose recording must fit in memory.
    pub(in crate::scenario) fn check(
        &self,
        ck: &Ck,
        duration_s: f64,
    ) -> Result<(f64, usize), ScenarioError> {
        let control_hz = ck.positive("rates.control_hz", self.control_hz)?;
        if !(1..=1000).contains(&self.substeps) {
            return Err(ck.invalid(
                "rates.substeps",
                self.substeps,
                "a whole number from 1 to 1000",
            ));
        }
        let ticks = (duration_s * control_hz).round();
        if ticks < 1.0 {
            return Err(ck.invalid("duration_s", duration_s, "at least one control period"));
        }
        // every row is kept until the run ends: bound the run before it starts
        let row_bytes = (8 * (crate::columns::Columns::STANDARD + SIGNAL_COLUMNS_ESTIMATE)) as f64;
        if ticks * row_bytes > MAX_RECORDING_BYTES {
            return Err(ck.invalid(
                "duration_s",
                format!(
                    "{duration_s} s at rates.control_hz = {control_hz} Hz, {ticks:.3e} ticks needing about {:.1} GB to record",
                    ticks * row_bytes / 1e9
                ),
                &format!(
                    "a run of at most {:.3e} ticks (duration_s × control_hz), whose recording fits in {:.1} GB",
                    (MAX_RECORDING_BYTES / row_bytes).floor(),
                    MAX_RECORDING_BYTES / 1e9
                ),
            ));
        }
        Ok((control_hz, self.substeps as usize))
    }
}
