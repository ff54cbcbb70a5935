//! File formats at the edges: numeric CSV tables and TOML documents, with errors that name the
//! file, the key or column, and the reason.

use crate::foundation::error::{Error, Result};
use serde::de::DeserializeOwned;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Largest input file ridelab reads (bytes): a road CSV of [`crate::foundation::road::MAX_SAMPLES`]
/// rows is about 1.2 GB; anything larger is not an input file.
pub const MAX_INPUT_BYTES: u64 = 2 << 30;

/// Reads a whole file into a string, without the UTF-8 byte-order mark some editors put first.
/// Only a regular file of at most [`MAX_INPUT_BYTES`] is read: a FIFO would block for ever and a
/// device such as `/dev/zero` never ends, so both are refused before they are opened.
pub fn read_text(path: &Path) -> Result<String> {
    use std::io::Read as _;
    let meta = std::fs::metadata(path).map_err(|e| Error::read(path, e))?;
    if !meta.is_file() {
        return Err(Error::input(path, "file", "is not a regular file (a directory, FIFO or device): give a file"));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::read(path, e))?;
    let mut text = String::new();
    file.take(MAX_INPUT_BYTES + 1).read_to_string(&mut text).map_err(|e| Error::read(path, e))?;
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Err(Error::input(
            path,
            "file",
            format!("is larger than the {MAX_INPUT_BYTES} bytes an input file may have"),
        ));
    }
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// Writes a whole file, creating parent directories. The text goes to `<path>.partial` first and
/// is renamed into place, so `path` holds the old file or the whole new one, never a part.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::write(dir, e))?;
    }
    let mut partial = path.as_os_str().to_owned();
    partial.push(".partial");
    let partial = PathBuf::from(partial);
    // A failed write (a full disk) leaves no `.partial` behind, nor does a failed rename.
    std::fs::write(&partial, text).map_err(|e| {
        let _ = std::fs::remove_file(&partial);
        Error::write(path, e)
    })?;
    std::fs::rename(&partial, path).map_err(|e| {
        let _ = std::fs::remove_file(&partial);
        Error::write(path, e)
    })
}

/// An output directory that holds a complete result or none: a command writes into a staging
/// directory, and [`StagedDir::commit`] moves each of its entries into the target, replacing the
/// entry of the same name (other files in the target are left alone). Dropped without a commit,
/// after a failure midway, the staging directory is removed and the target is as it was.
///
/// The staging directory is inside the target when the target exists (`<out>/.partial-<pid>`),
/// so every move is a rename on the target's own file system, also when `<out>` is a mount point
/// or a symlink to another file system (containers and CI mount volumes there); beside it
/// (`.<out>.partial-<pid>`) when the target does not exist yet. A staging directory of a process
/// that no longer runs (killed, or the machine lost power) is removed by the next run that stages
/// there; SIGINT and SIGTERM remove the running process's own ([`remove_active_staging`]).
#[derive(Debug)]
pub struct StagedDir {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

/// The staging directories of this process not yet committed or dropped, for the signal handler.
static ACTIVE_STAGING: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

/// Removes every staging directory this process has open (called on SIGINT or SIGTERM, before
/// the process exits: what a run interrupted leaves behind is its target as it was).
pub fn remove_active_staging() {
    let dirs = ACTIVE_STAGING.lock().map(|d| d.clone()).unwrap_or_default();
    for d in dirs {
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// The process `pid` no longer runs (`kill(pid, 0)` fails with ESRCH).
fn process_gone(pid: i32) -> bool {
    // SAFETY: signal 0 only checks whether the process exists; it sends nothing.
    let r = unsafe { libc::kill(pid, 0) };
    r == -1 && std::io::Error::last_os_error().raw_os_error() == Some(libc::ESRCH)
}

/// Removes staging directories named `{prefix}<pid>` in `dir` whose process is gone.
fn remove_stale_staging(dir: &Path, prefix: &str) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let Some(pid) = name.strip_prefix(prefix).and_then(|p| p.parse::<i32>().ok()) else { continue };
        if pid > 0 && pid as u32 != std::process::id() && process_gone(pid) && e.path().is_dir() {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

impl StagedDir {
    /// Stages output for the directory `target`.
    pub fn new(target: &Path) -> Result<StagedDir> {
        if target.exists() && !target.is_dir() {
            return Err(Error::input(target, "out", "exists and is not a directory"));
        }
        if !target.exists() && target.symlink_metadata().is_ok() {
            return Err(Error::input(target, "out", "is a symbolic link to nothing (its target does not exist)"));
        }
        let name = target.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().to_string());
        let parent = target.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let beside = format!(".{name}.partial-");
        remove_stale_staging(parent, &beside);
        let staging = if target.is_dir() {
            remove_stale_staging(target, ".partial-");
            target.join(format!(".partial-{}", std::process::id()))
        } else {
            parent.join(format!("{beside}{}", std::process::id()))
        };
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir_all(&staging).map_err(|e| Error::write(&staging, e))?;
        if let Ok(mut a) = ACTIVE_STAGING.lock() {
            a.push(staging.clone());
        }
        Ok(StagedDir { target: target.to_path_buf(), staging, committed: false })
    }

    /// Where to write now.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Runs `write` on the staging directory; an error about a file in it names the file where
    /// the user will look for it, in the target (`out/recording.rrd`, not
    /// `.out.partial-4242/recording.rrd`).
    pub fn fill<T>(&self, write: impl FnOnce(&Path) -> Result<T>) -> Result<T> {
        write(&self.staging).map_err(|e| e.relocated(&self.staging, &self.target))
    }

    /// Moves the staged result into the target.
    pub fn commit(self) -> Result<()> {
        let (staging, target) = (self.staging.clone(), self.target.clone());
        self.move_into_target().map_err(|e| e.relocated(&staging, &target))
    }

    fn move_into_target(mut self) -> Result<()> {
        std::fs::create_dir_all(&self.target).map_err(|e| Error::write(&self.target, e))?;
        let entries = std::fs::read_dir(&self.staging).map_err(|e| Error::read(&self.staging, e))?;
        for entry in entries {
            let entry = entry.map_err(|e| Error::read(&self.staging, e))?;
            let to = self.target.join(entry.file_name());
            if to.is_dir() {
                std::fs::remove_dir_all(&to).map_err(|e| Error::write(&to, e))?;
            } else if to.exists() {
                std::fs::remove_file(&to).map_err(|e| Error::write(&to, e))?;
            }
            std::fs::rename(entry.path(), &to).map_err(|e| Error::write(&to, e))?;
        }
        self.committed = true;
        self.forget();
        std::fs::remove_dir_all(&self.staging).map_err(|e| Error::write(&self.staging, e))
    }

    /// Takes this staging directory off the signal handler's list.
    fn forget(&self) {
        if let Ok(mut a) = ACTIVE_STAGING.lock() {
            a.retain(|d| d != &self.staging);
        }
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
            self.forget();
        }
    }
}

/// Parses TOML text into `T`; an error names the dotted key path (`front.spring.rate_n_per_m`)
/// and the line.
pub fn parse_toml<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T> {
    let de = toml::Deserializer::parse(text).map_err(|e| toml_error(path, text, "document", &e))?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let key = e.path().to_string();
        let inner = e.into_inner();
        toml_error(path, text, if key == "." { "document" } else { &key }, &inner)
    })
}

/// Reads and parses a TOML file.
pub fn read_toml<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let text = read_text(path)?;
    parse_toml(path, &text)
}

fn toml_error(path: &Path, text: &str, key: &str, e: &toml::de::Error) -> Error {
    let line = e
        .span()
        .map(|s| text[..s.start.min(text.len())].lines().count().max(1))
        .map(|l| format!(" (line {l})"))
        .unwrap_or_default();
    Error::input(path, key, format!("{}{line}", e.message()))
}

/// Deserialises a fixed-size array `[T; N]` from a TOML array of exactly `N` values
/// (`#[serde(deserialize_with = "exact_array")]`). serde's own `[T; N]` and tuple impls stop
/// after `N` elements, and the TOML reader drops the rest without a word: `[0.5, 2, 7]` for a
/// pair of bounds would read as `[0.5, 2]`. Any other length is the error `give N values, got M`.
pub fn exact_array<'de, D, T, const N: usize>(d: D) -> std::result::Result<[T; N], D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::Deserialize<'de>,
{
    let values: Vec<T> = serde::Deserialize::deserialize(d)?;
    let n = values.len();
    values.try_into().map_err(|_| serde::de::Error::custom(format!("give {N} values, got {n}")))
}

/// [`exact_array`] of an optional field (with `#[serde(default)]`).
pub fn exact_array_opt<'de, D, T, const N: usize>(d: D) -> std::result::Result<Option<[T; N]>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::Deserialize<'de>,
{
    exact_array(d).map(Some)
}

/// [`exact_array`] of a pair `(T, T)`, such as `[lo, hi]` bounds.
pub fn exact_pair<'de, D, T>(d: D) -> std::result::Result<(T, T), D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::Deserialize<'de>,
{
    let [a, b] = exact_array::<D, T, 2>(d)?;
    Ok((a, b))
}

/// A numeric CSV table: a header row of column names and rows of finite numbers.
#[derive(Debug, Clone)]
pub struct Table {
    /// Column names from the header row.
    pub names: Vec<String>,
    /// Columns, each as long as the table.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// Reads `path`, requiring exactly the columns `expected` (in that order). Blank lines and
    /// lines starting with `#` are skipped. Every value must parse as a finite number.
    pub fn read(path: &Path, expected: &[&str]) -> Result<Table> {
        let text = read_text(path)?;
        Table::parse(path, &text, expected)
    }

    /// Parses CSV text; see [`Table::read`].
    pub fn parse(path: &Path, text: &str, expected: &[&str]) -> Result<Table> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (_, header) = lines.next().ok_or_else(|| Error::input(path, "header", "file is empty"))?;
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        if names != expected {
            return Err(Error::input(
                path,
                "header",
                format!("expected columns `{}`, found {:?}", expected.join(","), names.join(",")),
            ));
        }
        let mut columns = vec![Vec::new(); names.len()];
        for (line_no, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != names.len() {
                return Err(Error::input(
                    path,
                    format!("line {line_no}"),
                    format!("expected {} values, found {}", names.len(), cells.len()),
                ));
            }
            for ((col, cell), name) in columns.iter_mut().zip(&cells).zip(&names) {
                let v: f64 = cell.parse().map_err(|_| {
                    // Escaped, so that a NUL or another control character shows in the message.
                    Error::input(path, format!("line {line_no}: {name}"), format!("{cell:?} is not a number"))
                })?;
                if !v.is_finite() {
                    return Err(Error::input(
                        path,
                        format!("line {line_no}: {name}"),
                        format!("value must be finite, got {cell}"),
                    ));
                }
                col.push(v);
            }
        }
        if columns[0].is_empty() {
            return Err(Error::input(path, "rows", "table has a header but no data rows"));
        }
        Ok(Table { names, columns })
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> &[f64] {
        let i = self.names.iter().position(|n| n == name).expect("column checked on read");
        &self.columns[i]
    }

    /// Checks that column `name` is uniformly spaced and increasing; returns the spacing
    /// (an [`Error::Invalid`] naming the column otherwise).
    pub fn uniform_step(&self, name: &str) -> Result<f64> {
        let x = self.column(name);
        if x.len() < 2 {
            return Err(Error::invalid(name, "need at least two rows"));
        }
        let step = (x[x.len() - 1] - x[0]) / (x.len() - 1) as f64;
        if step <= 0.0 {
            return Err(Error::invalid(name, "must increase down the file"));
        }
        for (i, w) in x.windows(2).enumerate() {
            let d = w[1] - w[0];
            if (d - step).abs() > 1e-6 * step.max(1e-12) + 1e-9 * w[1].abs() {
                return Err(Error::invalid(
                    format!("{name} (row {})", i + 2),
                    format!("sampling is not uniform: step {d} differs from mean step {step}"),
                ));
            }
        }
        Ok(step)
    }
}

/// Formats rows of numbers as CSV with a header. Numbers use Rust's shortest round-trip form, so
/// the same values always give the same bytes.
pub fn csv_string(header: &[&str], columns: &[&[f64]]) -> String {
    csv_with_notes(header, columns, None)
}

/// [`csv_string`] with a last text column `name` of `notes` (quoted when they hold a comma or a
/// quote); non-finite numbers are written as empty cells, so a row whose values could not be
/// computed says why in its note instead of holding NaN.
pub fn csv_string_with_notes(header: &[&str], columns: &[&[f64]], name: &str, notes: &[&str]) -> String {
    csv_with_notes(header, columns, Some((name, notes)))
}

fn csv_with_notes(header: &[&str], columns: &[&[f64]], notes: Option<(&str, &[&str])>) -> String {
    let mut s = header.join(",");
    if let Some((name, _)) = notes {
        let _ = write!(s, ",{name}");
    }
    s.push('\n');
    let n = columns.first().map_or(0, |c| c.len());
    for i in 0..n {
        for (j, c) in columns.iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            if notes.is_none() || c[i].is_finite() {
                let _ = write!(s, "{}", c[i]);
            }
        }
        if let Some((_, notes)) = notes {
            let note = notes.get(i).copied().unwrap_or("");
            if note.contains([',', '"']) {
                let _ = write!(s, ",\"{}\"", note.replace('"', "\"\""));
            } else {
                let _ = write!(s, ",{note}");
            }
        }
        s.push('\n');
    }
    s
}
