//! The resolve pass: lighting at the vertices, a colour plane per drawn
//! triangle, and one shading per pixel (per triangle among an edge
//! pixel's samples), encoded to sRGB.

use glam::{Vec3, Vec4};

use super::Renderer;
use crate::image::Image;
use crate::lanes::{corner, corner_color, pow_int4, NONE};
use crate::scene::{Background, Camera, Options, Scene};

fn srgb_to_linear(c: f32) -> f32 {
    c.max(0.0).powf(2.2)
}

struct EncodeLut([u8; 4096]);

impl EncodeLut {
    fn new() -> EncodeLut {
        let mut t = [0u8; 4096];
        for (i, v) in t.iter_mut().enumerate() {
            *v = ((i as f32 / 4095.0).powf(1.0 / 2.2) * 255.0 + 0.5) as u8;
        }
        EncodeLut(t)
    }

    /// The entry nearest `x` (clamped to `[0, 1]`). The index comes from
    /// the float's bits: adding 2^23 leaves the rounded integer in the low
    /// mantissa bits, cheaper than a float-to-int conversion per channel.
    #[inline]
    fn get(&self, x: f32) -> u8 {
        let i = (x.clamp(0.0, 1.0) * 4095.0 + 8_388_608.0).to_bits() & 0xfff;
        self.0[i as usize]
    }

    /// An opaque pixel of the colour in the first three lanes, the three
    /// indices computed at once.
    #[inline]
    fn get4(&self, c: Vec4) -> [u8; 4] {
        let i = (c.clamp(Vec4::ZERO, Vec4::ONE) * 4095.0 + Vec4::splat(8_388_608.0)).to_array();
        let at = |x: f32| self.0[(x.to_bits() & 0xfff) as usize];
        [at(i[0]), at(i[1]), at(i[2]), 255]
    }
}

impl Renderer {
    pub(super) fn resolve(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        options: &Options,
        ss: usize,
        image: &mut Image,
    ) {
        static LUT: std::sync::OnceLock<EncodeLut> = std::sync::OnceLock::new();
        let lut = LUT.get_or_init(EncodeLut::new);
        static DECODE: std::sync::OnceLock<Vec<f32>> = std::sync::OnceLock::new();
        let decode = DECODE.get_or_init(|| {
            (0..=4096)
                .map(|i| srgb_to_linear(i as f32 / 4096.0))
                .collect()
        });
        // The index from the float's bits, as in `EncodeLut::get`.
        let to_linear = |x: f32| {
            decode[((x.clamp(0.0, 1.0) * 4096.0 + 8_388_608.0).to_bits() & 0x1fff) as usize]
        };
        let lighting = &options.lighting;
        let (ow, oh) = (options.width as usize, options.height as usize);
        image.resize(options.width, options.height);
        let bg = match options.background {
            Background::Transparent => (Vec3::ZERO, 0.0),
            Background::Solid(c) => (
                Vec3::new(
                    srgb_to_linear(c[0] as f32 / 255.0),
                    srgb_to_linear(c[1] as f32 / 255.0),
                    srgb_to_linear(c[2] as f32 / 255.0),
                ),
                1.0,
            ),
        };
        let n_samples = (ss * ss) as f32;
        // The viewer is far compared with the head: one view direction for
        // the whole frame (the "infinite viewer" of Blinn-Phong), so the
        // half vectors are constant too. The mesh is dense (a triangle
        // covers a few pixels), so each vertex is lit once and pixels
        // interpolate the lit colours (Gouraud): the same image as
        // lighting each pixel, at a fraction of the cost.
        let v = (camera.eye - camera.target).normalize_or_zero();
        let lights = [&lighting.key, &lighting.fill]
            .map(|l| (l.direction, l.color, (l.direction + v).normalize_or_zero()));
        // Only the vertices of triangles that won a sample are lit.
        let nv = scene.positions.len();
        // (Fresh buffers are allocated zeroed, so that only the pages of
        // the vertices lit are ever touched: a small image of a large mesh
        // lights few.)
        zeroed_resize(&mut self.lit, nv);
        zeroed_resize(&mut self.lit_frame, nv);
        self.frame = self.frame.wrapping_add(1).max(1);
        self.to_light.clear();
        self.to_light.reserve(nv);
        for &t in &self.drawn {
            for i in scene.triangles[t as usize] {
                if self.lit_frame[i as usize] != self.frame {
                    self.lit_frame[i as usize] = self.frame;
                    self.to_light.push(i);
                }
            }
        }
        // Four vertices at a time, one per lane, and branch-free (which way
        // a normal faces and which lights reach it vary from vertex to
        // vertex); the same operations in the same order as lighting one
        // vertex, so the same colours.
        let ambient = lighting.ambient;
        for chunk in self.to_light.chunks(4) {
            let idx: [usize; 4] = std::array::from_fn(|k| chunk[k.min(chunk.len() - 1)] as usize);
            let lane = |f: &dyn Fn(usize) -> f32| Vec4::from_array(idx.map(f));
            let (nx, ny, nz) = (
                lane(&|i| scene.normals[i].x),
                lane(&|i| scene.normals[i].y),
                lane(&|i| scene.normals[i].z),
            );
            let len = Vec4::from_array((nx * nx + ny * ny + nz * nz).to_array().map(f32::sqrt));
            let inv = Vec4::ONE / len;
            let inv = Vec4::select(inv.cmplt(Vec4::INFINITY), inv, Vec4::ZERO);
            let (nx, ny, nz) = (nx * inv, ny * inv, nz * inv);
            // Normals turned toward the viewer (two-sided surfaces).
            let flip = (nx * v.x + ny * v.y + nz * v.z).cmplt(Vec4::ZERO);
            let sign = Vec4::select(flip, Vec4::NEG_ONE, Vec4::ONE);
            let (nx, ny, nz) = (nx * sign, ny * sign, nz * sign);
            let mut diffuse = [ambient.x, ambient.y, ambient.z].map(Vec4::splat);
            let mut spec = Vec4::ZERO;
            for (dir, color, half) in lights {
                let d = nx * dir.x + ny * dir.y + nz * dir.z;
                let on = d.cmpgt(Vec4::ZERO);
                for (k, c) in diffuse.iter_mut().enumerate() {
                    *c += Vec4::select(on, d * color[k], Vec4::ZERO);
                }
                let h = (nx * half.x + ny * half.y + nz * half.z).max(Vec4::ZERO);
                let p = pow_int4(h, lighting.shininess) * color.x;
                spec += Vec4::select(on, p, Vec4::ZERO);
            }
            let spec = (spec * lighting.specular).to_array();
            let diffuse = diffuse.map(|d| d.to_array());
            for (k, &i) in chunk.iter().enumerate() {
                let i = i as usize;
                let c = scene.colors[i];
                let albedo = Vec3::new(to_linear(c.x), to_linear(c.y), to_linear(c.z));
                let d = Vec3::new(diffuse[0][k], diffuse[1][k], diffuse[2][k]);
                self.lit[i] = (albedo * d + Vec3::splat(spec[k])).to_array();
            }
        }
        // Each drawn triangle's lit colour as an affine function of the
        // pixel position, c0 + cx x + cy y. A triangle covers a few pixels,
        // over which 1 / w changes by a fraction of a percent, so this is
        // what perspective-correct interpolation gives, for a fraction of
        // its cost per pixel.
        self.planes.clear();
        self.planes.resize(self.drawn.len(), [Vec4::ZERO; 3]);
        zeroed_resize(&mut self.plane_of, scene.triangles.len());
        for (k, &t) in self.drawn.iter().enumerate() {
            self.plane_of[t as usize] = k as u32;
        }
        // Four triangles at a time, one per lane, in the same operations
        // as one at a time.
        for (c, chunk) in self.drawn.chunks(4).enumerate() {
            let ids: [usize; 4] = std::array::from_fn(|k| chunk[k.min(chunk.len() - 1)] as usize);
            let [ax, ay, ..] = corner(&self.screen, scene.triangles, ids, 0);
            let [bx, by, ..] = corner(&self.screen, scene.triangles, ids, 1);
            let [cx, cy, ..] = corner(&self.screen, scene.triangles, ids, 2);
            let lit = |j: usize| corner_color(&self.lit, scene.triangles, ids, j);
            let (la, lb, lc) = (lit(0), lit(1), lit(2));
            let (abx, aby, acx, acy) = (bx - ax, by - ay, cx - ax, cy - ay);
            let d = abx * acy - aby * acx;
            let inv = Vec4::select(d.cmpne(Vec4::ZERO), Vec4::ONE / d, Vec4::ZERO);
            let mut plane = [[[0.0f32; 4]; 3]; 3];
            for ch in 0..3 {
                let (db, dc) = (lb[ch] - la[ch], lc[ch] - la[ch]);
                let gx = (db * acy - dc * aby) * inv;
                let gy = (dc * abx - db * acx) * inv;
                plane[0][ch] = (la[ch] - gx * ax - gy * ay).to_array();
                plane[1][ch] = gx.to_array();
                plane[2][ch] = gy.to_array();
            }
            for k in 0..chunk.len() {
                self.planes[4 * c + k] = plane.map(|p| Vec4::new(p[0][k], p[1][k], p[2][k], 0.0));
            }
        }
        let (planes, plane_of) = (&self.planes, &self.plane_of);
        // In lanes: red, green, blue and a spare.
        let shade = |t: u32, x: f32, y: f32| -> Vec4 {
            let [c0, cx, cy] = planes[plane_of[t as usize] as usize];
            c0 + cx * x + cy * y
        };
        let background = [
            lut.get(bg.0.x),
            lut.get(bg.0.y),
            lut.get(bg.0.z),
            (bg.1 * 255.0 + 0.5) as u8,
        ];
        if ss == 1 {
            let rows = image
                .rgba
                .chunks_exact_mut(4 * ow)
                .zip(self.tri.chunks_exact(ow));
            for (oy, (row, tris)) in rows.enumerate() {
                let y = oy as f32 + 0.5;
                for (ox, (px, &t)) in row.chunks_exact_mut(4).zip(tris).enumerate() {
                    if t == NONE {
                        px.copy_from_slice(&background);
                    } else {
                        let c = shade(t, ox as f32 + 0.5, y);
                        px.copy_from_slice(&lut.get4(c));
                    }
                }
            }
            return;
        }
        // A pixel off every edge is shaded once at its centre; an edge
        // pixel shades each distinct triangle among its samples once, at
        // the mean position of its samples, weighted by how many samples it
        // covers (like multisampling).
        let per_pixel = ss * ss;
        let inv_ss = 1.0 / ss as f32;
        // (triangle, sum of sample x, sum of sample y, count)
        let mut groups: Vec<(u32, u32, u32, u32)> = Vec::with_capacity(per_pixel);
        for oy in 0..oh {
            for ox in 0..ow {
                let p = oy * ow + ox;
                let o = p * 4;
                let slot = self.slot[p];
                if slot == NONE {
                    let t = self.tri[p];
                    let px = &mut image.rgba[o..o + 4];
                    if t == NONE {
                        px.copy_from_slice(&background);
                    } else {
                        let (x, y) = (ox as f32 + 0.5, oy as f32 + 0.5);
                        let c = shade(t, x, y);
                        px.copy_from_slice(&lut.get4(c));
                    }
                    continue;
                }
                groups.clear();
                let samples = &self.sample_tri[slot as usize * per_pixel..][..per_pixel];
                for (k, &t) in samples.iter().enumerate() {
                    let (sx, sy) = ((k % ss) as u32, (k / ss) as u32);
                    match groups.iter_mut().find(|g| g.0 == t) {
                        Some(g) => {
                            g.1 += sx;
                            g.2 += sy;
                            g.3 += 1;
                        }
                        None => groups.push((t, sx, sy, 1)),
                    }
                }
                let mut sum = Vec3::ZERO;
                let mut a = 0.0;
                for &(t, gx, gy, count) in &groups {
                    let k = count as f32;
                    if t == NONE {
                        sum += bg.0 * (bg.1 * k);
                        a += bg.1 * k;
                    } else {
                        // Mean sample position, in pixels.
                        let x = ox as f32 + (gx as f32 / k + 0.5) * inv_ss;
                        let y = oy as f32 + (gy as f32 / k + 0.5) * inv_ss;
                        sum += shade(t, x, y).truncate() * k;
                        a += k;
                    }
                }
                let alpha = a / n_samples;
                let color = if a > 0.0 { sum / a } else { Vec3::ZERO };
                let px = &mut image.rgba[o..o + 4];
                px[0] = lut.get(color.x);
                px[1] = lut.get(color.y);
                px[2] = lut.get(color.z);
                px[3] = (alpha * 255.0 + 0.5) as u8;
            }
        }
    }
}

/// `v.resize(n, zero)`, but a buffer that holds nothing yet is made by
/// `vec![zero; n]`, which std allocates zeroed for integers, floats and
/// arrays of them: the system hands out zeroed pages, and only those
/// later written are ever touched.
fn zeroed_resize<T: Clone + Default>(v: &mut Vec<T>, n: usize) {
    if v.capacity() == 0 {
        *v = vec![T::default(); n];
    } else {
        v.resize(n, T::default());
    }
}
