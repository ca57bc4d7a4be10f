//! Euclidean lengths as Python's `math.hypot` and `math.dist` compute them, bit for bit
//! (CPython's `vector_norm`: lossless scaling and squaring, a compensated sum and one
//! differential correction of the square root), so a length the core computes for the
//! exporter equals the one Python computed before and the programs stay byte-identical.
//! Plain `f64::hypot` (the C library's) can differ from it in the last bit.

/// `x * y` as a high part and the exact rest (`fma`).
fn mul_exact(x: f64, y: f64) -> (f64, f64) {
    let z = x * y;
    (z, x.mul_add(y, -z))
}

/// `a + b` as a high part and the exact rest, for `|a| >= |b|`.
fn sum_exact(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, (a - s) + b)
}

/// The exponent `e` of `frexp(x)` (`x = m * 2^e`, `0.5 <= m < 1`) of a positive normal `x`.
fn exponent(x: f64) -> i32 {
    #[allow(clippy::cast_possible_truncation, clippy::cast_possible_wrap)]
    let biased = ((x.to_bits() >> 52) & 0x7ff) as i32;
    biased - 1022
}

/// CPython's `vector_norm(n, vec, max, found_nan)` for absolute values `v` with maximum `max`.
fn vector_norm(v: &mut [f64], max: f64) -> f64 {
    if max.is_infinite() {
        return max;
    }
    if v.iter().any(|x| x.is_nan()) {
        return f64::NAN;
    }
    if max == 0.0 || v.len() <= 1 {
        return max;
    }
    if max < f64::MIN_POSITIVE {
        // subnormal: scale up to normals first (as CPython does)
        for x in v.iter_mut() {
            *x /= f64::MIN_POSITIVE;
        }
        return f64::MIN_POSITIVE * vector_norm(v, max / f64::MIN_POSITIVE);
    }
    let scale = 2f64.powi(-exponent(max));
    let (mut csum, mut frac1, mut frac2) = (1.0f64, 0.0f64, 0.0f64);
    for &x in v.iter() {
        let x = x * scale;
        let (hi, lo) = mul_exact(x, x);
        let (s, r) = sum_exact(csum, hi);
        csum = s;
        frac1 += lo;
        frac2 += r;
    }
    let mut h = (csum - 1.0 + (frac1 + frac2)).sqrt();
    let (hi, lo) = mul_exact(-h, h);
    let (s, r) = sum_exact(csum, hi);
    csum = s;
    frac1 += lo;
    frac2 += r;
    let x = csum - 1.0 + (frac1 + frac2);
    h += x / (2.0 * h);
    h / scale
}

fn norm<const N: usize>(mut v: [f64; N]) -> f64 {
    let mut max = 0.0f64;
    for x in &mut v {
        *x = x.abs();
        if *x > max {
            max = *x;
        }
    }
    vector_norm(&mut v, max)
}

/// `math.hypot(x, y)`.
#[must_use]
pub fn py_hypot(x: f64, y: f64) -> f64 {
    norm([x, y])
}

/// `math.dist(p, q)` of two points in the plane.
#[must_use]
pub fn py_dist2(p: (f64, f64), q: (f64, f64)) -> f64 {
    norm([p.0 - q.0, p.1 - q.1])
}

/// `math.dist(p, q)` of two points in space.
#[must_use]
pub fn py_dist3(p: [f64; 3], q: [f64; 3]) -> f64 {
    norm([p[0] - q[0], p[1] - q[1], p[2] - q[2]])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_are_exact_where_they_can_be_and_special_values_pass() {
        assert_eq!(py_hypot(3.0, 4.0), 5.0);
        assert_eq!(py_dist3([1.0, 2.0, 2.0], [0.0, 0.0, 0.0]), 3.0);
        assert_eq!(py_hypot(0.0, 0.0), 0.0);
        assert!(py_hypot(f64::NAN, 1.0).is_nan());
        assert_eq!(py_hypot(f64::INFINITY, f64::NAN), f64::INFINITY);
        assert_eq!(py_hypot(5e-324, 0.0), 5e-324);
        // values Python 3.11 gives (math.hypot / math.dist)
        assert_eq!(
            py_hypot(0.1, 0.2).to_bits(),
            0.223_606_797_749_979_f64.to_bits()
        );
        assert_eq!(py_dist2((1.0, 1.0), (0.0, 0.0)), std::f64::consts::SQRT_2);
    }
}
