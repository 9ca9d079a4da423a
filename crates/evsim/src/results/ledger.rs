//! A vehicle run's energy by mechanism: a line a mechanism, each powertrain's own, closed from
//! the run's sums in joules.

use serde::Serialize;

/// Joules per watt-hour.
pub const J_PER_WH: f64 = 3600.0;

/// Running sums of a vehicle run, in joules (signed as in [`VehicleLedger`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VehicleAccumulator {
    /// Aerodynamic drag.
    pub aero_j: f64,
    /// Rolling resistance.
    pub rolling_j: f64,
    /// Work against grade (negative downhill).
    pub grade_j: f64,
    /// Change of kinetic energy, rotating parts included.
    pub kinetic_j: f64,
    /// Driveline loss.
    pub driveline_j: f64,
    /// Motor loss (copper loss for the DC machine).
    pub motor_j: f64,
    /// Change of the energy stored in the DC machine's inductance.
    pub motor_magnetic_j: f64,
    /// Inverter or controller loss.
    pub inverter_j: f64,
    /// Auxiliary load.
    pub aux_j: f64,
    /// Friction-brake dissipation.
    pub friction_brake_j: f64,
    /// Battery R0 loss.
    pub battery_r0_j: f64,
    /// Battery RC-resistor loss.
    pub battery_rc_j: f64,
    /// Change of the energy in the battery's RC capacitors.
    pub battery_rc_stored_j: f64,
    /// Chemical energy released while discharging.
    pub battery_chemical_out_j: f64,
    /// Chemical energy stored while charging (negative).
    pub battery_chemical_in_j: f64,
}

/// One line of a vehicle ledger: its key in `summary.json` (`aero_wh`), its label in tables and
/// charts, and its energy, Wh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LedgerLine {
    /// The key in `summary.json`'s `ledger`.
    pub key: &'static str,
    /// The label in tables and charts.
    pub label: &'static str,
    /// The energy, Wh.
    pub wh: f64,
    /// Whether it is a store's energy (a source: the battery's chemical energy out and in, a
    /// tank's fuel) rather than where energy went.
    pub source: bool,
}

/// Energy by mechanism for a vehicle run, Wh, a line each, in the order the powertrain gives
/// them (sinks first, then the stores' energies). Kinetic and grade terms are negative when
/// they give energy back; a store's energy in is negative. The closure is worked out from the
/// run's sums in joules, before they become lines ([`VehicleLedger::closure`]).
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleLedger {
    lines: Vec<LedgerLine>,
    /// |sources − sinks| ÷ the sum of all terms' magnitudes.
    pub closure_relative_error: f64,
}

/// A ledger line as its builder gives it: key, label, J.
pub type Line = (&'static str, &'static str, f64);

impl Serialize for VehicleLedger {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.lines.len() + 1))?;
        for l in &self.lines {
            m.serialize_entry(l.key, &l.wh)?;
        }
        m.serialize_entry("closure_relative_error", &self.closure_relative_error)?;
        m.end()
    }
}

impl VehicleLedger {
    /// A ledger of `sinks` and then `sources`, each (key, label, J), that closes to
    /// `closure_relative_error`.
    pub fn new(sinks: &[Line], sources: &[Line], closure_relative_error: f64) -> Self {
        let line = |source: bool| {
            move |&(key, label, j): &Line| LedgerLine {
                key,
                label,
                wh: j / J_PER_WH,
                source,
            }
        };
        Self {
            lines: sinks
                .iter()
                .map(line(false))
                .chain(sources.iter().map(line(true)))
                .collect(),
            closure_relative_error,
        }
    }

    /// How far `sources` (J: each store's net energy out, by its parts, in and out) and `sinks`
    /// (J: every mechanism) are from closing: `|Σ sources − Σ sinks|` over the sum of all
    /// terms' magnitudes (the absolute residual when every term is 0).
    pub fn closure(sources: &[f64], sinks: &[f64]) -> f64 {
        let scale = sources
            .iter()
            .fold(sinks.iter().map(|v| v.abs()).sum::<f64>(), |a, v| {
                a + v.abs()
            });
        let residual = sources.iter().sum::<f64>() - sinks.iter().sum::<f64>();
        if scale > 0.0 {
            residual.abs() / scale
        } else {
            residual.abs()
        }
    }

    /// The lines, in order.
    pub fn lines(&self) -> &[LedgerLine] {
        &self.lines
    }

    /// The energy of the line `key` (`aux_wh`), Wh, if the ledger has it.
    pub fn wh(&self, key: &str) -> Option<f64> {
        self.lines.iter().find(|l| l.key == key).map(|l| l.wh)
    }

    /// Takes `wh` out of line `key` (nothing where the ledger has no such line).
    pub fn take(&mut self, key: &str, wh: f64) {
        if let Some(l) = self.lines.iter_mut().find(|l| l.key == key) {
            l.wh -= wh;
        }
    }

    /// Inserts the line `key` (`label`, `wh`) right after line `after` (at the end where the
    /// ledger has no such line). A thermal run gives the HVAC's share of the auxiliaries lines
    /// of their own.
    pub fn insert_after(&mut self, after: &str, key: &'static str, label: &'static str, wh: f64) {
        let at = self
            .lines
            .iter()
            .position(|l| l.key == after)
            .map_or(self.lines.len(), |i| i + 1);
        let source = false;
        self.lines.insert(
            at,
            LedgerLine {
                key,
                label,
                wh,
                source,
            },
        );
    }

    /// Removes the line `key`, returning it (`None` where the ledger has no such line).
    pub fn remove(&mut self, key: &str) -> Option<LedgerLine> {
        let i = self.lines.iter().position(|l| l.key == key)?;
        Some(self.lines.remove(i))
    }

    /// The terms as (label, Wh) pairs, in order, for tables and bar charts.
    pub fn terms(&self) -> Vec<(&'static str, f64)> {
        self.lines.iter().map(|l| (l.label, l.wh)).collect()
    }
}

impl VehicleAccumulator {
    /// The battery-electric drive's ledger: the chassis's lines, the motor's, the inverter's,
    /// the auxiliaries', the friction brakes', the battery's losses and its chemical energy.
    pub fn ledger(&self) -> VehicleLedger {
        let a = self;
        let sinks = [
            a.aero_j,
            a.rolling_j,
            a.grade_j,
            a.kinetic_j,
            a.driveline_j,
            a.motor_j,
            a.motor_magnetic_j,
            a.inverter_j,
            a.aux_j,
            a.friction_brake_j,
            a.battery_r0_j,
            a.battery_rc_j,
            a.battery_rc_stored_j,
        ];
        let closure =
            VehicleLedger::closure(&[a.battery_chemical_out_j, a.battery_chemical_in_j], &sinks);
        VehicleLedger::new(
            &[
                ("aero_wh", "aerodynamic", a.aero_j),
                ("rolling_wh", "rolling", a.rolling_j),
                ("grade_wh", "grade", a.grade_j),
                ("kinetic_wh", "kinetic (net)", a.kinetic_j),
                ("driveline_wh", "driveline", a.driveline_j),
                ("motor_wh", "motor", a.motor_j),
                ("motor_magnetic_wh", "motor inductance", a.motor_magnetic_j),
                ("inverter_wh", "inverter", a.inverter_j),
                ("aux_wh", "auxiliaries", a.aux_j),
                ("friction_brake_wh", "friction brakes", a.friction_brake_j),
                (
                    "battery_resistive_wh",
                    "battery resistance",
                    a.battery_r0_j + a.battery_rc_j,
                ),
                (
                    "battery_rc_stored_wh",
                    "battery RC stored",
                    a.battery_rc_stored_j,
                ),
            ],
            &[
                ("battery_out_wh", "battery out", a.battery_chemical_out_j),
                ("battery_in_wh", "battery in", a.battery_chemical_in_j),
            ],
            closure,
        )
    }
}
