//! A small software renderer: a z-buffer rasterizer with perspective
//! camera, Blinn-Phong lighting from a key and a fill light evaluated at
//! the vertices and interpolated (Gouraud; the meshes it is made for are
//! dense, a triangle covers a few pixels), vertex colours, supersampled
//! anti-aliasing and PNG output. Deterministic: the same scene gives the
//! same bytes.
//!
//! # Conventions
//!
//! - World space is right-handed, `+y` up. Screen space has its origin at
//!   the top-left, `y` down; a pixel's centre is at `(x + 0.5, y + 0.5)`.
//! - Colours are sRGB in `[0, 1]`; lighting is done in linear light and
//!   encoded back to sRGB.
//! - The first `Scene::one_sided` triangles (closed surfaces, wound
//!   counter-clockwise seen from outside) are culled when they face away;
//!   the rest are drawn from both sides and lit with the normal turned
//!   toward the viewer.
//! - Rendering is two passes: visibility (the nearest triangle per
//!   sample, rasterized span by span), then resolve: a pixel whose
//!   samples all see one triangle is shaded once at its centre; otherwise
//!   each triangle among its samples is shaded once at the mean position
//!   of its samples (perspective-correct) and weighted by their count.

mod font;
mod image;
mod raster;

pub use font::{draw_text, text_width, GLYPH_HEIGHT};
pub use image::{Image, PngError};
pub use raster::{Background, Camera, Light, Lighting, Options, Renderer, Scene};
