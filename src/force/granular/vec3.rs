//! 3-vector arithmetic in LAMMPS's evaluation order (spec "bit-exactness rules").
//!
//! Room: plain functions on `[f64; 3]`. Every expression is written left to right as the
//! spec states it; no `mul_add`, so no fused rounding.

pub type V3 = [f64; 3];

#[inline]
pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
pub fn len(a: V3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

#[inline]
pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `s*v` per component.
#[inline]
pub fn scale(s: f64, v: V3) -> V3 {
    [s * v[0], s * v[1], s * v[2]]
}

#[inline]
pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline]
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Unit vector: `s = 1/sqrt(a·a)` first, then `a_k*s` (never divide by the length).
#[inline]
pub fn unit(a: V3) -> V3 {
    let s = 1.0 / (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Removes the `m` component of `v` and rescales to the old length (0 if it collapses).
/// `dot(v,m)` and `|v|` are taken before `v` is modified (spec §5.2).
#[inline]
pub fn keep_length_projection(v: V3, m: V3) -> V3 {
    let rsht = dot(v, m);
    let s0 = len(v);
    let w = sub(v, scale(rsht, m));
    let s1 = len(w);
    scale(if s1 > 0.0 { s0 / s1 } else { 0.0 }, w)
}
