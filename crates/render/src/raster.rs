//! The visibility pass: the nearest triangle at each pixel centre, then
//! (with supersampling) at each sample of the pixels on edges between
//! surfaces ([`edges`]); the resolve pass shades them ([`resolve`]).

mod edges;
mod resolve;

use glam::{BVec4A, Vec3, Vec4};

use crate::image::Image;
use crate::lanes::{ceil, ceil4, corner, floor, floor4, whole4, LANES, NONE, SMALL};
use crate::scene::{Camera, Options, Scene};

/// A reusable rasterizer: keeps its sample buffers between frames so a
/// frame allocates nothing once the size is stable.
#[derive(Debug, Default)]
pub struct Renderer {
    depth: Vec<f32>,
    tri: Vec<u32>,
    screen: Vec<Vec4>,
    lit: Vec<[f32; 3]>,
    /// Per drawn triangle, in the order of `drawn`: its lit colour as a
    /// plane over the pixels.
    planes: Vec<[Vec4; 3]>,
    /// Per triangle: its index in `drawn` (read only for drawn ones). A
    /// few bytes a triangle, where a plane per triangle would be 48:
    /// writing planes for every triangle of the mesh cost more (in fresh
    /// pages) than lighting the few drawn at a small size.
    plane_of: Vec<u32>,
    /// Triangles that won at least one sample's depth test this frame.
    drawn: Vec<u32>,
    /// Per vertex: the frame (`frame`) its `lit` colour was computed for.
    lit_frame: Vec<u32>,
    /// The vertices to light this frame.
    to_light: Vec<u32>,
    frame: u32,
    /// Supersampling: per pixel, its slot among the edge pixels (or
    /// `NONE`), and each slot's samples (depth, triangle).
    slot: Vec<u32>,
    edge: Vec<bool>,
    edges: usize,
    sample_depth: Vec<f32>,
    sample_tri: Vec<u32>,
    /// Per row, the number of edge pixels before each pixel (`w + 1`
    /// entries a row).
    edge_prefix: Vec<u32>,
    /// Every triangle the visibility pass did not cull, with the pixels
    /// under its bounding box (`t, x0, y0, x1, y1`), for the edge pass.
    boxes: Vec<[u32; 5]>,
    keep_boxes: bool,
}

impl Renderer {
    pub fn new() -> Renderer {
        Renderer::default()
    }

    /// Rasterizes `scene` into a new image.
    pub fn render(&mut self, scene: &Scene, camera: &Camera, options: &Options) -> Image {
        let mut image = Image::new(options.width, options.height);
        self.render_into(scene, camera, options, &mut image);
        image
    }

    /// Rasterizes `scene` into `image` (resized to the options).
    pub fn render_into(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        options: &Options,
        image: &mut Image,
    ) {
        let ss = options.supersample.clamp(1, 8) as usize;
        self.visibility(scene, camera, options, ss);
        self.resolve(scene, camera, options, ss, image);
    }

    /// Visibility: one sample at each pixel centre, then, with `ss > 1`,
    /// `ss x ss` samples in each pixel where an edge between surfaces
    /// passes (adaptive supersampling; see [`Renderer::find_edges`]).
    fn visibility(&mut self, scene: &Scene, camera: &Camera, options: &Options, ss: usize) {
        let (w, h) = (options.width as usize, options.height as usize);
        self.keep_boxes = ss > 1;
        self.rasterize(scene, camera, w, h);
        if ss > 1 {
            self.find_edges(scene, camera, w, h);
            self.rasterize_edges(scene, w, ss);
        }
    }

    /// Like [`Renderer::render_into`], returning the seconds spent in the
    /// visibility pass and in the shading pass (`now` is the clock, e.g.
    /// `std::time::Instant::now`).
    pub fn render_timed(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        options: &Options,
        image: &mut Image,
        now: impl Fn() -> std::time::Instant,
    ) -> (f64, f64) {
        let ss = options.supersample.clamp(1, 8) as usize;
        let t0 = now();
        self.visibility(scene, camera, options, ss);
        let t1 = now();
        self.resolve(scene, camera, options, ss, image);
        let t2 = now();
        ((t1 - t0).as_secs_f64(), (t2 - t1).as_secs_f64())
    }

    /// Visibility pass: for each sample the nearest triangle. Each row of
    /// a triangle's bounding box is cut to the span its three edges
    /// allow, so only covered samples are visited; depth (`z / w`) is
    /// affine in screen space and steps by a constant along the span.
    fn rasterize(&mut self, scene: &Scene, camera: &Camera, w: usize, h: usize) {
        let n = w * h;
        self.depth.clear();
        self.depth.resize(n + w + SMALL, f32::INFINITY);
        self.tri.clear();
        self.tri.resize(n + w + SMALL, NONE);
        // Room for the most each buffer can hold, reserved once: growing
        // them push by push would copy each into fresh pages again.
        self.drawn.clear();
        self.drawn.reserve(scene.triangles.len());
        self.boxes.clear();
        if self.keep_boxes {
            self.boxes.reserve(scene.triangles.len());
        }
        let m = camera.matrix(w as f32 / h as f32);
        // Screen position, depth and 1 / w of every vertex, four at a time
        // (one per lane, in the same operations as `m * p` for one).
        self.screen.clear();
        self.screen.reserve(scene.positions.len());
        let (wf, hf) = (Vec4::splat(w as f32), Vec4::splat(h as f32));
        let (one, half) = (Vec4::ONE, Vec4::splat(0.5));
        let row = |k: usize| Vec4::new(m.x_axis[k], m.y_axis[k], m.z_axis[k], m.w_axis[k]);
        let rows = [row(0), row(1), row(2), row(3)];
        for chunk in scene.positions.chunks(4) {
            let p: [Vec3; 4] = std::array::from_fn(|k| chunk[k.min(chunk.len() - 1)]);
            let px = Vec4::new(p[0].x, p[1].x, p[2].x, p[3].x);
            let py = Vec4::new(p[0].y, p[1].y, p[2].y, p[3].y);
            let pz = Vec4::new(p[0].z, p[1].z, p[2].z, p[3].z);
            let clip = rows.map(|r| {
                Vec4::splat(r.x) * px
                    + Vec4::splat(r.y) * py
                    + Vec4::splat(r.z) * pz
                    + Vec4::splat(r.w)
            });
            let iw = one / clip[3];
            let x = ((clip[0] * iw + one) * half * wf).to_array();
            let y = ((one - clip[1] * iw) * half * hf).to_array();
            let z = (clip[2] * iw).to_array();
            let iw = iw.to_array();
            for k in 0..chunk.len() {
                self.screen.push(Vec4::new(x[k], y[k], z[k], iw[k]));
            }
        }
        // Triangles are set up four at a time, one per lane: culling, the
        // box of samples and the edge and depth equations (the same
        // operations in the same order as for one triangle).
        let tris = scene.triangles;
        for first in (0..tris.len()).step_by(4) {
            let count = (tris.len() - first).min(4);
            let ids: [usize; 4] = std::array::from_fn(|k| first + k.min(count - 1));
            let [ax, ay, az, aw] = corner(&self.screen, tris, ids, 0);
            let [bx, by, bz, bw] = corner(&self.screen, tris, ids, 1);
            let [cx, cy, cz, cw] = corner(&self.screen, tris, ids, 2);
            let zero = Vec4::ZERO;
            let area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
            // Screen y points down, so a triangle counter-clockwise in the
            // world as seen by the camera has negative area here.
            let one_sided = BVec4A::from_array(ids.map(|t| t < scene.one_sided));
            let real = BVec4A::from_array([0, 1, 2, 3].map(|k| k < count));
            let keep = real
                & aw.cmpgt(zero)
                & bw.cmpgt(zero)
                & cw.cmpgt(zero)
                & !(area.abs().cmplt(Vec4::splat(1e-12)) | (one_sided & area.cmpgt(zero)));
            if !keep.any() {
                continue;
            }
            let (lo_x, lo_y) = (ax.min(bx).min(cx), ay.min(by).min(cy));
            let (hi_x, hi_y) = (ax.max(bx).max(cx), ay.max(by).max(cy));
            if self.keep_boxes {
                // The pixels under each box, for the edge pass.
                let on =
                    keep & hi_x.cmpge(zero) & hi_y.cmpge(zero) & lo_x.cmplt(wf) & lo_y.cmplt(hf);
                let (lx, ly) = (lo_x.max(zero).to_array(), lo_y.max(zero).to_array());
                let (hx, hy) = (hi_x.to_array(), hi_y.to_array());
                for k in 0..4 {
                    if on.bitmask() & (1 << k) != 0 {
                        self.boxes.push([
                            ids[k] as u32,
                            lx[k] as u32,
                            ly[k] as u32,
                            (hx[k] as u32).min(w as u32 - 1),
                            (hy[k] as u32).min(h as u32 - 1),
                        ]);
                    }
                }
            }
            // Orient counter-clockwise in screen space (both faces drawn).
            let flip = area.cmplt(zero);
            let (bx, cx) = (Vec4::select(flip, cx, bx), Vec4::select(flip, bx, cx));
            let (by, cy) = (Vec4::select(flip, cy, by), Vec4::select(flip, by, cy));
            let (bz, cz) = (Vec4::select(flip, cz, bz), Vec4::select(flip, bz, cz));
            // Samples whose centre (x + 0.5, y + 0.5) lies in the box.
            let min_x = ceil4(lo_x - half).max(zero);
            let min_y = ceil4(lo_y - half).max(zero);
            let max_x = floor4(hi_x - half).min(Vec4::splat(w as f32 - 1.0));
            let max_y = floor4(hi_y - half).min(Vec4::splat(h as f32 - 1.0));
            let live = keep & max_x.cmpge(min_x) & max_y.cmpge(min_y);
            if !live.any() {
                continue;
            }
            // Edge function of the edge opposite vertex i at the box's
            // first sample, and its steps along x and y; positive inside,
            // e0 + e1 + e2 = area. Samples on an edge count for both
            // triangles (no gaps; the depth test keeps one), and a sliver
            // of tolerance keeps rounding from opening cracks.
            let area = area.abs();
            let tol = area * 1e-5;
            let (x0, y0) = (min_x + half, min_y + half);
            let edge = |px: Vec4, py: Vec4, qx: Vec4, qy: Vec4| {
                let e = (qx - px) * (y0 - py) - (qy - py) * (x0 - px);
                (e + tol, -(qy - py), qx - px)
            };
            let e = [
                edge(bx, by, cx, cy),
                edge(cx, cy, ax, ay),
                edge(ax, ay, bx, by),
            ];
            let inv_area = Vec4::ONE / area;
            // Depth at the first sample and its steps.
            let dzdx = (e[0].1 * az + e[1].1 * bz + e[2].1 * cz) * inv_area;
            let dzdy = (e[0].2 * az + e[1].2 * bz + e[2].2 * cz) * inv_area;
            let z0 = ((e[0].0 - tol) * az + (e[1].0 - tol) * bz + (e[2].0 - tol) * cz) * inv_area;
            let lanes = |v: Vec4| v.to_array();
            let (f0, f1, f2) = (lanes(e[0].0), lanes(e[1].0), lanes(e[2].0));
            let (sx0, sx1, sx2) = (lanes(e[0].1), lanes(e[1].1), lanes(e[2].1));
            let (sy0, sy1, sy2) = (lanes(e[0].2), lanes(e[1].2), lanes(e[2].2));
            let (z0, dzdx, dzdy) = (lanes(z0), lanes(dzdx), lanes(dzdy));
            // Negative `max_x` or `max_y` only in lanes that are not live.
            let (x0, y0) = (whole4(min_x), whole4(min_y));
            let (x1, y1) = (whole4(max_x.max(zero)), whole4(max_y.max(zero)));
            for k in 0..4 {
                if live.bitmask() & (1 << k) == 0 {
                    continue;
                }
                let t = ids[k] as u32;
                let edges = [
                    (f0[k], sx0[k], sy0[k]),
                    (f1[k], sx1[k], sy1[k]),
                    (f2[k], sx2[k], sy2[k]),
                ];
                let b = [x0[k], y0[k], x1[k], y1[k]];
                if self.fill(t, b, edges, (z0[k], dzdx[k], dzdy[k]), w) {
                    self.drawn.push(t);
                }
            }
        }
    }

    /// Writes triangle `t` into the samples it covers and wins in the box
    /// `[min_x, min_y, max_x, max_y]`, given its edge functions at the
    /// box's first sample with their steps along x and y, and its depth
    /// there with its steps. Whether it won any sample.
    #[inline(always)]
    fn fill(
        &mut self,
        t: u32,
        [min_x, min_y, max_x, max_y]: [usize; 4],
        e: [(f32, f32, f32); 3],
        (z0, dzdx, dzdy): (f32, f32, f32),
        w: usize,
    ) -> bool {
        let bw = max_x - min_x + 1;
        let mut any = false;
        if bw <= 2 {
            // Most boxes are one or two samples wide: two rows of two
            // samples per step, one per lane, computed as in the rows
            // below. Lanes off the box write back what they read; the
            // buffers carry a row of padding below the image.
            let (lx, ly) = (Vec4::new(0.0, 1.0, 0.0, 1.0), Vec4::new(0.0, 0.0, 1.0, 1.0));
            let sxl = e.map(|(_, sx, _)| Vec4::splat(sx) * lx);
            let dzl = Vec4::splat(dzdx) * lx;
            let cols = lx.cmplt(Vec4::splat(bw as f32));
            let last = Vec4::splat((max_y - min_y) as f32);
            let tv = Vec4::splat(f32::from_bits(t));
            let zero = Vec4::ZERO;
            for y in (min_y..=max_y).step_by(2) {
                let dy = Vec4::splat((y - min_y) as f32) + ly;
                let f = e.map(|(f0, _, sy)| Vec4::splat(f0) + Vec4::splat(sy) * dy);
                let z = Vec4::splat(z0) + Vec4::splat(dzdy) * dy + dzl;
                let inside = (f[0] + sxl[0]).cmpge(zero)
                    & (f[1] + sxl[1]).cmpge(zero)
                    & (f[2] + sxl[2]).cmpge(zero)
                    & z.cmpgt(Vec4::splat(-1.0))
                    & cols
                    & dy.cmple(last);
                let at = y * w + min_x;
                // Both rows in one slice: indices 0, 1, w and w + 1.
                let depth = &mut self.depth[at..at + w + 2];
                let d = Vec4::new(depth[0], depth[1], depth[w], depth[w + 1]);
                let hit = inside & z.cmplt(d);
                let nd = Vec4::select(hit, z, d).to_array();
                (depth[0], depth[1], depth[w], depth[w + 1]) = (nd[0], nd[1], nd[2], nd[3]);
                let tris = &mut self.tri[at..at + w + 2];
                let old = [tris[0], tris[1], tris[w], tris[w + 1]].map(f32::from_bits);
                let nt = Vec4::select(hit, tv, Vec4::from_array(old))
                    .to_array()
                    .map(f32::to_bits);
                (tris[0], tris[1], tris[w], tris[w + 1]) = (nt[0], nt[1], nt[2], nt[3]);
                any |= hit.any();
            }
            return any;
        }
        if bw <= SMALL {
            // A small box: every sample of a row at once, four lanes
            // at a time and without branches (inside or not is
            // unpredictable, and so is a short loop's length). Lanes
            // past the box write back what they read; the buffers
            // carry `SMALL` samples of padding for the last row.
            let sxl = e.map(|(_, sx, _)| (Vec4::splat(sx) * LANES[0], Vec4::splat(sx) * LANES[1]));
            let dzl = (Vec4::splat(dzdx) * LANES[0], Vec4::splat(dzdx) * LANES[1]);
            let width = Vec4::splat(bw as f32);
            let mask = (LANES[0].cmplt(width), LANES[1].cmplt(width));
            let tv = Vec4::splat(f32::from_bits(t));
            for y in min_y..=max_y {
                let dy = (y - min_y) as f32;
                let f = e.map(|(f0, _, sy)| Vec4::splat(f0 + sy * dy));
                let z = Vec4::splat(z0 + dzdy * dy);
                let base = y * w + min_x;
                let halves = if bw > 4 { 2 } else { 1 };
                for h in 0..halves {
                    let pick = |p: (Vec4, Vec4)| if h == 0 { p.0 } else { p.1 };
                    let z = z + pick(dzl);
                    let zero = Vec4::ZERO;
                    let inside = (f[0] + pick(sxl[0])).cmpge(zero)
                        & (f[1] + pick(sxl[1])).cmpge(zero)
                        & (f[2] + pick(sxl[2])).cmpge(zero)
                        & z.cmpgt(Vec4::splat(-1.0))
                        & if h == 0 { mask.0 } else { mask.1 };
                    let at = base + 4 * h;
                    let depth = &mut self.depth[at..at + 4];
                    let d = Vec4::from_slice(depth);
                    let hit = inside & z.cmplt(d);
                    Vec4::select(hit, z, d).write_to_slice(depth);
                    let tris = &mut self.tri[at..at + 4];
                    let old = Vec4::from_array([0, 1, 2, 3].map(|k| f32::from_bits(tris[k])));
                    let new = Vec4::select(hit, tv, old).to_array();
                    for k in 0..4 {
                        tris[k] = new[k].to_bits();
                    }
                    any |= hit.any();
                }
            }
            return any;
        }
        let inv_sx = e.map(|(_, sx, _)| if sx != 0.0 { 1.0 / sx } else { 0.0 });
        let last = (max_x - min_x) as f32;
        for y in min_y..=max_y {
            let dy = (y - min_y) as f32;
            // The span [lo, hi] (offsets from min_x) where every edge
            // function f0 + sy * dy + sx * x is at least zero.
            let (mut lo, mut hi) = (0.0f32, last);
            for k in 0..3 {
                let (f0, sx, sy) = e[k];
                let f = f0 + sy * dy;
                if sx > 0.0 {
                    lo = lo.max(-f * inv_sx[k]);
                } else if sx < 0.0 {
                    hi = hi.min(-f * inv_sx[k]);
                } else if f < 0.0 {
                    hi = -1.0;
                }
            }
            if hi < lo {
                continue;
            }
            let (lo, hi) = (ceil(lo).max(0) as usize, floor(hi));
            if hi < lo as isize {
                continue;
            }
            let hi = hi as usize;
            let base = y * w + min_x;
            let depth = &mut self.depth[base + lo..=base + hi];
            let tris = &mut self.tri[base + lo..=base + hi];
            let mut z = z0 + dzdy * dy + dzdx * lo as f32;
            for (d, id) in depth.iter_mut().zip(tris.iter_mut()) {
                let hit = (z < *d) & (z > -1.0);
                *d = if hit { z } else { *d };
                *id = if hit { t } else { *id };
                any |= hit;
                z += dzdx;
            }
        }
        any
    }
}
