//! SVG figures (plotters, SVG backend only: no system libraries needed).

use crate::foundation::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;

/// One line of a line plot.
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates.
    pub y: &'a [f64],
}

/// Axis scaling of a line plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axes {
    /// Linear x and y.
    Linear,
    /// Logarithmic x and y (PSDs).
    LogLog,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// The colour of a figure's `k`-th line as RGB bytes (the Rerun recordings colour the same
/// series alike).
pub fn palette_rgb(k: usize) -> [u8; 3] {
    let RGBColor(r, g, b) = PALETTE[k % PALETTE.len()];
    [r, g, b]
}

fn plot_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::input(path, "plot", e)
}

fn bounds(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return (if log { 1e-3 } else { 0.0 }, 1.0);
    }
    if log {
        return (lo, if hi > lo { hi } else { lo * 10.0 });
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { lo.abs().max(1.0) * 0.05 };
    (lo - pad, hi + pad)
}

/// Writes a line plot of `series` to `path` as SVG.
pub fn line_plot(path: &Path, title: &str, x_label: &str, y_label: &str, axes: Axes, series: &[Series]) -> Result<()> {
    line_plot_marked(path, title, x_label, y_label, axes, series, None)
}

/// [`line_plot`] with the abscissa range `window` (the metrics' measurement window, `[from,
/// to]`) shaded in light grey behind the lines and named in the legend.
pub fn line_plot_marked(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    axes: Axes,
    series: &[Series],
    window: Option<(f64, f64)>,
) -> Result<()> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
        let log = axes == Axes::LogLog;
        let (x0, x1) = bounds(series.iter().flat_map(|s| s.x.iter().copied()), log);
        let (y0, y1) = bounds(series.iter().flat_map(|s| s.y.iter().copied()), log);
        let mut builder = ChartBuilder::on(&root);
        builder.caption(title, ("sans-serif", 22)).margin(12).x_label_area_size(45).y_label_area_size(75);
        macro_rules! draw {
            ($chart:expr) => {{
                let mut chart = $chart.map_err(|e| plot_error(path, e))?;
                chart
                    .configure_mesh()
                    .max_light_lines(if log { 1 } else { 5 })
                    .x_desc(x_label)
                    .y_desc(y_label)
                    .x_label_formatter(&|v| tick_label(*v))
                    .y_label_formatter(&|v| tick_label(*v))
                    .draw()
                    .map_err(|e| plot_error(path, e))?;
                if let Some((from, to)) = window {
                    let shade = RGBColor(128, 128, 128).mix(0.15);
                    let (from, to) = (from.max(x0), to.min(x1));
                    chart
                        .draw_series(std::iter::once(Rectangle::new([(from, y0), (to, y1)], shade.filled())))
                        .map_err(|e| plot_error(path, e))?
                        .label(format!("metrics window {from:.2}-{to:.2} s"))
                        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], shade.filled()));
                }
                for (k, s) in series.iter().enumerate() {
                    let colour = PALETTE[k % PALETTE.len()];
                    let pts: Vec<(f64, f64)> =
                        s.x.iter()
                            .zip(s.y)
                            .filter(|(x, y)| x.is_finite() && y.is_finite() && (!log || (**x > 0.0 && **y > 0.0)))
                            .map(|(x, y)| (*x, *y))
                            .collect();
                    chart
                        .draw_series(LineSeries::new(envelope(&pts, PLOT_BUCKETS), colour.stroke_width(2)))
                        .map_err(|e| plot_error(path, e))?
                        .label(s.label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
                }
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .draw()
                    .map_err(|e| plot_error(path, e))?;
            }};
        }
        if log {
            draw!(builder.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale()));
        } else {
            draw!(builder.build_cartesian_2d(x0..x1, y0..y1));
        }
        root.present().map_err(|e| plot_error(path, e))?;
    }
    crate::foundation::io::write_text(path, &svg)
}

/// A trade-off figure: `points` as hollow circles, the `front` (in order) as a line through
/// filled circles, and `marks` as labelled crosses (the base design, the chosen optimum).
pub fn front_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[(f64, f64)],
    front: &[(f64, f64)],
    marks: &[(&str, f64, f64)],
) -> Result<()> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 640)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
        let all = || points.iter().chain(front).copied().chain(marks.iter().map(|m| (m.1, m.2)));
        let (x0, x1) = bounds(all().map(|p| p.0), false);
        let (y0, y1) = bounds(all().map(|p| p.1), false);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(75)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| plot_error(path, e))?;
        chart
            .configure_mesh()
            .max_light_lines(5)
            .x_desc(x_label)
            .y_desc(y_label)
            .x_label_formatter(&|v| tick_label(*v))
            .y_label_formatter(&|v| tick_label(*v))
            .draw()
            .map_err(|e| plot_error(path, e))?;
        let grey = RGBColor(120, 120, 120);
        chart
            .draw_series(points.iter().map(|&p| Circle::new(p, 5, grey.stroke_width(1))))
            .map_err(|e| plot_error(path, e))?
            .label("weight-sweep optimum")
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, grey.stroke_width(1)));
        let blue = PALETTE[0];
        chart
            .draw_series(LineSeries::new(front.iter().copied(), blue.stroke_width(2)))
            .map_err(|e| plot_error(path, e))?;
        chart
            .draw_series(front.iter().map(|&p| Circle::new(p, 5, blue.filled())))
            .map_err(|e| plot_error(path, e))?
            .label("Pareto front (non-dominated)")
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, blue.filled()));
        for (k, (label, mx, my)) in marks.iter().enumerate() {
            let colour = [BLACK, RED][k % 2];
            chart
                .draw_series(std::iter::once(Cross::new((*mx, *my), 9, colour.stroke_width(3))))
                .map_err(|e| plot_error(path, e))?
                .label(*label)
                .legend(move |(px, py)| Cross::new((px + 10, py), 6, colour.stroke_width(3)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| plot_error(path, e))?;
        root.present().map_err(|e| plot_error(path, e))?;
    }
    crate::foundation::io::write_text(path, &svg)
}

/// The band the PSD figures show (Hz): the body modes at 1-2 Hz to the wheel hop near 10 Hz and
/// the ISO 2631-1 range, without the empty decades up to the 500 Hz Nyquist frequency.
pub const PSD_BAND_HZ: (f64, f64) = (0.5, 50.0);

/// The part of a spectrum `(frequency, density)` inside `PSD_BAND_HZ`.
pub fn psd_band<'a>(frequency: &'a [f64], density: &'a [f64]) -> (&'a [f64], &'a [f64]) {
    let lo = frequency.iter().position(|f| *f >= PSD_BAND_HZ.0).unwrap_or(frequency.len());
    let hi = frequency.iter().rposition(|f| *f <= PSD_BAND_HZ.1).map_or(lo, |i| (i + 1).max(lo));
    (&frequency[lo..hi], &density[lo..hi.min(density.len())])
}

/// An axis tick as a reader writes it: a decade as `1e-5`, `0.01`, `1`, `100`, anything else with
/// at most four significant digits (the float arithmetic of a log axis gives 9.999999999999999e-6).
pub fn tick_label(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().round();
    let decade = 10f64.powf(e);
    if (v.abs() / decade - 1.0).abs() < 1e-9 {
        let sign = if v < 0.0 { "-" } else { "" };
        return match e as i32 {
            e @ -3..=-1 => format!("{sign}{:.*}", (-e) as usize, decade),
            0..=4 => format!("{sign}{}", decade as i64),
            e => format!("{sign}1e{e}"),
        };
    }
    let digits = format!("{:.4}", v);
    let trimmed = digits.trim_end_matches('0').trim_end_matches('.');
    if v.abs() >= 1e-3 && v.abs() < 1e5 { trimmed.to_string() } else { format!("{v:.3e}") }
}

/// Buckets a plotted line is reduced to: a few per pixel column of the 900 px figure.
const PLOT_BUCKETS: usize = 2000;

/// The points of a polyline to draw: all of them when there are at most `2 buckets`; otherwise,
/// for each of `buckets` runs of consecutive points, its lowest and highest point (in their
/// order), so a long record draws small without losing a peak.
fn envelope(points: &[(f64, f64)], buckets: usize) -> Vec<(f64, f64)> {
    if points.len() <= 2 * buckets {
        return points.to_vec();
    }
    let per = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 1);
    for run in points.chunks(per) {
        let lo = (0..run.len()).min_by(|&a, &b| run[a].1.total_cmp(&run[b].1)).unwrap_or(0);
        let hi = (0..run.len()).max_by(|&a, &b| run[a].1.total_cmp(&run[b].1)).unwrap_or(0);
        out.push(run[lo.min(hi)]);
        if lo != hi {
            out.push(run[lo.max(hi)]);
        }
    }
    out
}

/// Colour ramp (dark blue -> yellow, viridis-like) for `t` in [0, 1] as RGB bytes; a non-finite
/// `t` gives the low end. Shared by the SVG heat maps and the recordings.
pub fn ramp_rgb(t: f64) -> [u8; 3] {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let stops =
        [[68.0, 1.0, 84.0], [59.0, 82.0, 139.0], [33.0, 145.0, 140.0], [94.0, 201.0, 98.0], [253.0, 231.0, 37.0]];
    let s = t * (stops.len() - 1) as f64;
    let i = (s.floor() as usize).min(stops.len() - 2);
    let f = s - i as f64;
    let mix = |k: usize| (stops[i][k] + (stops[i + 1][k] - stops[i][k]) * f).round() as u8;
    [mix(0), mix(1), mix(2)]
}

fn ramp(t: f64) -> RGBColor {
    let [r, g, b] = ramp_rgb(t);
    RGBColor(r, g, b)
}

/// Writes a heat map of `values[row * nx + col]` over `x` (columns) and `y` (rows), marking the
/// points in `marks` (label, x, y) and drawing `path_xy` as a line (an optimiser's path).
#[allow(clippy::too_many_arguments)]
pub fn heat_map(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    x: &[f64],
    y: &[f64],
    values: &[f64],
    marks: &[(&str, f64, f64)],
    path_xy: &[(f64, f64)],
) -> Result<()> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 760)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
        let dx = if x.len() > 1 { x[1] - x[0] } else { 1.0 };
        let dy = if y.len() > 1 { y[1] - y[0] } else { 1.0 };
        let (vmin, vmax) = values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        let caption = format!("{title}: {vmin:.4} (dark) to {vmax:.4} (yellow)");
        let mut chart = ChartBuilder::on(&root)
            .caption(caption, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(
                (x[0] - dx / 2.0)..(x[x.len() - 1] + dx / 2.0),
                (y[0] - dy / 2.0)..(y[y.len() - 1] + dy / 2.0),
            )
            .map_err(|e| plot_error(path, e))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()
            .map_err(|e| plot_error(path, e))?;
        let span = if vmax > vmin { vmax - vmin } else { 1.0 };
        chart
            .draw_series(y.iter().enumerate().flat_map(|(r, &yc)| {
                x.iter().enumerate().map(move |(c, &xc)| {
                    let v = values[r * x.len() + c];
                    let colour = if v.is_finite() { ramp((v - vmin) / span) } else { RGBColor(200, 200, 200) };
                    Rectangle::new([(xc - dx / 2.0, yc - dy / 2.0), (xc + dx / 2.0, yc + dy / 2.0)], colour.filled())
                })
            }))
            .map_err(|e| plot_error(path, e))?;
        if path_xy.len() > 1 {
            chart
                .draw_series(LineSeries::new(path_xy.iter().copied(), WHITE.stroke_width(2)))
                .map_err(|e| plot_error(path, e))?;
        }
        for (k, (label, mx, my)) in marks.iter().enumerate() {
            let colour = [RED, WHITE, BLACK][k % 3];
            chart
                .draw_series(std::iter::once(Cross::new((*mx, *my), 8, colour.stroke_width(3))))
                .map_err(|e| plot_error(path, e))?
                .label(*label)
                .legend(move |(px, py)| Cross::new((px + 10, py), 6, colour.stroke_width(3)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| plot_error(path, e))?;
        root.present().map_err(|e| plot_error(path, e))?;
    }
    crate::foundation::io::write_text(path, &svg)
}

#[cfg(test)]
mod tests {
    use super::{envelope, tick_label};

    #[test]
    fn ticks_read_as_a_person_writes_them() {
        // A log axis's ticks come out of 10^k in floating point: 9.999999999999999e-6 is 1e-5.
        assert_eq!(tick_label(9.999999999999999e-6), "1e-5");
        assert_eq!(tick_label(1e-8), "1e-8");
        assert_eq!(tick_label(0.01), "0.01");
        assert_eq!(tick_label(0.1), "0.1");
        assert_eq!(tick_label(1.0), "1");
        assert_eq!(tick_label(100.0), "100");
        assert_eq!(tick_label(1e6), "1e6");
        assert_eq!(tick_label(2.5), "2.5");
        assert_eq!(tick_label(-40.0), "-40");
        assert_eq!(tick_label(0.0), "0");
    }

    #[test]
    fn envelope_keeps_short_lines_and_the_peaks_of_long_ones() {
        let short: Vec<(f64, f64)> = (0..100).map(|i| (i as f64, (i as f64).sin())).collect();
        assert_eq!(envelope(&short, 2000), short);
        // 100 000 samples of a sine with one spike: at most 2 points a bucket, the spike and
        // both extremes of the sine kept, abscissae still in order.
        let mut long: Vec<(f64, f64)> = (0..100_000).map(|i| (i as f64 * 1e-3, (i as f64 * 1e-3).sin())).collect();
        long[54_321].1 = 7.0;
        let e = envelope(&long, 2000);
        assert!(e.len() <= 4000, "{}", e.len());
        assert!(e.windows(2).all(|w| w[0].0 < w[1].0));
        let max = e.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        let min = e.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        assert_eq!(max, 7.0);
        assert!((min + 1.0).abs() < 1e-6);
    }
}
