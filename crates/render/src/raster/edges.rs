//! Adaptive supersampling: which pixels an edge between surfaces passes
//! through, and their `S x S` samples.

use glam::{BVec4A, Vec4};

use super::Renderer;
use crate::lanes::NONE;
use crate::scene::{Camera, Scene};

impl Renderer {
    /// Marks the pixels that need more than their centre sample: a pixel
    /// whose centre sees another surface than its right or lower
    /// neighbour's centre does (the background, or a triangle that shares
    /// no vertex with its own and lies at a depth more than about one and a
    /// half pixel widths away). Within one surface the vertex normals and
    /// colours are continuous, so one shading at the centre is what
    /// supersampling would give; across an edge (silhouette, lid over
    /// eyeball, lips over teeth, the nose over the cheek) it is not. Gives
    /// each marked pixel a slot.
    pub(super) fn find_edges(&mut self, scene: &Scene, camera: &Camera, w: usize, h: usize) {
        let n = w * h;
        self.edge.clear();
        self.edge.resize(n, false);
        // Depth (z / w) changes by about 1 / (1.5 d) per unit of distance
        // at distance d from the camera (near d / 2, far 2 d), and a pixel
        // is 2 d tan(fov / 2) / h wide: 1.5 pixel widths in depth.
        let gap = 2.0 * (camera.fov_y.to_radians() * 0.5).tan() / h as f32;
        let (tri, depth, edge) = (&self.tri, &self.depth, &mut self.edge);
        // Two different triangles (or one and the background) at p and q:
        // another surface, or the same one? First without branches (which
        // neighbours differ is unpredictable): different triangles, and
        // depths at least the gap apart (the background's is infinite).
        // Only those few pairs are looked at further.
        let maybe = |p: usize, q: usize| -> bool {
            (tri[p] != tri[q]) & ((depth[p] - depth[q]).abs() >= gap)
        };
        let apart = |p: usize, q: usize| -> bool {
            let (t, u) = (tri[p], tri[q]);
            if t == NONE || u == NONE {
                return true;
            }
            let (a, b) = (scene.triangles[t as usize], scene.triangles[u as usize]);
            !a.iter().any(|v| b.contains(v))
        };
        for y in 0..h {
            let row = y * w;
            for x in 0..w - 1 {
                let (p, q) = (row + x, row + x + 1);
                if maybe(p, q) && apart(p, q) {
                    edge[p] = true;
                    edge[q] = true;
                }
            }
            if y + 1 < h {
                for x in 0..w {
                    let (p, q) = (row + x, row + w + x);
                    if maybe(p, q) && apart(p, q) {
                        edge[p] = true;
                        edge[q] = true;
                    }
                }
            }
        }
        self.slot.clear();
        self.slot.resize(n, NONE);
        let mut k = 0u32;
        for (slot, &e) in self.slot.iter_mut().zip(&self.edge) {
            if e {
                *slot = k;
                k += 1;
            }
        }
        self.edges = k as usize;
    }

    /// The `ss x ss` samples of the edge pixels: every triangle the
    /// visibility pass kept whose bounding box touches an edge pixel is
    /// rasterized again at sample resolution, into the edge pixels' slots
    /// only.
    pub(super) fn rasterize_edges(&mut self, scene: &Scene, w: usize, ss: usize) {
        let per = ss * ss;
        let n = self.edges * per;
        // Four samples of a pixel per step, one per lane, as in the
        // visibility pass; a pixel's last step reads and writes back the
        // first samples of the next slot (or the padding after the last).
        self.sample_depth.clear();
        self.sample_depth.resize(n + 4, f32::INFINITY);
        self.sample_tri.clear();
        self.sample_tri.resize(n + 4, NONE);
        let inv = 1.0 / ss as f32;
        // Each sample's offset from its pixel's corner, in pixels, four per
        // step, with the lanes that are samples of the pixel.
        let offset = |k: usize| (((k % ss) as f32 + 0.5) * inv, ((k / ss) as f32 + 0.5) * inv);
        let steps: Vec<(Vec4, Vec4, BVec4A)> = (0..per.div_ceil(4))
            .map(|c| {
                let k: [usize; 4] = std::array::from_fn(|j| 4 * c + j);
                let o = k.map(|k| offset(k.min(per - 1)));
                (
                    Vec4::from_array(o.map(|o| o.0)),
                    Vec4::from_array(o.map(|o| o.1)),
                    BVec4A::from_array(k.map(|k| k < per)),
                )
            })
            .collect();
        // Edge pixels before each pixel of a row, to skip boxes off every
        // edge with two reads per row.
        let stride = w + 1;
        self.edge_prefix.clear();
        self.edge_prefix.reserve(self.edge.len() / w * stride);
        for row in self.edge.chunks_exact(w) {
            let mut count = 0u32;
            self.edge_prefix.push(0);
            for &e in row {
                count += e as u32;
                self.edge_prefix.push(count);
            }
        }
        let boxes = std::mem::take(&mut self.boxes);
        let zero = Vec4::ZERO;
        for &[t, x0, y0, x1, y1] in &boxes {
            let (px0, py0, px1, py1) = (x0 as usize, y0 as usize, x1 as usize, y1 as usize);
            let pre = &self.edge_prefix;
            if !(py0..=py1).any(|py| pre[py * stride + px1 + 1] != pre[py * stride + px0]) {
                continue;
            }
            let [a, b, c] = scene.triangles[t as usize].map(|i| self.screen[i as usize]);
            let area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
            // Edge functions and depth in pixel units, evaluated at each
            // sample of each edge pixel under the box.
            let (b, c) = if area < 0.0 { (c, b) } else { (b, c) };
            let area = area.abs();
            let edge = |p: Vec4, q: Vec4| {
                (
                    Vec4::splat(p.x),
                    Vec4::splat(p.y),
                    Vec4::splat(q.y - p.y),
                    Vec4::splat(q.x - p.x),
                )
            };
            let e = [edge(b, c), edge(c, a), edge(a, b)];
            let inv_area = Vec4::splat(1.0 / area);
            let tol = Vec4::splat(1e-5 * area);
            let (az, bz, cz) = (Vec4::splat(a.z), Vec4::splat(b.z), Vec4::splat(c.z));
            let tv = Vec4::splat(f32::from_bits(t));
            let mut any = false;
            for py in py0..=py1 {
                for px in px0..=px1 {
                    let slot = self.slot[py * w + px];
                    if slot == NONE {
                        continue;
                    }
                    let (xf, yf) = (Vec4::splat(px as f32), Vec4::splat(py as f32));
                    for (step, &(ox, oy, valid)) in steps.iter().enumerate() {
                        let (x, y) = (xf + ox, yf + oy);
                        let f = e.map(|(p_x, p_y, dy, dx)| dx * (y - p_y) - dy * (x - p_x) + tol);
                        let z = (f[0] * az + f[1] * bz + f[2] * cz) * inv_area;
                        let at = slot as usize * per + 4 * step;
                        let depth = &mut self.sample_depth[at..at + 4];
                        let d = Vec4::from_slice(depth);
                        let hit = f[0].cmpge(zero)
                            & f[1].cmpge(zero)
                            & f[2].cmpge(zero)
                            & z.cmplt(d)
                            & z.cmpgt(Vec4::splat(-1.0))
                            & valid;
                        Vec4::select(hit, z, d).write_to_slice(depth);
                        let tris = &mut self.sample_tri[at..at + 4];
                        let old = Vec4::from_array(
                            [tris[0], tris[1], tris[2], tris[3]].map(f32::from_bits),
                        );
                        let new = Vec4::select(hit, tv, old).to_array();
                        for (id, v) in tris.iter_mut().zip(new) {
                            *id = v.to_bits();
                        }
                        any |= hit.any();
                    }
                }
            }
            if any {
                self.drawn.push(t);
            }
        }
        self.boxes = boxes;
    }
}
