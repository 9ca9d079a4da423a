//! Pass 1 of a block: each step's drive chain from the wheels to the inverter with the battery's
//! limits open, a column per figure, as `Ctx::evaluate` works it out for a step along the trace.
//!
//! Along the trace each step starts at the trace's own speed, so no step depends on another.
//! The forces, speeds, torques and limits of every step come first (`ChainConstants::chain`,
//! both the driving and the braking torque worked out and one kept), four consecutive steps to
//! an `F64x4` where the kernel is AVX2, else a step at a time; then the motor map and the
//! inverter, up to the first step at which the motor's envelope or the tyres' grip binds: in
//! vector lanes, a step a lane ([`map_columns`]), where the CPU has them, the map's axes are
//! even and the inverter has one efficiency, else a step at a time.

use super::maps::Maps;
use super::BLOCK;
use crate::chassis::kinematics::{Chain, ChainConstants};
use crate::components::inverter::Inverter;
use crate::components::map_motor::MapMotor;
use crate::lane::{arrays, arrays_mut, Mask, Wide};
#[cfg(target_arch = "x86_64")]
use crate::lane::{Avx2, Avx512, F64x4, F64x8};
use crate::run::paths::{Kernel, Width};
use crate::run::prepared::Trace;

/// The drive chain over a block of steps.
#[derive(Debug, Clone)]
pub(in crate::powertrain::electric) struct ChainColumns {
    /// Step length, s, and mean speed, m/s.
    pub h: [f64; BLOCK],
    pub v_mean: [f64; BLOCK],
    /// Road-load forces and the inertial force, N.
    pub aero: [f64; BLOCK],
    pub rolling: [f64; BLOCK],
    pub grade: [f64; BLOCK],
    pub inertia: [f64; BLOCK],
    /// Tractive force, N, and wheel power, W.
    pub force: [f64; BLOCK],
    pub wheel: [f64; BLOCK],
    /// Motor speed, rad/s, and torque, N·m.
    pub motor_speed: [f64; BLOCK],
    pub torque: [f64; BLOCK],
    /// Friction-brake power at the wheels, W (≤ 0).
    pub friction: [f64; BLOCK],
    /// Motor efficiency, its electrical power and the inverter's DC-side power, W.
    pub eta: [f64; BLOCK],
    pub electrical: [f64; BLOCK],
    pub dc: [f64; BLOCK],
    /// Whether the motor's regeneration envelope bound.
    pub regen_limited: [bool; BLOCK],
}

impl Default for ChainColumns {
    fn default() -> Self {
        let zero = [0.0; BLOCK];
        Self {
            h: zero,
            v_mean: zero,
            aero: zero,
            rolling: zero,
            grade: zero,
            inertia: zero,
            force: zero,
            wheel: zero,
            motor_speed: zero,
            torque: zero,
            friction: zero,
            eta: zero,
            electrical: zero,
            dc: zero,
            regen_limited: [false; BLOCK],
        }
    }
}

impl ChainColumns {
    /// Works out steps `first..first + n` of `trace` (`n` at most [`BLOCK`]), the motor map and
    /// the inverter `width`'s lanes at a time where they can be. Returns how many of them the
    /// drive train delivers before the first at which the motor's envelope or the tyres' grip
    /// binds; the columns hold those.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn run(
        &mut self,
        chain: &ChainConstants<f64>,
        motor: &MapMotor,
        inverter: Inverter<'_>,
        hint: &mut [usize; 2],
        trace: &Trace,
        (first, n): (usize, usize),
        (kernel, width): (Kernel, Width),
    ) -> usize {
        let end = (first + n.min(BLOCK)).min(trace.len());
        let r = first.min(end)..end;
        let steps = Steps {
            h: &trace.h[r.clone()],
            v_mean: &trace.v_mean[r.clone()],
            accel: &trace.accel[r.clone()],
            sin: &trace.sin[r.clone()],
            cos: &trace.cos[r],
        };
        let n = match kernel {
            Kernel::Portable => self.forces::<f64, 1>((), chain, steps),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2(avx) => self.forces::<F64x4, 4>(avx, chain, steps),
        };
        let n = n.min(BLOCK);
        let out = MapColumns {
            eta: &mut self.eta,
            electrical: &mut self.electrical,
            dc: &mut self.dc,
        };
        let (speed, torque) = (&self.motor_speed, &self.torque);
        if !map_columns(width, motor, inverter, speed, torque, n, out) {
            self.electrical_in(motor, inverter, n, hint);
        }
        n
    }

    /// The motor map and the inverter over the first `n` steps, a step at a time. (`motor` and
    /// `inverter` come as arguments apart from `self`, so that the loop keeps their fields in
    /// registers.)
    #[inline(always)]
    fn electrical_in(
        &mut self,
        motor: &MapMotor,
        inverter: Inverter<'_>,
        n: usize,
        hint: &mut [usize; 2],
    ) {
        for j in 0..n.min(BLOCK) {
            let (electrical, eta) =
                motor.electrical_power_hinted(self.motor_speed[j], self.torque[j], hint);
            let dc = inverter.dc_side(electrical);
            self.eta[j] = eta;
            self.electrical[j] = electrical;
            self.dc[j] = dc;
        }
    }

    /// The forces, speeds, torques and limits of `steps` (of one length, at most [`BLOCK`]),
    /// `N` steps to a lane value `L` and those left over one at a time; returns the number
    /// before the first at which a limit binds.
    #[inline(always)]
    fn forces<L: Wide<N>, const N: usize>(
        &mut self,
        p: L::Proof,
        k1: &ChainConstants<f64>,
        steps: Steps<'_>,
    ) -> usize {
        let n = steps.h.len().min(BLOCK);
        let k = ChainConstants::<L>::of(p, [k1; N]);
        self.h[..n].copy_from_slice(&steps.h[..n]);
        self.v_mean[..n].copy_from_slice(&steps.v_mean[..n]);
        // The first step at which the motor's envelope or the tyres' grip binds (or may).
        let mut bound = n;
        for g in 0..n / N {
            let j = g * N;
            let at = |x: &[f64]| match x.get(j..).and_then(|x| x.first_chunk::<N>()) {
                Some(x) => L::load(p, x),
                None => L::splat(p, f64::NAN),
            };
            let c = k.chain(
                at(steps.v_mean),
                at(steps.accel),
                at(steps.sin),
                at(steps.cos),
            );
            self.put::<L, N>(j, &c);
            if c.bound.any() && bound == n {
                bound = j + L::mask_to_array(c.bound)
                    .iter()
                    .position(|&b| b)
                    .unwrap_or(0);
            }
        }
        for j in n - n % N..n {
            let c = k1.chain(steps.v_mean[j], steps.accel[j], steps.sin[j], steps.cos[j]);
            self.put::<f64, 1>(j, &c);
            if c.bound && bound == n {
                bound = j;
            }
        }
        bound
    }

    /// Writes the chain `c` of the `N` steps from row `j` on.
    #[inline(always)]
    fn put<L: Wide<N>, const N: usize>(&mut self, j: usize, c: &Chain<L>) {
        macro_rules! put {
            ($($column:ident: $value:expr),*) => {$(
                if let Some(x) = self.$column.get_mut(j..).and_then(|x| x.first_chunk_mut::<N>()) {
                    $value.store(x);
                }
            )*};
        }
        put!(
            aero: c.k.aero,
            rolling: c.k.rolling,
            grade: c.k.grade,
            inertia: c.k.inertia,
            force: c.k.force,
            wheel: c.k.wheel,
            motor_speed: c.k.motor_speed,
            torque: c.torque,
            friction: c.friction
        );
        if let Some(x) = self
            .regen_limited
            .get_mut(j..)
            .and_then(|x| x.first_chunk_mut::<N>())
        {
            *x = if c.regen_limited.any() {
                L::mask_to_array(c.regen_limited)
            } else {
                [false; N]
            };
        }
    }
}

/// The trace's columns over a block's steps.
#[derive(Clone, Copy)]
struct Steps<'a> {
    h: &'a [f64],
    v_mean: &'a [f64],
    accel: &'a [f64],
    sin: &'a [f64],
    cos: &'a [f64],
}

/// Where [`map_columns`] writes a block's motor efficiencies, electrical powers and inverter
/// DC-side powers.
struct MapColumns<'a> {
    eta: &'a mut [f64; BLOCK],
    electrical: &'a mut [f64; BLOCK],
    dc: &'a mut [f64; BLOCK],
}

/// The motor map and the inverter over the first `n` steps of one run's block, `width`'s lanes a
/// step each: the figures the block works out a step at a time, to the bit. False, with the
/// columns as they were, where the width is [`Width::Alone`], the CPU lacks it, the motor's map
/// is not on even axes or the inverter's efficiency is not one number.
#[allow(unused_variables)]
fn map_columns(
    width: Width,
    motor: &MapMotor,
    inverter: Inverter<'_>,
    speed: &[f64; BLOCK],
    torque: &[f64; BLOCK],
    n: usize,
    out: MapColumns<'_>,
) -> bool {
    let Some(inverter) = inverter.constant() else {
        return false;
    };
    let columns = (speed, torque, n, out);
    match width {
        Width::Alone => false,
        #[cfg(target_arch = "x86_64")]
        Width::Four => Avx2::detect().is_some_and(|p| {
            #[target_feature(enable = "avx2")]
            fn compiled(p: Avx2, m: &MapMotor, i: (f64, f64), c: Columns<'_>) -> bool {
                map_in::<F64x4, 4>(p, m, i, c)
            }
            // SAFETY: `p` proves that the CPU has AVX2.
            unsafe { compiled(p, motor, inverter, columns) }
        }),
        #[cfg(target_arch = "x86_64")]
        Width::Eight => Avx512::detect().is_some_and(|p| {
            #[target_feature(enable = "avx512f,avx512dq")]
            fn compiled(p: Avx512, m: &MapMotor, i: (f64, f64), c: Columns<'_>) -> bool {
                map_in::<F64x8, 8>(p, m, i, c)
            }
            // SAFETY: `p` proves that the CPU has AVX-512F and AVX-512DQ.
            unsafe { compiled(p, motor, inverter, columns) }
        }),
    }
}

/// The motor's speed and torque columns, how many steps they hold, and where the map's figures
/// go.
type Columns<'a> = (&'a [f64; BLOCK], &'a [f64; BLOCK], usize, MapColumns<'a>);

/// [`map_columns`] with lane type `L`, `N` steps at a time. The steps from `n` up to the next
/// whole `N` are worked out too, from whatever their columns hold, and written; the block reads
/// none of them.
#[inline(always)]
fn map_in<L: Wide<N>, const N: usize>(
    p: L::Proof,
    motor: &MapMotor,
    inverter: (f64, f64),
    (speed, torque, n, out): Columns<'_>,
) -> bool {
    let Some(maps) = Maps::<L, N>::single(p, motor, inverter) else {
        return false;
    };
    let groups = n.min(BLOCK).div_ceil(N);
    let (speed, torque) = (arrays::<N>(speed), arrays::<N>(torque));
    let eta = arrays_mut::<N>(&mut out.eta[..]);
    let electrical = arrays_mut::<N>(&mut out.electrical[..]);
    let dc = arrays_mut::<N>(&mut out.dc[..]);
    let steps = speed.zip(torque).zip(eta.zip(electrical).zip(dc));
    for ((s, t), ((eta, electrical), dc)) in steps.take(groups) {
        let f = maps.figures(L::load(p, s), L::load(p, t));
        f.0.store(eta);
        f.1.store(electrical);
        f.2.store(dc);
    }
    true
}
