//! Procedural construction of the face mesh.
//!
//! The skin is one grid over azimuth and elevation of the analytic head
//! ([`crate::shape`]), wrapped around the skull and closed at the poles. Three
//! grid rows are cut into slits: the two eyes and the mouth. A slit is a run
//! of vertices whose triangles below use a second copy, so the upper and
//! lower lid (or lip) are separate rows of vertices that coincide at rest
//! (the lips) or are pushed apart into an almond (the eyes). Eyeballs,
//! teeth, the mouth cavity, ears and neck are separate parts.

use glam::Vec3;

use crate::buffer::Buffer;

use crate::shape::{
    almond, elevation_of, eye_rho, front_surface, skull, smoothstep, EYE_HALF_WIDTH, EYE_X, EYE_Y,
    LOWER_OPENING, MOUTH_HALF_WIDTH, MOUTH_Y, UPPER_OPENING,
};

mod draft;
mod parts;

use draft::{Builder, Draft};
use parts::{ears_and_neck, eyes, mouth_parts};

/// Which half of the face, from the subject's point of view: the subject's
/// left is `+x`, on the viewer's right in the front view.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    Left,
    Right,
}

impl Side {
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// `+1` for the left (`+x`), `-1` for the right.
    pub fn sign(self) -> f32 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// 0 for the left, 1 for the right: the order of per-side arrays.
    pub(crate) fn index(self) -> usize {
        match self {
            Side::Left => 0,
            Side::Right => 1,
        }
    }

    pub fn id(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

/// What a vertex belongs to. Muscles and the jaw read tags to know which
/// vertices they may move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Tag {
    /// Face and head skin not covered by a more specific tag.
    Skin,
    /// Skin under the hair.
    Scalp,
    UpperLid,
    LowerLid,
    /// Upper lip and the skin between it and the nose.
    UpperLip,
    /// Lower lip down to the fold above the chin.
    LowerLip,
    Chin,
    Eyeball,
    UpperTeeth,
    LowerTeeth,
    /// Mouth cavity and tongue.
    Mouth,
    Ear,
    Neck,
}

impl Tag {
    /// Every tag, in declaration order.
    pub const ALL: [Tag; 13] = [
        Tag::Skin,
        Tag::Scalp,
        Tag::UpperLid,
        Tag::LowerLid,
        Tag::UpperLip,
        Tag::LowerLip,
        Tag::Chin,
        Tag::Eyeball,
        Tag::UpperTeeth,
        Tag::LowerTeeth,
        Tag::Mouth,
        Tag::Ear,
        Tag::Neck,
    ];
}

/// The rest mesh: positions, colours (linear RGB in `[0, 1]`), tags and
/// counter-clockwise triangles (seen from outside).
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    pub positions: Buffer<Vec3>,
    pub colors: Buffer<Vec3>,
    pub tags: Vec<Tag>,
    pub triangles: Buffer<[u32; 3]>,
    /// The first `one_sided` triangles are the skin and then the two
    /// eyeballs, closed surfaces wound counter-clockwise seen from
    /// outside; a renderer may cull them when they face away. The other
    /// parts need both sides.
    pub one_sided: usize,
    /// A lighter level of detail over the same vertices, for software
    /// rasterizers: the skin grid at every second row and column (the
    /// eye and mouth rows and the slit ends kept), the other parts as in
    /// `triangles`. Its first `light_one_sided` triangles are one-sided.
    pub light_triangles: Buffer<[u32; 3]>,
    pub light_one_sided: usize,
}

/// Construction facts the rig needs beyond the plain mesh.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    /// Per vertex: on the lower side of the mouth slit (hard side inside the
    /// mouth's width).
    pub lower_lip_side: Vec<bool>,
    /// Per vertex: on the lower side of an eye slit.
    pub lower_lid_side: Vec<bool>,
    /// Per vertex: grid column of skin vertices (`u32::MAX` elsewhere).
    pub column: Vec<u32>,
    /// Per eye (left, right): (upper copy, lower copy) pairs along the slit,
    /// medial to lateral, and the two canthi.
    pub eye_rims: [Vec<(u32, u32)>; 2],
    /// Mouth slit pairs (upper, lower) from right to left, and the corners
    /// (right, left).
    pub mouth_rim: Vec<(u32, u32)>,
    pub mouth_corners: [u32; 2],
    /// Number of skin vertices (they come first).
    pub skin_count: usize,
}

const COLUMNS: usize = 184;
const ROWS: usize = 172;

pub(crate) const SKIN: Vec3 = Vec3::new(0.86, 0.64, 0.53);
const LIP: Vec3 = Vec3::new(0.72, 0.36, 0.36);
const BROW: Vec3 = Vec3::new(0.25, 0.17, 0.11);
const HAIR: Vec3 = Vec3::new(0.23, 0.15, 0.09);
const LASH: Vec3 = Vec3::new(0.13, 0.09, 0.07);
const SCLERA: Vec3 = Vec3::new(0.94, 0.92, 0.88);
const IRIS: Vec3 = Vec3::new(0.33, 0.22, 0.12);
const IRIS_RIM: Vec3 = Vec3::new(0.16, 0.11, 0.07);
const PUPIL: Vec3 = Vec3::new(0.03, 0.03, 0.03);
const TOOTH: Vec3 = Vec3::new(0.93, 0.91, 0.84);
const GUM: Vec3 = Vec3::new(0.70, 0.32, 0.33);
const SHIRT: Vec3 = Vec3::new(0.2, 0.29, 0.36);
pub(crate) const CAVITY: Vec3 = Vec3::new(0.25, 0.06, 0.07);
pub(crate) const TONGUE: Vec3 = Vec3::new(0.68, 0.30, 0.31);

/// Distribute `n` samples over `[-1, 1]` with density `1 + gain * bump(t)`
/// (a Gaussian of width `width` at `centre`); odd symmetry when `centre` is 0.
fn warped(n: usize, centre: f32, width: f32, gain: f32, closed: bool) -> Vec<f32> {
    let steps = 4000;
    let density = |t: f32| 1.0 + gain * (-((t - centre) / width).powi(2)).exp();
    let mut cum = vec![0.0f32; steps + 1];
    for k in 0..steps {
        let t = -1.0 + 2.0 * (k as f32 + 0.5) / steps as f32;
        cum[k + 1] = cum[k] + density(t);
    }
    let total = cum[steps];
    let count = if closed { n } else { n - 1 };
    (0..n)
        .map(|i| {
            let target = total * i as f32 / count as f32;
            let k = cum.partition_point(|&c| c < target).clamp(1, steps);
            let (c0, c1) = (cum[k - 1], cum[k]);
            let f = if c1 > c0 {
                (target - c0) / (c1 - c0)
            } else {
                0.0
            };
            -1.0 + 2.0 * ((k - 1) as f32 + f) / steps as f32
        })
        .collect()
}

/// Builds the rest mesh. Deterministic: same output on every call.
pub(crate) fn build() -> (Mesh, Layout) {
    let mut b = Builder {
        mesh: Draft {
            positions: Vec::new(),
            colors: Vec::new(),
            tags: Vec::new(),
            triangles: Vec::new(),
            one_sided: 0,
            light_triangles: Vec::new(),
            light_one_sided: 0,
        },
        lower_lip_side: Vec::new(),
        lower_lid_side: Vec::new(),
        column: Vec::new(),
    };

    // Columns: azimuth, dense at the front. Column 0 is the back (-pi).
    let mut ts = warped(COLUMNS, 0.0, 0.33, 5.0, true);
    // Exact mirror symmetry: column COLUMNS - i is column i mirrored.
    ts[0] = -1.0;
    ts[COLUMNS / 2] = 0.0;
    for i in 1..COLUMNS / 2 {
        ts[COLUMNS - i] = -ts[i];
    }
    let thetas: Vec<f32> = ts.into_iter().map(|t| t * std::f32::consts::PI).collect();
    // Rows: elevation, bottom pole to top pole, dense over the face, with a
    // row exactly on the eye line and on the mouth line.
    let mut phis: Vec<f32> = warped(ROWS, -0.12, 0.45, 3.2, false)
        .into_iter()
        .map(|t| t * std::f32::consts::FRAC_PI_2)
        .collect();
    let eye_row = snap(&mut phis, elevation_of(EYE_Y));
    let mouth_row = snap(&mut phis, elevation_of(MOUTH_Y));

    // Skin grid.
    let mut idx = vec![vec![0u32; COLUMNS]; ROWS];
    for (j, &phi) in phis.iter().enumerate() {
        for (i, &theta) in thetas.iter().enumerate() {
            let p = skull(theta, phi);
            let v = b.push(p, SKIN, Tag::Skin);
            b.column[v as usize] = i as u32;
            idx[j][i] = v;
        }
    }

    // Slits: duplicate the run of vertices strictly inside each slit; the
    // copies serve the triangles below the row.
    let x_at = |b: &Builder, j: usize, i: usize| b.mesh.positions[idx[j][i] as usize].x;
    let front_cols: Vec<usize> = (0..COLUMNS).filter(|&i| thetas[i].cos() > 0.3).collect();
    let run = |b: &Builder, j: usize, lo: f32, hi: f32| -> Vec<usize> {
        front_cols
            .iter()
            .copied()
            .filter(|&i| {
                let x = x_at(b, j, i);
                x > lo && x < hi
            })
            .collect()
    };
    let mut lower_idx = idx.clone();
    let mut dup = |b: &mut Builder, j: usize, cols: &[usize]| -> Vec<(u32, u32)> {
        cols.iter()
            .map(|&i| {
                let u = idx[j][i];
                let p = b.mesh.positions[u as usize];
                let l = b.push(p, SKIN, Tag::Skin);
                b.column[l as usize] = i as u32;
                lower_idx[j][i] = l;
                (u, l)
            })
            .collect()
    };
    let mut eye_rims: [Vec<(u32, u32)>; 2] = [Vec::new(), Vec::new()];
    let mut eye_ends = [[0f32; 2]; 2];
    // Grid columns at and next to the ends of each slit (for the light
    // level of detail).
    let mut slit_ends = Vec::new();
    for (k, side) in Side::BOTH.iter().enumerate() {
        let s = side.sign();
        let (lo, hi) = if s > 0.0 {
            (EYE_X - EYE_HALF_WIDTH, EYE_X + EYE_HALF_WIDTH)
        } else {
            (-EYE_X - EYE_HALF_WIDTH, -EYE_X + EYE_HALF_WIDTH)
        };
        let mut cols = run(&b, eye_row, lo, hi);
        // Medial to lateral.
        if s < 0.0 {
            cols.reverse();
        }
        let first = cols[0];
        let last = *cols.last().expect("eye slit has columns");
        let step = |i: usize, d: isize| (i as isize + d).rem_euclid(COLUMNS as isize) as usize;
        let dir: isize = if s > 0.0 { 1 } else { -1 };
        let medial = step(first, -dir);
        let lateral = step(last, dir);
        slit_ends.extend([medial, first, last, lateral]);

        eye_ends[k] = [x_at(&b, eye_row, medial), x_at(&b, eye_row, lateral)];
        eye_rims[k] = dup(&mut b, eye_row, &cols);
    }
    let mouth_cols = run(&b, mouth_row, -MOUTH_HALF_WIDTH, MOUTH_HALF_WIDTH);
    let m_first = mouth_cols[0];
    let m_last = *mouth_cols.last().expect("mouth slit has columns");
    let mouth_corners = [idx[mouth_row][m_first - 1], idx[mouth_row][m_last + 1]];
    slit_ends.extend([m_first - 1, m_first, m_last, m_last + 1]);
    let mouth_rim = dup(&mut b, mouth_row, &mouth_cols);

    // Triangles: the strip just below a slit row takes the slit row's
    // lower copies as its upper edge.
    for j in 0..ROWS - 1 {
        let top = if j + 1 == eye_row || j + 1 == mouth_row {
            &lower_idx[j + 1]
        } else {
            &idx[j + 1]
        };
        for i in 0..COLUMNS {
            let i1 = (i + 1) % COLUMNS;
            let (a, c) = (idx[j][i], idx[j][i1]);
            let (d, e) = (top[i], top[i1]);
            b.tri(a, c, e);
            b.tri(a, e, d);
        }
    }
    let skin_count = b.mesh.positions.len();
    b.mesh.one_sided = b.mesh.triangles.len();
    let mut light = light_skin(&idx, &lower_idx, &[eye_row, mouth_row], &slit_ends);

    // Sides of the slits, then the eye opening warp, then the surface.
    for &(_, l) in &mouth_rim {
        b.lower_lip_side[l as usize] = true;
    }
    for rim in &eye_rims {
        for &(_, l) in rim {
            b.lower_lid_side[l as usize] = true;
        }
    }
    for v in 0..skin_count {
        let p = b.mesh.positions[v];
        if p.y < MOUTH_Y {
            b.lower_lip_side[v] = true;
        }
        if p.y < EYE_Y {
            b.lower_lid_side[v] = true;
        }
    }
    for v in 0..skin_count {
        let p = b.mesh.positions[v];
        if p.z < 0.0 {
            continue;
        }
        let mut y = p.y;
        for (k, side) in Side::BOTH.iter().enumerate() {
            let [a, e] = eye_ends[k];
            let (lo, hi) = (a.min(e), a.max(e));
            let skew = 0.12 * side.sign();
            if b.lower_lid_side[v] {
                let d = EYE_Y - p.y;
                let f = (1.0 - d / 1.0).max(0.0).powi(2);
                y -= LOWER_OPENING * almond(p.x, lo, hi, 0.7, -skew) * f;
            } else {
                let d = p.y - EYE_Y;
                let f = (1.0 - d / 1.3).max(0.0).powi(2);
                y += UPPER_OPENING * almond(p.x, lo, hi, 0.6, skew) * f;
            }
        }
        if let Some(z) = front_surface(p.x, y) {
            b.mesh.positions[v] = Vec3::new(p.x, y, z);
        }
    }

    // Tags and colours of the skin.
    for v in 0..skin_count {
        let p = b.mesh.positions[v];
        let (tag, color) = skin_tag_color(&b, v, p);
        b.mesh.tags[v] = tag;
        b.mesh.colors[v] = color;
    }
    // Lash lines: the upper lid margin and a dark band just above it; the
    // lower margin a little pinker than the skin.
    let mut margin = vec![f32::NAN; COLUMNS];
    for rim in &eye_rims {
        for &(u, l) in rim {
            b.mesh.colors[u as usize] = LASH;
            b.mesh.colors[l as usize] = SKIN * 0.8 + LIP * 0.2;
            margin[b.column[u as usize] as usize] = b.mesh.positions[u as usize].y;
        }
    }
    for v in 0..skin_count {
        let col = b.column[v] as usize;
        if col >= COLUMNS || margin[col].is_nan() || b.mesh.positions[v].z < 0.0 {
            continue;
        }
        let h = b.mesh.positions[v].y - margin[col];
        if b.mesh.tags[v] == Tag::UpperLid && h > 0.0 {
            let t = 1.0 - smoothstep(0.09, 0.25, h);
            b.mesh.colors[v] = mix(b.mesh.colors[v], LASH, t);
        }
    }

    let layout_partial = (eye_rims, mouth_rim, mouth_corners, skin_count);
    // The eyeballs are closed and wound outward too: they follow the skin
    // inside the one-sided range, so their far halves are culled.
    debug_assert_eq!(b.mesh.triangles.len(), b.mesh.one_sided);
    let skin_triangles = b.mesh.triangles.len();
    eyes(&mut b);
    b.mesh.one_sided = b.mesh.triangles.len();
    mouth_parts(&mut b);
    ears_and_neck(&mut b);
    // The light level keeps every part but the skin as it is.
    light.retain(|&[a, c, e]| a != c && c != e && a != e);
    b.mesh.light_one_sided = light.len() + b.mesh.one_sided - skin_triangles;
    light.extend_from_slice(&b.mesh.triangles[skin_triangles..]);
    b.mesh.light_triangles = light;

    let (eye_rims, mouth_rim, mouth_corners, skin_count) = layout_partial;
    let layout = Layout {
        lower_lip_side: b.lower_lip_side,
        lower_lid_side: b.lower_lid_side,
        column: b.column,
        eye_rims,
        mouth_rim,
        mouth_corners,
        skin_count,
    };
    (b.mesh.finish(), layout)
}

/// The skin grid's triangles at every second row and column, keeping the
/// first and last row, the slit rows `keep_rows` and the columns `keep_cols`
/// (the slits' ends), so the slits open as in the full grid: the strip
/// just below a slit row takes its lower copies, as in [`build`].
fn light_skin(
    idx: &[Vec<u32>],
    lower_idx: &[Vec<u32>],
    keep_rows: &[usize],
    keep_cols: &[usize],
) -> Vec<[u32; 3]> {
    let rows: Vec<usize> = (0..ROWS)
        .filter(|j| j % 2 == 0 || *j == ROWS - 1 || keep_rows.contains(j))
        .collect();
    let cols: Vec<usize> = (0..COLUMNS)
        .filter(|i| i % 2 == 0 || keep_cols.contains(i))
        .collect();
    let mut out = Vec::new();
    for w in rows.windows(2) {
        let (j, j1) = (w[0], w[1]);
        let top = if keep_rows.contains(&j1) {
            &lower_idx[j1]
        } else {
            &idx[j1]
        };
        for (k, &i) in cols.iter().enumerate() {
            let i1 = cols[(k + 1) % cols.len()];
            let (a, c) = (idx[j][i], idx[j][i1]);
            let (d, e) = (top[i], top[i1]);
            out.push([a, c, e]);
            out.push([a, e, d]);
        }
    }
    out
}

/// Moves the sample nearest `phi` onto it; returns its index.
fn snap(phis: &mut [f32], phi: f32) -> usize {
    let (j, _) = phis
        .iter()
        .enumerate()
        .map(|(j, p)| (j, (p - phi).abs()))
        .fold((0, f32::MAX), |m, x| if x.1 < m.1 { x } else { m });
    phis[j] = phi;
    j
}

fn mix(a: Vec3, b: Vec3, t: f32) -> Vec3 {
    a + (b - a) * t.clamp(0.0, 1.0)
}

fn skin_tag_color(b: &Builder, v: usize, p: Vec3) -> (Tag, Vec3) {
    let ax = p.x.abs();
    let front = p.z > 0.0;
    let lower_lip = b.lower_lip_side[v];
    let lower_lid = b.lower_lid_side[v];
    // Hair: above a hairline that dips at the temples, runs above the ears
    // and down to the nape, with a soft edge all round.
    let around = ax.atan2(p.z);
    let forehead = 7.2 - 0.05 * ax * ax + 0.9 * smoothstep(4.5, 6.5, ax);
    let hairline = forehead
        + (2.8 - forehead) * smoothstep(0.9, 1.6, around)
        + (-4.5 - 2.8) * smoothstep(1.8, 2.6, around);
    let mut color = SKIN;
    // Warm cheeks and nose, a little paler forehead.
    color = mix(
        color,
        Vec3::new(0.88, 0.58, 0.50),
        0.35 * g(ax - 3.7, p.y + 2.6, 1.6),
    );
    color = mix(
        color,
        Vec3::new(0.87, 0.60, 0.52),
        0.3 * g(ax, p.y + 3.2, 0.9),
    );
    if p.y > hairline {
        // Wider where the grid is coarser, round the back.
        let soft = 0.9 + 1.6 * smoothstep(0.9, 2.0, around);
        let edge = smoothstep(hairline, hairline + soft, p.y);
        return (Tag::Scalp, mix(color, HAIR, edge));
    }
    let mut tag = Tag::Skin;
    for side in [1.0f32, -1.0] {
        if front && p.x * side > 0.0 && eye_rho(side, p.x, p.y) < 1.0 {
            tag = if lower_lid {
                Tag::LowerLid
            } else {
                Tag::UpperLid
            };
        }
    }
    if front && tag == Tag::Skin && ax < 3.1 && p.y < -4.0 && p.y > MOUTH_Y - 1.45 {
        tag = if lower_lip {
            Tag::LowerLip
        } else {
            Tag::UpperLip
        };
    } else if front && tag == Tag::Skin && ax < 4.2 && p.y <= MOUTH_Y - 1.45 && p.y > -12.0 {
        tag = Tag::Chin;
    }
    if front {
        // Eyebrows: an arch above each eye, the head low and thick, the
        // peak over the outer third, the tail thin and drooping.
        let bx = ax - 3.0;
        if (-1.9..=2.4).contains(&bx) {
            let centre =
                1.5 + 0.3 * (1.0 - ((bx - 0.5) / 2.3).powi(2)) - 0.14 * smoothstep(1.0, 2.3, bx);
            let half = 0.27 - 0.06 * bx;
            let ends = smoothstep(-1.9, -1.5, bx) * (1.0 - smoothstep(1.9, 2.35, bx));
            let d = (p.y - centre).abs();
            // The head of a brow is sparser than its body: lighter.
            let head = 0.5 + 0.5 * smoothstep(-1.9, -0.5, bx);
            let t = (1.0 - smoothstep(half * 0.35, half * 1.35, d)) * ends * head;
            color = mix(color, BROW, t);
        }
        // Lips: vermilion between the slit and the lip outline.
        let m = (1.0 - (p.x / MOUTH_HALF_WIDTH).powi(2)).max(0.0);
        if m > 0.0 || ax < MOUTH_HALF_WIDTH + 0.2 {
            let bow = 0.5 * m.powf(0.45) + 0.09 * (-((ax - 0.42) / 0.3).powi(2)).exp()
                - 0.07 * (-(p.x / 0.18).powi(2)).exp();
            let low = 0.62 * m.powf(0.5);
            let rel = p.y - MOUTH_Y;
            let (inside, edge) = if lower_lip && tag != Tag::Chin || rel < 0.0 {
                (-rel, low)
            } else {
                (rel, bow)
            };
            if edge > 0.02 {
                let t = 1.0 - smoothstep(edge - 0.12, edge + 0.1, inside);
                color = mix(color, LIP, t);
            }
        }
        // Nostrils: dark openings under the tip.
        let n = g((ax - 0.55) / 0.33, (p.y + 3.95) / 0.16, 1.0);
        color = mix(color, Vec3::new(0.25, 0.12, 0.10), n * 0.45);
    }
    (tag, color)
}

/// A round Gaussian bump of width `s`, 1 at the origin.
fn g(u: f32, v: f32, s: f32) -> f32 {
    (-(u * u + v * v) / (s * s)).exp()
}
