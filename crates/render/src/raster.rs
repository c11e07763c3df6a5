use glam::{BVec4A, Mat4, Vec3, Vec4};

use crate::image::Image;

/// A perspective camera looking from `eye` at `target`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    /// Vertical field of view in degrees.
    pub fov_y: f32,
}

impl Camera {
    /// A camera at `distance` from `target`, turned `yaw` degrees about the
    /// vertical axis (positive: toward `+x`) and `pitch` degrees up.
    pub fn orbit(target: Vec3, distance: f32, yaw: f32, pitch: f32, fov_y: f32) -> Camera {
        let (yaw, pitch) = (yaw.to_radians(), pitch.to_radians());
        let dir = Vec3::new(
            yaw.sin() * pitch.cos(),
            pitch.sin(),
            yaw.cos() * pitch.cos(),
        );
        Camera {
            eye: target + dir * distance,
            target,
            up: Vec3::Y,
            fov_y,
        }
    }

    fn matrix(&self, aspect: f32) -> Mat4 {
        let view = Mat4::look_at_rh(self.eye, self.target, self.up);
        let dist = (self.eye - self.target).length();
        let proj = Mat4::perspective_rh(self.fov_y.to_radians(), aspect, dist * 0.5, dist * 2.0);
        proj * view
    }
}

/// A directional light: `direction` points from the surface toward the
/// light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    pub direction: Vec3,
    pub color: Vec3,
}

/// Lighting of a scene: a key and a fill light, ambient and a soft
/// specular highlight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lighting {
    pub key: Light,
    pub fill: Light,
    pub ambient: Vec3,
    pub specular: f32,
    /// Exponent of the Blinn-Phong highlight.
    pub shininess: i32,
}

impl Default for Lighting {
    fn default() -> Self {
        Lighting {
            key: Light {
                direction: Vec3::new(-0.45, 0.55, 0.75).normalize(),
                color: Vec3::splat(0.85),
            },
            fill: Light {
                direction: Vec3::new(0.7, 0.05, 0.6).normalize(),
                color: Vec3::new(0.30, 0.31, 0.34),
            },
            ambient: Vec3::splat(0.17),
            specular: 0.12,
            shininess: 24,
        }
    }
}

/// What to draw: positions, per-vertex normals and colours (sRGB in
/// `[0, 1]`), triangles.
#[derive(Debug, Clone, Copy)]
pub struct Scene<'a> {
    pub positions: &'a [Vec3],
    pub normals: &'a [Vec3],
    pub colors: &'a [Vec3],
    pub triangles: &'a [[u32; 3]],
    /// The first `one_sided` triangles belong to closed surfaces wound
    /// counter-clockwise seen from outside: they are skipped when they
    /// face away from the camera. The rest are drawn from both sides.
    pub one_sided: usize,
}

/// Background of the image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Background {
    Transparent,
    Solid([u8; 3]),
}

/// Output size, anti-aliasing and background.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel along each axis (1 = no anti-aliasing, 2 = 4
    /// samples per pixel, ...).
    pub supersample: u32,
    pub background: Background,
    pub lighting: Lighting,
}

impl Options {
    pub fn square(size: u32) -> Options {
        Options {
            width: size,
            height: size,
            supersample: 2,
            background: Background::Solid([236, 238, 241]),
            lighting: Lighting::default(),
        }
    }
}

const NONE: u32 = u32::MAX;

/// Bounding boxes up to this many samples wide are rasterized a row at a
/// time, wider ones by spans.
const SMALL: usize = 8;

/// Sample offsets along a row, in the lanes of the small-box path.
const LANES: [Vec4; 2] = [Vec4::new(0.0, 1.0, 2.0, 3.0), Vec4::new(4.0, 5.0, 6.0, 7.0)];

/// `floor` without a library call (SSE2 has no rounding instruction);
/// screen coordinates are far inside the `i32` range once culled.
#[inline]
fn floor(x: f32) -> isize {
    let i = x as isize;
    if (i as f32) > x {
        i - 1
    } else {
        i
    }
}

#[inline]
fn ceil(x: f32) -> isize {
    -floor(-x)
}

/// `x^n` in four lanes, by repeated squaring (`powi` is a library call
/// that loops).
#[inline]
fn pow_int4(mut x: Vec4, n: i32) -> Vec4 {
    let mut n = n.max(0) as u32;
    let mut r = Vec4::ONE;
    while n > 0 {
        if n & 1 == 1 {
            r *= x;
        }
        x *= x;
        n >>= 1;
    }
    r
}

/// Corner `j` of four triangles, one per lane: its x, y, z and w.
#[inline(always)]
fn corner(screen: &[Vec4], tris: &[[u32; 3]], ids: [usize; 4], j: usize) -> [Vec4; 4] {
    let at = |k: usize| screen[tris[ids[k]][j] as usize];
    let p = [at(0), at(1), at(2), at(3)];
    std::array::from_fn(|c| Vec4::new(p[0][c], p[1][c], p[2][c], p[3][c]))
}

/// The colours at corner `j` of four triangles, one per lane: red, green
/// and blue.
#[inline(always)]
fn corner_color(colors: &[Vec3], tris: &[[u32; 3]], ids: [usize; 4], j: usize) -> [Vec4; 3] {
    let at = |k: usize| colors[tris[ids[k]][j] as usize];
    let p = [at(0), at(1), at(2), at(3)];
    std::array::from_fn(|c| Vec4::new(p[0][c], p[1][c], p[2][c], p[3][c]))
}

/// 1.5 x 2^23: adding it to an `f32` of magnitude below 2^22 leaves that
/// number rounded to an integer in the low mantissa bits.
const ROUND: f32 = 12_582_912.0;

/// [`floor`] in four lanes, exact for magnitudes below 2^22 (4 million);
/// larger ones are clamped to that, as the box bounds are clamped to the
/// image afterwards. Float operations only: a float-to-integer conversion
/// of a lane is a saturating scalar sequence each.
#[inline]
fn floor4(x: Vec4) -> Vec4 {
    let x = x.clamp(Vec4::splat(-4e6), Vec4::splat(4e6));
    let r = (x + Vec4::splat(ROUND)) - Vec4::splat(ROUND);
    r - Vec4::select(r.cmpgt(x), Vec4::ONE, Vec4::ZERO)
}

/// The lanes of `v`, whole numbers in `[0, 2^22)`, as integers (read from
/// the bits, as in [`floor4`]).
#[inline]
fn whole4(v: Vec4) -> [usize; 4] {
    (v + Vec4::splat(ROUND))
        .to_array()
        .map(|x| (x.to_bits() & 0x3f_ffff) as usize)
}

#[inline]
fn ceil4(x: Vec4) -> Vec4 {
    -floor4(-x)
}

/// A reusable rasterizer: keeps its sample buffers between frames so a
/// frame allocates nothing once the size is stable.
#[derive(Debug, Default)]
pub struct Renderer {
    depth: Vec<f32>,
    tri: Vec<u32>,
    screen: Vec<Vec4>,
    lit: Vec<Vec3>,
    /// Per drawn triangle: its lit colour as a plane over the pixels.
    planes: Vec<[Vec4; 3]>,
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
        self.drawn.clear();
        self.boxes.clear();
        let m = camera.matrix(w as f32 / h as f32);
        // Screen position, depth and 1 / w of every vertex, four at a time
        // (one per lane, in the same operations as `m * p` for one).
        self.screen.clear();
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
                let (wf, hf) = (Vec4::splat(w as f32), Vec4::splat(h as f32));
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
            let half = Vec4::splat(0.5);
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

    /// Marks the pixels that need more than their centre sample: a pixel
    /// whose centre sees another surface than its right or lower
    /// neighbour's centre does (the background, or a triangle that shares
    /// no vertex with its own and lies at a depth more than about one and a
    /// half pixel widths away). Within one surface the vertex normals and
    /// colours are continuous, so one shading at the centre is what
    /// supersampling would give; across an edge (silhouette, lid over
    /// eyeball, lips over teeth, the nose over the cheek) it is not. Gives
    /// each marked pixel a slot.
    fn find_edges(&mut self, scene: &Scene, camera: &Camera, w: usize, h: usize) {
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
    fn rasterize_edges(&mut self, scene: &Scene, w: usize, ss: usize) {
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

    fn resolve(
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
        self.lit.resize(nv, Vec3::ZERO);
        self.lit_frame.resize(nv, 0);
        self.frame = self.frame.wrapping_add(1).max(1);
        self.to_light.clear();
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
                self.lit[i] = albedo * d + Vec3::splat(spec[k]);
            }
        }
        // Each drawn triangle's lit colour as an affine function of the
        // pixel position, c0 + cx x + cy y. A triangle covers a few pixels,
        // over which 1 / w changes by a fraction of a percent, so this is
        // what perspective-correct interpolation gives, for a fraction of
        // its cost per pixel.
        self.planes.resize(scene.triangles.len(), [Vec4::ZERO; 3]);
        // Four triangles at a time, one per lane, in the same operations
        // as one at a time.
        for chunk in self.drawn.chunks(4) {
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
            for (k, &t) in chunk.iter().enumerate() {
                self.planes[t as usize] = plane.map(|p| Vec4::new(p[0][k], p[1][k], p[2][k], 0.0));
            }
        }
        let planes = &self.planes;
        // In lanes: red, green, blue and a spare.
        let shade = |t: u32, x: f32, y: f32| -> Vec4 {
            let [c0, cx, cy] = planes[t as usize];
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
