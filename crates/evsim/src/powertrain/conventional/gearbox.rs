//! The gearbox: stepped ratios, an efficiency, a launch clutch (or an unlocked converter) that
//! slips below the speed at which first gear turns the engine at idle, and the shift schedule.
//!
//! The schedule is an economy schedule: of the gears that turn the engine at least
//! `min_speed` (the lugging limit; first gear always qualifies) and leave it a reserve of its
//! full-load torque (`torque_reserve`), the one that burns least. The present gear is kept
//! while it qualifies and burns at most `hysteresis` more than the best (of equal fuel, the
//! highest), so that a step's
//! small change of speed or load does not shift back and forth. Where no gear qualifies, the
//! lowest gear that delivers.
/// A gearbox's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Gearbox {
    /// Its kind (`transmission.kind`).
    pub kind: &'static str,
    /// Ratios, first gear first (engine speed over the final drive's input speed), falling.
    pub ratios: Vec<f64>,
    /// Power out over power in, in every gear, either way.
    pub efficiency: f64,
    /// The lowest engine speed the schedule takes a gear at above first, rad/s.
    pub min_speed: f64,
    /// The share of the full-load torque a gear must leave in reserve to be taken.
    pub torque_reserve: f64,
    /// How much more fuel (a fraction) the present gear may burn than the best and be kept.
    pub hysteresis: f64,
    /// A torque converter between the engine and the gears (an automatic's, a CVT's).
    pub converter: Option<super::converter::Converter>,
}

/// Radians a second per rpm.
const RPM: f64 = std::f64::consts::PI / 30.0;

/// The default torque reserve.
pub const TORQUE_RESERVE: f64 = 0.2;
/// The default hysteresis.
pub const HYSTERESIS: f64 = 0.03;

/// A gear as the schedule sees it: its engine speed, rad/s, its load fraction (brake torque
/// over the most there), its fuel power, W, and what the caller carries with it (its operating
/// point); `None` where it cannot deliver.
pub type Candidate<P = ()> = Option<(f64, f64, f64, P)>;

/// The most gears a file may give (a CVT's range is taken at [`CVT_STEPS`] ratios).
pub const MAX_GEARS: usize = 32;

impl Gearbox {
    /// The gears, as indices into `ratios`.
    pub fn gears(&self) -> std::ops::Range<usize> {
        0..self.ratios.len()
    }

    /// The gearbox's input torque (engine side) for output torque `out` (N·m) in gear `g`: more
    /// than `out / ratio` driving, less braking.
    pub fn input_torque(&self, g: usize, out: f64) -> f64 {
        let r = self.ratios[g];
        if out >= 0.0 {
            out / (r * self.efficiency)
        } else {
            out * self.efficiency / r
        }
    }

    /// The output torque for input torque `input` in gear `g` (the inverse of
    /// [`Gearbox::input_torque`]).
    pub fn output_torque(&self, g: usize, input: f64) -> f64 {
        let r = self.ratios[g];
        if input >= 0.0 {
            input * r * self.efficiency
        } else {
            input * r / self.efficiency
        }
    }

    /// The gear for a step from gear `present` whose output turns at `w_out` (rad/s), the
    /// engine at least at `idle`, and what `gear` carried with it (`None`: no gear delivers);
    /// `gear(g)` tells each gear's candidate (see the module's description), each worked out at
    /// most once. A gear that turns the engine below the lugging limit is passed over before its
    /// candidate is worked out; so are the gears below one whose `bound` (a lower bound of its
    /// fuel power that rises as the gears fall: see [`Conventional::fuel_bound`]) is above the
    /// least fuel found so far with the hysteresis on it, which neither could beat nor be kept.
    ///
    /// [`Conventional::fuel_bound`]: super::Conventional::fuel_bound
    pub fn choose<P: Copy>(
        &self,
        present: usize,
        (w_out, idle): (f64, f64),
        bound: impl Fn(usize) -> f64,
        gear: impl Fn(usize) -> Candidate<P>,
    ) -> (usize, Option<P>) {
        let lugs = |g: usize| g > 0 && (w_out * self.ratios[g]).max(idle) < self.min_speed;
        let qualifies = |g: usize, c: Candidate<P>| {
            c.filter(|&(speed, load, _, _)| {
                (g == 0 || speed >= self.min_speed) && load <= 1.0 - self.torque_reserve
            })
        };
        // The highest gear of equal fuel (braking with the fuel cut off, every gear burns none);
        // the present gear's candidate as it passes.
        let mut best: Option<(usize, f64, P)> = None;
        let mut kept: Candidate<P> = None;
        for g in self.gears().rev() {
            if lugs(g) {
                continue;
            }
            if best.is_some_and(|(_, f, _)| bound(g) > f * (1.0 + self.hysteresis)) {
                break;
            }
            let c = qualifies(g, gear(g));
            if g == present {
                kept = c;
            }
            if let Some((_, _, fuel, p)) = c {
                if best.is_none_or(|(_, f, _)| fuel < f) {
                    best = Some((g, fuel, p));
                }
            }
        }
        match (best, kept) {
            (Some((g, fuel, _)), Some((_, _, f, p)))
                if present != g && f <= fuel * (1.0 + self.hysteresis) =>
            {
                (present, Some(p))
            }
            (Some((g, _, p)), _) => (g, Some(p)),
            // No gear qualifies (a rare step): the lowest that delivers, worked out again.
            (None, _) => self
                .gears()
                .find_map(|g| gear(g).map(|c| (g, Some(c.3))))
                .unwrap_or((0, None)),
        }
    }
}

/// A kind of gearbox: its name in a file, whether its ratio is continuous, its default
/// efficiency and its lugging limit over the engine's idle speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kind {
    /// Its name (`transmission.kind`).
    pub name: &'static str,
    /// A CVT's.
    pub continuous: bool,
    /// The default efficiency.
    pub efficiency: f64,
    /// The default lugging limit over idle.
    pub lugging: f64,
    /// Whether it has a torque converter by default.
    pub converter: bool,
}

/// The kinds. Efficiencies are typical mid-load figures (a planetary automatic 0.92 to 0.96
/// with its pump, a dual clutch's wet or dry clutches and gears 0.95 to 0.97, a manual's
/// gears 0.96 to 0.98, a steel-belt CVT's 0.86 to 0.92 with its pump: Kluger and Long, SAE
/// 1999-01-1259, "An Overview of Current Automatic, Manual and Continuously Variable
/// Transmission Efficiencies"); a manual's lugging limit is higher because an EPA test shifts
/// a manual at the maker's recommended shift speeds, not at the economy schedule's.
pub const KINDS: [Kind; 5] = [
    Kind {
        name: "automatic",
        continuous: false,
        efficiency: 0.95,
        lugging: 1.6,
        converter: true,
    },
    Kind {
        name: "dual_clutch",
        continuous: false,
        efficiency: 0.96,
        lugging: 1.6,
        converter: false,
    },
    Kind {
        name: "automated_manual",
        continuous: false,
        efficiency: 0.96,
        lugging: 1.6,
        converter: false,
    },
    Kind {
        name: "manual",
        continuous: false,
        efficiency: 0.97,
        lugging: 2.4,
        converter: false,
    },
    Kind {
        name: "cvt",
        continuous: true,
        efficiency: 0.90,
        lugging: 1.6,
        converter: true,
    },
];

/// The ratios a CVT's range is taken at (the schedule's candidates).
pub const CVT_STEPS: usize = 24;

impl Kind {
    /// The kind of this name.
    pub fn named(name: &str) -> Option<Kind> {
        KINDS.iter().copied().find(|k| k.name == name)
    }
}

/// rpm in rad/s.
pub fn rad_s(rpm: f64) -> f64 {
    rpm * RPM
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gearbox() -> Gearbox {
        Gearbox {
            kind: "automatic",
            ratios: vec![4.0, 2.5, 1.6, 1.2, 1.0, 0.8],
            efficiency: 0.95,
            min_speed: rad_s(1100.0),
            torque_reserve: TORQUE_RESERVE,
            hysteresis: HYSTERESIS,
            converter: None,
        }
    }

    /// Torque through the gearbox by hand: in third (1.6) 100 N·m out takes 100/(1.6·0.95) =
    /// 65.789 N·m in; braking, −100 N·m out gives −100·0.95/1.6 = −59.375 N·m in; and back.
    #[test]
    fn torque_through_a_gear() {
        let g = gearbox();
        assert!((g.input_torque(2, 100.0) - 65.789_473_684).abs() < 1e-9);
        assert!((g.input_torque(2, -100.0) + 59.375).abs() < 1e-12);
        for t in [100.0, -100.0] {
            assert!((g.output_torque(2, g.input_torque(2, t)) - t).abs() < 1e-12);
        }
    }

    /// Output at 1,000 rpm: the gears turn the engine at 4,000, 2,500, 1,600, 1,200, 1,000 and
    /// 800 rpm. Fuel falling with speed, loads rising as the speed falls.
    fn at_1000_rpm(g: usize) -> Candidate {
        let rpm = [4000.0, 2500.0, 1600.0, 1200.0, 1000.0, 800.0][g];
        let load = [0.1, 0.2, 0.4, 0.6, 0.75, 0.95][g];
        let fuel = [30e3, 25e3, 21e3, 20e3, 19.9e3, 19e3][g];
        Some((rad_s(rpm), load, fuel, ()))
    }

    /// The gear `choose` takes, each candidate worked out at most twice (counted: once where a
    /// gear qualifies, again only where none does).
    fn gear_of(
        g: &Gearbox,
        present: usize,
        w: f64,
        idle: f64,
        c: impl Fn(usize) -> Candidate,
    ) -> usize {
        let calls = std::cell::Cell::new([0u8; MAX_GEARS]);
        let count = |k: usize| {
            let mut n = calls.get();
            n[k] += 1;
            calls.set(n);
            c(k)
        };
        let (chosen, _) = g.choose(present, (w, idle), |_| 0.0, count);
        assert!(calls.get().iter().all(|&n| n <= 2), "{:?}", calls.get());
        // With each gear's own fuel as its bound (the tightest there is), the same gear.
        let tight = |k: usize| c(k).map_or(0.0, |x| x.2);
        assert_eq!(g.choose(present, (w, idle), tight, &c).0, chosen);
        chosen
    }

    /// The least fuel among the gears above the lugging limit with a fifth of their torque in
    /// reserve; the present gear kept within 3 % of it; the lowest gear that delivers where none
    /// qualifies.
    #[test]
    fn the_economy_schedule() {
        let g = gearbox();
        let w = rad_s(1000.0);
        // Fifth (1,000 rpm) is below 1,100 and sixth has no reserve: fourth, the least fuel of
        // the rest.
        assert_eq!(gear_of(&g, 0, w, 0.0, at_1000_rpm), 3);
        // From third (21 kW, 5 % more than fourth's 20): fourth.
        assert_eq!(gear_of(&g, 2, w, 0.0, at_1000_rpm), 3);
        // Fourth's fuel 2 % below third's: third kept.
        let close = |k: usize| {
            at_1000_rpm(k).map(|(w, l, f, _)| (w, l, if k == 3 { 20.6e3 } else { f }, ()))
        };
        assert_eq!(gear_of(&g, 2, w, 0.0, close), 2);
        assert_eq!(gear_of(&g, 0, w, 0.0, close), 3);
        // Only the lowest gears deliver, none with a reserve: the lowest.
        let heavy = |k: usize| (k <= 1).then_some((rad_s(3000.0), 0.95, 40e3, ()));
        assert_eq!(gear_of(&g, 1, w, 0.0, heavy), 0);
        // Equal fuel (the fuel cut off): the present gear kept, else the highest that qualifies.
        let cut = |k: usize| at_1000_rpm(k).map(|(w, l, _, _)| (w, l, 0.0, ()));
        assert_eq!(gear_of(&g, 2, w, 0.0, cut), 2);
        assert_eq!(gear_of(&g, 0, w, 0.0, |k| cut(k).filter(|_| k != 0)), 3);
        // Nothing delivers: first.
        assert_eq!(gear_of(&g, 4, w, 0.0, |_| None), 0);
        assert_eq!(
            g.choose(4, (w, 0.0), |_| 0.0, |_| None::<(f64, f64, f64, ())>),
            (0, None)
        );
        // First gear qualifies below the lugging limit (launch): output at 200 rpm turns the
        // engine at 800 rpm in first, less in the others, all below 1,100.
        let slow = |k: usize| Some((rad_s(800.0 / (k + 1) as f64), 0.3, 5e3 - k as f64, ()));
        assert_eq!(gear_of(&g, 3, rad_s(200.0), 0.0, slow), 0);
        // An engine idling above the lugging limit: every gear turns it fast enough.
        let idling = |k: usize| Some((rad_s(1200.0), 0.3, 5e3 * (1.0 - 0.1 * k as f64), ()));
        assert_eq!(gear_of(&g, 3, rad_s(200.0), rad_s(1200.0), idling), 5);
    }
}
