//! The muscles of the paper's Table 1 as Waters vector muscles.
//!
//! A linear muscle pulls skin toward its bony attachment `A` inside a cone
//! around `A -> I` (zone angle `Ω`), with the angular factor
//! `cos(μ/Ω · π/2)` and the radial factor that rises to 1 at `Rs` and falls
//! to 0 at `Rf` (Waters, SIGGRAPH 1987; `docs/src/reference/face.md`, section 4). The
//! displacement is linear in the contraction, so each muscle is computed
//! once on the rest mesh as a field and a pose is the rest mesh plus the
//! contraction-weighted sum of fields.
//!
//! Orbicularis oris and both parts of orbicularis oculi are rings of linear
//! muscles pulling toward the centre of the mouth or eye, as in the paper.
//! Their angular factor is squared, with each zone reaching the next
//! muscle's axis: `cos²` lobes spaced by their zone sum to one, so the ring
//! pulls evenly all round.
//! On the lids only the part of each displacement tangent to the sphere
//! round the eyeball is kept: tangent moves, however many add up, never
//! bring a vertex closer to the eye centre, so a lid cannot enter the eye
//! and the pose stays a plain sum of fields.

use glam::Vec3;
use model::Muscle;

use crate::mesh::{Layout, Mesh, Side, Tag};
use crate::shape::{
    eye_centre, eye_rho, front_surface, smoothstep, EYE_Y, MOUTH_HALF_WIDTH, MOUTH_Y, UPPER_OPENING,
};

/// Where a muscle may act: a weight in `[0, 1]` per vertex.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Mask {
    /// Forehead and brows, never the lids.
    Brow,
    /// Forehead and brows, and a third of the pull on the upper lids (the
    /// brow lowerers push the lid down a little as the brow comes down, so
    /// the skin between them is not crushed).
    BrowAndLid,
    /// Upper lip side of the mouth slit (and the cheeks beside it).
    UpperLip,
    /// Lower lip side.
    LowerLip,
    /// Lower lip side, fading out before the corners (which the slit
    /// holds together).
    LowerLipMiddle,
    /// Both lips (muscles at the mouth corners).
    Lips,
    /// The upper lid of one eye.
    UpperLid,
    /// Both lids of one eye.
    Lids,
    /// Around the eye: cheek, lower lid, brow tail; not the upper lid.
    Orbit,
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct Linear {
    pub attach: Vec3,
    pub insert: Vec3,
    pub zone: f32,
    pub rs: f32,
    pub rf: f32,
    pub k: f32,
    pub mask: Mask,
    /// Power of the angular factor: 1 is Waters' cosine; the rings use 2,
    /// so neighbouring muscles' lobes add up to an even pull.
    pub angular_power: i32,
}

impl Linear {
    /// Waters' displacement of rest point `p` at full contraction.
    pub fn displacement(&self, p: Vec3) -> Vec3 {
        let ai = self.insert - self.attach;
        let ap = p - self.attach;
        let d = ap.length();
        if d >= self.rf || d < 1e-6 {
            return Vec3::ZERO;
        }
        let cos_mu = (ai.dot(ap) / (ai.length() * d)).clamp(-1.0, 1.0);
        let mu = cos_mu.acos();
        if mu >= self.zone {
            return Vec3::ZERO;
        }
        let half_pi = std::f32::consts::FRAC_PI_2;
        let angular = (mu / self.zone * half_pi).cos().powi(self.angular_power);
        let radial = if d < self.rs {
            ((1.0 - d / self.rs) * half_pi).cos()
        } else {
            ((d - self.rs) / (self.rf - self.rs) * half_pi).cos()
        };
        (self.attach - p) / d * (self.k * angular * radial)
    }
}

/// A point on the rest surface at `(x, y)`, `depth` cm under the skin.
fn at(x: f32, y: f32, depth: f32) -> Vec3 {
    let z = front_surface(x, y).expect("muscle points are on the front of the face");
    Vec3::new(x, y, z - depth)
}

/// A linear muscle from attachment `(ax, ay)` at `depth` to insertion
/// `(ix, iy)` on the skin; `Rs` is the muscle's length, `Rf` reaches `reach`
/// beyond the insertion.
#[allow(clippy::too_many_arguments)]
fn line(
    a: (f32, f32),
    depth: f32,
    i: (f32, f32),
    zone_deg: f32,
    reach: f32,
    k: f32,
    mask: Mask,
) -> Linear {
    let attach = at(a.0, a.1, depth);
    let insert = at(i.0, i.1, 0.1);
    let len = (insert - attach).length();
    Linear {
        attach,
        insert,
        zone: zone_deg.to_radians(),
        rs: len,
        rf: len + reach,
        k,
        mask,
        angular_power: 1,
    }
}

/// A ring of `n` linear muscles around `(cx, cy)`: insertions on an ellipse
/// with radii `(rx, ry)`, all pulling toward the centre.
/// `k(angle)` gives each muscle's strength, `mask(angle)` its mask. With
/// `side`, only that half is returned (the paper's one sphincter of the
/// mouth becomes a left and a right half so the sides can be driven apart).
#[allow(clippy::too_many_arguments)]
fn ring(
    side: Option<f32>,
    centre: (f32, f32),
    depth: f32,
    radii: (f32, f32),
    n: usize,
    reach: f32,
    k: impl Fn(f32) -> f32,
    mask: impl Fn(f32) -> Mask,
) -> Vec<Linear> {
    let mut out = Vec::new();
    for j in 0..n {
        let angle = std::f32::consts::TAU * (j as f32 + 0.5) / n as f32;
        let (s, c) = angle.sin_cos();
        let ix = centre.0 + radii.0 * c;
        if side.is_some_and(|side| (ix - centre.0) * side < 0.0) {
            continue;
        }
        let iy = centre.1 + radii.1 * s;
        let (ax, ay) = centre;
        // Neighbouring zones overlap by half, so the ring pulls evenly.
        let zone = 360.0 / n as f32;
        out.push(line(
            (ax, ay),
            depth,
            (ix, iy),
            zone,
            reach,
            k(angle),
            mask(angle),
        ));
    }
    out
}

/// The linear muscles making up `muscle` on `side` (none for the jaw).
pub(crate) fn parts(muscle: Muscle, side: Side) -> Vec<Linear> {
    let s = side.sign();
    let p = |x: f32, y: f32| (s * x, y);
    use Mask::{Brow, Lids, Lips, LowerLip, LowerLipMiddle, UpperLid, UpperLip};
    use Muscle::{
        CorrugatorSupercilii, DepressorGlabellae, DepressorLabii, DepressorSupercilii,
        FrontalisLateralis, FrontalisMedialis, Jaw, LevatorLabiiNasi, LevatorLabiiSuperioris,
        LevatorPalpebraeSuperioris, Mentalis, OrbicularisOculiOrbitalis,
        OrbicularisOculiPalpebralis, OrbicularisOris, Risorius, Triangularis, ZygomaticMajor,
        ZygomaticMinor,
    };
    let mw = MOUTH_HALF_WIDTH;
    let my = MOUTH_Y;
    match muscle {
        ZygomaticMajor => vec![line(
            p(5.5, -1.3),
            0.6,
            p(mw + 0.05, my + 0.05),
            22.0,
            1.4,
            1.0,
            Lips,
        )],
        ZygomaticMinor => vec![line(
            p(3.9, -1.7),
            0.6,
            p(1.5, my + 0.35),
            24.0,
            0.9,
            0.55,
            UpperLip,
        )],
        Triangularis => vec![line(
            p(3.6, -10.2),
            0.8,
            p(mw - 0.15, my - 0.05),
            24.0,
            1.4,
            1.0,
            Lips,
        )],
        Risorius => vec![line(
            p(6.6, -6.8),
            1.0,
            p(mw - 0.1, my),
            20.0,
            1.6,
            1.1,
            Lips,
        )],
        DepressorLabii => vec![line(
            p(2.0, -10.0),
            0.8,
            p(0.8, my - 0.3),
            30.0,
            1.3,
            0.9,
            LowerLipMiddle,
        )],
        Mentalis => vec![
            line(p(0.55, -7.9), 1.2, p(0.55, -9.7), 30.0, 1.0, 0.7, LowerLip),
            // The bulge pushes the lower lip up and out: a negative pull
            // away from the chin.
            line(
                p(0.55, -9.6),
                0.8,
                p(0.55, my - 0.3),
                28.0,
                0.3,
                -0.55,
                LowerLip,
            ),
        ],
        // The lip presser is a sheet field (see `lip_press_sheet`).
        OrbicularisOris => Vec::new(),
        FrontalisMedialis => vec![line(p(1.4, 7.2), 0.8, p(1.6, 2.0), 28.0, 1.0, 1.2, Brow)],
        FrontalisLateralis => vec![line(p(4.3, 7.2), 0.8, p(4.6, 1.8), 28.0, 1.0, 0.95, Brow)],
        LevatorLabiiNasi => vec![line(
            p(0.75, 0.6),
            0.8,
            p(1.2, -3.7),
            20.0,
            1.8,
            0.95,
            UpperLip,
        )],
        LevatorLabiiSuperioris => vec![line(
            p(2.1, -1.5),
            1.0,
            p(0.7, my + 0.45),
            24.0,
            0.8,
            0.6,
            UpperLip,
        )],
        // The brow lowerers are sheet fields (see `brow_sheet`).
        DepressorSupercilii | CorrugatorSupercilii | DepressorGlabellae => Vec::new(),
        LevatorPalpebraeSuperioris => {
            let e = eye_centre(s);
            let rim = at(e.x, EYE_Y + UPPER_OPENING, 0.0);
            let attach = e + Vec3::new(0.0, 1.6, -1.2);
            let len = (rim - attach).length();
            vec![Linear {
                attach,
                insert: rim,
                zone: 40f32.to_radians(),
                rs: len,
                rf: len + 0.4,
                k: 1.3,
                mask: UpperLid,
                angular_power: 1,
            }]
        }
        OrbicularisOculiPalpebralis => {
            let e = eye_centre(s);
            ring(
                None,
                (e.x, EYE_Y),
                0.0,
                (1.45, 0.95),
                6,
                0.9,
                // FACS AU7 narrows the eye from below as much as from
                // above: the lower lid rises and straightens. (Pulling the
                // upper lid hardest cancels AU5's stare; pulling the lower
                // lid harder still folds the skin where m16 meets m17 in
                // the ARKit shapes' mixes.)
                |a| if a.sin().abs() > 0.9 { 0.6 } else { 0.3 },
                |_| Lids,
            )
        }
        // The orbital part is a sheet field (see `orbit_sheet`).
        OrbicularisOculiOrbitalis | Jaw => Vec::new(),
    }
}

/// The orbital part of orbicularis oculi (AU6), at full contraction, at
/// rest point `p` on the eye on `side`: the cheek below the eye rises and
/// bulges forward, carrying the lower lid up, the skin beside the outer
/// corner gathers toward the eye and the brow tail comes down a little.
///
/// A ring of linear muscles pulling toward the eye centre (as for the
/// other sphincters) folds the skin here: the cheek, pulled hardest at the
/// ring, overtakes the lower lid, which cannot move into the eye. So the
/// displacement is written as a smooth sheet instead, lifting the lid
/// margin by nine tenths of its peak and the cheek by all of it, fading
/// beyond the orbit and toward both corners of the eye, where the lids
/// meet; its slope stays below one, so it cannot fold.
pub(crate) fn orbit_sheet(side: f32, p: Vec3) -> Vec3 {
    let e = eye_centre(side);
    let (dx, dy) = (p.x - e.x, p.y - e.y);
    let r = ((dx / 2.5).powi(2) + (dy / 2.1).powi(2)).sqrt();
    if r >= 1.7 {
        return Vec3::ZERO;
    }
    let outer = 1.0 - smoothstep(0.95, 1.7, r);
    let below = smoothstep(0.25, -0.9, dy);
    let above = smoothstep(0.2, 1.0, dy);
    let lateral = smoothstep(0.6, 1.8, dx * side);
    // The inner corner stays put: the cheek rises under the middle and
    // outer part of the eye.
    let medial = smoothstep(-1.7, -0.5, dx * side);
    // Nor does the outer corner, where the lids meet: the lift there
    // halves, back to full a centimetre below the eye line.
    let corner = 1.0 - 0.5 * smoothstep(0.8, 1.4, dx * side) * smoothstep(-1.0, -0.2, dy);
    let medial = medial * corner;
    let rise = (0.95 + 0.05 * smoothstep(0.1, 0.8, r)) * outer * medial;
    Vec3::new(
        -side * 0.2 * lateral * rise,
        0.88 * below * rise - 0.1 * above * rise,
        0.3 * below * rise * smoothstep(0.3, 0.9, r),
    )
}

/// A smooth bump: 1 at `(cx, cy)`, falling to 0 at the ellipse with
/// radii `(rx, ry)` above the centre and `(rx, below)` under it.
fn bump(x: f32, y: f32, (cx, cy): (f32, f32), (rx, ry): (f32, f32), below: f32) -> f32 {
    let ry = if y < cy { below } else { ry };
    let r = (((x - cx) / rx).powi(2) + ((y - cy) / ry).powi(2)).sqrt();
    1.0 - smoothstep(0.15, 1.0, r)
}

/// The brow lowerers (AU4) on `side`, at full contraction, at rest point
/// `p`, as smooth sheets over the brow (a Waters muscle inserting in the
/// brow moves only the skin within its zone and creases at the zone's
/// edge; FACS describes the brow as moving as a whole):
///
/// - depressor supercilii (m12) pulls the head of the brow down;
/// - corrugator supercilii (m13) draws the inner half of the brow toward
///   the midline and down, bunching the skin between the brows;
/// - depressor glabellae (procerus, m14) pulls the skin between the brows
///   and the brow heads down.
///
/// The amplitudes are FACS's: the brow head comes down about 5 mm under
/// each. The medial pull grows from zero at the midline with a slope
/// below one (at most 0.83), so the bunched glabella cannot fold. The halves blend across
/// the midline and sum to the whole.
pub(crate) fn brow_sheet(muscle: Muscle, side: f32, p: Vec3) -> Vec3 {
    let x = p.x * side;
    let half = smoothstep(-0.3, 0.3, x);
    if half == 0.0 || p.z < 0.0 {
        return Vec3::ZERO;
    }
    let (shape, d) = match muscle {
        Muscle::DepressorSupercilii => (
            bump(x, p.y, (1.5, 1.5), (2.3, 2.0), 4.0),
            Vec3::new(-0.05, -0.85, 0.0),
        ),
        Muscle::CorrugatorSupercilii => {
            // The medial pull grows from the midline and spares the lids.
            let rho = eye_rho(side, p.x, p.y);
            let medial = smoothstep(0.0, 2.0, x) * smoothstep(0.9, 1.5, rho);
            (
                bump(x, p.y, (2.1, 1.6), (2.6, 1.9), 2.4),
                Vec3::new(-1.1 * medial, -0.55, 0.08),
            )
        }
        Muscle::DepressorGlabellae => (
            bump(x, p.y, (0.9, 1.5), (2.2, 2.0), 4.5),
            Vec3::new(0.0, -0.75, 0.0),
        ),
        _ => return Vec3::ZERO,
    };
    Vec3::new(d.x * side, d.y, d.z) * (shape * half)
}

/// Orbicularis oris as the lip presser (AU24, with AU23's tightening) on
/// `side`, at full contraction, at rest point `p`: each red lip is
/// compressed toward the lip line and rolled in, so the lips press thin
/// without the mouth narrowing. (A ring of linear muscles pulling toward
/// the mouth centre narrows the mouth instead: a pucker, AU18.) The two
/// halves blend across the midline and sum to the whole.
pub(crate) fn lip_press_sheet(side: f32, p: Vec3) -> Vec3 {
    let ax = p.x.abs();
    let reach = MOUTH_HALF_WIDTH + 0.6;
    if ax >= reach || p.z < 0.0 {
        return Vec3::ZERO;
    }
    let h = p.y - MOUTH_Y;
    if !(-1.6..1.4).contains(&h) {
        return Vec3::ZERO;
    }
    let half = smoothstep(-0.3, 0.3, p.x * side);
    let across = 1.0 - smoothstep(0.55 * MOUTH_HALF_WIDTH, reach, ax);
    // Zero at the lip line, where the two lips meet, and a squeeze of up
    // to 40 % of the height over the red lip.
    let squeeze = if h >= 0.0 {
        -0.4 * h * (1.0 - smoothstep(0.45, 1.3, h))
    } else {
        -0.4 * h * (1.0 - smoothstep(0.55, 1.5, -h))
    };
    let back = -0.22 * (1.0 - smoothstep(0.0, 0.9, h.abs()));
    Vec3::new(0.0, squeeze, back) * (half * across)
}

/// Per-vertex weight of `mask` for the muscle on `side`.
pub(crate) fn mask_weight(mask: Mask, side: f32, mesh: &Mesh, layout: &Layout, v: usize) -> f32 {
    match mesh.tags[v] {
        Tag::Skin
        | Tag::Scalp
        | Tag::UpperLid
        | Tag::LowerLid
        | Tag::UpperLip
        | Tag::LowerLip
        | Tag::Chin => {}
        _ => return 0.0,
    }
    let p = mesh.positions[v];
    if p.z < 0.0 {
        return 0.0;
    }
    let rho = eye_rho(side, p.x, p.y).min(eye_rho(-side, p.x, p.y));
    let own_rho = eye_rho(side, p.x, p.y);
    let not_lids = smoothstep(0.85, 1.2, rho);
    let lower = lower_lip_weight(p, layout.lower_lip_side[v]);
    let lower_lid = layout.lower_lid_side[v];
    match mask {
        // The brows carry the skin above the upper lid's margin with them.
        Mask::Brow => smoothstep(0.6, 1.25, rho),
        Mask::BrowAndLid => {
            // Near the eye: a third of the pull at the upper lid's margin,
            // none on the lower lid; away from it, all of it.
            // The pull on the lid fades toward the corners of the eye,
            // where the lids meet and cannot close further.
            let e = eye_centre(side);
            let elevation = (p.y - e.y) / (p - e).truncate().length().max(1e-3);
            let lid = if lower_lid {
                0.0
            } else {
                smoothstep(0.15, 0.9, elevation) * (0.3 + 0.7 * smoothstep(0.45, 1.3, own_rho))
            };
            let near_eye = 1.0 - smoothstep(1.1, 1.7, own_rho);
            1.0 + (lid - 1.0) * near_eye
        }
        Mask::UpperLip => not_lids * (1.0 - lower),
        Mask::LowerLip => not_lids * lower,
        Mask::LowerLipMiddle => {
            let corner = smoothstep(0.4 * MOUTH_HALF_WIDTH, 1.1 * MOUTH_HALF_WIDTH, p.x.abs());
            not_lids * lower * (1.0 - corner)
        }
        Mask::Lips => not_lids,
        Mask::UpperLid => {
            if lower_lid {
                0.0
            } else {
                1.0 - smoothstep(0.8, 1.0, own_rho)
            }
        }
        Mask::Lids => 1.0 - smoothstep(0.9, 1.25, own_rho),
        Mask::Orbit => {
            if lower_lid {
                1.0
            } else {
                // Skin below the eye line moves with the lower lid.
                let below = smoothstep(0.1, -0.3, p.y - EYE_Y);
                smoothstep(0.85, 1.2, own_rho).max(below)
            }
        }
    }
}

/// How much a vertex belongs to the lower lip side: hard inside the mouth's
/// width (the slit separates the lips), a smooth transition beside the
/// corners where the skin is continuous.
fn lower_lip_weight(p: Vec3, hard_lower: bool) -> f32 {
    let hard = if hard_lower { 1.0 } else { 0.0 };
    let soft = smoothstep(MOUTH_Y + 0.7, MOUTH_Y - 0.7, p.y);
    let t = smoothstep(MOUTH_HALF_WIDTH, MOUTH_HALF_WIDTH + 1.0, p.x.abs());
    hard + (soft - hard) * t
}
