//! A number per lane in one AVX-512 register, eight lanes, with the arithmetic of `f64` lane by
//! lane: the same types and operations as `v4` (whose notes say why intrinsics), for the same
//! code compiled a second time, eight lanes wide.
//!
//! Every operation is the `f64` one in each lane (IEEE, correctly rounded, no fused
//! multiply-adds), so a formula written with [`F64x8`] gives in each lane the bits the same formula
//! gives in `f64`; the tests (shared with `v4`) hold each operation to that, signed zeros, NaN and
//! infinities included. A truth value per lane is a bit of a mask register.
//!
//! Soundness: the AVX-512 intrinsics may run only on a CPU that has AVX-512F and AVX-512DQ.
//! Every [`F64x8`] and [`M8`] is made through an [`Avx512`], which only [`Avx512::detect`] makes, after
//! asking the CPU; so where a value of either type exists, the CPU has them, and the operations
//! on it are safe.

use std::arch::x86_64 as arch;
use std::arch::x86_64::{__m256i, __m512d, __mmask8};
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

const LANES: usize = 8;

/// Proof that this CPU has AVX-512F and AVX-512DQ (the name is `v4`'s, so that the same code
/// builds with either).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Avx512(());

impl Avx512 {
    /// The proof, where the CPU has AVX-512F and AVX-512DQ.
    pub fn detect() -> Option<Avx512> {
        let has = std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512dq");
        has.then_some(Avx512(()))
    }

    /// The same value in every lane.
    #[inline(always)]
    pub fn splat(self, x: f64) -> F64x8 {
        F64x8(_mm512_set1_pd(x))
    }

    /// The lanes' values.
    #[inline(always)]
    pub fn lanes(self, x: [f64; LANES]) -> F64x8 {
        // SAFETY: `__m512d` is eight `f64`s, of the same size, lane `l` the `l`-th.
        F64x8(unsafe { std::mem::transmute::<[f64; LANES], __m512d>(x) })
    }

    /// The eight numbers of `x`, lane by lane (one load).
    #[inline(always)]
    pub fn load(self, x: &[f64; LANES]) -> F64x8 {
        self.lanes(*x)
    }

    /// Each lane's pair `x[l]` as two vectors: the pairs' first numbers, one to a lane, and
    /// their second numbers.
    #[inline(always)]
    pub fn pairs(self, x: [&[f64; 2]; LANES]) -> (F64x8, F64x8) {
        (self.each(|l| x[l][0]), self.each(|l| x[l][1]))
    }

    /// True in the lanes where `f` holds.
    #[inline(always)]
    pub fn mask(self, f: impl Fn(usize) -> bool) -> M8 {
        M8((0..LANES).fold(0, |m, l| m | (u8::from(f(l)) << l)))
    }
}

/// The AVX-512 intrinsics used here, as safe functions for this module.
macro_rules! safe {
    ($($name:ident($($a:ident: $t:ty),*) -> $r:ty;)*) => {$(
        #[inline(always)]
        fn $name($($a: $t),*) -> $r {
            // SAFETY: each is called only by the methods of `Avx512`, `F64x8` and `M8`, and a value of
            // one of those exists only where `Avx512::detect` found AVX-512F and AVX-512DQ (see
            // the module's notes). None of them takes a pointer.
            unsafe { arch::$name($($a),*) }
        }
    )*};
}
safe! {
    _mm512_add_pd(a: __m512d, b: __m512d) -> __m512d;
    _mm512_sub_pd(a: __m512d, b: __m512d) -> __m512d;
    _mm512_mul_pd(a: __m512d, b: __m512d) -> __m512d;
    _mm512_div_pd(a: __m512d, b: __m512d) -> __m512d;
    _mm512_max_pd(a: __m512d, b: __m512d) -> __m512d;
    _mm512_sqrt_pd(a: __m512d) -> __m512d;
    _mm512_abs_pd(a: __m512d) -> __m512d;
    _mm512_xor_pd(a: __m512d, b: __m512d) -> __m512d;
    _mm512_mask_blend_pd(k: __mmask8, a: __m512d, b: __m512d) -> __m512d;
    _mm512_set1_pd(a: f64) -> __m512d;
    _mm512_cvttpd_epi32(a: __m512d) -> __m256i;
}

/// The comparison `P` (an `_CMP_*` predicate) of each lane.
#[inline(always)]
fn cmp<const P: i32>(a: __m512d, b: __m512d) -> __mmask8 {
    // SAFETY: as for `safe!`.
    unsafe { arch::_mm512_cmp_pd_mask::<P>(a, b) }
}

/// One `f64` per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct F64x8(__m512d);

/// One truth value per lane, a bit each.
#[derive(Debug, Clone, Copy)]
pub(crate) struct M8(__mmask8);

impl F64x8 {
    /// The proof of AVX-512 that any lanes are.
    #[inline(always)]
    pub fn avx(self) -> Avx512 {
        Avx512(())
    }

    /// [`f64::trunc`] in each lane.
    #[inline(always)]
    pub fn trunc(self) -> F64x8 {
        // SAFETY: as for `safe!`.
        F64x8(unsafe {
            arch::_mm512_roundscale_pd::<{ arch::_MM_FROUND_TO_ZERO | arch::_MM_FROUND_NO_EXC }>(
                self.0,
            )
        })
    }

    /// Each lane truncated to an `i32` (lanes beyond its range or NaN give `i32::MIN`), as
    /// indices: for lanes that hold small whole numbers, one instruction for all eight.
    #[inline(always)]
    pub fn to_indices(self) -> [usize; LANES] {
        // SAFETY: `__m256i` is eight `i32`s, of the same size, and any bits are a valid `i32`.
        let i =
            unsafe { std::mem::transmute::<__m256i, [i32; LANES]>(_mm512_cvttpd_epi32(self.0)) };
        i.map(|i| i as usize)
    }

    /// Writes the lanes' values into `x`.
    #[inline(always)]
    pub fn store(self, x: &mut [f64; LANES]) {
        *x = self.to_array();
    }

    /// The lanes' values.
    #[inline(always)]
    pub fn to_array(self) -> [f64; LANES] {
        // SAFETY: `__m512d` is eight `f64`s, of the same size, and any bits are a valid `f64`.
        unsafe { std::mem::transmute::<__m512d, [f64; LANES]>(self.0) }
    }

    #[inline(always)]
    pub fn abs(self) -> F64x8 {
        F64x8(_mm512_abs_pd(self.0))
    }

    #[inline(always)]
    pub fn sqrt(self) -> F64x8 {
        F64x8(_mm512_sqrt_pd(self.0))
    }

    /// [`f64::max`] in each lane: the other value where one is NaN (as `v4`'s).
    #[inline(always)]
    pub fn max(self, o: F64x8) -> F64x8 {
        let m = _mm512_max_pd(o.0, self.0);
        let nan = cmp::<{ arch::_CMP_UNORD_Q }>(self.0, self.0);
        F64x8(_mm512_mask_blend_pd(nan, m, o.0))
    }
}

impl M8 {
    /// `if m { a } else { b }` in each lane.
    #[inline(always)]
    pub fn select(self, a: F64x8, b: F64x8) -> F64x8 {
        F64x8(_mm512_mask_blend_pd(self.0, b.0, a.0))
    }

    /// Lane `l`'s truth value in bit `l`.
    #[inline(always)]
    pub fn bits(self) -> u32 {
        u32::from(self.0)
    }

    /// Whether any lane holds.
    #[inline(always)]
    pub fn any(self) -> bool {
        self.0 != 0
    }

    /// Whether every lane holds.
    #[inline(always)]
    pub fn all(self) -> bool {
        self.0 == u8::MAX
    }
}

macro_rules! binary {
    ($($op:ident $f:ident $intrinsic:ident),*) => {$(
        impl $op for F64x8 {
            type Output = F64x8;
            #[inline(always)]
            fn $f(self, o: F64x8) -> F64x8 {
                F64x8($intrinsic(self.0, o.0))
            }
        }
    )*};
}
binary!(Add add _mm512_add_pd, Sub sub _mm512_sub_pd, Mul mul _mm512_mul_pd, Div div _mm512_div_pd);

impl Neg for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn neg(self) -> F64x8 {
        F64x8(_mm512_xor_pd(self.0, _mm512_set1_pd(-0.0)))
    }
}

impl BitAnd for M8 {
    type Output = M8;
    #[inline(always)]
    fn bitand(self, o: M8) -> M8 {
        M8(self.0 & o.0)
    }
}

impl BitOr for M8 {
    type Output = M8;
    #[inline(always)]
    fn bitor(self, o: M8) -> M8 {
        M8(self.0 | o.0)
    }
}

impl Not for M8 {
    type Output = M8;
    #[inline(always)]
    fn not(self) -> M8 {
        M8(!self.0)
    }
}

crate::lane::vector_lane!(F64x8, M8, Avx512, 8);
