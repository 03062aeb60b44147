//! The number types the contact kernel is written over: one contact (`f64`) or four
//! independent contacts side by side ([`F4`], one per lane).
//!
//! Room: the [`Real`] operations the kernel uses, each exactly one IEEE operation per lane
//! (`+ - * /`, `sqrt`, `abs`, negation, comparisons), so a lane of `F4` computes the same
//! bits as `f64` does: no fused multiply-add, no reassociation, no approximation. A
//! branch of the scalar kernel becomes a per-lane choice ([`Real::select`], [`when`]):
//! both sides are computed where lanes disagree and each lane keeps its own side, which
//! for `f64` is the branch itself.
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// The outcome of a comparison, per lane.
pub trait Mask:
    Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> + From<bool>
{
    /// Some lane is set.
    fn any(self) -> bool;
    /// Every lane is set.
    fn all(self) -> bool;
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

/// A real number of the kernel: `f64`, or one `f64` per lane.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    type M: Mask;
    /// The constant `v` in every lane.
    fn splat(v: f64) -> Self;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    /// `self < o` (false for NaN, as C's).
    fn lt(self, o: Self) -> Self::M;
    /// `self == o`.
    fn eq(self, o: Self) -> Self::M;
    /// `self > o`.
    #[inline(always)]
    fn gt(self, o: Self) -> Self::M {
        o.lt(self)
    }
    /// `self != o` (true for NaN, as C's).
    #[inline(always)]
    fn ne(self, o: Self) -> Self::M {
        !self.eq(o)
    }
    /// `a` in the lanes of `m`, `b` in the others.
    fn select(m: Self::M, a: Self, b: Self) -> Self;
}

/// The constant `v` as a kernel number.
#[inline(always)]
pub fn k<T: Real>(v: f64) -> T {
    T::splat(v)
}

impl Real for f64 {
    type M = bool;
    #[inline(always)]
    fn splat(v: f64) -> f64 {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn lt(self, o: f64) -> bool {
        self < o
    }
    #[inline(always)]
    fn eq(self, o: f64) -> bool {
        self == o
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m {
            a
        } else {
            b
        }
    }
}

/// Values that can be chosen per lane (the vectors of the kernel; numbers use
/// [`Real::select`]).
pub trait Blend: Copy {
    type M: Mask;
    fn blend(m: Self::M, a: Self, b: Self) -> Self;
}

impl<T: Real> Blend for [T; 3] {
    type M = T::M;
    #[inline(always)]
    fn blend(m: T::M, a: [T; 3], b: [T; 3]) -> [T; 3] {
        [
            T::select(m, a[0], b[0]),
            T::select(m, a[1], b[1]),
            T::select(m, a[2], b[2]),
        ]
    }
}

/// `when!(m, a, b)`: `if m { a } else { b }` per lane; only the side some lane takes is
/// evaluated (a macro, so that both sides are always inlined).
macro_rules! when {
    ($m:expr, $a:expr, $b:expr) => {{
        let m = $m;
        if $crate::force::granular::real::Mask::all(m) {
            $a
        } else if !$crate::force::granular::real::Mask::any(m) {
            $b
        } else {
            $crate::force::granular::real::Blend::blend(m, $a, $b)
        }
    }};
}
pub(crate) use when;

/// Lanes of [`F4`].
pub const W: usize = 4;

/// Four independent numbers, one per lane (AVX2's vector of doubles where the processor
/// has it: the engine compiles its callers with the target feature).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct F4(pub [f64; W]);

/// A per-lane condition of [`F4`]: all bits set or none, as the vector compares give.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct M4(pub [u64; W]);

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, o: F4) -> F4 {
                let (a, b) = (self.0, o.0);
                F4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        let a = self.0;
        F4([-a[0], -a[1], -a[2], -a[3]])
    }
}

macro_rules! maskwise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for M4 {
            type Output = M4;
            #[inline(always)]
            fn $f(self, o: M4) -> M4 {
                let (a, b) = (self.0, o.0);
                M4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}
maskwise!(BitAnd, bitand, &);
maskwise!(BitOr, bitor, |);

impl Not for M4 {
    type Output = M4;
    #[inline(always)]
    fn not(self) -> M4 {
        let a = self.0;
        M4([!a[0], !a[1], !a[2], !a[3]])
    }
}

impl From<bool> for M4 {
    #[inline(always)]
    fn from(b: bool) -> M4 {
        M4([m(b); W])
    }
}

impl Mask for M4 {
    #[inline(always)]
    fn any(self) -> bool {
        let a = self.0;
        (a[0] | a[1] | a[2] | a[3]) != 0
    }
    #[inline(always)]
    fn all(self) -> bool {
        let a = self.0;
        (a[0] & a[1] & a[2] & a[3]) == u64::MAX
    }
}

#[inline(always)]
fn m(b: bool) -> u64 {
    (b as u64).wrapping_neg()
}

impl Real for F4 {
    type M = M4;
    #[inline(always)]
    fn splat(v: f64) -> F4 {
        F4([v; W])
    }
    #[inline(always)]
    fn sqrt(self) -> F4 {
        let a = self.0;
        F4([a[0].sqrt(), a[1].sqrt(), a[2].sqrt(), a[3].sqrt()])
    }
    #[inline(always)]
    fn abs(self) -> F4 {
        let a = self.0;
        F4([a[0].abs(), a[1].abs(), a[2].abs(), a[3].abs()])
    }
    #[inline(always)]
    fn lt(self, o: F4) -> M4 {
        let (a, b) = (self.0, o.0);
        M4([
            m(a[0] < b[0]),
            m(a[1] < b[1]),
            m(a[2] < b[2]),
            m(a[3] < b[3]),
        ])
    }
    #[inline(always)]
    fn eq(self, o: F4) -> M4 {
        let (a, b) = (self.0, o.0);
        M4([
            m(a[0] == b[0]),
            m(a[1] == b[1]),
            m(a[2] == b[2]),
            m(a[3] == b[3]),
        ])
    }
    #[inline(always)]
    fn select(mk: M4, a: F4, b: F4) -> F4 {
        let mut o = [0.0; W];
        for l in 0..W {
            let bits = (a.0[l].to_bits() & mk.0[l]) | (b.0[l].to_bits() & !mk.0[l]);
            o[l] = f64::from_bits(bits);
        }
        F4(o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every lane of an `F4` operation is the `f64` operation, bit for bit, including
    /// NaN, infinities, signed zeros and subnormals, and comparisons agree with C's.
    #[test]
    fn lanes_are_scalars() {
        let vals = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            1e-310,
            3.7e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            0.1,
            7.0,
        ];
        for &a in &vals {
            for &b in &vals {
                let x = F4([a, b, a, b]);
                let y = F4([b, a, a, 1.0]);
                let sc = |f: &dyn Fn(f64, f64) -> f64, v: F4| {
                    for l in 0..W {
                        assert_eq!(f(x.0[l], y.0[l]).to_bits(), v.0[l].to_bits());
                    }
                };
                sc(&|p, q| p + q, x + y);
                sc(&|p, q| p - q, x - y);
                sc(&|p, q| p * q, x * y);
                sc(&|p, q| p / q, x / y);
                sc(&|p, _| -p, -x);
                sc(&|p, _| p.sqrt(), x.sqrt());
                sc(&|p, _| p.abs(), x.abs());
                let (lt, eq, gt, ne) = (x.lt(y), x.eq(y), x.gt(y), x.ne(y));
                for l in 0..W {
                    let (p, q) = (x.0[l], y.0[l]);
                    assert_eq!(lt.0[l] != 0, p < q);
                    assert_eq!(eq.0[l] != 0, p == q);
                    assert_eq!(gt.0[l] != 0, p > q);
                    assert_eq!(ne.0[l] != 0, p != q);
                    let s = F4::select(lt, x, y).0[l];
                    assert_eq!(s.to_bits(), if p < q { p } else { q }.to_bits());
                }
            }
        }
        let mk = M4([u64::MAX, 0, u64::MAX, 0]);
        assert!(mk.any() && !mk.all() && (!mk | mk).all() && !(!mk & mk).any());
    }
}
