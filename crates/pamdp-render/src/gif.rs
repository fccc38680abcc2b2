//! Animated GIF encoding with a fixed palette: every scene colour exactly, a 6×6×6 colour cube
//! and greys, and nearest-colour mapping through a 15-bit lookup table built once per process.
//! (Per-frame quantisation such as NeuQuant would be far slower.)

use std::borrow::Cow;
use std::io::Write;
use std::sync::OnceLock;

use gif::{Encoder, EncodingError, Frame, Repeat};

use crate::paint::SCENE_COLOURS;

/// Colours in the palette.
const PALETTE_SIZE: usize = 256;
/// Entries of the lookup table: 5 bits per channel.
const LUT_SIZE: usize = 1 << 15;

/// A fixed 256-colour palette and its nearest-colour lookup table.
#[derive(Debug)]
pub struct Palette {
    rgb: Vec<u8>,
    lut: Vec<u8>,
}

impl Palette {
    /// The process-wide palette (built on first use, a few milliseconds).
    pub fn shared() -> &'static Palette {
        static PALETTE: OnceLock<Palette> = OnceLock::new();
        PALETTE.get_or_init(Palette::build)
    }

    fn build() -> Self {
        let mut colours: Vec<[u8; 3]> = SCENE_COLOURS.iter().map(|c| [c.0, c.1, c.2]).collect();
        let cube = [0u8, 51, 102, 153, 204, 255];
        for r in cube {
            for g in cube {
                for b in cube {
                    colours.push([r, g, b]);
                }
            }
        }
        let mut grey = 8u8;
        while colours.len() < PALETTE_SIZE {
            colours.push([grey; 3]);
            grey = grey.saturating_add(14);
        }
        let mut lut: Vec<u8> = (0..LUT_SIZE).map(|key| nearest(&colours, bin_centre(key))).collect();
        // The scene's own colours are drawn exactly, so their bins keep them exactly.
        for (i, c) in SCENE_COLOURS.iter().enumerate() {
            lut[lut_key(c.0, c.1, c.2)] = u8::try_from(i).unwrap_or(0);
        }
        Self { rgb: colours.concat(), lut }
    }

    /// The palette as `r, g, b` triples (the GIF's global colour table).
    pub fn rgb(&self) -> &[u8] {
        &self.rgb
    }

    /// The palette index closest to the colour `(r, g, b)`.
    #[inline]
    pub fn index_of(&self, r: u8, g: u8, b: u8) -> u8 {
        self.lut[lut_key(r, g, b)]
    }

    /// Maps packed RGB pixels to palette indices in `out` (resized to fit).
    pub fn map_rgb(&self, rgb: &[u8], out: &mut Vec<u8>) {
        out.clear();
        out.extend(rgb.chunks_exact(3).map(|p| self.index_of(p[0], p[1], p[2])));
    }
}

/// The lookup table's key of a colour: its top 5 bits per channel.
#[inline]
fn lut_key(r: u8, g: u8, b: u8) -> usize {
    (usize::from(r >> 3) << 10) | (usize::from(g >> 3) << 5) | usize::from(b >> 3)
}

/// The colour at the centre of a lookup-table bin.
fn bin_centre(key: usize) -> [i32; 3] {
    let channel = |shift: usize| i32::try_from((key >> shift) & 31).unwrap_or(0) * 8 + 4;
    [channel(10), channel(5), channel(0)]
}

/// The index of the palette colour nearest to `c` (squared RGB distance).
fn nearest(colours: &[[u8; 3]], c: [i32; 3]) -> u8 {
    let distance = |p: &[u8; 3]| (0..3).map(|i| (i32::from(p[i]) - c[i]).pow(2)).sum::<i32>();
    let best = colours.iter().enumerate().min_by_key(|(_, p)| distance(p)).map_or(0, |(i, _)| i);
    u8::try_from(best).unwrap_or(0)
}

/// Writes RGB frames as an endlessly looping GIF through the shared [`Palette`].
pub struct GifWriter<W: Write> {
    encoder: Encoder<W>,
    indices: Vec<u8>,
    width: u16,
    height: u16,
}

impl<W: Write> GifWriter<W> {
    /// A GIF of `width × height` frames written to `out`.
    pub fn new(out: W, width: u16, height: u16) -> Result<Self, EncodingError> {
        let mut encoder = Encoder::new(out, width, height, Palette::shared().rgb())?;
        encoder.set_repeat(Repeat::Infinite)?;
        let indices = Vec::with_capacity(usize::from(width) * usize::from(height));
        Ok(Self { encoder, indices, width, height })
    }

    /// Appends one frame of packed RGB pixels, shown for `delay_cs` hundredths of a second.
    pub fn write_rgb(&mut self, rgb: &[u8], delay_cs: u16) -> Result<(), EncodingError> {
        Palette::shared().map_rgb(rgb, &mut self.indices);
        let frame = Frame {
            width: self.width,
            height: self.height,
            delay: delay_cs,
            buffer: Cow::Borrowed(&self.indices),
            ..Frame::default()
        };
        self.encoder.write_frame(&frame)
    }

    /// Writes the trailer and returns the output.
    pub fn finish(self) -> Result<W, EncodingError> {
        self.encoder.into_inner()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_colours_map_to_themselves() {
        let palette = Palette::shared();
        assert_eq!(palette.rgb().len(), 3 * PALETTE_SIZE);
        for (i, c) in SCENE_COLOURS.iter().enumerate() {
            let index = usize::from(palette.index_of(c.0, c.1, c.2));
            assert_eq!(&palette.rgb()[3 * index..3 * index + 3], &[c.0, c.1, c.2], "colour {i}");
        }
    }

    #[test]
    fn other_colours_map_nearby() {
        let palette = Palette::shared();
        let index = usize::from(palette.index_of(250, 5, 240));
        let got = &palette.rgb()[3 * index..3 * index + 3];
        assert!(got.iter().zip([250u8, 5, 240]).all(|(a, b)| a.abs_diff(b) <= 30), "{got:?}");
    }

    #[test]
    fn writes_a_gif_with_every_frame() {
        let mut writer = GifWriter::new(Vec::new(), 4, 2).unwrap();
        for shade in [0u8, 128, 255] {
            writer.write_rgb(&[shade; 24], 5).unwrap();
        }
        let bytes = writer.finish().unwrap();
        let mut decoder = gif::DecodeOptions::new().read_info(bytes.as_slice()).unwrap();
        let mut frames = 0;
        while decoder.read_next_frame().unwrap().is_some() {
            frames += 1;
        }
        assert_eq!(frames, 3);
    }
}
