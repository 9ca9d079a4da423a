//! The motor map and the inverter in every lane at once, where each lane's efficiency map has
//! evenly spaced axes (the generic map's, and most files') and each lane's inverter one
//! efficiency: the cell and the fractions along it are worked out for all lanes in one go, then
//! each lane's four corners are read from its own map. The figures are those of
//! `MapMotor::electrical_power_hinted` and `Inverter::dc_side`, to the bit.

use super::v::{Avx, V};
use super::{Lane, MapColumns, LANES};
use crate::components::inverter::dc_side;
use crate::components::inverter::Inverter;
use crate::components::map_motor::electrical_power;
use crate::lane::{Lane as _, Mask as _};
use crate::sim::runner::block::BLOCK;
use crate::table::{bilinear, locate_even, EvenAxis, EvenGrid};

const _: () = assert!(BLOCK.is_multiple_of(LANES));

/// The motor map and the inverter over the first `n` steps of one run's block, `LANES` steps at
/// a time, a step a lane: the figures the block works out a step at a time, to the bit. The
/// steps from `n` up to the next whole `LANES` are worked out too, from whatever their columns
/// hold, and written; the block reads none of them.
#[inline(always)]
pub(super) fn columns(
    avx: Avx,
    grid: EvenGrid<'_>,
    inverter: (f64, f64),
    speed: &[f64; BLOCK],
    torque: &[f64; BLOCK],
    n: usize,
    out: MapColumns<'_>,
) {
    let maps = Maps::single(avx, grid, inverter);
    let groups = n.min(BLOCK).div_ceil(LANES);
    let (speed, torque) = (speed.as_chunks::<LANES>().0, torque.as_chunks::<LANES>().0);
    let eta = out.eta.as_chunks_mut::<LANES>().0;
    let electrical = out.electrical.as_chunks_mut::<LANES>().0;
    let dc = out.dc.as_chunks_mut::<LANES>().0;
    let steps = speed
        .iter()
        .zip(torque)
        .zip(eta.iter_mut().zip(electrical).zip(dc));
    for ((s, t), ((eta, electrical), dc)) in steps.take(groups) {
        let f = maps.figures(avx.lanes(*s), avx.lanes(*t));
        *eta = f.0.to_array();
        *electrical = f.1.to_array();
        *dc = f.2.to_array();
    }
}

/// The corners of a cell outside the map.
static NAN_PAIR: [f64; 2] = [f64::NAN; 2];

/// An evenly spaced axis in every lane.
struct Axis {
    lo: V,
    hi: V,
    inv_step: V,
    last: V,
}

impl Axis {
    fn new(avx: Avx, axes: [EvenAxis; LANES]) -> Self {
        Axis {
            lo: avx.each(|l| axes[l].lo),
            hi: avx.each(|l| axes[l].hi),
            inv_step: avx.each(|l| axes[l].inv_step),
            last: avx.each(|l| axes[l].last as f64),
        }
    }

    /// The interval (as a number) and the fraction along it of `v` (see `table::locate_even`).
    #[inline(always)]
    fn locate(&self, v: V) -> (V, V) {
        locate_even(self.lo, self.hi, self.inv_step, self.last, v)
    }
}

/// The lanes' efficiency maps and inverters.
pub(super) struct Maps<'a> {
    speed: Axis,
    torque: Axis,
    ny: [usize; LANES],
    ny_f: V,
    z: [&'a [f64]; LANES],
    /// Whether every lane's map is lane 0's (a sweep over body or road-load keys): lanes in
    /// one cell then read its corners once.
    one_map: bool,
    inverter_eta: V,
    inverter_inv: V,
}

impl<'a> Maps<'a> {
    /// The lanes' maps and inverters, where every map's axes are even and every inverter has
    /// one efficiency.
    pub(super) fn new(
        avx: Avx,
        lanes: &[Lane<'a>; LANES],
        inverters: &[Inverter<'_>; LANES],
    ) -> Option<Self> {
        let mut grids = Vec::with_capacity(LANES);
        let mut inverter = [(0.0, 0.0); LANES];
        for l in 0..LANES {
            grids.push(lanes[l].motor.efficiency.even_grid()?);
            inverter[l] = inverters[l].constant()?;
        }
        let grids: [EvenGrid<'a>; LANES] = grids.try_into().ok()?;
        let g = &grids[0];
        // The same numbers (shared, as a sweep's copies of one template's motor are), or equal.
        let same = |z: &[f64]| std::ptr::eq(z, g.z) || z == g.z;
        let one_map = grids
            .iter()
            .all(|h| (h.x, h.y, h.ny) == (g.x, g.y, g.ny) && same(h.z));
        Some(Maps {
            speed: Axis::new(avx, grids.map(|g| g.x)),
            torque: Axis::new(avx, grids.map(|g| g.y)),
            ny: grids.map(|g| g.ny),
            ny_f: avx.each(|l| grids[l].ny as f64),
            z: grids.map(|g| g.z),
            one_map,
            inverter_eta: avx.each(|l| inverter[l].0),
            inverter_inv: avx.each(|l| inverter[l].1),
        })
    }

    /// One map and inverter in every lane: one run's steps, a lane each.
    #[inline(always)]
    fn single(avx: Avx, grid: EvenGrid<'a>, inverter: (f64, f64)) -> Self {
        Maps {
            speed: Axis::new(avx, [grid.x; LANES]),
            torque: Axis::new(avx, [grid.y; LANES]),
            ny: [grid.ny; LANES],
            ny_f: avx.splat(grid.ny as f64),
            z: [grid.z; LANES],
            one_map: true,
            inverter_eta: avx.splat(inverter.0),
            inverter_inv: avx.splat(inverter.1),
        }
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

    /// The motor's electrical power and the inverter's DC-side power at `speed` (rad/s) and
    /// `torque` (N·m), W.
    #[inline(always)]
    pub(super) fn electrical(&self, speed: V, torque: V) -> (V, V) {
        let (_, electrical, dc) = self.figures(speed, torque);
        (electrical, dc)
    }

    /// The motor's efficiency, its electrical power and the inverter's DC-side power at `speed`
    /// (rad/s) and `torque` (N·m).
    #[inline(always)]
    fn figures(&self, speed: V, torque: V) -> (V, V, V) {
        let (i, fx) = self.speed.locate(speed.abs());
        let (j, fy) = self.torque.locate(torque.abs());
        // The cells' first corners, `i·ny + j`: whole numbers well within an `f64`'s.
        let cell = i * self.ny_f + j;
        let avx = speed.avx();
        let (z00, z01, z10, z11) = if self.one_map && cell.eq(avx.splat(cell.get(0))).all() {
            // One map and every lane in one cell: its four corners once, in every lane.
            let (low, high) = self.corner_pairs(0, cell.get(0) as usize);
            (
                avx.splat(low[0]),
                avx.splat(low[1]),
                avx.splat(high[0]),
                avx.splat(high[1]),
            )
        } else {
            let at = cell.to_indices();
            let mut low = [&NAN_PAIR; LANES];
            let mut high = [&NAN_PAIR; LANES];
            for l in 0..LANES {
                (low[l], high[l]) = self.corner_pairs(l, at[l]);
            }
            let (z00, z01) = avx.pairs(low);
            let (z10, z11) = avx.pairs(high);
            (z00, z01, z10, z11)
        };
        let eta = bilinear([z00, z01, z10, z11], fx, fy);
        let electrical = electrical_power(torque * speed, eta);
        let dc = dc_side(electrical, self.inverter_eta, self.inverter_inv);
        (eta, electrical, dc)
    }
}
