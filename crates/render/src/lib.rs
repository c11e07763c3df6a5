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
//! - Rendering is two passes. Visibility: the nearest triangle at each
//!   pixel centre (rasterized span by span); with supersampling, the
//!   pixels where an edge between surfaces passes (a centre seeing the
//!   background, or a triangle sharing no vertex with its neighbour's and
//!   at another depth) get all `S x S` samples (adaptive supersampling:
//!   inside a surface the interpolated normals and colours are continuous,
//!   so one shading at the centre is what full supersampling gives). Then
//!   resolve: one shading per pixel off the edges; on an edge, each
//!   triangle among the samples is shaded once at the mean position of its
//!   samples and weighted by their count. A shading is the triangle's lit
//!   vertex colours as a plane over the pixels (over a triangle of a few
//!   pixels this is what perspective-correct interpolation gives).
//! - The hot loops run in four SIMD lanes (glam's `Vec4`) with the same
//!   operations in the same order as one at a time, so the bytes do not
//!   depend on the lane width.

mod canvas;
mod font;
mod image;
mod lanes;
mod raster;
mod scene;

pub use canvas::{Anchor, Canvas};
pub use font::{draw_text, text_width, GLYPH_HEIGHT};
pub use image::{Image, PngError};
pub use raster::Renderer;
pub use scene::{Background, Camera, Light, Lighting, Options, Scene};
