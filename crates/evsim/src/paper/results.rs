//! What a paper-model run produces: the five signal groups of the paper over time, and a summary.

use serde::Serialize;

use crate::keys::schema::section;
use crate::paper::ledger::PaperLedger;

/// The numeric columns' accessors, from one list of fields (each column is named after its field).
macro_rules! paper_columns {
    ($($field:ident),*) => {
        /// The numeric columns with their CSV header names (unit in each name), in file order.
        pub fn columns(&self) -> [(&'static str, &[f64]); 12] {
            [$((stringify!($field), &self.$field[..])),*]
        }

        /// [`Self::columns`] and the quadrant column, the vectors moved out rather than
        /// borrowed.
        pub fn into_columns(self) -> ([(&'static str, Vec<f64>); 12], Vec<u8>) {
            ([$((stringify!($field), self.$field)),*], self.quadrant)
        }
    };
}

/// The paper's five simulation points, one entry per recorded step (structure of arrays).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PaperHistory {
    /// Time, s.
    pub time_s: Vec<f64>,
    /// (1) Motor shaft ("road") speed ω, rad/s.
    pub speed_rad_s: Vec<f64>,
    /// (1) Shaft torque T, N·m.
    pub torque_nm: Vec<f64>,
    /// (1) Shaft power T·ω, W.
    pub road_power_w: Vec<f64>,
    /// (2) Motor voltage V_H, V.
    pub motor_voltage_v: Vec<f64>,
    /// (2) Motor current I_H, A.
    pub motor_current_a: Vec<f64>,
    /// (2) Motor electrical power V_H·I_H, W.
    pub motor_power_w: Vec<f64>,
    /// (3) Battery terminal voltage V_L, V.
    pub battery_voltage_v: Vec<f64>,
    /// (3) Battery current I_L (positive discharging), A.
    pub battery_current_a: Vec<f64>,
    /// (3) Battery power V_L·I_L, W.
    pub battery_power_w: Vec<f64>,
    /// (4) Battery error B_err = E_B(calculated) − E_B, V.
    pub battery_error_v: Vec<f64>,
    /// (5) Controller gain K.
    pub gain: Vec<f64>,
    /// Operating quadrant (paper's Figure 2), 0 at rest.
    pub quadrant: Vec<u8>,
}

/// One recorded instant, as pushed into a [`PaperHistory`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperSample {
    /// Time, s.
    pub time_s: f64,
    /// ω, rad/s.
    pub speed_rad_s: f64,
    /// T, N·m.
    pub torque_nm: f64,
    /// V_H, V.
    pub motor_voltage_v: f64,
    /// I_H, A.
    pub motor_current_a: f64,
    /// V_L, V.
    pub battery_voltage_v: f64,
    /// I_L, A.
    pub battery_current_a: f64,
    /// B_err, V.
    pub battery_error_v: f64,
    /// K.
    pub gain: f64,
}

impl PaperHistory {
    /// An empty history with room for `n` samples.
    pub fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            time_s: v(),
            speed_rad_s: v(),
            torque_nm: v(),
            road_power_w: v(),
            motor_voltage_v: v(),
            motor_current_a: v(),
            motor_power_w: v(),
            battery_voltage_v: v(),
            battery_current_a: v(),
            battery_power_w: v(),
            battery_error_v: v(),
            gain: v(),
            quadrant: Vec::with_capacity(n),
        }
    }

    /// Number of recorded samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Appends one instant.
    pub fn push(&mut self, s: &PaperSample) {
        self.time_s.push(s.time_s);
        self.speed_rad_s.push(s.speed_rad_s);
        self.torque_nm.push(s.torque_nm);
        self.road_power_w.push(s.torque_nm * s.speed_rad_s);
        self.motor_voltage_v.push(s.motor_voltage_v);
        self.motor_current_a.push(s.motor_current_a);
        self.motor_power_w
            .push(s.motor_voltage_v * s.motor_current_a);
        self.battery_voltage_v.push(s.battery_voltage_v);
        self.battery_current_a.push(s.battery_current_a);
        self.battery_power_w
            .push(s.battery_voltage_v * s.battery_current_a);
        self.battery_error_v.push(s.battery_error_v);
        self.gain.push(s.gain);
        self.quadrant
            .push(crate::quadrant::quadrant(s.speed_rad_s, s.torque_nm));
    }

    paper_columns!(
        time_s,
        speed_rad_s,
        torque_nm,
        road_power_w,
        motor_voltage_v,
        motor_current_a,
        motor_power_w,
        battery_voltage_v,
        battery_current_a,
        battery_power_w,
        battery_error_v,
        gain
    );
}

/// Figures of a whole paper-model run (written as `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperSummary {
    /// Simulated span, s.
    pub duration_s: f64,
    /// Number of time steps.
    pub steps: usize,
    /// Step length, s.
    pub time_step_s: f64,
    /// Battery energy while motoring (battery power > 0), Wh.
    pub motoring_energy_wh: f64,
    /// Battery energy while regenerating (battery power < 0), Wh (negative).
    pub regen_energy_wh: f64,
    /// Sum of the two, Wh.
    pub net_energy_wh: f64,
    /// Smallest gain K.
    pub gain_min: f64,
    /// Largest gain K.
    pub gain_max: f64,
    /// Battery error at the first instant, V.
    pub battery_error_initial_v: f64,
    /// First time the battery error is within 1 V of zero (a sample inside ±1 V, or a change of
    /// sign between two samples, which passes through the band), s; null if never.
    pub battery_error_settle_time_s: Option<f64>,
    /// Largest |B_err| after the error first comes within 1 V of zero, V.
    pub battery_error_peak_after_start_v: f64,
    /// Time of that peak, s.
    pub battery_error_peak_after_start_time_s: Option<f64>,
    /// Fraction of the recorded instants (every step) at which |B_err| < 1 V.
    pub battery_error_within_1v_fraction: f64,
    /// Largest motor voltage V_H, V.
    pub motor_voltage_max_v: f64,
    /// Largest motor current magnitude |I_H|, A.
    pub motor_current_max_abs_a: f64,
    /// Largest battery current (discharge), A.
    pub battery_current_max_a: f64,
    /// Smallest battery current (most negative: charge), A.
    pub battery_current_min_a: f64,
    /// Time spent at rest and in each of the paper's four quadrants, counted over the steps'
    /// end points, s.
    pub quadrant_time_s: QuadrantTimes,
    /// Energy by mechanism and its closure.
    pub ledger: PaperLedger,
    /// Closure of the ledger, relative to the battery's gross throughput.
    pub ledger_closure_relative_error: f64,
    /// The figures the scenario's `[reference]` gives (a publication's, a measurement's),
    /// beside which `evsim run` and `evsim compare` show the run's.
    #[serde(skip_serializing_if = "PaperReference::is_empty")]
    pub reference: PaperReference,
    /// What made the run (set by whoever starts it: the command line, the Python binding);
    /// written last in `summary.json`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Box<crate::results::Inputs>>,
}

section! {
    /// A paper scenario's reference figures (its `[reference]` section): any of the summary's
    /// figures, by the same names, and where they come from.
    #[derive(Debug, Clone, Default, PartialEq)]
    pub struct PaperReference, defaults PaperReferenceDefaults {
        /// Where the figures come from.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub source: String => (optional "none") ["", "text", None, "where the reference figures come from ([reference]: figures shown beside the run's by `evsim run` and `evsim compare`)", Commented("\"the paper's text\"")];
        /// See [`PaperSummary::motoring_energy_wh`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub motoring_energy_wh: f64 => (optional "none") ["Wh", "finite", None, "reference: battery energy while motoring", Commented("745.0")];
        /// See [`PaperSummary::regen_energy_wh`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub regen_energy_wh: f64 => (optional "none") ["Wh", "finite", None, "reference: battery energy while regenerating (negative)", Commented("-413.0")];
        /// See [`PaperSummary::net_energy_wh`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub net_energy_wh: f64 => (optional "none") ["Wh", "finite", None, "reference: the sum of the two", Omitted];
        /// See [`PaperSummary::gain_min`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub gain_min: f64 => (optional "none") ["", "finite", None, "reference: smallest gain K", Omitted];
        /// See [`PaperSummary::gain_max`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub gain_max: f64 => (optional "none") ["", "finite", None, "reference: largest gain K", Commented("2.93")];
        /// See [`PaperSummary::battery_error_initial_v`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub battery_error_initial_v: f64 => (optional "none") ["V", "finite", None, "reference: battery error at the start", Omitted];
        /// See [`PaperSummary::battery_error_settle_time_s`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub battery_error_settle_time_s: f64 => (optional "none") ["s", "finite", None, "reference: first time the error is within 1 V", Omitted];
        /// See [`PaperSummary::battery_error_peak_after_start_v`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub battery_error_peak_after_start_v: f64 => (optional "none") ["V", "finite", None, "reference: largest |error| after it first comes within 1 V", Omitted];
        /// See [`PaperSummary::battery_error_within_1v_fraction`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub battery_error_within_1v_fraction: f64 => (optional "none") ["", "finite", None, "reference: fraction of the time within 1 V", Omitted];
        /// See [`PaperSummary::motor_voltage_max_v`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub motor_voltage_max_v: f64 => (optional "none") ["V", "finite", None, "reference: largest motor voltage", Omitted];
        /// See [`PaperSummary::motor_current_max_abs_a`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub motor_current_max_abs_a: f64 => (optional "none") ["A", "finite", None, "reference: largest motor current magnitude", Omitted];
        /// See [`PaperSummary::battery_current_max_a`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub battery_current_max_a: f64 => (optional "none") ["A", "finite", None, "reference: largest battery current", Omitted];
        /// See [`PaperSummary::battery_current_min_a`].
        #[serde(skip_serializing_if = "Option::is_none")]
        pub battery_current_min_a: f64 => (optional "none") ["A", "finite", None, "reference: smallest battery current (charge)", Omitted];
    }
}

impl PaperReference {
    /// The figures given, by summary key, in the summary's order.
    pub fn values(&self) -> Vec<(&'static str, f64)> {
        [
            ("motoring_energy_wh", self.motoring_energy_wh),
            ("regen_energy_wh", self.regen_energy_wh),
            ("net_energy_wh", self.net_energy_wh),
            ("gain_min", self.gain_min),
            ("gain_max", self.gain_max),
            ("battery_error_initial_v", self.battery_error_initial_v),
            (
                "battery_error_settle_time_s",
                self.battery_error_settle_time_s,
            ),
            (
                "battery_error_peak_after_start_v",
                self.battery_error_peak_after_start_v,
            ),
            (
                "battery_error_within_1v_fraction",
                self.battery_error_within_1v_fraction,
            ),
            ("motor_voltage_max_v", self.motor_voltage_max_v),
            ("motor_current_max_abs_a", self.motor_current_max_abs_a),
            ("battery_current_max_a", self.battery_current_max_a),
            ("battery_current_min_a", self.battery_current_min_a),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| (k, v)))
        .collect()
    }

    /// The value given for `key`.
    pub fn get(&self, key: &str) -> Option<f64> {
        self.values()
            .into_iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v)
    }

    /// True when it gives no figure (and is left out of `summary.json`).
    pub fn is_empty(&self) -> bool {
        self.values().is_empty()
    }

    /// The first figure that is not finite, as an error naming its key.
    pub fn check(&self, origin: &str) -> crate::Result<()> {
        match self.values().into_iter().find(|(_, v)| !v.is_finite()) {
            Some((k, v)) => Err(crate::Error::invalid(
                origin,
                &format!("reference.{k}"),
                format!("found {v}, expected a finite number"),
            )),
            None => Ok(()),
        }
    }
}

/// Time spent at rest and in each operating quadrant of the paper's Figure 2, s.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct QuadrantTimes {
    /// Neither turning nor loaded.
    pub rest: f64,
    /// Q1: speed > 0, torque > 0.
    pub q1_forward_motoring: f64,
    /// Q2: speed < 0, torque > 0.
    pub q2_reverse_braking: f64,
    /// Q3: speed < 0, torque < 0.
    pub q3_reverse_motoring: f64,
    /// Q4: speed > 0, torque < 0.
    pub q4_forward_braking: f64,
}

impl QuadrantTimes {
    /// From the time in quadrant 0 (rest), 1, 2, 3 and 4, s.
    pub fn from_array(t: [f64; 5]) -> Self {
        QuadrantTimes {
            rest: t[0],
            q1_forward_motoring: t[1],
            q2_reverse_braking: t[2],
            q3_reverse_motoring: t[3],
            q4_forward_braking: t[4],
        }
    }
}
