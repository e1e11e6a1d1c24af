//! AVL's mean-line slope tables: how AVL turns NACA designations and airfoil coordinates into
//! the camber slopes its lattice sees, reproduced step by step so that an `.avl` file gives
//! AVL's normals to the last digits.
//!
//! AVL (Drela & Youngren, AVL 3.x: `ainput.f`, `airutil.f`, `spline.f`, `sgutil.f`) stores each
//! section's mean line as slopes at 50 chord stations and reads them with Akima's local cubic
//! (Akima, J. ACM 17(4) 1970) at each control point. From coordinates it first fits cubic
//! splines x(s), y(s) in arc length s (zero third derivative at the ends, `SEGSPL`), finds the
//! leading edge as the point of minimum x (Newton on dx/ds = 0), scales the airfoil to unit
//! chord, and takes the mean line at 50 cosine-spaced stations as the average of the upper and
//! lower spline heights (`GETCAM`).

use super::camber::Camber;
use crate::{Error, Result};

/// Number of mean-line stations AVL keeps per section (`MIN(50, IBX)`).
const STATIONS: usize = 50;

/// Akima interpolation of `y(x)` at `xx` (AVL's `AKIMA`): value and slope. `x` ascending or
/// descending; beyond the ends the end slopes are extrapolated quadratically.
pub fn akima(x: &[f64], y: &[f64], xx: f64) -> (f64, f64) {
    let n = x.len();
    if n == 0 {
        return (0.0, 0.0);
    }
    if x[0] == x[n - 1] {
        return (y[0], 0.0);
    }
    let order = if x[0] > x[n - 1] { -1.0 } else { 1.0 };
    // 1-based indices as in the original, to keep the end rules legible.
    let (mut ibot, mut itop) = (1usize, n);
    let xxo = xx * order;
    let mut i;
    loop {
        let nstep = (itop - ibot) / 2;
        i = ibot + nstep;
        let xo = x[i - 1] * order;
        if xxo >= xo {
            ibot = i;
        } else {
            itop = i;
        }
        if nstep == 0 {
            break;
        }
    }
    let mut d = [0.0f64; 5];
    for (j, dj) in d.iter_mut().enumerate() {
        let k = i as i64 + j as i64 - 1; // K = I + (J-2) with J 1-based
        if k > 1 && k <= n as i64 {
            let k = k as usize;
            *dj = (y[k - 1] - y[k - 2]) / (x[k - 1] - x[k - 2]);
        }
    }
    if n == 2 {
        d[1] = d[2];
    }
    if i + 2 > n {
        d[3] = 2.0 * d[2] - d[1];
    }
    if i + 3 > n {
        d[4] = 2.0 * d[3] - d[2];
    }
    if i < 2 {
        d[1] = 2.0 * d[2] - d[3];
    }
    if i < 3 {
        d[0] = 2.0 * d[1] - d[2];
    }
    let mut t = [0.0; 2];
    for (j, tj) in t.iter_mut().enumerate() {
        let mut a = (d[j + 3] - d[j + 2]).abs();
        let mut b = (d[j + 1] - d[j]).abs();
        if a + b == 0.0 {
            a = 1.0;
            b = 1.0;
        }
        *tj = (a * d[j + 1] + b * d[j + 2]) / (a + b);
    }
    if xx == x[i] {
        return (y[i], t[1]);
    }
    let xint = x[i] - x[i - 1];
    let xdif = xx - x[i - 1];
    let p0 = y[i - 1];
    let p1 = t[0];
    let p2 = (3.0 * d[2] - 2.0 * t[0] - t[1]) / xint;
    let p3 = (t[0] + t[1] - 2.0 * d[2]) / (xint * xint);
    (
        p0 + xdif * (p1 + xdif * (p2 + xdif * p3)),
        p1 + xdif * (2.0 * p2 + xdif * (3.0 * p3)),
    )
}

/// AVL's slope table of a NACA 4-digit mean line (`NACA` keyword): 50 uniform stations over
/// the airfoil's chord range `range` (AVL's optional X1 X2, normally 0..1), analytic slope
/// 2m(p − x)/p² ahead of the maximum camber, 2m(p − x)/(1 − p)² behind, 0 at it; the stations
/// are then renumbered 0..1 over the section's chord (`NRMLIZ`).
pub fn naca_slopes(m: f64, p: f64, range: (f64, f64)) -> Camber {
    let stations = uniform_stations(range);
    let s = stations
        .iter()
        .map(|&xf| {
            if xf < p {
                m * 2.0 * (p - xf) / (p * p)
            } else if xf > p {
                m * 2.0 * (p - xf) / ((1.0 - p) * (1.0 - p))
            } else {
                0.0
            }
        })
        .collect();
    Camber::Slopes {
        x: normalised(stations),
        s,
    }
}

/// 50 uniform stations from `range.0` to `range.1`.
fn uniform_stations(range: (f64, f64)) -> Vec<f64> {
    (0..STATIONS)
        .map(|i| range.0 + (range.1 - range.0) * (i as f64 / (STATIONS - 1) as f64))
        .collect()
}

/// AVL's `NRMLIZ`: (x − x₁)/(xₙ − x₁).
fn normalised(mut x: Vec<f64>) -> Vec<f64> {
    let n = x.len();
    let x1 = x[0];
    let dx = if x[n - 1] - x1 == 0.0 {
        1.0
    } else {
        x[n - 1] - x1
    };
    x.iter_mut().for_each(|v| *v = (*v - x1) / dx);
    x
}

/// AVL's flat default section: slopes 0 at x = 0 and 1.
pub fn flat_slopes() -> Camber {
    Camber::Slopes {
        x: vec![0.0, 1.0],
        s: vec![0.0, 0.0],
    }
}

/// Spline derivative array of `x(s)` with zero third derivative at both ends (AVL's `SPLIND`
/// with end conditions −999), solved by the tridiagonal sweep of `TRISOL`. A segment of one
/// point (between two corners of an airfoil with a point repeated three times) has no spline:
/// its derivative is 0, where AVL would read past its arrays.
fn splind(x: &[f64], s: &[f64]) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return vec![0.0; n];
    }
    let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut xs = vec![0.0; n];
    for i in 1..n - 1 {
        let dsm = s[i] - s[i - 1];
        let dsp = s[i + 1] - s[i];
        b[i] = dsp;
        a[i] = 2.0 * (dsm + dsp);
        c[i] = dsm;
        xs[i] = 3.0 * ((x[i + 1] - x[i]) * dsm / dsp + (x[i] - x[i - 1]) * dsp / dsm);
    }
    a[0] = 1.0;
    c[0] = 1.0;
    xs[0] = 2.0 * (x[1] - x[0]) / (s[1] - s[0]);
    b[n - 1] = 1.0;
    a[n - 1] = 1.0;
    xs[n - 1] = 2.0 * (x[n - 1] - x[n - 2]) / (s[n - 1] - s[n - 2]);
    if n == 2 {
        b[n - 1] = 1.0;
        a[n - 1] = 2.0;
        xs[n - 1] = 3.0 * (x[n - 1] - x[n - 2]) / (s[n - 1] - s[n - 2]);
    }
    for k in 1..n {
        let km = k - 1;
        c[km] /= a[km];
        xs[km] /= a[km];
        a[k] -= b[k] * c[km];
        xs[k] -= b[k] * xs[km];
    }
    xs[n - 1] /= a[n - 1];
    for k in (0..n - 1).rev() {
        xs[k] -= c[k] * xs[k + 1];
    }
    xs
}

/// `SEGSPL`: [`splind`] on each segment between repeated arc-length values (corners).
fn segspl(x: &[f64], s: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut xs = vec![0.0; n];
    let mut start = 0;
    for iseg in 1..n.saturating_sub(2) {
        if s[iseg] == s[iseg + 1] {
            let d = splind(&x[start..=iseg], &s[start..=iseg]);
            xs[start..=iseg].copy_from_slice(&d);
            start = iseg + 1;
        }
    }
    let d = splind(&x[start..], &s[start..]);
    xs[start..].copy_from_slice(&d);
    xs
}

/// The spline interval [s(i−1), s(i)] holding `ss` (AVL's bisection, 1-based `i` ≥ 2).
fn interval(ss: f64, s: &[f64]) -> usize {
    let (mut ilow, mut i) = (1usize, s.len());
    while i - ilow > 1 {
        let imid = (i + ilow) / 2;
        if ss < s[imid - 1] {
            i = imid;
        } else {
            ilow = imid;
        }
    }
    i
}

/// Spline value, first and second derivative at `ss` (`SEVAL`, `DEVAL`, `D2VAL`).
fn seval(ss: f64, x: &[f64], xs: &[f64], s: &[f64]) -> (f64, f64, f64) {
    let i = interval(ss, s);
    let ds = s[i - 1] - s[i - 2];
    let t = (ss - s[i - 2]) / ds;
    let cx1 = ds * xs[i - 2] - x[i - 1] + x[i - 2];
    let cx2 = ds * xs[i - 1] - x[i - 1] + x[i - 2];
    let v = t * x[i - 1] + (1.0 - t) * x[i - 2] + (t - t * t) * ((1.0 - t) * cx1 - t * cx2);
    let d = (x[i - 1] - x[i - 2] + (1.0 - 4.0 * t + 3.0 * t * t) * cx1 + t * (3.0 * t - 2.0) * cx2)
        / ds;
    let d2 = ((6.0 * t - 4.0) * cx1 + (6.0 * t - 2.0) * cx2) / (ds * ds);
    (v, d, d2)
}

/// `SINVRT`: Newton for s with x(s) = `xi`, from the guess `si` (10 steps, as AVL).
fn sinvrt(mut si: f64, xi: f64, x: &[f64], xs: &[f64], s: &[f64]) -> f64 {
    let range = s[s.len() - 1] - s[0];
    for _ in 0..10 {
        let (v, d, _) = seval(si, x, xs, s);
        let ds = -(v - xi) / d;
        si += ds;
        if (ds / range).abs() < 1e-5 {
            break;
        }
    }
    si
}

/// AVL's slope table from airfoil coordinates (`AFILE`, `AIRFOIL`): `GETCAM` then Akima slopes
/// of the mean line at 50 uniform stations. Points run as in the file (trailing edge, upper
/// surface, leading edge, lower surface). `source` names the airfoil in errors.
pub fn slopes_from_coordinates(
    points: &[(f64, f64)],
    range: (f64, f64),
    source: &str,
) -> Result<Camber> {
    let (xc, yc, _) = mean_line(points, true, source)?;
    let nc = STATIONS;
    // Slopes at 50 uniform stations between the leading and trailing edge, then the stations
    // normalised to 0..1 (NRMLIZ).
    let (x0, x1) = (xc[0], xc[nc - 1]);
    let xa: Vec<f64> = uniform_stations(range)
        .into_iter()
        .map(|xf| x0 + xf * (x1 - x0))
        .collect();
    let sa: Vec<f64> = xa.iter().map(|&xx| akima(&xc, &yc, xx).1).collect();
    Ok(Camber::Slopes {
        x: normalised(xa),
        s: sa,
    })
}

/// AVL's `GETCAM` (airutil.f) at its 50 stations: the mean line x, y and the thickness
/// (upper minus lower y) of an outline given as in an airfoil file (trailing edge, upper
/// surface, leading edge, lower surface), on cosine-spaced x from the leading point (the
/// outline's leftmost point on its spline) to the mean trailing point. With `normalise` the
/// outline is first scaled to unit chord with its leading point at x = 0 (`NORMIT`, as for
/// AFILE sections); without, it stays in the file's units (BFIL body outlines).
pub fn mean_line(
    points: &[(f64, f64)],
    normalise: bool,
    source: &str,
) -> Result<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let fail = |m: String| Error::parse(source, None, None, m);
    let n = points.len();
    if n < 5 {
        return Err(fail(format!(
            "airfoil needs at least 5 coordinate points, got {n}"
        )));
    }
    if points.iter().any(|(a, b)| !a.is_finite() || !b.is_finite()) {
        return Err(fail("airfoil coordinates must be finite numbers".into()));
    }
    let mut x: Vec<f64> = points.iter().map(|p| p.0).collect();
    let mut y: Vec<f64> = points.iter().map(|p| p.1).collect();
    let mut s = vec![0.0; n];
    for i in 1..n {
        s[i] = s[i - 1] + ((x[i] - x[i - 1]).powi(2) + (y[i] - y[i - 1]).powi(2)).sqrt();
    }
    if s[0] == s[1] || s[n - 1] == s[n - 2] {
        return Err(fail("airfoil's first or last point is duplicated".into()));
    }
    let xp = segspl(&x, &s);
    let yp = segspl(&y, &s);
    // LEFIND: first point where x starts to increase, then Newton on dx/ds = 0.
    let first_up = (1..n).find(|&i| x[i] > x[i - 1]).unwrap_or(n - 1);
    let guess = s[first_up - 1];
    let sref = s[n - 1] - s[0];
    let mut sle = guess;
    let mut found = false;
    for _ in 0..20 {
        let (_, d, d2) = seval(sle, &x, &xp, &s);
        let dsle = -d / d2;
        sle += dsle;
        if !sle.is_finite() {
            break;
        }
        if (dsle.abs() / sref) < 1e-5 {
            found = true;
            break;
        }
    }
    if !found {
        sle = guess;
    }
    let xle = seval(sle, &x, &xp, &s).0;
    let xte = 0.5 * (x[0] + x[n - 1]);
    if !(xte - xle).is_finite() || xte - xle == 0.0 {
        return Err(fail("airfoil has zero chord".into()));
    }
    if normalise {
        // NORMIT: unit chord, leading edge at x = 0.
        let dnorm = 1.0 / (xte - xle);
        for i in 0..n {
            x[i] = (x[i] - xle) * dnorm;
            y[i] *= dnorm;
            s[i] *= dnorm;
        }
        // The spline derivatives dx/ds, dy/ds are unchanged by a common scaling (NORMIT keeps
        // them).
        sle *= dnorm;
    }
    let xle = seval(sle, &x, &xp, &s).0;
    let yle = seval(sle, &y, &yp, &s).0;
    let xte = 0.5 * (x[0] + x[n - 1]);
    let pi = 4.0 * 1.0f64.atan();
    let nc = STATIONS;
    let mut xc = vec![xle];
    let mut yc = vec![yle];
    let mut tc = vec![0.0];
    let (mut su, mut sl) = (sle - 0.01, sle + 0.01);
    for i in 2..=nc {
        let xout = xle + (xte - xle) * 0.5 * (1.0 - (pi * (i - 1) as f64 / (nc - 1) as f64).cos());
        su = sinvrt(su, xout, &x, &xp, &s);
        let yu = seval(su, &y, &yp, &s).0;
        sl = sinvrt(sl, xout, &x, &xp, &s);
        let yl = seval(sl, &y, &yp, &s).0;
        xc.push(xout);
        yc.push(0.5 * (yu + yl));
        tc.push(yu - yl);
    }
    if xc.iter().chain(&yc).chain(&tc).any(|v| !v.is_finite()) {
        return Err(fail(
            "airfoil mean line could not be found (are the points in the usual order: trailing edge, upper surface, leading edge, lower surface?)".into(),
        ));
    }
    Ok((xc, yc, tc))
}

#[cfg(test)]
mod tests {
    // Found by the fuzzing soak (`avl` target, docs/robustness.md): an inline AIRFOIL whose
    // points repeat three times in a row made a corner segment of one point, and the spline
    // indexed past it.
    #[test]
    fn an_airfoil_with_a_point_repeated_three_times_is_not_a_panic() {
        let points = [
            (1.0, 0.0),
            (0.5, 0.06),
            (0.5, 0.06),
            (0.5, 0.06),
            (0.0, 0.0),
            (0.5, -0.04),
            (1.0, 0.0),
        ];
        // Either a mean line or a clear error; never a panic or a non-finite slope.
        if let Ok(super::Camber::Slopes { s, .. }) =
            super::slopes_from_coordinates(&points, (0.0, 1.0), "t.avl")
        {
            assert!(s.iter().all(|v| v.is_finite()));
        }
        assert_eq!(super::splind(&[0.3], &[0.0]), vec![0.0]);
        assert!(super::splind(&[], &[]).is_empty());
    }

    use super::*;

    #[test]
    fn akima_reproduces_a_cubic_through_its_points_between_them_closely() {
        let x: Vec<f64> = (0..20).map(|i| i as f64 / 19.0).collect();
        let y: Vec<f64> = x.iter().map(|v| v * v).collect();
        // A parabola: Akima's slopes at interior points are exact for a quadratic.
        let (v, d) = akima(&x, &y, 0.3);
        assert!((v - 0.09).abs() < 1e-12 && (d - 0.6).abs() < 1e-12);
    }

    #[test]
    fn naca_coordinates_give_the_naca_slope_table() {
        // NACA 2412 coordinates (camber ± thickness normal to... vertical here), then GETCAM.
        let (m, p) = (0.02, 0.4);
        let z = |x: f64| {
            if x < p {
                m / (p * p) * (2.0 * p * x - x * x)
            } else {
                m / ((1.0 - p) * (1.0 - p)) * ((1.0 - 2.0 * p) + 2.0 * p * x - x * x)
            }
        };
        let t = |x: f64| {
            0.6 * (0.2969 * x.sqrt() - 0.126 * x - 0.3516 * x * x + 0.2843 * x.powi(3)
                - 0.1036 * x.powi(4))
        };
        let k = 120;
        let xs: Vec<f64> = (0..=k)
            .map(|i| 0.5 * (1.0 - (std::f64::consts::PI * i as f64 / k as f64).cos()))
            .collect();
        let mut pts: Vec<(f64, f64)> = xs.iter().rev().map(|&x| (x, z(x) + t(x))).collect();
        pts.extend(xs.iter().skip(1).map(|&x| (x, z(x) - t(x))));
        let Camber::Slopes { x, s } = slopes_from_coordinates(&pts, (0.0, 1.0), "test").unwrap()
        else {
            panic!("slope table expected");
        };
        assert_eq!(x.len(), 50);
        let exact = naca_slopes(m, p, (0.0, 1.0));
        for xx in [0.1, 0.3, 0.6, 0.9] {
            let a = akima(&x, &s, xx).0;
            let b = exact.slope(xx);
            assert!((a - b).abs() < 2e-3, "x = {xx}: {a} vs {b}");
        }
    }
}
