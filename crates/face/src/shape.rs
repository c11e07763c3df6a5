//! The analytic head: a superquadric skull with the facial features added as
//! smooth depth offsets, written as functions of the frontal coordinates
//! `(x, y)`. Every number is in centimetres.

use glam::Vec3;

/// Eye line height.
pub const EYE_Y: f32 = 0.0;
/// Horizontal distance of each eye centre from the midline.
pub const EYE_X: f32 = 3.1;
/// Half the width of the eye opening (canthus to canthus).
pub const EYE_HALF_WIDTH: f32 = 1.35;
/// Eyeball radius.
pub const EYE_RADIUS: f32 = 1.2;
/// Lid thickness: the lids lie on a sphere this much larger than the eyeball.
pub const LID_GAP: f32 = 0.12;
/// Height of the lip line (the mouth slit).
pub const MOUTH_Y: f32 = -6.3;
/// Half the width of the mouth (the slit, corner to corner).
pub const MOUTH_HALF_WIDTH: f32 = 2.35;
/// Height of the opening of the upper lid above the slit line, at its peak.
pub const UPPER_OPENING: f32 = 0.5;
/// Depth of the opening of the lower lid below the slit line, at its peak.
pub const LOWER_OPENING: f32 = 0.42;

const CY: f32 = -0.5;
const B_UP: f32 = 10.8;
const B_DOWN: f32 = 11.0;
const CZ: f32 = -2.5;
const DEPTH: f32 = 9.5;
const EPS_LOW: f32 = 0.35;
const EPS_UP: f32 = 0.7;
const EPS_H: f32 = 0.85;

/// Extra depth of the eye socket at the eye centre, and its radius.
const SOCKET_DEPTH: f32 = 2.0;
const SOCKET_RADIUS: f32 = 0.95;
/// Width of the fillet where the lids meet the socket.
const LID_FILLET: f32 = 0.35;

/// A smooth maximum: `max(a, b)` where they differ by more than `k`, a
/// quadratic blend within (C1 continuous).
fn smooth_max(a: f32, b: f32, k: f32) -> f32 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.max(b) + h * h * k * 0.25
}

pub fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

fn g2(u: f32, v: f32) -> f32 {
    (-(u * u + v * v)).exp()
}

fn spow(x: f32, e: f32) -> f32 {
    x.signum() * x.abs().powf(e)
}

/// Half-width of the skull at height `y`: the lower face narrows to the chin.
fn half_width(y: f32) -> f32 {
    7.3 - 2.3 * smoothstep(-2.0, -10.5, y)
}

fn semi_y(phi: f32) -> f32 {
    if phi >= 0.0 {
        B_UP
    } else {
        B_DOWN
    }
}

/// Horizontal scale of the cross-section at elevation `phi`: a rounded
/// superellipse above the eyes (a broad cranium), a box-like one below so the jaw and chin stand
/// forward and the underside of the chin turns back sharply.
fn section(phi: f32) -> f32 {
    let c = phi.cos().max(0.0);
    if phi >= 0.0 {
        c.powf(EPS_UP)
    } else {
        c.powf(EPS_LOW)
    }
}

pub fn elevation_of(y: f32) -> f32 {
    let b = if y >= CY { B_UP } else { B_DOWN };
    ((y - CY) / b).clamp(-1.0, 1.0).asin()
}

pub fn elevation_height(phi: f32) -> f32 {
    CY + semi_y(phi) * phi.sin()
}

/// The skull point at azimuth `theta` (0 = front, positive toward +x) and
/// elevation `phi`, before the features.
pub fn skull(theta: f32, phi: f32) -> Vec3 {
    let y = elevation_height(phi);
    let s = section(phi);
    Vec3::new(
        half_width(y) * s * spow(theta.sin(), EPS_H),
        y,
        CZ + DEPTH * s * spow(theta.cos(), EPS_H),
    )
}

/// Frontness of a skull point: the superellipse's cosine term, 1 at the
/// front midline, 0 at the silhouette.
fn frontness(x: f32, y: f32) -> Option<(f32, f32)> {
    let phi = elevation_of(y);
    let s = section(phi);
    let w = half_width(y) * s;
    if w <= 1e-4 {
        return None;
    }
    let sx = (x / w).abs().min(1.0);
    let sin_t = sx.powf(1.0 / EPS_H);
    let cos_t = (1.0 - sin_t * sin_t).max(0.0).sqrt();
    Some((cos_t.powf(EPS_H), s))
}

/// Depth offsets of the features at frontal position `(x, y)`.
pub fn features(x: f32, y: f32) -> f32 {
    let ax = x.abs();
    let mut z = 0.0;
    // Eye sockets, brow ridge, forehead, temples.
    z -= 1.05 * g2((ax - EYE_X) / 1.9, (y - 0.1) / 1.45);
    z += 0.6 * g2((ax - 2.7) / 2.6, (y - 1.75) / 0.85);
    z += 0.3 * g2(x / 4.0, (y - 5.0) / 3.0);
    z -= 0.45 * g2((ax - 6.1) / 1.2, (y - 2.0) / 2.0);
    // Nose: bridge to tip, tip ball, nostril wings.
    let t = ((1.2 - y) / 4.6).clamp(0.0, 1.0);
    let mut h = 0.45 + 2.05 * t.powf(1.3);
    h *= 1.0 - smoothstep(-3.45, -4.15, y);
    h *= 1.0 - smoothstep(1.2, 2.8, y) * 0.9;
    let sigma = 0.5 + 0.5 * t * t;
    z += h * (-(x / sigma).powi(2)).exp();
    z += 0.45 * g2(x / 0.75, (y + 3.25) / 0.65);
    z += 0.85 * g2((ax - 1.2) / 0.55, (y + 3.6) / 0.5);
    // Cheeks and cheekbones, nasolabial bulge.
    z += 0.9 * g2((ax - 3.7) / 1.8, (y + 2.6) / 1.6);
    z += 0.45 * g2((ax - 4.9) / 1.3, (y + 1.2) / 1.0);
    z += 0.25 * g2((ax - 2.4) / 0.7, (y + 4.8) / 1.2);
    // The muzzle over the teeth, the lips and the lip line.
    z += 1.0 * g2(x / 3.2, (y + 6.6) / 2.4);
    let wx = (-(x / 2.0).powi(4)).exp();
    z += 0.42 * wx * (-((y - (MOUTH_Y + 0.32)) / 0.33).powi(2)).exp();
    z += 0.5 * wx * (-((y - (MOUTH_Y - 0.42)) / 0.4).powi(2)).exp();
    z -= 0.12 * wx * (-((y - MOUTH_Y) / 0.12).powi(2)).exp();
    z -= 0.12
        * (-(x / 0.28).powi(2)).exp()
        * smoothstep(MOUTH_Y + 0.5, MOUTH_Y + 0.9, y)
        * (1.0 - smoothstep(-4.6, -4.1, y));
    // Below the lip, the chin.
    z -= 0.35 * g2(x / 1.8, (y + 7.75) / 0.5);
    z += 1.4 * g2(x / 1.8, (y + 9.5) / 1.3);
    z
}

/// Centre of the eyeball on `side` (+1 subject's left = +x, -1 right).
pub fn eye_centre(side: f32) -> Vec3 {
    Vec3::new(side * EYE_X, EYE_Y + 0.05, 4.2)
}

/// The front surface at `(x, y)`: skull, features, and the lids hugging the
/// eyeball. `None` behind the silhouette.
pub fn front_surface(x: f32, y: f32) -> Option<f32> {
    let (cz, s) = frontness(x, y)?;
    let base = CZ + DEPTH * s * cz;
    let fade = smoothstep(0.0, 0.35, cz);
    let mut z = base + features(x, y) * fade;
    for side in [-1.0, 1.0] {
        let e = eye_centre(side);
        let r = EYE_RADIUS + LID_GAP;
        let d2 = (x - e.x).powi(2) + (y - e.y).powi(2);
        // The socket deepens toward the eye so that the lids, which lie on
        // a sphere just outside the eyeball, meet the brow and cheek in a
        // smooth fillet (a smooth maximum) instead of a trench.
        let socket = z - SOCKET_DEPTH * (-d2 / (SOCKET_RADIUS * SOCKET_RADIUS)).exp();
        z = if d2 < r * r {
            smooth_max(socket, e.z + (r * r - d2).sqrt(), LID_FILLET)
        } else {
            socket
        };
    }
    Some(z)
}

/// Lid-hugging zone of the eye on `side`: 0 at the eye centre, 1 at the lid
/// sphere's outline.
pub fn eye_rho(side: f32, x: f32, y: f32) -> f32 {
    let e = eye_centre(side);
    ((x - e.x).powi(2) + (y - e.y).powi(2)).sqrt() / (EYE_RADIUS + LID_GAP)
}

/// Opening profile of a slit from `a` to `b` at `x`: 0 at the ends, 1 at
/// the middle; `skew` shifts the peak toward `a` (> 0) or `b` (< 0).
pub fn almond(x: f32, a: f32, b: f32, power: f32, skew: f32) -> f32 {
    let s = (2.0 * x - a - b) / (b - a);
    if s.abs() >= 1.0 {
        return 0.0;
    }
    let s = s + skew * (1.0 - s * s);
    (1.0 - s * s).max(0.0).powf(power)
}
