//! The optimum that bounds a two-machine hybrid's controllers on a known cycle: dynamic
//! programming over the pack's state of charge and whether the engine runs (Bellman's
//! backward recursion; Sundström & Guzzella's DPM is the field's reference implementation).
//!
//! The trace is followed as a backward run follows it, so each step's demand at the ring is
//! known. Each step's controls are the candidates ECMS chooses among
//! ([`TwoMotor::candidates`]) at [`LEVELS`] power and torque levels; a candidate costs its fuel
//! over the step and an engine start's fuel where the engine was off. The state is the pack's
//! state of charge on a grid ([`Grid`]) and the engine's on or off; the pack steps by its own
//! formula ([`Pack::step`]) from each grid node (its RC pairs relaxed there), its room and the
//! auxiliaries it serves by the books' (`books::pack_room`). The cost-to-go between nodes is
//! interpolated linearly. The run must end at its starting state of charge or above (or at a
//! given one, to set the optimum beside a run that ended elsewhere): a
//! shortfall costs the fuel that would make it up at the equivalence factor's rate, ten times
//! over (a soft bound the recursion can interpolate).
//!
//! A forward pass then drives the cycle from the exact starting state, at each step taking
//! the control of least cost plus interpolated cost-to-go, and steps the pack exactly: its fuel
//! is the optimum reported. What DP leaves out against a run: the minimum engine on-time (the
//! optimum bounds a controller free of it), the engine's warm-up (a warm start), the grid's
//! resolution.

use super::TwoMotor;
use crate::chassis::kinematics::ChainConstants;
use crate::chassis::Chassis;
use crate::components::battery::StepConstants;
use crate::components::map_motor::Envelope;
use crate::error::{Error, Result};
use crate::powertrain::parallel::books::pack_room;
use crate::powertrain::parallel::PackRoom;
use crate::run::prepared::PreparedCycle;

/// The power and torque levels of the engine the recursion tries each step.
pub const LEVELS: usize = 16;

/// The most nodes a grid may have (the recursion keeps a cost-to-go for every step and node).
pub const MAX_NODES: usize = 20_001;

/// The state-of-charge grid: `nodes` evenly from `low` to `high`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// The lowest node's state of charge.
    pub low: f64,
    /// The highest node's.
    pub high: f64,
    /// How many nodes.
    pub nodes: usize,
}

/// The optimum on a cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// The fuel's energy, J.
    pub fuel_j: f64,
    /// Its mass, kg.
    pub fuel_kg: f64,
    /// The distance driven (the trace's), m.
    pub distance_m: f64,
    /// The state of charge at the start.
    pub soc_initial: f64,
    /// At the end.
    pub soc_final: f64,
    /// The engine's starts.
    pub engine_starts: usize,
}

/// One step's controls, worked out once: for each, whether the engine runs, its fuel power,
/// W, and the machines' DC side, W; driving controls do not depend on the state of charge
/// (their room is checked per node), a braking step's regeneration does (`braking`).
struct Stage {
    h: f64,
    constants: StepConstants,
    controls: Vec<(bool, f64, f64)>,
    braking: Option<(f64, f64)>,
}

impl TwoMotor {
    /// The optimum on `cycle` with the chassis `ch`, the state of charge on `grid`, ending at
    /// `soc_end` or above (`None`: where it starts); `Err` where the grid is not a grid or a
    /// step cannot be driven from any state.
    pub fn optimum(
        &self,
        ch: &Chassis,
        cycle: &PreparedCycle,
        grid: Grid,
        soc_end: Option<f64>,
    ) -> Result<Optimum> {
        let soc0 = self.soc_initial;
        let spans = grid.low <= soc0 && soc0 <= grid.high && grid.low < grid.high;
        if !((2..=MAX_NODES).contains(&grid.nodes) && 0.0 <= grid.low && grid.high <= 1.0 && spans)
        {
            return Err(Error::invalid(
                "optimum",
                "grid",
                format!("{grid:?}: expected 2 to {MAX_NODES} nodes, 0 ≤ low ≤ the starting SOC {soc0} ≤ high ≤ 1, low < high"),
            ));
        }
        let stages = self.stages(ch, cycle);
        let soc: Vec<f64> = (0..grid.nodes)
            .map(|i| grid.low + (grid.high - grid.low) * i as f64 / (grid.nodes - 1) as f64)
            .collect();
        // Fuel per joule of the pack's shortfall, tenfold.
        let pack = &self.battery;
        let e0 = pack
            .circuit(&mut pack.initial_state(soc0), &pack.constants(1.0))
            .e;
        let penalty = 10.0 * self.control.equivalence * pack.capacity_c * e0;
        let end = soc_end.unwrap_or(soc0);
        let last: Vec<[f64; 2]> = soc
            .iter()
            .map(|&s| [penalty * (end - s).max(0.0); 2])
            .collect();
        // The cost-to-go after each stage, the last first.
        let mut to_go: Vec<Vec<[f64; 2]>> = vec![last];
        for st in stages.iter().rev() {
            let next = to_go.last().map(Vec::as_slice).unwrap_or(&[]);
            let j: Vec<[f64; 2]> = soc
                .iter()
                .map(|&s| self.best(ch, st, s, (&soc, next)).map(|b| b.0))
                .collect();
            to_go.push(j);
        }
        to_go.reverse();
        // Forward from the exact start.
        let (mut s, mut on, mut fuel_j, mut starts) = (soc0, false, 0.0, 0);
        for (k, st) in stages.iter().enumerate() {
            let (cost, pick) = self.best(ch, st, s, (&soc, &to_go[k + 1]))[usize::from(on)];
            let Some((now_on, fuel_w, soc_next)) = pick.filter(|_| cost.is_finite()) else {
                return Err(Error::invalid(
                    "optimum",
                    cycle.name.as_str(),
                    format!("no control drives step {k} from SOC {s:.4}"),
                ));
            };
            starts += usize::from(now_on && !on);
            fuel_j += fuel_w * st.h
                + if now_on && !on {
                    self.control.start_fuel_j
                } else {
                    0.0
                };
            (s, on) = (soc_next, now_on);
        }
        Ok(Optimum {
            fuel_j,
            fuel_kg: self.fuel.kg_of_j(fuel_j),
            distance_m: cycle.distance_m,
            soc_initial: soc0,
            soc_final: s,
            engine_starts: starts,
        })
    }

    /// Each step's controls along the trace.
    fn stages(&self, ch: &Chassis, cycle: &PreparedCycle) -> Vec<Stage> {
        let chain = ChainConstants::new(ch, Envelope::unbounded());
        let free = PackRoom {
            discharge: f64::INFINITY,
            charge: f64::NEG_INFINITY,
        };
        cycle
            .steps
            .iter()
            .map(|s| {
                let vm = 0.5 * (s.v_start + s.v);
                let c = chain.chain(vm, (s.v - s.v_start) / s.h, s.sin, s.cos);
                let (w_r, t_r) = (c.k.motor_speed.max(0.0), c.torque);
                let mut controls = Vec::new();
                if t_r > 0.0 {
                    let mut take = |p: Option<super::Point>, on: bool| {
                        if let Some(p) = p.filter(|p| !p.beyond) {
                            controls.push((on, p.engine.fuel, p.dc));
                        }
                    };
                    self.candidates((1.0, free), (vm, w_r, t_r), LEVELS, &mut take);
                }
                Stage {
                    h: s.h,
                    constants: self.battery.constants(s.h),
                    controls,
                    braking: (t_r <= 0.0).then_some((w_r, t_r)),
                }
            })
            .collect()
    }

    /// The control of least cost plus cost-to-go (`next`, on the grid `soc`) at state of charge
    /// `s`, for the engine off and on before the step (indexed by it): its cost, and (the engine
    /// on, its fuel power, W, the state of charge after). The pack is looked up once for both.
    #[allow(clippy::type_complexity)]
    fn best(
        &self,
        ch: &Chassis,
        st: &Stage,
        s: f64,
        (soc, next): (&[f64], &[[f64; 2]]),
    ) -> [(f64, Option<(bool, f64, f64)>); 2] {
        let (pack, kc) = (&self.battery, &st.constants);
        let mut state = pack.initial_state(s);
        let (circuit, aux, room) = pack_room(pack, &mut state, kc, ch.aux_power_w);
        let mut best = [(f64::INFINITY, None); 2];
        let mut consider = |on: bool, fuel_w: f64, dc: f64| {
            if dc > room.discharge * (1.0 + 1e-12) || dc < room.charge * (1.0 + 1e-12) {
                return;
            }
            let mut after = state;
            pack.step(&mut after, kc, &circuit, dc + aux);
            let cost = fuel_w * st.h + interpolate(soc, next, after.soc, on);
            // A start's fuel where the engine was off.
            let start = if on { self.control.start_fuel_j } else { 0.0 };
            for (was_on, b) in best.iter_mut().enumerate() {
                let c = if was_on == 0 { cost + start } else { cost };
                if c < b.0 {
                    *b = (c, Some((on, fuel_w, after.soc)));
                }
            }
        };
        match st.braking {
            Some((w_r, t_r)) => {
                if let Some(p) = self.point((w_r, t_r), None, false, 1.0, room) {
                    consider(false, 0.0, p.dc);
                }
            }
            None => {
                for &(on, fuel_w, dc) in &st.controls {
                    consider(on, fuel_w, dc);
                }
            }
        }
        best
    }
}

/// The cost-to-go at state of charge `s` with the engine `on`, linear between the grid's
/// nodes and held at its ends' beyond them (plus the shortfall's slope below the lowest).
fn interpolate(soc: &[f64], j: &[[f64; 2]], s: f64, on: bool) -> f64 {
    let e = usize::from(on);
    let n = soc.len();
    if s <= soc[0] {
        return j[0][e] + (soc[0] - s) * 1e12;
    }
    if s >= soc[n - 1] {
        return j[n - 1][e];
    }
    let step = (soc[n - 1] - soc[0]) / (n - 1) as f64;
    let i = (((s - soc[0]) / step) as usize).min(n - 2);
    let f = (s - soc[i]) / step;
    j[i][e] + f * (j[i + 1][e] - j[i][e])
}
