//! Road load, the final drive and wheels, and the braking blend.

use crate::lane::Lane;

/// Standard gravity, m/s².
pub const G: f64 = 9.80665;

/// Resistance to motion, from coastdown coefficients or from physical parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RoadLoad {
    /// `F = A + B·v + C·v²` (plus grade). The coefficients come from coastdown tests and already
    /// hold tyre, aerodynamic and driveline spin losses: `A + B·v` is booked as rolling, `C·v²` as
    /// aerodynamic drag.
    Coastdown {
        /// A, N.
        a_n: f64,
        /// B, N/(m/s).
        b_n_per_mps: f64,
        /// C, N/(m/s)².
        c_n_per_mps2: f64,
    },
    /// `F = ½·ρ·C_d·A·v² + m·g·C_rr·cos θ` (plus grade).
    Physical {
        /// Drag coefficient × frontal area, m².
        drag_area_m2: f64,
        /// Rolling-resistance coefficient.
        rolling_resistance_coefficient: f64,
        /// Air density, kg/m³.
        air_density_kg_m3: f64,
    },
}

/// Road-load forces at one instant, N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forces {
    /// Aerodynamic drag.
    pub aero: f64,
    /// Rolling resistance (and, for coastdown, the other speed-proportional losses).
    pub rolling: f64,
    /// Grade: `m·g·sin θ`.
    pub grade: f64,
}

impl RoadLoad {
    /// Forces at speed `v` (m/s, ≥ 0) on a slope with `sin θ`, `cos θ`, for mass `m` (kg).
    #[inline]
    pub fn forces(&self, m: f64, v: f64, sin: f64, cos: f64) -> Forces {
        let f = self.coefficients(m).forces(v, sin, cos);
        Forces {
            aero: f.aero,
            rolling: f.rolling,
            grade: f.grade,
        }
    }

    /// Where a coastdown force `A + B·v + C·v²` turns negative between standing still and
    /// `top_speed` (m/s): the key most to blame (`a_n` below zero at rest, else `b_n_per_mps` or
    /// `c_n_per_mps2`, whichever is negative) and the lowest such speed, m/s. A negative B is
    /// common in coastdown fits and harmless while C·v² outweighs it; `None` when the force
    /// stays at least 0 (a physical road load always does).
    pub fn turns_negative(&self, top_speed: f64) -> Option<(&'static str, f64)> {
        let RoadLoad::Coastdown {
            a_n: a,
            b_n_per_mps: b,
            c_n_per_mps2: c,
        } = *self
        else {
            return None;
        };
        if a < 0.0 {
            return Some(("road_load.a_n", 0.0));
        }
        let force = |v: f64| a + b * v + c * v * v;
        let top = if top_speed.is_finite() {
            top_speed.max(0.0)
        } else {
            1e3
        };
        // The lowest root of the quadratic within [0, top], if the force dips below 0 there.
        let lowest = if c != 0.0 {
            let disc = b * b - 4.0 * a * c;
            if disc < 0.0 {
                None
            } else {
                let q = -0.5 * (b + b.signum() * disc.sqrt());
                let mut roots = [q / c, if q != 0.0 { a / q } else { f64::NAN }];
                roots.sort_by(|x, y| x.total_cmp(y));
                roots
                    .into_iter()
                    .filter(|&v| v.is_finite() && v > 0.0 && v <= top)
                    .find(|&v| force(v * (1.0 + 1e-9) + 1e-9) < 0.0)
            }
        } else if b < 0.0 {
            Some(-a / b).filter(|&v| v <= top)
        } else {
            None
        };
        let lowest = lowest.or_else(|| (force(top) < 0.0).then_some(top))?;
        let key = if c < 0.0 && b >= 0.0 {
            "road_load.c_n_per_mps2"
        } else {
            "road_load.b_n_per_mps"
        };
        Some((key, lowest))
    }

    /// The coefficients for mass `m` (kg): the forces at any speed and slope, with no branch
    /// on the kind of road load.
    #[inline(always)]
    pub(crate) fn coefficients(&self, m: f64) -> RoadCoefficients {
        let weight = m * G;
        match *self {
            RoadLoad::Coastdown {
                a_n,
                b_n_per_mps,
                c_n_per_mps2,
            } => RoadCoefficients {
                aero: c_n_per_mps2,
                a_n,
                b_n_per_mps,
                per_cos: 0.0,
                physical: false,
                weight,
            },
            RoadLoad::Physical {
                drag_area_m2,
                rolling_resistance_coefficient,
                air_density_kg_m3,
            } => RoadCoefficients {
                aero: 0.5 * air_density_kg_m3 * drag_area_m2,
                a_n: 0.0,
                b_n_per_mps: 0.0,
                per_cos: weight * rolling_resistance_coefficient,
                physical: true,
                weight,
            },
        }
    }
}

/// A road load's coefficients for one mass (see [`RoadLoad::coefficients`]), a value per lane
/// (`f64`, one vehicle, by default); its forces are `chassis::kinematics`'.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RoadCoefficients<L: Lane = f64> {
    /// Drag per speed squared, N/(m/s)².
    pub(crate) aero: L,
    /// The coastdown's rolling force `A + B·v`, N.
    pub(crate) a_n: L,
    pub(crate) b_n_per_mps: L,
    /// The physical rolling force per cos θ, `m·g·C_rr`, N.
    pub(crate) per_cos: L,
    /// Whether the rolling force is the physical one.
    pub(crate) physical: L::Mask,
    /// `m·g`, N.
    pub(crate) weight: L,
}

/// The reduction between the driven shaft (a battery-electric drive's motor, a gearbox's output)
/// and the wheels, and the wheels' radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Driveline {
    /// Motor turns per wheel turn.
    pub gear_ratio: f64,
    /// Rolling radius, m.
    pub wheel_radius_m: f64,
    /// Efficiency while driving (motor → wheels).
    pub efficiency: f64,
    /// Efficiency while regenerating (wheels → motor).
    pub regen_efficiency: f64,
}

impl Driveline {
    /// Motor speed for a road speed, rad/s.
    #[inline]
    pub fn motor_speed(&self, v: f64) -> f64 {
        super::kinematics::motor_speed(v, self.wheel_radius_m, self.gear_ratio)
    }

    /// Road speed for a motor speed, m/s.
    #[inline]
    pub fn road_speed(&self, motor_speed: f64) -> f64 {
        motor_speed * self.wheel_radius_m / self.gear_ratio
    }
}

/// How braking is shared between regeneration and the friction brakes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegenBlend {
    /// Fraction of the braking force asked of the motor at speed.
    pub max_fraction: f64,
    /// Below this speed there is no regeneration, m/s.
    pub zero_speed_mps: f64,
    /// Above this speed the full fraction applies, m/s; linear in between.
    pub full_speed_mps: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn road_load_by_hand() {
        let c = RoadLoad::Coastdown {
            a_n: 100.0,
            b_n_per_mps: 2.0,
            c_n_per_mps2: 0.4,
        };
        let f = c.forces(1500.0, 20.0, 0.0, 1.0);
        assert_eq!((f.rolling, f.aero, f.grade), (140.0, 160.0, 0.0));
        let p = RoadLoad::Physical {
            drag_area_m2: 0.6,
            rolling_resistance_coefficient: 0.01,
            air_density_kg_m3: 1.2,
        };
        // ½·1.2·0.6·400 = 144 N; 1500·9.80665·0.01 = 147.1 N; 5 % grade: sin = 0.05/√1.0025.
        let sin = 0.05 / 1.0025f64.sqrt();
        let f = p.forces(1500.0, 20.0, sin, (1.0 - sin * sin).sqrt());
        assert!((f.aero - 144.0).abs() < 1e-12);
        assert!((f.grade - 1500.0 * G * sin).abs() < 1e-9);
        assert!((f.rolling - 1500.0 * G * 0.01 * (1.0 - sin * sin).sqrt()).abs() < 1e-9);
    }

    #[test]
    fn a_negative_b_is_a_road_load_while_the_force_stays_positive() {
        let c = |a_n, b_n_per_mps, c_n_per_mps2| RoadLoad::Coastdown {
            a_n,
            b_n_per_mps,
            c_n_per_mps2,
        };
        // Kona Electric's targets: 24.859 lbf, −0.20036 lbf/mph, 0.023656 lbf/mph². The minimum
        // is at v = 0.20036/(2·0.023656) = 4.23 mph, 24.859 − 0.20036²/(4·0.023656) = 24.44 lbf.
        let lbf = 4.448_221_615;
        let kona = c(
            24.859 * lbf,
            -0.20036 * lbf / 0.44704,
            0.023656 * lbf / 0.44704f64.powi(2),
        );
        assert_eq!(kona.turns_negative(50.0), None);
        // A = 10, B = −7, C = 1: negative between the roots 2 and 5 m/s.
        assert_eq!(c(10.0, -7.0, 1.0).turns_negative(1.5), None);
        let (key, v) = c(10.0, -7.0, 1.0).turns_negative(40.0).unwrap();
        assert_eq!(key, "road_load.b_n_per_mps");
        assert!((v - 2.0).abs() < 1e-12, "{v}");
        // A negative C: F = 100 − v², negative beyond 10 m/s.
        let (key, v) = c(100.0, 0.0, -1.0).turns_negative(40.0).unwrap();
        assert_eq!(key, "road_load.c_n_per_mps2");
        assert!((v - 10.0).abs() < 1e-12, "{v}");
        assert_eq!(c(100.0, 0.0, -1.0).turns_negative(9.0), None);
        // No C: F = 30 − 2v turns at 15 m/s.
        assert_eq!(
            c(30.0, -2.0, 0.0).turns_negative(20.0),
            Some(("road_load.b_n_per_mps", 15.0))
        );
        assert_eq!(
            c(-1.0, 1.0, 1.0).turns_negative(20.0),
            Some(("road_load.a_n", 0.0))
        );
        // The all-zero road load of idealised tests stays allowed.
        assert_eq!(c(0.0, 0.0, 0.0).turns_negative(20.0), None);
    }

    #[test]
    fn regen_fades_linearly() {
        let r = RegenBlend {
            max_fraction: 0.9,
            zero_speed_mps: 1.0,
            full_speed_mps: 4.0,
        };
        assert_eq!(r.fraction(0.5), 0.0);
        assert!((r.fraction(2.5) - 0.45).abs() < 1e-12);
        assert_eq!(r.fraction(10.0), 0.9);
    }

    #[test]
    fn gear_by_hand() {
        let d = Driveline {
            gear_ratio: 9.0,
            wheel_radius_m: 0.3,
            efficiency: 0.97,
            regen_efficiency: 0.97,
        };
        assert!((d.motor_speed(30.0) - 900.0).abs() < 1e-12);
        assert!((d.road_speed(900.0) - 30.0).abs() < 1e-12);
    }
}
