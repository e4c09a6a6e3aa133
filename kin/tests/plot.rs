//! The plotting code lives in the `kin` binary (`src/plot/`, unit-tested there: SVG and PNG
//! output, axis labels, decoding, bad extensions). This test guards the bundled font that code
//! embeds: it must stay in the crate together with its license.

use std::path::Path;

#[test]
fn bundled_font_ships_with_its_license() {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    let font = std::fs::read(assets.join("DejaVuSans.ttf")).expect("kin/assets/DejaVuSans.ttf");
    assert!(font.len() > 100_000, "font is {} bytes", font.len());
    // TrueType files start with the sfnt version 0x00010000.
    assert_eq!(&font[..4], &[0, 1, 0, 0]);
    let license =
        std::fs::read_to_string(assets.join("LICENSE-DejaVu.txt")).expect("the font's license");
    for term in [
        "Bitstream Vera",
        "Permission is hereby granted",
        "DejaVu changes are in public domain",
    ] {
        assert!(license.contains(term), "license lacks `{term}`");
    }
}
