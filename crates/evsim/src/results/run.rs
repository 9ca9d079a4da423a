//! A vehicle run's result: its summary, history, thermal steps, which paths took its steps,
//! and a forward run's figures of how it followed the trace.

use super::vehicle::{History, VehicleSummary};
use crate::cycle::tolerance::ToleranceReport;
use crate::powertrain::dc::results::{DcDriveHistory, DcDriveSummary};
use crate::thermal::results::ThermalHistory;

/// How many of a run's steps each path took.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct PathCounts {
    /// Steps taken one at a time by `Runner::step` (a limit binding, the first step after one
    /// that fell short, a step of its own length, a DC machine's, a forward run's).
    pub step: usize,
    /// Steps a block took along the trace with the battery's recurrence in registers (the
    /// carried source voltage, the window and the OCV's interval all holding).
    pub stretch: usize,
    /// Steps a block took along the trace otherwise (the pack's own functions a step at a
    /// time).
    pub block: usize,
}

impl PathCounts {
    /// Every step counted.
    pub fn total(&self) -> usize {
        self.step + self.stretch + self.block
    }
}

/// How well a forward run's driver followed the trace, and a DC drive's own figures.
#[derive(Debug, Clone, PartialEq)]
pub struct ForwardFigures {
    /// The EPA tolerance check at the cycle's own sample times.
    pub tolerance: ToleranceReport,
    /// Largest |achieved − trace| at the cycle's sample times, km/h.
    pub trace_error_max_kmh: f64,
    /// Root mean square of achieved − trace at the cycle's sample times, km/h.
    pub trace_error_rms_kmh: f64,
    /// The DC drive train's figures, for a vehicle with the paper's DC machine.
    pub dc_summary: Option<DcDriveSummary>,
    /// Its armature and gain-loop signals, when a history was recorded.
    pub dc_history: Option<DcDriveHistory>,
}

/// The result of a vehicle run. Two runs are equal where everything but [`Run::paths`] is
/// (which paths took the steps says how a run was computed, not what it is).
#[derive(Debug, Clone)]
pub struct Run {
    /// Whole-run figures.
    pub summary: VehicleSummary,
    /// Recorded signals, if asked for.
    pub history: Option<History>,
    /// The thermal steps of a run at an ambient temperature (`thermal.csv`), if asked for.
    pub thermal: Option<ThermalHistory>,
    /// How many of the run's steps each path took (the same run: the counts say only how it
    /// was computed).
    pub paths: PathCounts,
    /// A forward run's figures of how the driver followed the trace.
    pub forward: Option<Box<ForwardFigures>>,
}

impl PartialEq for Run {
    fn eq(&self, other: &Self) -> bool {
        let Run {
            summary,
            history,
            thermal,
            paths: _,
            forward,
        } = self;
        (summary, history, thermal, forward)
            == (
                &other.summary,
                &other.history,
                &other.thermal,
                &other.forward,
            )
    }
}

impl Run {
    /// The run with its path counts cleared, for comparing runs through `Debug` (which tells
    /// −0.0 from 0.0, as `==` does not).
    pub fn without_paths(mut self) -> Self {
        self.paths = PathCounts::default();
        self
    }
}
