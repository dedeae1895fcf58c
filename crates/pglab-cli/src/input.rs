//! What the user hands in: files (bounded, regular files only), knob values, worlds, feature
//! sets and whole numbers, each checked with an error that names its flag and quotes at most
//! a clip of what was given.

use std::fmt::Display;
use std::fs::{File, Metadata};
use std::io::Read;
use std::path::Path;

use pglab_core::error::clip;
use pglab_core::settings::{parse_whole, MAX_SEED};
use pglab_core::{Change, FeatureSet, Knob, World, WorldSpec};

/// Why a command stopped.
#[derive(Debug)]
pub enum Failure {
    /// Bad input, found before anything was printed: exit 2.
    Usage(String),
    /// A step was refused (theta or the solve would not be finite); the lines before it are
    /// printed: exit 1.
    Stopped(String),
    /// Writing to stdout failed (a closed pipe ends quietly).
    Output(std::io::Error),
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Self {
        Failure::Output(e)
    }
}

/// A refused value of `flag`.
pub fn usage(flag: &str, why: impl Display) -> Failure {
    Failure::Usage(format!("invalid value for '{flag}': {why}"))
}

/// Longest file read (world files, run descriptions, theta): the core's JSON limit.
pub const MAX_FILE_BYTES: u64 = pglab_core::text::MAX_JSON_BYTES as u64;

/// A path as a message quotes it.
pub fn shown(path: &Path) -> String {
    format!("'{}'", clip(&path.display().to_string()))
}

/// Read a text file of at most [`MAX_FILE_BYTES`], refusing anything but a regular file
/// (a directory, a device such as /dev/zero, a FIFO) before reading a byte of it.
pub fn read_file(path: &Path, flag: &str) -> Result<String, Failure> {
    let cannot = |e: std::io::Error| usage(flag, format!("cannot read {}: {e}", shown(path)));
    // Look before opening: opening a FIFO for reading would wait for a writer.
    check_regular(&std::fs::metadata(path).map_err(cannot)?, path, flag)?;
    let file = File::open(path).map_err(cannot)?;
    // The same check on what was opened, in case the path changed in between.
    check_regular(&file.metadata().map_err(cannot)?, path, flag)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_big(path, flag));
    }
    String::from_utf8(bytes).map_err(|_| usage(flag, format!("{} is not UTF-8 text", shown(path))))
}

fn too_big(path: &Path, flag: &str) -> Failure {
    usage(
        flag,
        format!(
            "{} is larger than {MAX_FILE_BYTES} bytes (4 MB), the most that is read",
            shown(path)
        ),
    )
}

fn check_regular(meta: &Metadata, path: &Path, flag: &str) -> Result<(), Failure> {
    if meta.is_file() {
        if meta.len() > MAX_FILE_BYTES {
            return Err(too_big(path, flag));
        }
        return Ok(());
    }
    Err(usage(
        flag,
        format!("{} is {}, not a regular file", shown(path), file_kind(meta)),
    ))
}

#[cfg(unix)]
fn file_kind(meta: &Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_dir() {
        "a directory"
    } else if t.is_char_device() || t.is_block_device() {
        "a device"
    } else if t.is_fifo() {
        "a FIFO (named pipe)"
    } else if t.is_socket() {
        "a socket"
    } else {
        "a special file"
    }
}

#[cfg(not(unix))]
fn file_kind(meta: &Metadata) -> &'static str {
    if meta.is_dir() {
        "a directory"
    } else {
        "a special file"
    }
}

/// A knob flag's value, checked by the knob table.
pub fn knob(flag: &str, knob: Knob, text: Option<&str>) -> Result<Option<Change>, Failure> {
    text.map(|t| Change::parse(knob, t).map_err(|e| usage(flag, e)))
        .transpose()
}

/// A whole number of at least `min` (and below 2^53).
pub fn whole(flag: &str, text: &str, min: u64) -> Result<u64, Failure> {
    match parse_whole(text) {
        Some(n) if n as u64 >= min => Ok(n as u64),
        _ => Err(usage(
            flag,
            format!(
                "expected a whole number from {min} to {MAX_SEED}, got '{}'",
                clip(text)
            ),
        )),
    }
}

/// The built-in world `--world` names, if it names one rather than a file.
pub fn builtin_name(given: &Path) -> Option<&'static str> {
    let text = given.to_str()?;
    pglab_core::settings::gallery::BUILTIN_WORLDS
        .iter()
        .map(|&(n, _)| n)
        .find(|&n| n == text)
}

/// `--world NAME|FILE` (a built-in world's name or a world file), validated as a world (a file named like a built-in world
/// is reached as ./NAME).
pub fn world(flag: &str, given: Option<&Path>) -> Result<Option<WorldSpec>, Failure> {
    let Some(path) = given else {
        return Ok(None);
    };
    let spec = match builtin_name(path) {
        // A built-in name wins over a file of that name in the working directory.
        Some(name) => WorldSpec::builtin(name).map_err(|e| usage(flag, e))?,
        _ => {
            let text = read_file(path, flag)?;
            WorldSpec::from_json(&text).map_err(|e| usage(flag, format!("{}: {e}", shown(path))))?
        }
    };
    World::new(spec.clone()).map_err(|e| usage(flag, format!("{}: {e}", shown(path))))?;
    Ok(Some(spec))
}

/// `--features tabular|rowcol|coords|aliased`.
pub fn features(flag: &str, text: Option<&str>) -> Result<Option<FeatureSet>, Failure> {
    text.map(|t| FeatureSet::from_name(t).map_err(|e| usage(flag, e)))
        .transpose()
}
