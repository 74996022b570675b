//! A rendered image: every pixel's colour (linear RGB) and raw channels, as floats.

use std::path::Path;

use crate::color::{srgb8, srgb16};

/// A rendered view: `channels.len()` floats per pixel, row after row from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// What each value of a pixel is: `r`, `g`, `b` (linear), then raw channels.
    pub channels: Vec<String>,
    /// The values, pixel after pixel.
    pub data: Vec<f32>,
}

impl Image {
    /// An image from words as a renderer writes them (a float's bits per value).
    #[must_use]
    pub fn from_words(width: u32, height: u32, channels: Vec<String>, words: &[u32]) -> Image {
        Image { width, height, channels, data: words.iter().map(|&w| f32::from_bits(w)).collect() }
    }

    /// The colour of every pixel, sRGB-encoded to 8 bits, RGB after RGB.
    #[must_use]
    pub fn rgb8(&self) -> Vec<u8> {
        let n = self.channels.len();
        self.data.chunks_exact(n).flat_map(|px| [srgb8(px[0]), srgb8(px[1]), srgb8(px[2])]).collect()
    }

    /// The colour of every pixel, sRGB-encoded to 16 bits.
    #[must_use]
    pub fn rgb16(&self) -> Vec<u16> {
        let n = self.channels.len();
        self.data.chunks_exact(n).flat_map(|px| [srgb16(px[0]), srgb16(px[1]), srgb16(px[2])]).collect()
    }

    /// Writes the colour as an 8-bit sRGB PNG.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), ::image::ImageError> {
        ::image::save_buffer(path, &self.rgb8(), self.width, self.height, ::image::ColorType::Rgb8)
    }

    /// The largest difference between the values of `self` and `other` (infinite if their
    /// shapes differ).
    #[must_use]
    pub fn max_difference(&self, other: &Image) -> f32 {
        if (self.width, self.height, &self.channels) != (other.width, other.height, &other.channels) {
            return f32::INFINITY;
        }
        self.data.iter().zip(&other.data).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max)
    }
}
