//! The lanes' constants.
//!
//! What the lanes' formulas take of their vehicles: the chain's (`vehicle::chain`) and the
//! pack's (`components::battery::formulas`), a lane each.

use super::v::{Avx, M, V};
use super::{Lane, LANES};
use crate::components::battery::{Limits, StepConstants};
use crate::lane::{Lane as _, Mask as _};
use crate::vehicle::chain::ChainConstants;

/// The lanes' vehicles, one value per lane per figure.
pub(super) struct Constants {
    pub avx: Avx,
    /// The drive chains.
    pub chain: ChainConstants<V>,
    pub aux_w: V,
    /// The packs' limits, and their constants over the step length.
    pub limits: Limits<V>,
    pub pack: StepConstants<V>,
}

impl Constants {
    #[inline(always)]
    pub(super) fn new(avx: Avx, lanes: &[Lane<'_>; LANES], kc: &[StepConstants; LANES]) -> Self {
        Constants {
            avx,
            chain: ChainConstants::of(avx, lanes.each_ref().map(|l| &l.chain)),
            aux_w: avx.each(|l| lanes[l].aux_w),
            limits: Limits::of(avx, lanes.map(|l| l.pack)),
            pack: StepConstants::of(avx, kc.each_ref()),
        }
    }
}
