//! The bundled font. Plotters' `ab_glyph` backend has no font of its own and `kin` must draw
//! text on machines without system fonts, so DejaVu Sans (kin/assets/DejaVuSans.ttf, license in
//! kin/assets/LICENSE-DejaVu.txt) is compiled into the binary and registered as the family
//! `sans-serif`, the family every plot in this module uses. Plotters measures text with it
//! (layout, and the SVG output); PNG text is rasterised from it by
//! [`super::raster::RasterBackend`].

use std::sync::OnceLock;

use ab_glyph::FontRef;
use anyhow::{Result, anyhow};
use plotters::style::{FontStyle, register_font};

/// DejaVu Sans, embedded at compile time.
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The font family name the plots use; SVG output names it too, so viewers fall back to their
/// own sans-serif font.
pub(crate) const FAMILY: &str = "sans-serif";

/// Registers the bundled font with plotters (once per process; later calls return the first
/// outcome). Must run before any text is measured or drawn.
pub(crate) fn ensure_registered() -> Result<()> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS)
                .map_err(|_| "the bundled DejaVu Sans font could not be parsed".to_owned())
        })
        .clone()
        .map_err(|e| anyhow!(e))
}

/// The bundled font, parsed once (`None` only if the embedded file were corrupt).
pub(crate) fn font_ref() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(DEJAVU_SANS).ok())
        .as_ref()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_font_registers() {
        assert!(DEJAVU_SANS.len() > 100_000);
        ensure_registered().unwrap();
        ensure_registered().unwrap();
        assert!(font_ref().is_some());
    }
}
