//! Each lane's battery window (`components::battery::Window`): a step whose demand every lane's
//! window passes is within every lane's limits, and the lanes skip working them out.

use super::Lane;
use crate::components::battery::Window;
use crate::lane::Wide;

/// New windows around the lanes' states (SOC `soc`, source voltage `e`, resistance `r`) for
/// the lanes where `held` is false, for steps of capacity over length `q_over_h` (A).
#[cold]
#[inline(never)]
pub(super) fn refill<L: Wide<N>, const N: usize>(
    windows: &mut Window<L>,
    lanes: &[Lane<'_>; N],
    q_over_h: &[f64; N],
    (soc, e, r): (L, L, L),
    held: L::Mask,
) {
    let w: [Window; N] = std::array::from_fn(|l| {
        if L::mask_lane(held, l) {
            windows.lane(l)
        } else {
            lanes[l]
                .pack
                .window(soc.lane(l), e.lane(l), r.lane(l), q_over_h[l])
        }
    });
    *windows = Window::of(soc.proof(), &w);
}
