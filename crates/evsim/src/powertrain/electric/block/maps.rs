//! The motor map and the inverter `N` steps at a time, where the efficiency map has evenly
//! spaced axes (the generic map's, and most files') and the inverter one efficiency: the cells
//! and the fractions along them are worked out for all lanes in one go (`table::locate_even`),
//! then each lane's four corners are read (`table::bilinear`), and the powers follow
//! (`map_motor::electrical_power`, `inverter::dc_side`): the figures of
//! `MapMotor::electrical_power_hinted` and `Inverter::dc_side`, to the bit. A block's first pass
//! takes one run's steps a lane each.

use crate::components::inverter::dc_side;
use crate::components::map_motor::{electrical_power, MapMotor};
use crate::lane::{Lane, Mask, Wide};
use crate::table::{bilinear, locate_even, EvenAxis};

/// The corners of a cell outside the map.
static NAN_PAIR: [f64; 2] = [f64::NAN; 2];

/// An evenly spaced axis in every lane.
struct Axis<L> {
    lo: L,
    hi: L,
    inv_step: L,
    last: L,
}

impl<L: Lane> Axis<L> {
    fn new(p: L::Proof, axis: EvenAxis) -> Self {
        Axis {
            lo: L::splat(p, axis.lo),
            hi: L::splat(p, axis.hi),
            inv_step: L::splat(p, axis.inv_step),
            last: L::splat(p, axis.last as f64),
        }
    }
}

/// One efficiency map and inverter, in every lane.
pub(crate) struct Maps<'a, L: Lane, const N: usize> {
    speed: Axis<L>,
    torque: Axis<L>,
    ny: usize,
    ny_f: L,
    z: &'a [f64],
    inverter_eta: L,
    inverter_inv: L,
}

impl<'a, L: Wide<N>, const N: usize> Maps<'a, L, N> {
    /// `motor`'s map and an inverter of one efficiency (and its inverse), in every lane: one
    /// run's steps, a lane each (`None` where the map's axes are not even).
    #[inline(always)]
    pub(crate) fn single(p: L::Proof, motor: &'a MapMotor, inverter: (f64, f64)) -> Option<Self> {
        let grid = motor.efficiency.even_grid()?;
        Some(Maps {
            speed: Axis::new(p, grid.x),
            torque: Axis::new(p, grid.y),
            ny: grid.ny,
            ny_f: L::splat(p, grid.ny as f64),
            z: grid.z,
            inverter_eta: L::splat(p, inverter.0),
            inverter_inv: L::splat(p, inverter.1),
        })
    }

    /// The cell at `at`: its corners as two pairs, (i, j), (i, j + 1) and (i + 1, j),
    /// (i + 1, j + 1), which lie side by side in the map. A cell outside the map (which an even
    /// axis never gives) reads NaN, which the run's finiteness check finds.
    #[inline(always)]
    fn corner_pairs(&self, at: usize) -> (&'a [f64; 2], &'a [f64; 2]) {
        let ny = self.ny;
        let z: &'a [f64] = self.z;
        match z.get(at..at + ny + 2) {
            Some(cell) => (
                cell.first_chunk().unwrap_or(&NAN_PAIR),
                cell[ny..].first_chunk().unwrap_or(&NAN_PAIR),
            ),
            None => (&NAN_PAIR, &NAN_PAIR),
        }
    }

    /// The motor's efficiency, its electrical power and the inverter's DC-side power at `speed`
    /// (rad/s) and `torque` (N·m).
    #[inline(always)]
    pub(crate) fn figures(&self, speed: L, torque: L) -> (L, L, L) {
        let p = speed.proof();
        let (i, fx) = locate_even(
            self.speed.lo,
            self.speed.hi,
            self.speed.inv_step,
            self.speed.last,
            speed.abs(),
        );
        let t = &self.torque;
        let (j, fy) = locate_even(t.lo, t.hi, t.inv_step, t.last, torque.abs());
        // The cells' first corners, `i·ny + j`: whole numbers well within an `f64`'s.
        let cell = i * self.ny_f + j;
        let first = cell.lane(0);
        let z = if cell.eq(L::splat(p, first)).all() {
            // Every lane in one cell: its four corners once, in every lane.
            let (low, high) = self.corner_pairs(first as i64 as usize);
            [low[0], low[1], high[0], high[1]].map(|z| L::splat(p, z))
        } else {
            let at = cell.to_indices();
            let mut low = [&NAN_PAIR; N];
            let mut high = [&NAN_PAIR; N];
            for l in 0..N {
                (low[l], high[l]) = self.corner_pairs(at[l]);
            }
            let (z00, z01) = L::pairs(p, low);
            let (z10, z11) = L::pairs(p, high);
            [z00, z01, z10, z11]
        };
        let eta = bilinear(z, fx, fy);
        let electrical = electrical_power(torque * speed, eta);
        let dc = dc_side(electrical, self.inverter_eta, self.inverter_inv);
        (eta, electrical, dc)
    }
}
