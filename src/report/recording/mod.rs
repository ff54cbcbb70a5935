//! Rerun recordings (`.rrd`, Rerun 0.36) of full-vehicle runs: the 3D scene in ISO 8855 z-up,
//! time series on the `sim_time` timeline and PSDs as static 2D plots.
//!
//! Entity layout, under a prefix (`default/`, `optimised/`, or the run's name):
//! - `/` (static): `ViewCoordinates` right-handed z-up, where every 3D view finds it whatever its
//!   origin (the viewer looks at the origin and its ancestors, so `world` reached no view of the
//!   `<p>/world` trees);
//! - `<p>/world/road` (static): road surface mesh, 1 m x 0.5 m cells (a stretch of identical
//!   cross-sections, a flat road, in one cell along the road);
//! - `<p>/world/cones` (static): cone points; `<p>/world/path` (static): reference path;
//! - `<p>/world/chassis` (`sim_time`, 25 Hz: `SCENE_EVERY`): chassis pose;
//!   `<p>/world/chassis/body` (static): box;
//! - `<p>/world/wheels/{fl,fr,rl,rr}` (`sim_time`, 25 Hz): wheel-centre transforms with a cylinder;
//! - `<p>/world/tyre_forces` (`sim_time`, 25 Hz): tyre force arrows at the contact points
//!   (1 kN = 0.25 m);
//! - `<p>/series/{roll_deg, roll_rate_deg_s, yaw_rate_deg_s, lateral_accel_m_s2, handwheel_deg,
//!   speed_m_s}` and `<p>/series/tyre_fz_n/{fl,...}`, `<p>/series/travel_mm/{fl,...}`
//!   (`sim_time`, the 1 kHz samples min-max decimated: the smallest and largest of every 40 ms,
//!   `SERIES_BUCKET`, `decimate`; `CHANNELS`); `<p>/series/<name>/window` (`sim_time`): a
//!   bracket over the metrics window, where that is not the whole run;
//! - `<p>/psd/body_db/{fl,...}`, `<p>/psd/wheel_db/{fl,...}` (static): Welch PSDs of vertical
//!   acceleration as line strips of level (dB re 1 (m/s^2)^2/Hz) against log frequency over the
//!   figures' band, with their axes at `<p>/psd/<name>/axes` (`SPECTRA`).
//!
//! [`run_blueprint`] lays these out for the viewer from the same names ([`run`]); optimisation
//! histories and grid maps are recorded by [`history`]. A [`Layout`] is a blueprint with the view
//! properties the Rust 0.36 blueprint builders cannot set (the 3D eye, plot legends).

pub mod decimate;
pub mod history;
pub mod run;

pub use decimate::{SERIES_BUCKET, decimate};
pub use history::{EVALUATION_TIMELINE, ITERATION_TIMELINE, write_history_recording};
pub use run::{Overlay, SCENE_EVERY, SIM_TIME_TIMELINE, run_blueprint, run_blueprint_with_esc};

use crate::foundation::error::{Error, Result};
use std::path::Path;

/// A blueprint and view properties that the Rust 0.36 builders leave out (the 3D view's eye, a
/// plot's legend), logged into the blueprint's store at `view/<id>/<archetype>` as the Python
/// SDK logs them.
pub struct Layout {
    blueprint: rerun::blueprint::Blueprint,
    properties: Vec<(String, Vec<rerun::SerializedComponentBatch>)>,
}

impl Layout {
    /// A layout of `blueprint` and the view properties collected while building it.
    pub fn new(blueprint: rerun::blueprint::Blueprint, properties: ViewProperties) -> Layout {
        Layout { blueprint, properties: properties.0 }
    }
}

/// View properties for a [`Layout`]: (property entity path, components).
#[derive(Default)]
pub struct ViewProperties(Vec<(String, Vec<rerun::SerializedComponentBatch>)>);

impl ViewProperties {
    /// Sets `property` (a view-property archetype, logged under its short name `name`) of `view`.
    pub fn set(&mut self, view: &rerun::blueprint::ContainerLike, name: &str, property: &dyn rerun::AsComponents) {
        if let rerun::blueprint::ContainerLike::View(v) = view {
            self.0.push((format!("{}/{name}", v.blueprint_path()), property.as_serialized_batches()));
        }
    }
}

/// An open `.rrd` file.
pub struct Recording {
    rec: rerun::RecordingStream,
    file: std::sync::Arc<RrdFile>,
    path: std::path::PathBuf,
}

/// The `.rrd` file a [`Recording`] streams into, encoded as Rerun's own file sink encodes it (its
/// stream header, LZ4-compressed protobuf messages, the footer with the chunk manifest) on a
/// writer thread of its own. Rerun's `FileSink` stops its writer thread on a write error, after
/// which the next flush waits for ever (a full disk hung `optimise` and `study` at 0 % CPU); this
/// writer keeps the first error, discards every later message, answers every flush with the
/// error, and [`RrdFile::finish`] returns it.
struct RrdFile {
    tx: std::sync::Mutex<Option<std::sync::mpsc::SyncSender<RrdCommand>>>,
    writer: std::sync::Mutex<Option<std::thread::JoinHandle<std::result::Result<(), String>>>>,
}

enum RrdCommand {
    Message(Box<rerun::log::LogMsg>),
    Flush(std::sync::mpsc::SyncSender<std::result::Result<(), String>>),
}

type RrdEncoder = rerun::external::re_log_encoding::Encoder<std::io::BufWriter<std::fs::File>>;

impl RrdFile {
    fn create(path: &Path) -> Result<RrdFile> {
        use rerun::external::re_log_encoding::{Encoder, EncodingOptions};
        let file = std::fs::File::create(path).map_err(|e| Error::write(path, e))?;
        let version = rerun::external::re_build_info::CrateVersion::LOCAL;
        let encoder = Encoder::new_eager(version, EncodingOptions::PROTOBUF_COMPRESSED, std::io::BufWriter::new(file))
            .map_err(|e| rr_error(path, e))?;
        let (tx, rx) = std::sync::mpsc::sync_channel(1024);
        let writer = std::thread::Builder::new()
            .name("rrd_writer".into())
            .spawn(move || write_rrd(encoder, rx))
            .map_err(|e| rr_error(path, e))?;
        Ok(RrdFile { tx: std::sync::Mutex::new(Some(tx)), writer: std::sync::Mutex::new(Some(writer)) })
    }

    fn send(&self, command: RrdCommand) -> bool {
        let tx = self.tx.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        tx.as_ref().is_some_and(|tx| tx.send(command).is_ok())
    }

    /// Flushes what was sent; the first write error so far, if any.
    fn flush(&self) -> std::result::Result<(), String> {
        let (reply, answer) = std::sync::mpsc::sync_channel(1);
        if !self.send(RrdCommand::Flush(reply)) {
            return Err("the file is closed".into());
        }
        answer.recv().unwrap_or_else(|_| Err("the writer thread ended".into()))
    }

    /// Closes the file after everything sent: writes the footer; the first error of the whole
    /// stream, if any.
    fn finish(&self) -> std::result::Result<(), String> {
        drop(self.tx.lock().unwrap_or_else(std::sync::PoisonError::into_inner).take());
        let writer = self.writer.lock().unwrap_or_else(std::sync::PoisonError::into_inner).take();
        match writer.map(std::thread::JoinHandle::join) {
            Some(Ok(result)) => result,
            Some(Err(_)) => Err("the writer thread panicked".into()),
            None => Err("the file was closed twice".into()),
        }
    }
}

/// The writer thread: encodes every message until the channel closes, then the footer. After
/// the first error it keeps receiving (so no sender ever waits on it) and discards.
fn write_rrd(mut encoder: RrdEncoder, rx: std::sync::mpsc::Receiver<RrdCommand>) -> std::result::Result<(), String> {
    let mut failed: Option<String> = None;
    for command in rx {
        match command {
            RrdCommand::Message(msg) => {
                if failed.is_none() {
                    failed = encoder.append(&msg).err().map(|e| e.to_string());
                }
            }
            RrdCommand::Flush(reply) => {
                if failed.is_none() {
                    failed = encoder.flush_blocking().err().map(|e| e.to_string());
                }
                let _ = reply.send(failed.clone().map_or(Ok(()), Err));
            }
        }
    }
    let result = match failed {
        Some(reason) => Err(reason),
        None => encoder.finish().and_then(|()| encoder.flush_blocking()).map_err(|e| e.to_string()),
    };
    // Unwrapped, the encoder does not try the footer again on drop.
    let _ = encoder.into_inner();
    result
}

fn rr_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::input(path, "recording", e)
}

fn f32x3(a: [f64; 3]) -> [f32; 3] {
    [a[0] as f32, a[1] as f32, a[2] as f32]
}

/// The [`RrdFile`] as the recording stream's sink.
struct RrdSink(std::sync::Arc<RrdFile>);

impl rerun::sink::LogSink for RrdSink {
    fn send(&self, msg: rerun::log::LogMsg) {
        // A failure is kept by the writer and reported by `Recording::finish`.
        self.0.send(RrdCommand::Message(Box::new(msg)));
    }

    fn flush_blocking(&self, _timeout: std::time::Duration) -> std::result::Result<(), rerun::sink::SinkFlushError> {
        self.0.flush().map_err(rerun::sink::SinkFlushError::failed)
    }

    fn defers_finalization_to_shutdown(&self) -> bool {
        true
    }
}

impl Recording {
    /// Creates `path` (an `.rrd` file) for runs, without a blueprint (the viewer's heuristics lay
    /// it out).
    pub fn create(path: &Path, application_id: &'static str) -> Result<Recording> {
        Self::create_runs(path, rerun::RecordingStreamBuilder::new(application_id))
    }

    /// Creates `path` (an `.rrd` file) for runs with `layout`, made active as well as the default
    /// (see [`Recording::send_blueprint`]).
    pub fn create_with_blueprint(path: &Path, application_id: &'static str, layout: Layout) -> Result<Recording> {
        let rec = Self::create(path, application_id)?;
        rec.send_blueprint(&layout)?;
        Ok(rec)
    }

    /// Opens `path` and logs the scene's view coordinates at the root, where every 3D view finds
    /// them whatever its origin (the viewer looks at the origin and its ancestors).
    fn create_runs(path: &Path, builder: rerun::RecordingStreamBuilder) -> Result<Recording> {
        let rec = Self::open(path, builder)?;
        rec.rec.log_static("/", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP()).map_err(|e| rr_error(path, e))?;
        Ok(rec)
    }

    /// Sends `layout`, made active as well as the default. Even sent as the stream opens, a
    /// blueprint follows the recording's first data (its properties); a default-only blueprint
    /// then loses to the layout the viewer has built from its heuristics, and shows only after
    /// "Reset to default blueprint". Made active, it is used on every open of the file (and of
    /// an FMVSS 126 series, whose blueprint is sent after the runs that it lays out).
    pub fn send_blueprint(&self, layout: &Layout) -> Result<()> {
        send_layout(&self.rec, layout).map_err(|e| rr_error(&self.path, e))
    }

    /// Creates `path` (an `.rrd` file) from a configured builder.
    fn open(path: &Path, builder: rerun::RecordingStreamBuilder) -> Result<Recording> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| Error::write(dir, e))?;
        }
        let file = std::sync::Arc::new(RrdFile::create(path)?);
        let rec = builder.buffered().map_err(|e| rr_error(path, e))?;
        rec.set_sink(Box::new(RrdSink(file.clone())));
        Ok(Recording { rec, file, path: path.to_path_buf() })
    }

    /// Flushes and closes the file: the first write error of the recording, if any (a full disk).
    pub fn finish(self) -> Result<()> {
        let flushed = self.rec.flush_blocking();
        drop(self.rec);
        let closed = self.file.finish();
        match (closed, flushed) {
            (Err(reason), _) => Err(rr_error(&self.path, reason)),
            (Ok(()), Err(e)) => Err(rr_error(&self.path, e)),
            (Ok(()), Ok(())) => Ok(()),
        }
    }
}

/// Sends `layout` through `rec`: the blueprint's messages, those of its view properties (into the
/// same blueprint store, on its `blueprint` timeline at 0), then the activation command.
fn send_layout(rec: &rerun::RecordingStream, layout: &Layout) -> std::result::Result<(), Box<dyn std::error::Error>> {
    use rerun::log::LogMsg;
    let app = rec.store_info().map_or_else(|| "ridelab".into(), |i| i.application_id().clone());
    // The builders' messages, caught in memory.
    let (mem, storage) = rerun::RecordingStreamBuilder::new(app.clone()).send_properties(false).memory()?;
    let activation = rerun::blueprint::BlueprintActivation { make_active: true, make_default: true };
    layout.blueprint.send(&mem, activation)?;
    mem.flush_blocking()?;
    let mut msgs = storage.take();
    let Some(at) = msgs.iter().position(|m| matches!(m, LogMsg::BlueprintActivationCommand(_))) else {
        return Ok(());
    };
    let LogMsg::BlueprintActivationCommand(command) = msgs.remove(at) else { unreachable!() };
    msgs.retain(|m| *m.store_id() == command.blueprint_id);
    if !layout.properties.is_empty() {
        let (bp, storage) = rerun::RecordingStreamBuilder::new(app)
            .recording_id(command.blueprint_id.recording_id().clone())
            .blueprint()
            .send_properties(false)
            .memory()?;
        bp.set_time_sequence("blueprint", 0);
        for (entity, batches) in &layout.properties {
            bp.log_serialized_batches(entity.as_str(), false, batches.iter().cloned())?;
        }
        bp.flush_blocking()?;
        msgs.extend(storage.take().into_iter().filter(|m| matches!(m, LogMsg::ArrowMsg(..))));
    }
    rec.send_blueprint(msgs, command);
    Ok(())
}
