//! The motor map and the inverter `N` lanes at a time, where each lane's efficiency map has
//! evenly spaced axes (the generic map's, and most files') and each lane's inverter one
//! efficiency: the cell and the fractions along it are worked out for all lanes in one go
//! (`table::locate_even`), then each lane's four corners are read from its own map
//! (`table::bilinear`), and the powers follow (`map_motor::electrical_power`,
//! `inverter::dc_side`): the figures of `MapMotor::electrical_power_hinted` and
//! `Inverter::dc_side`, to the bit. A block's first pass takes one run's steps a lane each; the
//! sweep's lanes a run a lane.

use crate::components::inverter::dc_side;
use crate::components::map_motor::{electrical_power, MapMotor};
use crate::lane::{Lane, Mask, Wide};
use crate::table::{bilinear, locate_even, EvenAxis, EvenGrid};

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
    fn new<const N: usize>(p: L::Proof, axes: [EvenAxis; N]) -> Self
    where
        L: Wide<N>,
    {
        Axis {
            lo: L::each(p, |l| axes[l].lo),
            hi: L::each(p, |l| axes[l].hi),
            inv_step: L::each(p, |l| axes[l].inv_step),
            last: L::each(p, |l| axes[l].last as f64),
        }
    }
}

/// The lanes' efficiency maps and inverters.
pub(crate) struct Maps<'a, L: Lane, const N: usize> {
    speed: Axis<L>,
    torque: Axis<L>,
    ny: [usize; N],
    ny_f: L,
    z: [&'a [f64]; N],
    /// Whether every lane's map is lane 0's (a sweep over body or road-load keys, or one run's
    /// steps): lanes in one cell then read its corners once.
    one_map: bool,
    inverter_eta: L,
    inverter_inv: L,
}

impl<'a, L: Wide<N>, const N: usize> Maps<'a, L, N> {
    /// The lanes' maps and inverters (each an efficiency and its inverse), where every map's
    /// axes are even.
    pub(crate) fn new(
        p: L::Proof,
        motors: [&'a MapMotor; N],
        inverters: [(f64, f64); N],
    ) -> Option<Self> {
        let mut grids = Vec::with_capacity(N);
        for m in motors {
            grids.push(m.efficiency.even_grid()?);
        }
        let grids: [EvenGrid<'a>; N] = grids.try_into().ok()?;
        let g = &grids[0];
        // The same numbers (shared, as a sweep's copies of one template's motor are), or equal.
        let same = |z: &[f64]| std::ptr::eq(z, g.z) || z == g.z;
        let one_map = grids
            .iter()
            .all(|h| (h.x, h.y, h.ny) == (g.x, g.y, g.ny) && same(h.z));
        Some(Maps {
            speed: Axis::new(p, grids.map(|g| g.x)),
            torque: Axis::new(p, grids.map(|g| g.y)),
            ny: grids.map(|g| g.ny),
            ny_f: L::each(p, |l| grids[l].ny as f64),
            z: grids.map(|g| g.z),
            one_map,
            inverter_eta: L::each(p, |l| inverters[l].0),
            inverter_inv: L::each(p, |l| inverters[l].1),
        })
    }

    /// One map and inverter in every lane: one run's steps, a lane each (`None` where the map's
    /// axes are not even).
    #[inline(always)]
    pub(crate) fn single(p: L::Proof, motor: &'a MapMotor, inverter: (f64, f64)) -> Option<Self> {
        let grid = motor.efficiency.even_grid()?;
        Some(Maps {
            speed: Axis::new(p, [grid.x; N]),
            torque: Axis::new(p, [grid.y; N]),
            ny: [grid.ny; N],
            ny_f: L::splat(p, grid.ny as f64),
            z: [grid.z; N],
            one_map: true,
            inverter_eta: L::splat(p, inverter.0),
            inverter_inv: L::splat(p, inverter.1),
        })
    }

    /// Lane `l`'s cell at `at`: its corners as two pairs, (i, j), (i, j + 1) and (i + 1, j),
    /// (i + 1, j + 1), which lie side by side in the map. A cell outside the map (which an even
    /// axis never gives) reads NaN, which the run's finiteness check finds.
    #[inline(always)]
    fn corner_pairs(&self, l: usize, at: usize) -> (&'a [f64; 2], &'a [f64; 2]) {
        let ny = self.ny[l];
        let z: &'a [f64] = self.z[l];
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
        let z = if self.one_map && cell.eq(L::splat(p, first)).all() {
            // One map and every lane in one cell: its four corners once, in every lane.
            let (low, high) = self.corner_pairs(0, first as i64 as usize);
            [low[0], low[1], high[0], high[1]].map(|z| L::splat(p, z))
        } else {
            let at = cell.to_indices();
            let mut low = [&NAN_PAIR; N];
            let mut high = [&NAN_PAIR; N];
            for l in 0..N {
                (low[l], high[l]) = self.corner_pairs(l, at[l]);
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
