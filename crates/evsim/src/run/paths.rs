//! Which paths a run's steps take: how the fast paths are compiled and how wide they run
//! ([`Kernel`], [`Width`]), and how many steps each path took ([`PathCounts`]), so that a fast
//! path that stops taking the steps it should shows in a test instead of in a slower run.

#[cfg(target_arch = "x86_64")]
use crate::lane::Avx2;

/// How a block's loops are compiled: for the CPU the build targets, or for AVX2, which runs
/// four steps to an instruction where the baseline's two do not pay. The same figures either
/// way, to the bit: no fused multiply-adds, the same operations in the same order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kernel {
    /// The build's own target.
    Portable,
    /// AVX2, chosen only where the CPU has it (the proof is its).
    #[cfg(target_arch = "x86_64")]
    Avx2(Avx2),
}

impl Kernel {
    /// The fastest this CPU runs.
    pub(crate) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx) = Avx2::detect() {
            return Kernel::Avx2(avx);
        }
        Kernel::Portable
    }
}

/// How many lanes a block's vector paths take at once (its motor map and books, a step a
/// lane), where the CPU has them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Width {
    /// None: a step, or a run, at a time.
    Alone,
    /// Four, in AVX2 registers.
    #[cfg(target_arch = "x86_64")]
    Four,
    /// Eight, in AVX-512 registers (and what is left over four at a time).
    #[cfg(target_arch = "x86_64")]
    Eight,
}

impl Width {
    /// The most this CPU takes.
    pub(crate) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if crate::lane::Avx512::detect().is_some() {
                return Width::Eight;
            }
            if Avx2::detect().is_some() {
                return Width::Four;
            }
        }
        Width::Alone
    }
}

/// Which paths a run's steps may take: the block along the trace (or none: every step one at
/// a time), how its loops are compiled and how wide they run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Choice {
    pub block: bool,
    pub kernel: Kernel,
    pub width: Width,
}

impl Choice {
    /// The fastest this CPU runs.
    pub(crate) fn detect() -> Self {
        Choice {
            block: true,
            kernel: Kernel::detect(),
            width: Width::detect(),
        }
    }

    /// Every step one at a time.
    #[cfg(test)]
    pub(crate) fn one_at_a_time() -> Self {
        Choice {
            block: false,
            kernel: Kernel::Portable,
            width: Width::Alone,
        }
    }
}

pub use crate::results::PathCounts;
