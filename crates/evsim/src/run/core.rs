//! What every vehicle run carries whatever its powertrain: the achieved speed, the sums of the
//! books (`totals`), the history's recorder, which paths took the steps, and where a stretch of
//! the run ends. A powertrain's [`Drive`](crate::powertrain::Drive) steps it.

use super::paths::PathCounts;
use super::totals::Totals;
use crate::results::vehicle::History;

/// Which limit shaped a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) enum Limit {
    #[default]
    None,
    /// The powertrain's envelope (a motor's torque, power or speed).
    Motor,
    /// The store (a battery's power, current, voltage or state of charge).
    Battery,
    /// The driven tyres' grip.
    Grip,
}

impl Limit {
    /// Counts a step's regeneration limited by this limit (the machine's envelope or the pack).
    #[inline(always)]
    pub(crate) fn count_regen(self, counts: &mut crate::results::vehicle::LimitCounts) {
        match self {
            Limit::Motor => counts.regen_motor += 1,
            Limit::Battery => counts.regen_battery += 1,
            Limit::None | Limit::Grip => {}
        }
    }
}

/// Records every `save`-th step (and the first and last) into a history, when asked.
#[derive(Debug, Clone)]
pub(crate) struct Recorder {
    pub history: Option<History>,
    pub save: usize,
    /// Steps until the next row.
    pub until_save: usize,
}

impl Recorder {
    /// A recorder of every `save`-th step (0: none) of a run of about `steps` steps, into
    /// `columns`.
    pub(crate) fn new(columns: &'static [&'static str], save: usize, steps: usize) -> Self {
        Recorder {
            history: (save > 0).then(|| History::with_capacity(columns, steps / save.max(1) + 2)),
            save,
            until_save: save,
        }
    }

    /// Whether the step about to be booked will be recorded (`last`: the run's last step).
    #[inline(always)]
    pub(crate) fn will_record(&self, last: bool) -> bool {
        self.history.is_some() && (self.until_save == 1 || last)
    }

    /// Counts the step just booked; the history to record it in, where it is due.
    #[inline(always)]
    pub(crate) fn due(&mut self, last: bool) -> Option<&mut History> {
        let hist = self.history.as_mut()?;
        self.until_save -= 1;
        if self.until_save == 0 || last {
            self.until_save = self.save;
            Some(hist)
        } else {
            None
        }
    }
}

/// A vehicle run's own state, apart from its powertrain's.
#[derive(Debug, Clone)]
pub(crate) struct Core {
    /// Time and speed at the start, s and m/s.
    pub t0: f64,
    pub v0: f64,
    /// Achieved speed at the end of the last step, m/s.
    pub v: f64,
    /// The run's sums and statistics.
    pub totals: Totals,
    pub recorder: Recorder,
    /// How many steps each path took.
    pub paths: PathCounts,
    /// The index of the first step a fast path may not take (a thermal step's end; the
    /// cycle's length otherwise).
    pub end: usize,
}

impl Core {
    /// Starts at time `t0` and speed `v0`, recording every `save`-th step (0: none) of about
    /// `steps` steps into `columns`.
    pub(crate) fn new(
        t0: f64,
        v0: f64,
        columns: &'static [&'static str],
        save: usize,
        steps: usize,
    ) -> Self {
        Core {
            t0,
            v0,
            v: v0,
            totals: Totals::new(),
            recorder: Recorder::new(columns, save, steps),
            paths: PathCounts::default(),
            end: usize::MAX,
        }
    }
}
