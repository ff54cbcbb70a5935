//! Range and consistency checks of a manoeuvre file, each error a `key: reason` that the loader
//! makes one `file: key: reason` line.
//! A file that passes them can be turned into its [`super::Plan`] without further checks.

use super::spec::{
    Amplitude, AmplitudeSeries, CourseSpec, KMH_PER_MPH, MAX_SERIES_RUNS, ManoeuvreSpec, SpeedSearch, SteeringSpec,
};
use crate::foundation::error::{Error, InFile, Result, check_positive, check_range};
use std::path::Path as FsPath;

impl ManoeuvreSpec {
    /// Reads and checks a manoeuvre file.
    pub fn load(path: &FsPath) -> Result<ManoeuvreSpec> {
        let m: ManoeuvreSpec = crate::foundation::io::read_toml(path)?;
        m.validate().in_file(path)?;
        Ok(m)
    }

    /// Checks the values; an error names the key ([`Error::Invalid`]: the loader names the file).
    pub fn validate(&self) -> Result<()> {
        self.validate_road()?;
        self.validate_speed()?;
        let d = &self.driver;
        for (key, v, lo, hi) in [
            ("driver.min_look_ahead_m", d.min_look_ahead_m, 0.1, 100.0),
            ("driver.preview_s", d.preview_s, 0.0, 10.0),
            ("driver.yaw_damping", d.yaw_damping, 0.0, 10.0),
            ("driver.feedforward_s", d.feedforward_s, 0.0, 5.0),
            ("driver.speed_kp_per_m_s", d.speed_kp_per_m_s, 0.0, 100.0),
            ("driver.speed_ki_per_m", d.speed_ki_per_m, 0.0, 100.0),
        ] {
            check_range(key, v, lo, hi)?;
        }
        if let Some(max) = self.criteria.max_roll_deg {
            check_range("criteria.max_roll_deg", max, 0.0, 180.0)?;
        }
        check_range("max_time_s", self.max_time_s, 0.1, 3600.0)?;
        self.validate_course()?;
        self.validate_ramp()?;
        self.validate_criteria()?;
        if let Some(steering) = &self.steering {
            validate_steering(steering, self.max_time_s)?;
        }
        if let Some(SteeringSpec::SineWithDwell { amplitude, series: Some(series), .. }) = &self.steering {
            validate_series(amplitude, series)?;
        }
        Ok(())
    }

    /// The road: length, width, spacing, rough section within it, disturbances.
    fn validate_road(&self) -> Result<()> {
        check_range("road.length_m", self.road.length_m, 20.0, crate::foundation::road::MAX_COURSE_ROAD_M)?;
        check_range("road.width_m", self.road.width_m, 3.0, 1000.0)?;
        check_range("road.dx_m", self.road.dx_m, 0.005, 1.0)?;
        if self.road.source.is_some() && self.road.rough.is_some() {
            return Err(Error::invalid("road.rough", "a measured road (road.source) has its own roughness: give one"));
        }
        if let Some(r) = &self.road.rough {
            r.spectrum.validate("road.rough.spectrum")?;
            if !(r.from_m >= 0.0 && r.to_m > r.from_m && r.to_m <= self.road.length_m) {
                return Err(Error::invalid("road.rough", "needs 0 <= from_m < to_m <= road.length_m"));
            }
        }
        for (i, d) in self.road.disturbances.iter().enumerate() {
            d.validate(&format!("road.disturbances[{i}]"), self.road.length_m, self.road.dx_m)?;
        }
        Ok(())
    }

    /// The speed programme: either one target speed or an entry-speed search; the stop and the
    /// coasting point on the road.
    fn validate_speed(&self) -> Result<()> {
        for (key, x) in
            [("speed.stop_after_m", self.speed.stop_after_m), ("speed.coast_from_m", self.speed.coast_from_m)]
        {
            if let Some(x) = x {
                check_range(key, x, 0.0, self.road.length_m)?;
            }
        }
        if let Some(a) = self.speed.stop_decel_m_s2 {
            if self.speed.stop_after_m.is_none() {
                return Err(Error::invalid("speed.stop_decel_m_s2", "needs `stop_after_m`: there is no stop"));
            }
            if !(a.is_finite() && a > 0.0 && a <= 15.0) {
                return Err(Error::invalid("speed.stop_decel_m_s2", format!("must lie in (0, 15] m/s^2, got {a}")));
            }
        }
        match (self.speed.target_kmh, &self.speed.search) {
            (Some(v), None) => check_range("speed.target_kmh", v, 1.0, 250.0).map(|_| ()),
            (None, Some(search)) => self.validate_search(search),
            (Some(_), Some(_)) => Err(Error::invalid(
                "speed.target_kmh",
                "give either `target_kmh` or `search` (the search sets the entry speed), not both",
            )),
            (None, None) => Err(Error::invalid("speed.target_kmh", "missing (or give an entry-speed `search`)")),
        }?;
        // A stop must fit on the road: from the target speed (the ramp's top) at the asked
        // deceleration, v^2 / (2 a), after the point where it starts. (A search is not refused
        // here: it ends at its first failure, and a run that reaches the road's end says so.)
        if let (Some(x), Some(v_kmh)) = (self.speed.stop_after_m, self.speed.target_kmh) {
            let top_kmh = self.speed.ramp_to_kmh.unwrap_or(v_kmh).max(v_kmh);
            let (v, a) = (top_kmh / 3.6, self.speed.stop_decel_m_s2());
            let need = x + v * v / (2.0 * a) + 10.0;
            if need.is_finite() && need > self.road.length_m {
                let (key, given) = match self.speed.stop_decel_m_s2 {
                    Some(_) => ("speed.stop_decel_m_s2", ""),
                    None => ("speed.stop_after_m", " (the default deceleration)"),
                };
                return Err(Error::invalid(
                    key,
                    format!(
                        "a stop from {top_kmh:.0} km/h at {a} m/s^2{given} after {x} m needs {need:.0} m of road (with 10 m to spare), the road is {} m (road.length_m): ask a harder stop, stop earlier or give a longer road",
                        self.road.length_m
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The course's own dimensions, and that the road holds it.
    fn validate_course(&self) -> Result<()> {
        match self.course {
            CourseSpec::Iso3888_1 { entry_x_m } => {
                check_range("course.entry_x_m", entry_x_m, 10.0, self.road.length_m - 130.0)?;
            }
            CourseSpec::Iso3888_2 { entry_x_m } => {
                check_range("course.entry_x_m", entry_x_m, 10.0, self.road.length_m - 70.0)?;
            }
            CourseSpec::Straight => {}
            CourseSpec::ConstantRadius { radius_m } => {
                check_range("course.radius_m", radius_m, 10.0, 1000.0)?;
                let need = 2.0 * radius_m + 20.0;
                for (key, v) in [("road.length_m", self.road.length_m), ("road.width_m", self.road.width_m)] {
                    if v < need {
                        return Err(Error::invalid(
                            key,
                            format!("{v} m cannot hold the {radius_m} m circle with 10 m to spare (need {need} m)"),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// The speed ramp (ISO 4138): a rate and a top, only with a target speed.
    fn validate_ramp(&self) -> Result<()> {
        if let Some(rate) = self.speed.ramp_kmh_per_s {
            check_range("speed.ramp_kmh_per_s", rate, 0.0, 36.0)?;
            if self.speed.search.is_some() {
                return Err(Error::invalid("speed.ramp_kmh_per_s", "a ramp needs `target_kmh`, not a `search`"));
            }
        }
        if let Some(top) = self.speed.ramp_to_kmh {
            check_range("speed.ramp_to_kmh", top, self.speed.target_kmh.unwrap_or(1.0), 250.0)?;
            if self.speed.ramp_kmh_per_s.is_none() {
                return Err(Error::invalid("speed.ramp_to_kmh", "needs `ramp_kmh_per_s`"));
            }
        }
        Ok(())
    }

    /// Criteria that only some manoeuvres can measure: ISO 4138 gradients on a circle, ISO 7401
    /// times on a step steer, the required entry speed of a search.
    fn validate_criteria(&self) -> Result<()> {
        let is_circle = matches!(self.course, CourseSpec::ConstantRadius { .. });
        for (key, limit) in [
            ("min_understeer_gradient_deg_per_g", self.criteria.min_understeer_gradient_deg_per_g),
            ("max_understeer_gradient_deg_per_g", self.criteria.max_understeer_gradient_deg_per_g),
            ("max_roll_gradient_deg_per_g", self.criteria.max_roll_gradient_deg_per_g),
        ] {
            if let Some(limit) = limit {
                let key = format!("criteria.{key}");
                check_range(&key, limit, -100.0, 100.0)?;
                if !is_circle {
                    return Err(Error::invalid(key, "an ISO 4138 criterion needs `course.type = \"constant_radius\"`"));
                }
            }
        }
        let is_step = matches!(self.steering, Some(SteeringSpec::Step { .. }));
        for (key, limit) in self.criteria.step_response_limits() {
            if let Some(limit) = limit {
                let key = format!("criteria.{key}");
                check_range(&key, limit, 0.0, 100.0)?;
                if !is_step {
                    return Err(Error::invalid(key, "an ISO 7401 criterion needs `steering.type = \"step\"`"));
                }
            }
        }
        if let Some(min) = self.criteria.min_passing_entry_kmh {
            let key = "criteria.min_passing_entry_kmh";
            let lane_change = matches!(self.course, CourseSpec::Iso3888_1 { .. } | CourseSpec::Iso3888_2 { .. });
            let Some(search) = self.speed.search.as_ref().filter(|_| lane_change) else {
                return Err(Error::invalid(key, "needs a lane change's entry-speed search (`speed.search`)"));
            };
            let top = search.speeds().last().map_or(250.0, |s| s.entry_kmh);
            check_range(key, min, 1.0, top)?;
        }
        Ok(())
    }

    /// Checks a speed search: one form, the evenly spaced (`from_kmh`, `step_kmh > 0`,
    /// `to_kmh >= from_kmh`) or the list (`speeds_mph`: not empty, strictly ascending); speeds
    /// within 1..250 km/h, at most [`MAX_SERIES_RUNS`] runs; an ISO 3888 course or a fishhook,
    /// no amplitude series besides.
    fn validate_search(&self, search: &SpeedSearch) -> Result<()> {
        let key = "speed.search";
        let stepped = [search.from_kmh, search.step_kmh, search.to_kmh];
        match (&search.speeds_mph, stepped) {
            (Some(_), s) if s.iter().any(Option::is_some) => {
                return Err(Error::invalid(
                    key,
                    "give either `speeds_mph` or `from_kmh`, `step_kmh`, `to_kmh`, not both",
                ));
            }
            (Some(list), _) => validate_speed_list(&format!("{key}.speeds_mph"), list)?,
            (None, [Some(from), Some(step), Some(to)]) => {
                check_range(&format!("{key}.from_kmh"), from, 1.0, 250.0)?;
                check_range(&format!("{key}.to_kmh"), to, 1.0, 250.0)?;
                check_positive(&format!("{key}.step_kmh"), step)?;
                if to < from {
                    return Err(Error::invalid(
                        format!("{key}.to_kmh"),
                        format!("must be >= from_kmh ({from}), got {to}"),
                    ));
                }
                if (to - from) / step >= MAX_SERIES_RUNS as f64 {
                    return Err(Error::invalid(key, format!("asks for more than {MAX_SERIES_RUNS} runs")));
                }
            }
            (None, s) => {
                let missing = ["from_kmh", "step_kmh", "to_kmh"]
                    .iter()
                    .zip(s)
                    .find(|(_, v)| v.is_none())
                    .map_or("from_kmh", |(k, _)| *k);
                return Err(Error::invalid(
                    format!("{key}.{missing}"),
                    "missing: give `from_kmh`, `step_kmh` and `to_kmh`, or a list `speeds_mph`",
                ));
            }
        }
        let lane_change = matches!(self.course, CourseSpec::Iso3888_1 { .. } | CourseSpec::Iso3888_2 { .. });
        let fishhook = matches!(self.steering, Some(SteeringSpec::Fishhook { .. }));
        if !lane_change && !fishhook {
            return Err(Error::invalid(
                key,
                "a speed search needs `course.type = \"iso3888_1\"` or `\"iso3888_2\"`, or `steering.type = \"fishhook\"`",
            ));
        }
        if self.series().is_some() {
            return Err(Error::invalid(key, "one series per file: not with `steering.series`"));
        }
        Ok(())
    }

    /// The amplitude series of the steering input, if it has one.
    pub fn series(&self) -> Option<&AmplitudeSeries> {
        match &self.steering {
            Some(SteeringSpec::SineWithDwell { series, .. }) => series.as_ref(),
            _ => None,
        }
    }
}

/// Checks a list of entry speeds (mph) under `key`: not empty, each finite and within
/// 1..250 km/h, strictly ascending, at most [`MAX_SERIES_RUNS`].
fn validate_speed_list(key: &str, mph: &[f64]) -> Result<()> {
    if mph.is_empty() {
        return Err(Error::invalid(key, "no speeds: give at least one entry speed"));
    }
    if mph.len() > MAX_SERIES_RUNS {
        return Err(Error::invalid(key, format!("asks for more than {MAX_SERIES_RUNS} runs")));
    }
    let (lo, hi) = (1.0 / KMH_PER_MPH, 250.0 / KMH_PER_MPH);
    for (i, &v) in mph.iter().enumerate() {
        check_range(&format!("{key}[{i}]"), v, (lo * 1e4).ceil() / 1e4, (hi * 1e4).floor() / 1e4)?;
        if i > 0 && v <= mph[i - 1] {
            return Err(Error::invalid(
                format!("{key}[{i}]"),
                format!("speeds must be strictly ascending: {v} follows {}", mph[i - 1]),
            ));
        }
    }
    Ok(())
}

/// Checks an FMVSS 126 amplitude series: positive multiples, ascending, at most
/// [`MAX_SERIES_RUNS`] runs, the amplitude given only by its SIS file (and cap), each direction
/// once.
fn validate_series(amplitude: &Amplitude, series: &AmplitudeSeries) -> Result<()> {
    let key = "steering.series";
    check_positive(&format!("{key}.from_sis_multiple"), series.from_sis_multiple)?;
    check_positive(&format!("{key}.step_sis_multiple"), series.step_sis_multiple)?;
    check_positive(&format!("{key}.to_sis_multiple"), series.to_sis_multiple)?;
    check_range(&format!("{key}.min_last_deg"), series.min_last_deg, 0.0, 3600.0)?;
    if series.to_sis_multiple < series.from_sis_multiple {
        return Err(Error::invalid(
            format!("{key}.to_sis_multiple"),
            format!("must be >= from_sis_multiple ({}), got {}", series.from_sis_multiple, series.to_sis_multiple),
        ));
    }
    let n = (series.to_sis_multiple - series.from_sis_multiple) / series.step_sis_multiple;
    if n > MAX_SERIES_RUNS as f64 {
        return Err(Error::invalid(key, format!("asks for more than {MAX_SERIES_RUNS} runs")));
    }
    if amplitude.deg.is_some() || amplitude.sis_multiple.is_some() || amplitude.sis_file.is_none() {
        return Err(Error::invalid(
            "steering.amplitude",
            "with a series give only `sis_file` (and `max_deg`): the series sets the multiples",
        ));
    }
    if let Some(cap) = amplitude.max_deg {
        check_positive("steering.amplitude.max_deg", cap)?;
    }
    let d = &series.directions;
    let each_once = d.iter().enumerate().all(|(i, x)| !d[..i].contains(x));
    if d.is_empty() || !each_once {
        return Err(Error::invalid(
            format!("{key}.directions"),
            "give \"left\", \"right\" or both, each once (FMVSS 126 S7.9 runs both)",
        ));
    }
    Ok(())
}

/// Largest handwheel amplitude (deg): three turns, beyond any steering's lock.
pub const MAX_HANDWHEEL_DEG: f64 = 1080.0;

/// Checks an open-loop steering input: its start within the run, rates, frequency and dwell of
/// the standards' order, the amplitude in degrees or as a multiple of delta_0.3g within reach.
fn validate_steering(steering: &SteeringSpec, max_time_s: f64) -> Result<()> {
    let start = |start_s: f64| check_range("steering.start_s", start_s, 0.0, max_time_s).map(|_| ());
    let rate = |rate: f64| check_range("steering.rate_deg_s", rate, 0.1, 3600.0).map(|_| ());
    match *steering {
        SteeringSpec::Ramp { start_s, rate_deg_s } => {
            start(start_s)?;
            rate(rate_deg_s.abs())?;
        }
        SteeringSpec::Step { start_s, ref amplitude, rate_deg_s } => {
            start(start_s)?;
            rate(rate_deg_s)?;
            validate_amplitude(amplitude)?;
        }
        SteeringSpec::SineWithDwell { start_s, ref amplitude, frequency_hz, dwell_s, ref series } => {
            start(start_s)?;
            check_range("steering.frequency_hz", frequency_hz, 0.05, 5.0)?;
            check_range("steering.dwell_s", dwell_s, 0.0, 10.0)?;
            if series.is_none() {
                validate_amplitude(amplitude)?;
            }
        }
        SteeringSpec::Fishhook { start_s, ref amplitude, rate_deg_s, dwell_roll_rate_deg_s, hold_s } => {
            start(start_s)?;
            rate(rate_deg_s)?;
            check_range("steering.dwell_roll_rate_deg_s", dwell_roll_rate_deg_s, 0.01, 100.0)?;
            check_range("steering.hold_s", hold_s, 0.0, 10.0)?;
            validate_amplitude(amplitude)?;
        }
    }
    Ok(())
}

/// An amplitude in degrees (up to [`MAX_HANDWHEEL_DEG`] either way) or as a multiple of
/// delta_0.3g (up to 20), capped by a positive `max_deg`.
fn validate_amplitude(a: &Amplitude) -> Result<()> {
    if let Some(deg) = a.deg {
        check_range("steering.amplitude.deg", deg, -MAX_HANDWHEEL_DEG, MAX_HANDWHEEL_DEG)?;
    }
    if let Some(k) = a.sis_multiple {
        check_range("steering.amplitude.sis_multiple", k, -20.0, 20.0)?;
    }
    if let Some(cap) = a.max_deg {
        check_range("steering.amplitude.max_deg", cap, 1e-3, MAX_HANDWHEEL_DEG)?;
    }
    Ok(())
}
