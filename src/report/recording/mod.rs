//! Rerun recordings (`.rrd`, Rerun 0.36) of full-vehicle runs: the 3D scene in ISO 8855 z-up,
//! time series on the `sim_time` timeline and PSDs on a `frequency_mhz` sequence timeline.
//!
//! Entity layout, under a prefix (`default/`, `optimised/`, or the run's name):
//! - `/` (static): `ViewCoordinates` right-handed z-up, where every 3D view finds it whatever its
//!   origin (the viewer looks at the origin and its ancestors, so `world` reached no view of the
//!   `<p>/world` trees);
//! - `<p>/world/road` (static): road surface mesh, 1 m x 0.5 m cells;
//! - `<p>/world/cones` (static): cone points; `<p>/world/path` (static): reference path;
//! - `<p>/world/chassis` (`sim_time`): chassis pose; `<p>/world/chassis/body` (static): box;
//! - `<p>/world/wheels/{fl,fr,rl,rr}` (`sim_time`): wheel-centre transforms with a cylinder;
//! - `<p>/world/tyre_forces` (`sim_time`): tyre force arrows at the contact points (1 kN = 0.25 m);
//! - `<p>/series/{roll_deg, roll_rate_deg_s, yaw_rate_deg_s, lateral_accel_m_s2, handwheel_deg,
//!   speed_m_s}` and `<p>/series/tyre_fz_n/{fl,...}`, `<p>/series/travel_mm/{fl,...}`
//!   (`sim_time`, every 1 kHz sample; `CHANNELS`);
//! - `<p>/psd/body_db/{fl,...}`, `<p>/psd/wheel_db/{fl,...}` (`frequency_mhz`): Welch PSDs of
//!   vertical acceleration in dB re 1 (m/s^2)^2/Hz (`SPECTRA`).
//!
//! [`run_blueprint`] lays these out for the viewer from the same names ([`run`]); optimisation
//! histories and grid maps are recorded by [`history`].

pub mod history;
pub mod run;

pub use history::{EVALUATION_TIMELINE, ITERATION_TIMELINE, write_history_recording};
pub use run::{FREQUENCY_TIMELINE, Overlay, SCENE_EVERY, SIM_TIME_TIMELINE, run_blueprint};

use crate::foundation::error::{Error, Result};
use std::path::Path;

/// An open `.rrd` file.
pub struct Recording {
    rec: rerun::RecordingStream,
    path: std::path::PathBuf,
}

fn rr_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::input(path, "recording", e)
}

fn f32x3(a: [f64; 3]) -> [f32; 3] {
    [a[0] as f32, a[1] as f32, a[2] as f32]
}

impl Recording {
    /// Creates `path` (an `.rrd` file) for runs, without a blueprint (the viewer's heuristics lay
    /// it out).
    pub fn create(path: &Path, application_id: &'static str) -> Result<Recording> {
        Self::create_runs(path, rerun::RecordingStreamBuilder::new(application_id))
    }

    /// Creates `path` (an `.rrd` file) for runs with `blueprint` as the default blueprint, sent
    /// ahead of the data, as [`write_history_recording`] does: the viewer uses it unless it already
    /// holds a layout for `application_id`.
    pub fn create_with_blueprint(
        path: &Path,
        application_id: &'static str,
        blueprint: rerun::blueprint::Blueprint,
    ) -> Result<Recording> {
        Self::create_runs(path, rerun::RecordingStreamBuilder::new(application_id).with_default_blueprint(blueprint))
    }

    /// Opens `path` and logs the scene's view coordinates at the root, where every 3D view finds
    /// them whatever its origin (the viewer looks at the origin and its ancestors).
    fn create_runs(path: &Path, builder: rerun::RecordingStreamBuilder) -> Result<Recording> {
        let rec = Self::open(path, builder)?;
        rec.rec.log_static("/", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP()).map_err(|e| rr_error(path, e))?;
        Ok(rec)
    }

    /// Sends `blueprint` after the data, activated as well as made the default: for a recording
    /// whose runs are known only once they are logged (an FMVSS 126 series stops at a rollover). A
    /// default-only blueprint arriving after the data would lose to the layout the viewer builds
    /// from its heuristics while the file loads.
    pub fn send_blueprint(&self, blueprint: &rerun::blueprint::Blueprint) -> Result<()> {
        let activation = rerun::blueprint::BlueprintActivation { make_active: true, make_default: true };
        blueprint.send(&self.rec, activation).map_err(|e| rr_error(&self.path, e))
    }

    /// Creates `path` (an `.rrd` file) from a configured builder.
    fn open(path: &Path, builder: rerun::RecordingStreamBuilder) -> Result<Recording> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| Error::write(dir, e))?;
        }
        let rec = builder.save(path).map_err(|e| rr_error(path, e))?;
        Ok(Recording { rec, path: path.to_path_buf() })
    }

    /// Flushes and closes the file.
    pub fn finish(self) -> Result<()> {
        self.rec.flush_blocking().map_err(|e| rr_error(&self.path, e))
    }
}
