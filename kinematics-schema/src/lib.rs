//! The TOML robot format shared by the `#[derive(Robot)]` macro and the runtime loader.
//!
//! Pipeline: [`parse_str`] reads TOML with spans, the validation step turns it into a
//! [`RobotModel`] and reports every problem at once as [`Diagnostics`], each with
//! `file:line:column`. The format is documented in `docs/robot-format.md`.

pub mod classify;
mod diagnostics;
mod expr;
pub mod general6r;
pub mod geometry;
pub mod model;
pub mod plan;
pub mod structure;
pub mod urdf;
mod validate;

pub use classify::{Family, Structure, classify};
pub use diagnostics::{Diagnostic, Diagnostics, MAX_REPORTED};
pub use model::*;

/// Parses and validates a robot description.
///
/// `file` is the name used in diagnostics (usually the path the text came from).
/// On failure every problem found is returned, sorted by position.
pub fn parse_str(source: &str, file: &str) -> Result<RobotModel, Diagnostics> {
    validate::parse(source, file)
}

/// Largest robot file [`parse_file`] and [`read_file`] accept: 16 MiB. A real DH table is a
/// few kilobytes; the cap keeps a mistaken path (a log, a disk image) from being read whole.
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// Reads a robot file as text: only a regular file (or a symlink to one) of at most
/// [`MAX_FILE_BYTES`] bytes, in UTF-8. A device such as `/dev/zero`, a FIFO or a directory is
/// refused before it is opened, so reading never blocks or runs away. The error message
/// names the path and says what is wrong.
pub fn read_file(path: &std::path::Path) -> Result<String, String> {
    use std::io::Read;
    let shown = path.display();
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot read robot file: {e}"))?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a directory"
        } else {
            "not a regular file (a device, FIFO or socket)"
        };
        return Err(format!("cannot read robot file `{shown}`: it is {what}"));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(format!(
            "robot file `{shown}` is {} bytes; the limit is {MAX_FILE_BYTES} bytes (16 MiB)",
            meta.len()
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read robot file: {e}"))?;
    // The file may grow between the check and the read: never take more than the cap + 1.
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read robot file: {e}"))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(format!(
            "robot file `{shown}` is larger than the limit of {MAX_FILE_BYTES} bytes (16 MiB)"
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "robot file `{shown}` is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        )
    })
}

/// Reads and parses a robot file (through [`read_file`]: regular files of at most
/// [`MAX_FILE_BYTES`]). A read failure is reported as a diagnostic at line 1.
pub fn parse_file(path: &std::path::Path) -> Result<RobotModel, Diagnostics> {
    let file = path.display().to_string();
    match read_file(path) {
        Ok(source) => parse_str(&source, &file),
        Err(message) => Err(Diagnostics::single(Diagnostic::new(&file, 1, 1, message))),
    }
}
