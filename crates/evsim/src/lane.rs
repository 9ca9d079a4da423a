//! Numbers a lane or several lanes at a time: the type the vehicle step's formulas are written
//! over, so that each formula exists once.
//!
//! A formula generic over [`Lane`] runs on `f64` (one step of one run: `Runner::step`, a
//! block's battery recurrence), on four lanes of AVX2 ([`F64x4`]: four consecutive steps of one
//! run in a block's first pass and books, or four runs side by side in a sweep) and on eight
//! lanes of AVX-512 ([`F64x8`]: eight runs side by side). Every operation of a vector type is
//! the `f64` one in each lane (IEEE, correctly rounded, no fused multiply-adds), so a formula
//! gives in each lane the bits it gives in `f64`; `tests` holds each operation to that, signed
//! zeros, NaN and infinities included.
//!
//! Write formulas with the lane value on the left of a mixed operation (`x * 2.0`, not
//! `2.0 * x`: only the former exists for every lane type); `+` and `×` are commutative in IEEE
//! arithmetic, so the bits are the same either way.
//!
//! Soundness: a vector value exists only behind proof that the CPU has its instructions. Each
//! vector type's [`Lane::Proof`] ([`Avx2`], [`Avx512`]) is made only by its `detect`, after
//! asking the CPU, and every vector value is made from a proof; so where one exists, its
//! operations are safe. `f64`'s proof is `()`.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
#[cfg(test)]
mod tests;

#[cfg(target_arch = "x86_64")]
pub(crate) use avx2::{Avx2, F64x4};
#[cfg(target_arch = "x86_64")]
pub(crate) use avx512::{Avx512, F64x8};

/// One truth value per lane: `bool` for `f64`.
pub(crate) trait Mask:
    Copy + std::fmt::Debug + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self>
{
    /// Whether any lane holds.
    fn any(self) -> bool;
    /// Whether every lane holds.
    fn all(self) -> bool;
}

/// One `f64` per lane, with `f64`'s arithmetic lane by lane.
pub(crate) trait Lane:
    Copy
    + std::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A truth value per lane.
    type Mask: Mask;
    /// Proof that the CPU has the instructions (`()` for `f64`).
    type Proof: Copy;

    /// The proof any value of the type carries.
    fn proof(self) -> Self::Proof;
    /// The same value in every lane.
    fn splat(p: Self::Proof, x: f64) -> Self;
    /// `if m { a } else { b }` in each lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// Comparisons lane by lane, false where either side is NaN.
    fn eq(self, o: Self) -> Self::Mask;
    fn lt(self, o: Self) -> Self::Mask;
    fn le(self, o: Self) -> Self::Mask;
    fn gt(self, o: Self) -> Self::Mask;
    fn ge(self, o: Self) -> Self::Mask;
    /// Whether each lane is NaN.
    fn is_nan(self) -> Self::Mask;
    /// [`f64::max`] in each lane: the other value where one is NaN.
    fn max(self, o: Self) -> Self;
    fn abs(self) -> Self;
    fn sqrt(self) -> Self;
    /// `self` truncated towards zero, NaN as 0 (for values within ±2⁶³, as indices).
    fn whole(self) -> Self;

    /// `if b < self { b } else { self }` in each lane: a plain comparison, not `f64::min`'s
    /// NaN rule (the battery's limits, whose callers check the results for NaN themselves).
    #[inline(always)]
    fn lesser(self, b: Self) -> Self {
        Self::select(b.lt(self), b, self)
    }

    /// `if b > self { b } else { self }` in each lane.
    #[inline(always)]
    fn greater(self, b: Self) -> Self {
        Self::select(b.gt(self), b, self)
    }

    /// `x` in every lane, with `self`'s proof.
    #[inline(always)]
    fn like(self, x: f64) -> Self {
        Self::splat(self.proof(), x)
    }
}

/// `x` as whole groups of `N` (a partial last group left out): what `slice::as_chunks` gives,
/// written so that the web build's older compiler takes it.
#[inline(always)]
pub(crate) fn arrays<const N: usize>(x: &[f64]) -> impl Iterator<Item = &[f64; N]> {
    x.chunks_exact(N).filter_map(|c| c.try_into().ok())
}

/// [`arrays`], to write into.
#[inline(always)]
pub(crate) fn arrays_mut<const N: usize>(x: &mut [f64]) -> impl Iterator<Item = &mut [f64; N]> {
    x.chunks_exact_mut(N).filter_map(|c| c.try_into().ok())
}

/// A lane type of `N` lanes, whose lanes can be filled and read one by one.
pub(crate) trait Wide<const N: usize>: Lane {
    fn from_array(p: Self::Proof, x: [f64; N]) -> Self;
    fn to_array(self) -> [f64; N];
    fn mask_from(p: Self::Proof, x: [bool; N]) -> Self::Mask;
    fn mask_to_array(m: Self::Mask) -> [bool; N];

    /// The `N` numbers of `x`, lane by lane.
    #[inline(always)]
    fn load(p: Self::Proof, x: &[f64; N]) -> Self {
        Self::from_array(p, *x)
    }

    /// Writes the lanes' values into `x`.
    #[inline(always)]
    fn store(self, x: &mut [f64; N]) {
        *x = self.to_array();
    }

    /// Each lane's pair `x[l]` as two lane values: the pairs' first numbers and their second.
    #[inline(always)]
    fn pairs(p: Self::Proof, x: [&[f64; 2]; N]) -> (Self, Self) {
        (Self::each(p, |l| x[l][0]), Self::each(p, |l| x[l][1]))
    }

    /// Each lane, a small whole number, as an index.
    #[inline(always)]
    fn to_indices(self) -> [usize; N] {
        self.to_array().map(|x| x as i64 as usize)
    }

    /// Each lane's value, from a function of the lane.
    #[inline(always)]
    fn each(p: Self::Proof, f: impl Fn(usize) -> f64) -> Self {
        Self::from_array(p, std::array::from_fn(f))
    }

    /// True in the lanes where `f` holds.
    #[inline(always)]
    fn mask_each(p: Self::Proof, f: impl Fn(usize) -> bool) -> Self::Mask {
        Self::mask_from(p, std::array::from_fn(f))
    }

    /// Lane `l`'s value.
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self.to_array()[l]
    }

    /// Whether lane `l` of `m` holds.
    #[inline(always)]
    #[cfg(test)]
    fn mask_lane(m: Self::Mask, l: usize) -> bool {
        Self::mask_to_array(m)[l]
    }
}

impl Mask for bool {
    #[inline(always)]
    fn any(self) -> bool {
        self
    }
    #[inline(always)]
    fn all(self) -> bool {
        self
    }
}

impl Lane for f64 {
    type Mask = bool;
    type Proof = ();

    #[inline(always)]
    fn proof(self) {}
    #[inline(always)]
    fn splat((): (), x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn eq(self, o: f64) -> bool {
        self == o
    }
    #[inline(always)]
    fn lt(self, o: f64) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: f64) -> bool {
        self <= o
    }
    #[inline(always)]
    fn gt(self, o: f64) -> bool {
        self > o
    }
    #[inline(always)]
    fn ge(self, o: f64) -> bool {
        self >= o
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        f64::is_nan(self)
    }
    #[inline(always)]
    fn max(self, o: f64) -> f64 {
        f64::max(self, o)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn whole(self) -> f64 {
        // One instruction each way (an unsigned conversion takes a dozen, and the baseline
        // x86-64, without SSE4.1's `roundsd`, calls the library for `f64::trunc`).
        (self as i64) as f64
    }
}

impl Wide<1> for f64 {
    #[inline(always)]
    fn from_array((): (), x: [f64; 1]) -> f64 {
        x[0]
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 1] {
        [self]
    }
    #[inline(always)]
    fn mask_from((): (), x: [bool; 1]) -> bool {
        x[0]
    }
    #[inline(always)]
    fn mask_to_array(m: bool) -> [bool; 1] {
        [m]
    }
}

/// The trait implementations and mixed arithmetic a vector type `$v` of `$n` lanes with mask
/// `$m` and proof `$p` shares with the other (its own inherent methods do the work).
#[cfg(target_arch = "x86_64")]
macro_rules! vector_lane {
    ($v:ident, $m:ident, $p:ident, $n:literal) => {
        impl $crate::lane::Mask for $m {
            #[inline(always)]
            fn any(self) -> bool {
                $m::any(self)
            }
            #[inline(always)]
            fn all(self) -> bool {
                $m::all(self)
            }
        }

        impl $crate::lane::Lane for $v {
            type Mask = $m;
            type Proof = $p;
            #[inline(always)]
            fn proof(self) -> $p {
                $p(())
            }
            #[inline(always)]
            fn splat(p: $p, x: f64) -> $v {
                p.splat(x)
            }
            #[inline(always)]
            fn select(m: $m, a: $v, b: $v) -> $v {
                m.select(a, b)
            }
            #[inline(always)]
            fn eq(self, o: $v) -> $m {
                $m(cmp::<{ arch::_CMP_EQ_OQ }>(self.0, o.0))
            }
            #[inline(always)]
            fn lt(self, o: $v) -> $m {
                $m(cmp::<{ arch::_CMP_LT_OQ }>(self.0, o.0))
            }
            #[inline(always)]
            fn le(self, o: $v) -> $m {
                $m(cmp::<{ arch::_CMP_LE_OQ }>(self.0, o.0))
            }
            #[inline(always)]
            fn gt(self, o: $v) -> $m {
                $m(cmp::<{ arch::_CMP_GT_OQ }>(self.0, o.0))
            }
            #[inline(always)]
            fn ge(self, o: $v) -> $m {
                $m(cmp::<{ arch::_CMP_GE_OQ }>(self.0, o.0))
            }
            #[inline(always)]
            fn is_nan(self) -> $m {
                $m(cmp::<{ arch::_CMP_UNORD_Q }>(self.0, self.0))
            }
            #[inline(always)]
            fn max(self, o: $v) -> $v {
                $v::max(self, o)
            }
            #[inline(always)]
            fn abs(self) -> $v {
                $v::abs(self)
            }
            #[inline(always)]
            fn sqrt(self) -> $v {
                $v::sqrt(self)
            }
            #[inline(always)]
            fn whole(self) -> $v {
                let zero = self.avx().splat(0.0);
                $crate::lane::Lane::select($crate::lane::Lane::is_nan(self), zero, $v::trunc(self))
            }
        }

        impl $crate::lane::Wide<$n> for $v {
            #[inline(always)]
            fn from_array(p: $p, x: [f64; $n]) -> $v {
                p.lanes(x)
            }
            #[inline(always)]
            fn to_array(self) -> [f64; $n] {
                $v::to_array(self)
            }
            #[inline(always)]
            fn mask_from(p: $p, x: [bool; $n]) -> $m {
                p.mask(|l| x[l])
            }
            #[inline(always)]
            fn mask_to_array(m: $m) -> [bool; $n] {
                let bits = m.bits();
                std::array::from_fn(|l| bits & (1 << l) != 0)
            }
            #[inline(always)]
            fn load(p: $p, x: &[f64; $n]) -> $v {
                p.load(x)
            }
            #[inline(always)]
            fn pairs(p: $p, x: [&[f64; 2]; $n]) -> ($v, $v) {
                p.pairs(x)
            }
            #[inline(always)]
            fn to_indices(self) -> [usize; $n] {
                $v::to_indices(self)
            }
            #[inline(always)]
            fn store(self, x: &mut [f64; $n]) {
                $v::store(self, x)
            }
        }

        impl $p {
            /// Each lane's value, from a function of the lane.
            #[inline(always)]
            pub fn each(self, f: impl Fn(usize) -> f64) -> $v {
                self.lanes(std::array::from_fn(f))
            }
        }

        $crate::lane::vector_lane!(@mixed $v, Add add, Sub sub, Mul mul, Div div);
    };
    (@mixed $v:ident, $($op:ident $f:ident),*) => {$(
        impl std::ops::$op<f64> for $v {
            type Output = $v;
            #[inline(always)]
            fn $f(self, o: f64) -> $v {
                std::ops::$op::$f(self, self.avx().splat(o))
            }
        }
        impl std::ops::$op<$v> for f64 {
            type Output = $v;
            #[inline(always)]
            fn $f(self, o: $v) -> $v {
                std::ops::$op::$f(o.avx().splat(self), o)
            }
        }
    )*};
}
#[cfg(target_arch = "x86_64")]
pub(crate) use vector_lane;
