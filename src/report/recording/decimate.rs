//! What a run recording keeps of the 1 kHz time series: min-max decimation for the viewer
//! (docs/recordings.md "Rates").

/// The time series of a run recording keep, of each bucket of this many 1 kHz samples (40 ms),
/// its smallest and its largest value at their own times (see [`decimate`]): on opening, a plot
/// about 400 px wide spans the whole run, 25 ms a pixel for a 10 s run, so a bucket is a pixel
/// or two and the plot's extent over every pixel (its peaks) is that of the 1 kHz series.
/// The metrics and figures use every sample, telemetry.csv its own rate; the scene is at
/// `run::SCENE_EVERY`.
pub const SERIES_BUCKET: usize = 40;

/// The samples of a series kept in a recording: the first and the last, and of each bucket of
/// `bucket` consecutive samples the smallest and the largest value, in time order (one sample
/// where they coincide, a constant stretch); every sample of a bucket that holds a value that is
/// not finite (a NaN is a gap in the plot). Min-max decimation (M4 without the bucket's first and
/// last, Jugel et al. 2014, "M4: a visualization-oriented time series data aggregation"): the
/// series' extremes over any run of whole buckets are those of the full series, so its peak is
/// kept exactly. Indices into `values`, increasing.
pub fn decimate(values: &[f64], bucket: usize) -> Vec<usize> {
    let bucket = bucket.max(1);
    let mut keep = Vec::with_capacity(2 * values.len() / bucket + 2);
    keep.extend((!values.is_empty()).then_some(0));
    for (b, chunk) in values.chunks(bucket).enumerate() {
        let base = b * bucket;
        if chunk.iter().any(|v| !v.is_finite()) {
            keep.extend(base..base + chunk.len());
            continue;
        }
        let (mut lo, mut hi) = (0, 0);
        for (i, v) in chunk.iter().enumerate() {
            if *v < chunk[lo] {
                lo = i;
            }
            if *v > chunk[hi] {
                hi = i;
            }
        }
        keep.push(base + lo.min(hi));
        keep.push(base + lo.max(hi));
    }
    keep.extend(values.len().checked_sub(1));
    keep.dedup();
    keep
}
