//! 3-vector arithmetic in LAMMPS's evaluation order (spec "bit-exactness rules").
//!
//! Room: plain functions on `[T; 3]` for any kernel number `T` (`f64`, or four lanes of
//! them: `super::real`). Every expression is written left to right as the spec states
//! it; no `mul_add`, so no fused rounding.
use super::real::{k, Real};

pub type V3<T = f64> = [T; 3];

#[inline(always)]
pub fn dot<T: Real>(a: V3<T>, b: V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub fn len<T: Real>(a: V3<T>) -> T {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

#[inline(always)]
pub fn cross<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `s*v` per component.
#[inline(always)]
pub fn scale<T: Real>(s: T, v: V3<T>) -> V3<T> {
    [s * v[0], s * v[1], s * v[2]]
}

#[inline(always)]
pub fn add<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
pub fn sub<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// The zero vector.
#[inline(always)]
pub fn zero<T: Real>() -> V3<T> {
    [k(0.0); 3]
}

/// Unit vector: `s = 1/sqrt(a·a)` first, then `a_k*s` (never divide by the length).
#[inline(always)]
pub fn unit<T: Real>(a: V3<T>) -> V3<T> {
    let s = k::<T>(1.0) / (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Removes the `m` component of `v` and rescales to the old length (0 if it collapses).
/// `dot(v,m)` and `|v|` are taken before `v` is modified (spec §5.2).
#[inline(always)]
pub fn keep_length_projection<T: Real>(v: V3<T>, m: V3<T>) -> V3<T> {
    let rsht = dot(v, m);
    let s0 = len(v);
    let w = sub(v, scale(rsht, m));
    let s1 = len(w);
    let z = k::<T>(0.0);
    scale(T::select(s1.gt(z), s0 / s1, z), w)
}
