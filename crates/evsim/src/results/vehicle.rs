//! What a vehicle run produces: per-step signals (structure of arrays) and a summary.

use serde::Serialize;

use crate::results::ledger::VehicleLedger;

/// A sample struct and its structure-of-arrays history, with CSV column names.
macro_rules! signals {
    ($sample:ident, $history:ident, $what:literal; $(#[$doc:meta] $field:ident: $column:literal,)*) => {
        #[doc = concat!("One recorded instant of ", $what, ".")]
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        pub struct $sample {
            $(#[$doc] pub $field: f64,)*
        }

        #[doc = concat!("Recorded signals of ", $what, ", one entry per recorded step.")]
        #[derive(Debug, Clone, PartialEq, Default)]
        pub struct $history {
            $(#[$doc] pub $field: Vec<f64>,)*
        }

        impl $history {
            /// An empty history with room for `n` samples.
            pub fn with_capacity(n: usize) -> Self {
                Self { $($field: Vec::with_capacity(n),)* }
            }

            /// Appends one instant.
            #[inline]
            pub fn push(&mut self, s: &$sample) {
                $(self.$field.push(s.$field);)*
            }

            /// The columns with their CSV header names (unit in each name), in file order.
            pub fn columns(&self) -> Vec<(&'static str, &[f64])> {
                vec![$(($column, &self.$field[..]),)*]
            }

            /// [`Self::columns`], the vectors moved out rather than borrowed.
            pub fn into_columns(self) -> Vec<(&'static str, Vec<f64>)> {
                vec![$(($column, self.$field),)*]
            }
        }
    };
}
pub(crate) use signals;

/// Recorded signals of a vehicle run: named columns, the unit in each name (`speed_kmh`), one
/// entry per recorded step. Which columns a run records is its powertrain's to say (the
/// chassis's first and last, see [`crate::powertrain`]); the first is always `time_s`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct History {
    names: &'static [&'static str],
    columns: Vec<Vec<f64>>,
}

impl History {
    /// An empty history of columns `names` with room for `n` samples each.
    pub fn with_capacity(names: &'static [&'static str], n: usize) -> Self {
        Self {
            names,
            columns: names.iter().map(|_| Vec::with_capacity(n)).collect(),
        }
    }

    /// The columns' names, in file order.
    pub fn names(&self) -> &'static [&'static str] {
        self.names
    }

    /// The column named `name`, if the run recorded one.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| *n == name)?;
        self.columns.get(i).map(Vec::as_slice)
    }

    /// The column named `name`, or nothing (for figures that draw what a run has).
    pub fn column_or_empty(&self, name: &str) -> &[f64] {
        self.column(name).unwrap_or_default()
    }

    /// The recorded times, s.
    pub fn time_s(&self) -> &[f64] {
        self.columns.first().map(Vec::as_slice).unwrap_or_default()
    }

    /// Column `i` (in the order of [`History::names`]), to extend.
    #[inline(always)]
    pub(crate) fn at_mut(&mut self, i: usize) -> &mut Vec<f64> {
        &mut self.columns[i]
    }

    /// Appends one instant: a value per column, in order.
    #[inline]
    pub fn push(&mut self, row: &[f64]) {
        for (c, &x) in self.columns.iter_mut().zip(row) {
            c.push(x);
        }
    }

    /// The columns with their CSV header names (unit in each name), in file order.
    pub fn columns(&self) -> Vec<(&'static str, &[f64])> {
        self.names
            .iter()
            .zip(&self.columns)
            .map(|(n, c)| (*n, c.as_slice()))
            .collect()
    }

    /// [`Self::columns`], the vectors moved out rather than borrowed.
    pub fn into_columns(self) -> Vec<(&'static str, Vec<f64>)> {
        self.names.iter().copied().zip(self.columns).collect()
    }

    /// Number of recorded samples.
    pub fn len(&self) -> usize {
        self.time_s().len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.time_s().is_empty()
    }
}

/// The columns a battery-electric run records, in file order.
pub const ELECTRIC_COLUMNS: &[&str] = &[
    // Time at the end of the step, s; the speed the cycle asks for and the speed achieved,
    // km/h; the shortfall, target minus achieved, km/h; the grade, percent.
    "time_s",
    "target_speed_kmh",
    "speed_kmh",
    "trace_shortfall_kmh",
    "grade_pct",
    // Tractive force at the wheels (mean over the step), N, and tractive power, W.
    "tractive_force_n",
    "wheel_power_w",
    // Motor speed, rpm; torque, N·m; efficiency (map motor) or shaft/electrical power ratio
    // (DC), 0 when idle; operating quadrant (the paper's Figure 2); electrical power, W.
    "motor_speed_rpm",
    "motor_torque_nm",
    "motor_efficiency",
    "quadrant",
    "motor_power_w",
    // Inverter DC-side power, W; battery terminal power (auxiliaries included), W; current, A;
    // terminal voltage (mean over the step), V; state of charge at the end of the step.
    "inverter_power_w",
    "battery_power_w",
    "battery_current_a",
    "battery_voltage_v",
    "soc",
    // Friction-brake power (dissipated, ≥ 0), W.
    "friction_brake_power_w",
];

/// Where each of [`ELECTRIC_COLUMNS`] sits.
#[allow(missing_docs)]
pub mod electric_column {
    pub const TIME: usize = 0;
    pub const TARGET_SPEED: usize = 1;
    pub const SPEED: usize = 2;
    pub const SHORTFALL: usize = 3;
    pub const GRADE: usize = 4;
    pub const FORCE: usize = 5;
    pub const WHEEL: usize = 6;
    pub const MOTOR_SPEED: usize = 7;
    pub const MOTOR_TORQUE: usize = 8;
    pub const MOTOR_EFFICIENCY: usize = 9;
    pub const QUADRANT: usize = 10;
    pub const MOTOR_POWER: usize = 11;
    pub const INVERTER_POWER: usize = 12;
    pub const BATTERY_POWER: usize = 13;
    pub const BATTERY_CURRENT: usize = 14;
    pub const BATTERY_VOLTAGE: usize = 15;
    pub const SOC: usize = 16;
    pub const FRICTION: usize = 17;
}

/// How often each limit bound during a run (counts of steps).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct LimitCounts {
    /// Traction limited by the motor's torque or power envelope or its top speed.
    pub motor: usize,
    /// Traction limited by the battery (power, current, voltage or SOC window).
    pub battery: usize,
    /// Traction limited by tyre grip on the driven wheels.
    pub grip: usize,
    /// Regeneration limited by the motor's regeneration envelope.
    pub regen_motor: usize,
    /// Regeneration limited by the battery's charge limits.
    pub regen_battery: usize,
}

/// Figures of a whole vehicle run (written as `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VehicleSummary {
    /// Vehicle name.
    pub vehicle: String,
    /// Cycle name.
    pub cycle: String,
    /// Simulated span, s.
    pub duration_s: f64,
    /// Distance driven, km.
    pub distance_km: f64,
    /// Distance the cycle asks for, km.
    pub target_distance_km: f64,
    /// Battery energy used (net chemical energy) per km driven, Wh/km.
    pub consumption_wh_per_km: f64,
    /// The same per mile, Wh/mi.
    pub consumption_wh_per_mi: f64,
    /// Wall (AC) energy per mile: battery energy ÷ charger efficiency, Wh/mi.
    pub consumption_wh_per_mi_wall: f64,
    /// Unadjusted miles per gallon equivalent, 33,705 Wh/gal ÷ wall Wh/mi.
    pub mpge_unadjusted: f64,
    /// Positive tractive energy at the wheels, Wh.
    pub wheel_energy_positive_wh: f64,
    /// Negative tractive energy at the wheels (braking demand), Wh.
    pub wheel_energy_negative_wh: f64,
    /// Energy out of the battery terminals, Wh.
    pub battery_terminal_out_wh: f64,
    /// Energy into the battery terminals while regenerating, Wh (negative).
    pub regen_energy_wh: f64,
    /// Energy dissipated by the friction brakes, Wh.
    pub friction_brake_energy_wh: f64,
    /// SOC at the start.
    pub soc_initial: f64,
    /// SOC at the end.
    pub soc_final: f64,
    /// Usable battery energy (open circuit, SOC window), kWh.
    pub usable_energy_kwh: f64,
    /// Range at this cycle's consumption: usable energy ÷ Wh/km, km.
    pub range_km: f64,
    /// Largest shortfall against the trace, km/h.
    pub trace_miss_max_kmh: f64,
    /// Time more than 0.1 km/h behind the trace, s.
    pub trace_miss_seconds: f64,
    /// Auxiliary energy the pack could not serve (at the bottom of its window), Wh.
    pub aux_unserved_wh: f64,
    /// Steps on which each limit bound.
    pub limited_steps: LimitCounts,
    /// Highest battery current (discharging), A.
    pub battery_current_max_a: f64,
    /// Lowest battery current (most negative: charging), A.
    pub battery_current_min_a: f64,
    /// Highest battery terminal voltage, V.
    pub battery_voltage_max_v: f64,
    /// Lowest battery terminal voltage, V.
    pub battery_voltage_min_v: f64,
    /// Energy by mechanism.
    pub ledger: VehicleLedger,
    /// On the FTP-75, the wall energy weighted as the EPA weights its bags (see `run::ftp`),
    /// Wh/mi.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ftp_weighted_wh_per_mi_wall: Option<f64>,
    /// On the FTP-75, each bag's net energy out of the stores, J, and distance, m (not written:
    /// a drive's summary reports them in its own terms).
    #[serde(skip)]
    pub ftp_bags: Option<[(f64, f64); 3]>,
    /// A conventional drive's fuel: mass, volume, economy, CO2, gears.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fuel: Option<crate::powertrain::conventional::results::FuelSummary>,
    /// A hybrid's engine starts, modes and the pack's net energy as J1711 judges it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hybrid: Option<crate::powertrain::parallel::results::HybridSummary>,
    /// A run at an ambient temperature: its temperatures and heat books.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thermal: Option<Box<crate::thermal::ThermalSummary>>,
    /// What made the run (set by whoever starts it: the command line, the Python binding);
    /// written last in `summary.json`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Box<super::inputs::Inputs>>,
}

impl VehicleSummary {
    /// The fuel economy (mpg) and CO2 (g/mi) as a test reports them: a hybrid's corrected to no
    /// net change of its pack's energy (SAE J1711), another engine vehicle's as run; `None`
    /// without fuel.
    pub fn test_fuel_economy(&self) -> Option<(f64, f64)> {
        let f = self.fuel.as_ref()?;
        Some(
            match self.hybrid.as_ref().and_then(|h| h.correction.as_ref()) {
                Some(c) => (c.fuel_economy_mpg, c.co2_g_per_mi),
                None => (f.fuel_economy_mpg, f.co2_g_per_mi),
            },
        )
    }
}

/// A forward run's `summary.json`: `mode`, the backward run's figures, the trace error and the
/// EPA tolerance report (and the DC drive's figures, for the paper's DC machine).
#[derive(Debug, Clone, Serialize)]
pub struct ForwardSummary<'a> {
    /// Always `"forward"`.
    pub mode: &'static str,
    /// The figures a backward run reports.
    #[serde(flatten)]
    pub summary: &'a VehicleSummary,
    /// Largest |achieved − trace| at the cycle's sample times, km/h.
    pub trace_error_max_kmh: f64,
    /// Root mean square of achieved − trace at the cycle's sample times, km/h.
    pub trace_error_rms_kmh: f64,
    /// The EPA tolerance check.
    pub epa_tolerance: &'a crate::cycle::tolerance::ToleranceReport,
    /// The DC drive train's figures, for a vehicle with the paper's DC machine.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dc_drive: Option<&'a crate::powertrain::dc::results::DcDriveSummary>,
}

impl<'a> ForwardSummary<'a> {
    /// The summary of a forward run: its figures and how it followed the trace.
    pub fn of(summary: &'a VehicleSummary, forward: &'a crate::results::ForwardFigures) -> Self {
        Self {
            mode: "forward",
            summary,
            trace_error_max_kmh: forward.trace_error_max_kmh,
            trace_error_rms_kmh: forward.trace_error_rms_kmh,
            epa_tolerance: &forward.tolerance,
            dc_drive: forward.dc_summary.as_ref(),
        }
    }
}
