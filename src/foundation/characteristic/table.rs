//! Monotone piecewise-cubic interpolation (Fritsch and Carlson 1980, PCHIP) of a tabulated
//! curve, with straight-line extrapolation: the spring and damper tables of a vehicle file.

use crate::foundation::error::{Error, Result};

/// Largest |abscissa| of a table: compression (m) or velocity (m/s). A suspension's travel and
/// damper speeds stay far inside it; beyond it the cubic's arithmetic loses its meaning.
pub const MAX_ABSCISSA: f64 = 100.0;

/// Largest |force| of a table (N).
pub const MAX_FORCE_N: f64 = 1e7;

/// A tabulated curve `y(x)` with monotone piecewise-cubic (Fritsch-Carlson PCHIP) interpolation.
///
/// Extrapolation rule: beyond either end the curve continues as a straight line with the end
/// point's tangent, so force keeps rising at the last measured rate.
#[derive(Debug, Clone, PartialEq)]
pub struct MonotoneTable {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Tangents dy/dx at the knots.
    m: Vec<f64>,
    /// Uniform grid over the knot range, each cell no wider than a quarter of the narrowest
    /// segment, so it meets at most two segments: finding the segment is O(1) (the hot path of
    /// every ride simulation).
    cells: Vec<Cell>,
    /// 1 / cell width.
    inv_cell: f64,
    /// End knots and tangents, for the linear extrapolation.
    ends: [(f64, f64, f64); 2],
}

/// One grid cell of a [`MonotoneTable`]: the cubic(s) of the segment(s) it meets, re-expressed in
/// the cell's own coordinate `u` in [0, 1), `y = q0 + q1 u + q2 u^2 + q3 u^3`; `hi` applies from
/// `u >= split` (a knot inside the cell; `split > 1` when there is none).
#[derive(Debug, Clone, PartialEq)]
struct Cell {
    split: f64,
    lo: [f64; 4],
    hi: [f64; 4],
}

impl MonotoneTable {
    /// Builds the table (abscissae within [`MAX_ABSCISSA`], forces within [`MAX_FORCE_N`]); `x` must be strictly increasing and `y` non-decreasing (a spring or damper
    /// whose force falls with deflection or velocity is not physical). `key` names the table in
    /// errors.
    pub fn new(key: &str, x: &[f64], y: &[f64]) -> Result<Self> {
        if x.len() != y.len() {
            return Err(Error::invalid(key, format!("the two columns differ in length ({} and {})", x.len(), y.len())));
        }
        if x.len() < 2 {
            return Err(Error::invalid(key, "a table needs at least two points"));
        }
        for (i, (&xi, &yi)) in x.iter().zip(y).enumerate() {
            if !xi.is_finite() || !yi.is_finite() {
                return Err(Error::invalid(format!("{key}[{i}]"), "values must be finite"));
            }
            if xi.abs() > MAX_ABSCISSA || yi.abs() > MAX_FORCE_N {
                return Err(Error::invalid(
                    format!("{key}[{i}]"),
                    format!(
                        "({xi}, {yi}) lies beyond what a suspension sees (|x| <= {MAX_ABSCISSA} m or m/s, |F| <= {MAX_FORCE_N:e} N)"
                    ),
                ));
            }
        }
        let span = x[x.len() - 1] - x[0];
        for i in 1..x.len() {
            if x[i] > x[i - 1] && x[i] - x[i - 1] < 1e-6 * span {
                return Err(Error::invalid(
                    format!("{key}[{i}]"),
                    format!("{:e} is too close to {:e} (the slope between them would overflow)", x[i], x[i - 1]),
                ));
            }
            if x[i] <= x[i - 1] {
                return Err(Error::invalid(
                    format!("{key}[{i}]"),
                    format!("abscissae must increase strictly ({} after {})", x[i], x[i - 1]),
                ));
            }
            if y[i] < y[i - 1] {
                return Err(Error::invalid(
                    format!("{key}[{i}]"),
                    format!("force must not decrease ({} after {}): not monotone", y[i], y[i - 1]),
                ));
            }
        }
        let n = x.len();
        let delta: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i])).collect();
        let mut m = vec![0.0; n];
        m[0] = delta[0];
        m[n - 1] = delta[n - 2];
        for i in 1..n - 1 {
            // Fritsch-Carlson: weighted harmonic mean of neighbouring secants, zero at extrema.
            if delta[i - 1] * delta[i] <= 0.0 {
                m[i] = 0.0;
            } else {
                let h0 = x[i] - x[i - 1];
                let h1 = x[i + 1] - x[i];
                let w1 = 2.0 * h1 + h0;
                let w2 = h1 + 2.0 * h0;
                m[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
            }
        }
        // Segment i as a cubic in t = (x - x_i) / h_i (Hermite basis expanded).
        let segment = |i: usize| -> [f64; 4] {
            let h = x[i + 1] - x[i];
            let (y0, y1, m0, m1) = (y[i], y[i + 1], h * m[i], h * m[i + 1]);
            [y0, m0, 3.0 * (y1 - y0) - 2.0 * m0 - m1, 2.0 * (y0 - y1) + m0 + m1]
        };
        let span = x[n - 1] - x[0];
        let narrowest = (0..n - 1).map(|i| x[i + 1] - x[i]).fold(f64::INFINITY, f64::min);
        let count = ((4.0 * span / narrowest).ceil() as usize).clamp(1, 1 << 16);
        let width = span / count as f64;
        // Segment i's cubic in the coordinate u of a cell starting at xc: t = a + b u.
        let in_cell = |i: usize, xc: f64| -> [f64; 4] {
            let c = segment(i);
            let inv_h = 1.0 / (x[i + 1] - x[i]);
            let (a, b) = ((xc - x[i]) * inv_h, width * inv_h);
            [
                c[0] + a * (c[1] + a * (c[2] + a * c[3])),
                b * (c[1] + a * (2.0 * c[2] + 3.0 * a * c[3])),
                b * b * (c[2] + 3.0 * a * c[3]),
                b * b * b * c[3],
            ]
        };
        let cells = (0..count)
            .map(|k| {
                let xc = x[0] + k as f64 * width;
                let i = x.partition_point(|&xi| xi <= xc).clamp(1, n - 1) - 1;
                let lo = in_cell(i, xc);
                if i + 1 < n - 1 && x[i + 1] < xc + width {
                    Cell { split: (x[i + 1] - xc) / width, lo, hi: in_cell(i + 1, xc) }
                } else {
                    Cell { split: 2.0, hi: lo, lo }
                }
            })
            .collect();
        let ends = [(x[0], y[0], m[0]), (x[n - 1], y[n - 1], m[n - 1])];
        Ok(MonotoneTable { x: x.to_vec(), y: y.to_vec(), m, cells, inv_cell: 1.0 / width, ends })
    }

    /// Knot abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// Knot ordinates.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Interpolated value at `x`.
    #[inline(always)]
    pub fn eval(&self, x: f64) -> f64 {
        let [(x0, y0, m0), (x1, y1, m1)] = self.ends;
        if x <= x0 {
            return y0 + m0 * (x - x0);
        }
        if x >= x1 {
            return y1 + m1 * (x - x1);
        }
        // x lies strictly inside the table here, so the i32 conversion cannot saturate.
        let s = (x - x0) * self.inv_cell;
        let k = (s as i32 as usize).min(self.cells.len() - 1);
        let cell = &self.cells[k];
        let u = s - k as f64;
        let q = if u >= cell.split { &cell.hi } else { &cell.lo };
        // Estrin's scheme: shorter dependency chain than Horner's.
        (q[0] + q[1] * u) + (q[2] + q[3] * u) * (u * u)
    }

    /// Slope dy/dx at `x` (one-sided at knots is not needed: PCHIP is C1).
    pub fn slope(&self, x: f64) -> f64 {
        let n = self.x.len();
        if x <= self.x[0] {
            return self.m[0];
        }
        if x >= self.x[n - 1] {
            return self.m[n - 1];
        }
        let i = self.x.partition_point(|&xi| xi <= x) - 1;
        let h = self.x[i + 1] - self.x[i];
        let t = (x - self.x[i]) / h;
        let t2 = t * t;
        let d00 = (6.0 * t2 - 6.0 * t) / h;
        let d10 = 3.0 * t2 - 4.0 * t + 1.0;
        let d01 = (-6.0 * t2 + 6.0 * t) / h;
        let d11 = 3.0 * t2 - 2.0 * t;
        d00 * self.y[i] + d10 * self.m[i] + d01 * self.y[i + 1] + d11 * self.m[i + 1]
    }
}
