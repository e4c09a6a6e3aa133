//! Helpers shared by the plot modules' tests.

use std::path::{Path, PathBuf};

use anyhow::Result;

/// Width and height of a PNG file's bytes.
pub(super) fn png_size(bytes: &[u8]) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let reader = decoder.read_info().expect("valid PNG");
    let info = reader.info();
    (info.width, info.height)
}

/// What [`assert_writes_svg_and_png`] expects of the two files.
pub(super) struct Expected<'a> {
    /// Strictly fewer SVG bytes fail.
    pub svg_min_bytes: usize,
    /// Text the SVG must contain.
    pub svg_labels: &'a [&'a str],
    /// Strictly fewer PNG bytes fail.
    pub png_min_bytes: usize,
    /// The PNG's width and height.
    pub png_size: (u32, u32),
}

/// Draws `{stem}.svg` and then `{stem}.png` into `dir` with `draw` and checks both files.
pub(super) fn assert_writes_svg_and_png(
    dir: &Path,
    stem: &str,
    draw: impl Fn(&Path) -> Result<()>,
    expected: &Expected<'_>,
) {
    let svg = dir.join(format!("{stem}.svg"));
    draw(&svg).unwrap();
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(s.len() > expected.svg_min_bytes, "{} bytes", s.len());
    for label in expected.svg_labels {
        assert!(s.contains(label), "SVG lacks `{label}`");
    }
    let png = dir.join(format!("{stem}.png"));
    draw(&png).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert!(
        bytes.len() > expected.png_min_bytes,
        "{} bytes",
        bytes.len()
    );
    assert_eq!(png_size(&bytes), expected.png_size);
}

/// Where the sample plots go: `$KIN_PLOT_SAMPLES` if set (created if missing), else the
/// returned temporary directory (keep it alive while writing).
pub(super) fn sample_dir() -> (tempfile::TempDir, PathBuf) {
    let keep = std::env::var_os("KIN_PLOT_SAMPLES");
    let tmp = tempfile::tempdir().unwrap();
    let out = keep.map_or_else(|| tmp.path().to_owned(), PathBuf::from);
    std::fs::create_dir_all(&out).unwrap();
    (tmp, out)
}
