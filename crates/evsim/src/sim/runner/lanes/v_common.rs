//! What `v4` and `v8` write alike, in terms of each one's own types and intrinsics: compiled into
//! both (as their tests are).

use super::{arch, cmp, Avx, M, V};
use std::ops::{Add, Div, Mul, Sub};

impl Avx {
    /// Each lane's value, from a function of the lane.
    #[inline(always)]
    pub fn each(self, f: impl Fn(usize) -> f64) -> V {
        self.lanes(std::array::from_fn(f))
    }
}

impl V {
    /// Lane `l`'s value.
    #[inline(always)]
    pub fn get(self, l: usize) -> f64 {
        self.to_array()[l]
    }

    /// Whether each lane is NaN.
    #[inline(always)]
    pub fn is_nan(self) -> M {
        M(cmp::<{ arch::_CMP_UNORD_Q }>(self.0, self.0))
    }

    #[inline(always)]
    pub fn eq(self, o: V) -> M {
        M(cmp::<{ arch::_CMP_EQ_OQ }>(self.0, o.0))
    }

    #[inline(always)]
    pub fn lt(self, o: V) -> M {
        M(cmp::<{ arch::_CMP_LT_OQ }>(self.0, o.0))
    }

    #[inline(always)]
    pub fn le(self, o: V) -> M {
        M(cmp::<{ arch::_CMP_LE_OQ }>(self.0, o.0))
    }

    #[inline(always)]
    pub fn gt(self, o: V) -> M {
        M(cmp::<{ arch::_CMP_GT_OQ }>(self.0, o.0))
    }

    #[inline(always)]
    pub fn ge(self, o: V) -> M {
        M(cmp::<{ arch::_CMP_GE_OQ }>(self.0, o.0))
    }

    /// `if b < self { b } else { self }` in each lane (the battery's `lesser`).
    #[inline(always)]
    pub fn lesser(self, b: V) -> V {
        b.lt(self).select(b, self)
    }

    /// `if b > self { b } else { self }` in each lane (the battery's `greater`).
    #[inline(always)]
    pub fn greater(self, b: V) -> V {
        b.gt(self).select(b, self)
    }
}

/// The arithmetic of a lane value with an `f64`, which stands in every lane.
macro_rules! with_f64 {
    ($($op:ident $f:ident),*) => {$(
        impl $op<f64> for V {
            type Output = V;
            #[inline(always)]
            fn $f(self, o: f64) -> V {
                self.$f(self.avx().splat(o))
            }
        }
        impl $op<V> for f64 {
            type Output = V;
            #[inline(always)]
            fn $f(self, o: V) -> V {
                o.avx().splat(self).$f(o)
            }
        }
    )*};
}
with_f64!(Add add, Sub sub, Mul mul, Div div);
