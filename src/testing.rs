//! Tools for screenshot tests, benchmarks and demos, kept apart from the toolkit: RGBA images
//! and PNG files ([`RgbaImage`]), image comparisons ([`diff`]), and with the `scenes` feature
//! the built-in demo scenes ([`scenes`]).

pub mod diff;
mod image;
#[cfg(feature = "scenes")]
pub mod scenes;

pub use image::RgbaImage;
