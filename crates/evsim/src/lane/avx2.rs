//! A number per lane in one AVX register, with the arithmetic of `f64` lane by lane.
//!
//! Every operation is the `f64` one in each lane (IEEE, correctly rounded, no fused
//! multiply-adds), so a formula written with [`F64x4`] gives in each lane the bits the same formula
//! gives in `f64`; the tests below hold each operation to that, signed zeros, NaN and
//! infinities included.
//!
//! Why intrinsics: written as `[f64; 4]` with loops over the lanes, the compiler keeps each lane
//! in a scalar register. A run of steps keeps everything in registers and stores nothing until
//! it ends, so the SLP vectoriser, which starts from stores, finds nothing to start from (see
//! `docs/performance.md`).
//!
//! Soundness: the AVX intrinsics may run only on a CPU that has AVX. Every [`F64x4`] and [`M4`] is
//! made through an [`Avx2`], which only [`Avx2::detect`] makes, after asking the CPU; so where a
//! value of either type exists, the CPU has AVX, and the operations on it are safe.

use std::arch::x86_64 as arch;
use std::arch::x86_64::{__m256d, __m256i};
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

const LANES: usize = 4;

/// Proof that this CPU has AVX2 (and so AVX).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Avx2(());

impl Avx2 {
    /// The proof, where the CPU has AVX2.
    pub fn detect() -> Option<Avx2> {
        std::arch::is_x86_feature_detected!("avx2").then_some(Avx2(()))
    }

    /// The same value in every lane.
    #[inline(always)]
    pub fn splat(self, x: f64) -> F64x4 {
        F64x4(_mm256_set1_pd(x))
    }

    /// The lanes' values.
    #[inline(always)]
    pub fn lanes(self, x: [f64; LANES]) -> F64x4 {
        F64x4(_mm256_set_pd(x[3], x[2], x[1], x[0]))
    }

    /// True in the lanes where `f` holds.
    #[inline(always)]
    pub fn mask(self, f: impl Fn(usize) -> bool) -> M4 {
        let m = |l: usize| -i64::from(f(l));
        M4(_mm256_castsi256_pd(_mm256_set_epi64x(
            m(3),
            m(2),
            m(1),
            m(0),
        )))
    }
}

/// The AVX intrinsics used here, as safe functions for this module.
macro_rules! safe {
    ($($name:ident($($a:ident: $t:ty),*) -> $r:ty;)*) => {$(
        #[inline(always)]
        fn $name($($a: $t),*) -> $r {
            // SAFETY: each is called only by the methods of `Avx2`, `F64x4` and `M4`, and a value of
            // one of those exists only where `Avx2::detect` found AVX2 (see the module's notes).
            // None of them takes a pointer.
            unsafe { arch::$name($($a),*) }
        }
    )*};
}
safe! {
    _mm256_add_pd(a: __m256d, b: __m256d) -> __m256d;
    _mm256_sub_pd(a: __m256d, b: __m256d) -> __m256d;
    _mm256_mul_pd(a: __m256d, b: __m256d) -> __m256d;
    _mm256_div_pd(a: __m256d, b: __m256d) -> __m256d;
    _mm256_max_pd(a: __m256d, b: __m256d) -> __m256d;
    _mm256_sqrt_pd(a: __m256d) -> __m256d;
    _mm256_and_pd(a: __m256d, b: __m256d) -> __m256d;
    _mm256_or_pd(a: __m256d, b: __m256d) -> __m256d;
    _mm256_xor_pd(a: __m256d, b: __m256d) -> __m256d;
    _mm256_blendv_pd(a: __m256d, b: __m256d, m: __m256d) -> __m256d;
    _mm256_movemask_pd(a: __m256d) -> i32;
    _mm256_set_pd(a: f64, b: f64, c: f64, d: f64) -> __m256d;
    _mm256_set1_pd(a: f64) -> __m256d;
    _mm256_set1_epi64x(a: i64) -> __m256i;
    _mm256_set_epi64x(a: i64, b: i64, c: i64, d: i64) -> __m256i;
    _mm256_castsi256_pd(a: __m256i) -> __m256d;
}

impl Avx2 {
    /// The four numbers of `x`, lane by lane (one load).
    #[inline(always)]
    pub fn load(self, x: &[f64; LANES]) -> F64x4 {
        // SAFETY: as for `safe!`; and `x` is four `f64`s, readable for the 32-byte load (which
        // needs no alignment).
        F64x4(unsafe { arch::_mm256_loadu_pd(x.as_ptr()) })
    }

    /// Each lane's pair `x[l]` as two vectors: the pairs' first numbers, one to a lane, and
    /// their second numbers. (Four 16-byte loads and four shuffles, where lane by lane it takes
    /// eight loads and six inserts.)
    #[inline(always)]
    pub fn pairs(self, x: [&[f64; 2]; LANES]) -> (F64x4, F64x4) {
        // SAFETY: as for `safe!`; and each `x[l]` is two `f64`s, readable for the 16-byte load
        // (which needs no alignment).
        unsafe {
            let load = |p: &[f64; 2]| arch::_mm_loadu_pd(p.as_ptr());
            // Lanes 0 and 2 in one register (a 128-bit half each), 1 and 3 in the other; the
            // shuffles within halves then put lane l's numbers in place l.
            let even = arch::_mm256_insertf128_pd::<1>(
                arch::_mm256_castpd128_pd256(load(x[0])),
                load(x[2]),
            );
            let odd = arch::_mm256_insertf128_pd::<1>(
                arch::_mm256_castpd128_pd256(load(x[1])),
                load(x[3]),
            );
            (
                F64x4(arch::_mm256_unpacklo_pd(even, odd)),
                F64x4(arch::_mm256_unpackhi_pd(even, odd)),
            )
        }
    }
}

/// The comparison `P` (an `_CMP_*` predicate) of each lane.
#[inline(always)]
fn cmp<const P: i32>(a: __m256d, b: __m256d) -> __m256d {
    // SAFETY: as for `safe!`.
    unsafe { arch::_mm256_cmp_pd::<P>(a, b) }
}

/// One `f64` per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct F64x4(__m256d);

/// One truth value per lane, as the bits of a comparison's result.
#[derive(Debug, Clone, Copy)]
pub(crate) struct M4(__m256d);

impl F64x4 {
    /// The proof of AVX2 that any lanes are.
    #[inline(always)]
    pub fn avx(self) -> Avx2 {
        Avx2(())
    }

    /// [`f64::trunc`] in each lane.
    #[inline(always)]
    pub fn trunc(self) -> F64x4 {
        // SAFETY: as for `safe!`.
        F64x4(unsafe {
            arch::_mm256_round_pd::<{ arch::_MM_FROUND_TO_ZERO | arch::_MM_FROUND_NO_EXC }>(self.0)
        })
    }

    /// Each lane truncated to an `i32` (lanes beyond its range or NaN give `i32::MIN`), as
    /// indices: for lanes that hold small whole numbers, one instruction for all four.
    #[inline(always)]
    pub fn to_indices(self) -> [usize; LANES] {
        // SAFETY: as for `safe!`; and `__m128i` is four `i32`s, of the same size.
        let i = unsafe {
            std::mem::transmute::<arch::__m128i, [i32; LANES]>(arch::_mm256_cvttpd_epi32(self.0))
        };
        i.map(|i| i as usize)
    }

    /// Writes the lanes' values into `x` (one store).
    #[inline(always)]
    pub fn store(self, x: &mut [f64; LANES]) {
        // SAFETY: as for `safe!`; and `x` is four `f64`s, writable for the 32-byte store (which
        // needs no alignment).
        unsafe { arch::_mm256_storeu_pd(x.as_mut_ptr(), self.0) }
    }

    /// The lanes' values.
    #[inline(always)]
    pub fn to_array(self) -> [f64; LANES] {
        // SAFETY: `__m256d` is four `f64`s, of the same size, and any bits are a valid `f64`.
        unsafe { std::mem::transmute::<__m256d, [f64; LANES]>(self.0) }
    }

    #[inline(always)]
    pub fn abs(self) -> F64x4 {
        let bits = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
        F64x4(_mm256_and_pd(self.0, bits))
    }

    #[inline(always)]
    pub fn sqrt(self) -> F64x4 {
        F64x4(_mm256_sqrt_pd(self.0))
    }

    /// [`f64::max`] in each lane: the other value where one is NaN.
    #[inline(always)]
    pub fn max(self, o: F64x4) -> F64x4 {
        // `maxpd(a, b)` is `if a > b { a } else { b }`. With `a` the other value, that is the
        // scalar `f64::max` (`self` where they are equal, as for −0.0 and 0.0, or where the
        // other is NaN) except where `self` is NaN, which gives the other value.
        let m = _mm256_max_pd(o.0, self.0);
        let nan = cmp::<{ arch::_CMP_UNORD_Q }>(self.0, self.0);
        F64x4(_mm256_blendv_pd(m, o.0, nan))
    }
}

impl M4 {
    /// `if m { a } else { b }` in each lane.
    #[inline(always)]
    pub fn select(self, a: F64x4, b: F64x4) -> F64x4 {
        F64x4(_mm256_blendv_pd(b.0, a.0, self.0))
    }

    /// Lane `l`'s truth value in bit `l`.
    #[inline(always)]
    pub fn bits(self) -> u32 {
        _mm256_movemask_pd(self.0) as u32
    }

    /// Whether any lane holds.
    #[inline(always)]
    pub fn any(self) -> bool {
        _mm256_movemask_pd(self.0) != 0
    }

    /// Whether every lane holds.
    #[inline(always)]
    pub fn all(self) -> bool {
        _mm256_movemask_pd(self.0) == (1 << LANES) - 1
    }
}

macro_rules! binary {
    ($($op:ident $f:ident $intrinsic:ident),*) => {$(
        impl $op for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, o: F64x4) -> F64x4 {
                F64x4($intrinsic(self.0, o.0))
            }
        }
    )*};
}
binary!(Add add _mm256_add_pd, Sub sub _mm256_sub_pd, Mul mul _mm256_mul_pd, Div div _mm256_div_pd);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        F64x4(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)))
    }
}

impl BitAnd for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitand(self, o: M4) -> M4 {
        M4(_mm256_and_pd(self.0, o.0))
    }
}

impl BitOr for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitor(self, o: M4) -> M4 {
        M4(_mm256_or_pd(self.0, o.0))
    }
}

impl Not for M4 {
    type Output = M4;
    #[inline(always)]
    fn not(self) -> M4 {
        let ones = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
        M4(_mm256_xor_pd(self.0, ones))
    }
}

crate::lane::vector_lane!(F64x4, M4, Avx2, 4);
