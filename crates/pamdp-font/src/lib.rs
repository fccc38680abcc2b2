//! # pamdp-font — the bundled DejaVu Sans font
//!
//! Registered with plotters' `ab_glyph` support once per process, so that drawing text (the
//! episode pictures of `pamdp-render`, the figures of `pamdp-experiment`) needs no system font or
//! library. The font's licence (Bitstream Vera, with the DejaVu changes in the public domain) is
//! `assets/DejaVuSans-LICENSE.txt`.

use std::sync::OnceLock;

use plotters::style::{FontStyle, register_font};

/// The family name every text of this workspace's pictures uses.
pub const FONT_FAMILY: &str = "DejaVu Sans";

/// The font file, compiled into the binary.
const FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The bundled font could not be parsed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the bundled DejaVu Sans font could not be loaded")]
pub struct FontError;

/// Registers [`FONT_FAMILY`] with plotters (the first call does the work; later calls only
/// report the first call's result).
pub fn ensure_font_registered() -> Result<(), FontError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let registered = *REGISTERED.get_or_init(|| register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES).is_ok());
    if registered { Ok(()) } else { Err(FontError) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bundled_font_registers_and_stays_registered() {
        assert_eq!(ensure_font_registered(), Ok(()));
        assert_eq!(ensure_font_registered(), Ok(()));
    }
}
