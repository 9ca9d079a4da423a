//! Running statistics of a paper-model run: gain range, battery-error figures, extremes.

use crate::control::LoopSolution;

/// Running statistics of the battery error and the other extremes.
pub(super) struct Stats {
    pub gain_min: f64,
    pub gain_max: f64,
    pub error_initial: f64,
    pub settle_time: Option<f64>,
    pub peak_after: f64,
    pub peak_after_time: Option<f64>,
    pub within_1v: usize,
    pub samples: usize,
    last_error: f64,
    pub vh_max: f64,
    pub ih_max_abs: f64,
    pub il_max: f64,
    pub il_min: f64,
    pub quadrant_steps: [usize; 5],
}

impl Stats {
    pub(super) fn new(error_initial: f64) -> Self {
        Self {
            gain_min: f64::INFINITY,
            gain_max: f64::NEG_INFINITY,
            error_initial,
            settle_time: None,
            peak_after: 0.0,
            peak_after_time: None,
            within_1v: 0,
            samples: 0,
            last_error: error_initial,
            vh_max: f64::NEG_INFINITY,
            ih_max_abs: 0.0,
            il_max: f64::NEG_INFINITY,
            il_min: f64::INFINITY,
            quadrant_steps: [0; 5],
        }
    }

    #[inline]
    pub(super) fn add(&mut self, t: f64, vh: f64, ih: f64, sol: &LoopSolution) {
        let (k, e) = (sol.gain, sol.battery_error_v);
        self.gain_min = self.gain_min.min(k);
        self.gain_max = self.gain_max.max(k);
        let abs = e.abs();
        if abs < 1.0 {
            self.within_1v += 1;
        }
        if self.settle_time.is_some() {
            if abs > self.peak_after {
                self.peak_after = abs;
                self.peak_after_time = Some(t);
            }
        } else if abs <= 1.0 || (self.samples > 0 && e.signum() != self.last_error.signum()) {
            // Within 1 V, or across zero since the last sample (it passed through the band).
            self.settle_time = Some(t);
        }
        self.last_error = e;
        self.samples += 1;
        self.vh_max = self.vh_max.max(vh);
        self.ih_max_abs = self.ih_max_abs.max(ih.abs());
        let il = k * ih;
        self.il_max = self.il_max.max(il);
        self.il_min = self.il_min.min(il);
    }
}
