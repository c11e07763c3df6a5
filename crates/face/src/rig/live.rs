//! The living face's rig: eyeballs that turn, lids that follow the gaze
//! and blink, a head that turns about the neck, and a chest that breathes
//! (the [`Pose`] channels beside the muscles).
//!
//! - **Eyes** turn rigidly about their centres ([`eye_centre`]).
//! - **Lids** hug a sphere round the eyeball ([`crate::shape::LID_GAP`]),
//!   so they move by turning about the eye's horizontal axis: column by
//!   column, the margin's angle about that axis is where the lid is. The
//!   upper lid follows vertical gaze closely, the lower lid less (lid-eye
//!   coupling), and a blink carries both margins to a meeting angle a fifth
//!   of the way up from the lower one, from wherever the muscles and the
//!   gaze left them: the margins meet at 1 and never cross, and the lids
//!   stay on their sphere, outside the eyeball. Each lid's skin follows
//!   its margin fully and less with distance from it, so the skin stretches
//!   without a step.
//! - **Head:** everything above the neck turns about a pivot at the top of
//!   the neck; the neck's rings take a share of the rotation that grows
//!   smoothly from nothing at the collar to all of it under the jaw, so the
//!   neck bends and twists along its length instead of at a hinge.
//! - **Breath** lifts the shoulders and chest a few millimetres and swells
//!   the chest; the neck's lower rings stretch with them.
//!
//! All of it is computed from the mesh and the layout at load time (a few
//! milliseconds); nothing is stored with the face's bytes.

use glam::{Affine3A, Quat, Vec3};

use crate::mesh::{Layout, Mesh, Tag};
use crate::pose::Pose;
use crate::shape::{eye_centre, smoothstep};

/// Where the head turns: on the neck's axis, just under the jaw.
pub(super) const NECK_PIVOT: Vec3 = Vec3::new(0.0, -9.0, -3.0);

/// Heights of the neck (cm) over which its share of the head's rotation
/// grows from 0 to 1: just under the collar (the top of the bust, at
/// -15.5) and the underside of the head.
const NECK_LOW: f32 = -18.0;
const NECK_HIGH: f32 = -11.5;

/// How far (cm) a breath lifts the shoulders, and swells the chest.
const BREATH_LIFT: f32 = 0.35;
const BREATH_SWELL: f32 = 0.25;

/// How far (cm, along the skin from the margin) each lid's skin follows
/// its margin, fading to nothing. (The upper skin reached 1.1 cm once: a
/// closed lid then dimpled above the margin, where the middle columns
/// turn furthest.)
const UPPER_REACH: f32 = 0.6;
const LOWER_REACH: f32 = 0.8;

/// Lid-eye coupling: degrees of lid rotation per degree of eye pitch, for
/// the upper and the lower lid, looking down and looking up.
const UPPER_DOWN: f32 = 0.85;
const UPPER_UP: f32 = 0.55;
const LOWER_DOWN: f32 = 0.4;
const LOWER_UP: f32 = 0.3;

/// Where a blink's margins meet: this fraction of the open angle above
/// the lower margin. At 0 the upper lid does all the closing, as in a
/// real blink, and the lower stays put (raised, it reads as a squint).
/// Below 0 a mix of ARKit's blink and look-down shapes folds the lower
/// lid.
const MEET: f32 = 0.0;

/// Distance (cm) from each canthus over which the lid skin's share of the
/// margin's motion widens from the margin alone to its full reach.
const TAPER: f32 = 1.0;

/// Distance (cm) from each canthus over which the gaze's lid motion
/// fades in.
const CORNER: f32 = 0.6;

/// One column of one eye's slit: the margin vertices and the lid skin
/// that follows each, with weights.
#[derive(Debug, Clone, PartialEq)]
struct LidColumn {
    /// Share of the gaze's lid motion this column takes: none at the
    /// canthi, which the canthal tendons hold.
    corner: f32,
    upper: u32,
    lower: u32,
    upper_skin: Vec<(u32, f32)>,
    lower_skin: Vec<(u32, f32)>,
}

#[derive(Debug, Clone, PartialEq)]
pub(super) struct Live {
    /// Per eye (left, right).
    lids: [Vec<LidColumn>; 2],
    eyes: [Vec<u32>; 2],
    centres: [Vec3; 2],
    /// Vertices that follow the head only in part, with their share.
    neck: Vec<(u32, f32)>,
    /// Per vertex: whether it turns fully with the head (not the bust, not
    /// the neck's lower rings).
    full: Vec<bool>,
    breath: Vec<(u32, Vec3)>,
}

impl Live {
    pub(super) fn new(mesh: &Mesh, layout: &Layout) -> Live {
        let n = mesh.positions.len();
        // The front skin's vertices by grid column, in index order.
        // (A column is below the skin's vertex count in any face that
        // `Face::new` built; one that is not, from a damaged file, is left
        // out rather than allocated for.)
        let skin = &layout.column[..layout.skin_count];
        let in_range = |c: u32| (c as usize) < skin.len();
        let columns = skin
            .iter()
            .filter(|&&c| in_range(c))
            .max()
            .map_or(0, |&c| c as usize + 1);
        let mut by_column: Vec<Vec<u32>> = vec![Vec::new(); columns];
        for (v, &c) in skin.iter().enumerate() {
            if mesh.positions[v].z >= 0.0 && in_range(c) {
                by_column[c as usize].push(v as u32);
            }
        }
        let centres = [eye_centre(1.0), eye_centre(-1.0)];
        let ends: [(f32, f32); 2] = std::array::from_fn(|k| {
            let xs = layout.eye_rims[k]
                .iter()
                .map(|&(u, _)| mesh.positions[u as usize].x);
            xs.fold((f32::MAX, f32::MIN), |(lo, hi), x| (lo.min(x), hi.max(x)))
        });
        let lids = std::array::from_fn(|k| {
            let c = centres[k];
            layout.eye_rims[k]
                .iter()
                .map(|&(u, l)| {
                    let (pu, pl) = (mesh.positions[u as usize], mesh.positions[l as usize]);
                    // Toward the canthi the lids move less, down to nothing
                    // at the corners, so the skin beyond them (which does
                    // not move) joins without a step.
                    let ends = ends[k];
                    let from_corner = (pu.x - ends.0).abs().min((pu.x - ends.1).abs());
                    let taper = smoothstep(0.0, TAPER, from_corner);
                    let (mut upper_skin, mut lower_skin) = (Vec::new(), Vec::new());
                    let column = by_column.get(layout.column[u as usize] as usize);
                    for &v in column.map_or(&[][..], Vec::as_slice) {
                        let p = mesh.positions[v as usize];
                        if (p.x - c.x).abs() > 2.5 || v == u || v == l {
                            continue;
                        }
                        if layout.lower_lid_side[v as usize] {
                            let d = pl.y - p.y;
                            if (0.0..LOWER_REACH).contains(&d) {
                                lower_skin.push((v, follow(d, LOWER_REACH, taper)));
                            }
                        } else {
                            let d = p.y - pu.y;
                            if (0.0..UPPER_REACH).contains(&d) {
                                upper_skin.push((v, follow(d, UPPER_REACH, taper)));
                            }
                        }
                    }
                    LidColumn {
                        corner: smoothstep(0.0, CORNER, from_corner),
                        upper: u,
                        lower: l,
                        upper_skin,
                        lower_skin,
                    }
                })
                .collect()
        });
        let mut eyes = [Vec::new(), Vec::new()];
        let mut neck = Vec::new();
        let mut full = vec![true; n];
        let mut breath = Vec::new();
        for (v, (&p, &tag)) in mesh.positions.iter().zip(&mesh.tags).enumerate() {
            match tag {
                Tag::Eyeball => eyes[usize::from(p.x < 0.0)].push(v as u32),
                Tag::Neck => {
                    let share = smoothstep(NECK_LOW, NECK_HIGH, p.y);
                    if share < 1.0 {
                        full[v] = false;
                        if share > 0.0 {
                            neck.push((v as u32, share));
                        }
                    }
                    // Shoulders and chest rise; the neck's lower rings
                    // stretch with them.
                    let lift = 1.0 - smoothstep(-19.0, -14.0, p.y);
                    let front = smoothstep(-4.0, 1.0, p.z) * smoothstep(-18.0, -22.0, p.y);
                    let d = Vec3::new(0.0, BREATH_LIFT * lift, BREATH_SWELL * front);
                    if d != Vec3::ZERO {
                        breath.push((v as u32, d));
                    }
                }
                _ => {}
            }
        }
        Live {
            lids,
            eyes,
            centres,
            neck,
            full,
            breath,
        }
    }

    /// Applies the living channels of `a` (clamped) to `out`, the posed
    /// muscles and jaw: lids, eyes, breath, then the head.
    pub(super) fn apply(&self, a: &Pose, out: &mut [Vec3]) {
        let a = a.clamped();
        let pitch = a.gaze.pitch.to_radians();
        if a.blink > 0.0 || pitch != 0.0 {
            self.lids(pitch, a.blink, out);
        }
        if a.gaze.yaw != 0.0 || pitch != 0.0 {
            let q = Quat::from_rotation_y(a.gaze.yaw.to_radians()) * Quat::from_rotation_x(-pitch);
            for (eye, &c) in self.eyes.iter().zip(&self.centres) {
                let turn = about(q, c);
                for &v in eye {
                    let p = &mut out[v as usize];
                    *p = turn.transform_point3(*p);
                }
            }
        }
        if a.breath > 0.0 {
            for &(v, d) in &self.breath {
                out[v as usize] += d * a.breath;
            }
        }
        let h = a.head;
        if h.yaw != 0.0 || h.pitch != 0.0 || h.roll != 0.0 || h.forward != 0.0 {
            let q = head_rotation(h.yaw, h.pitch, h.roll);
            // (The move only when there is one: a turn alone stays the
            // same arithmetic, to the bit.)
            let shift = Vec3::Z * h.forward;
            let moved = |a: Affine3A, share: f32| {
                if h.forward == 0.0 {
                    a
                } else {
                    Affine3A::from_translation(shift * share) * a
                }
            };
            let turn = moved(about(q, NECK_PIVOT), 1.0);
            for (p, &full) in out.iter_mut().zip(&self.full) {
                if full {
                    *p = turn.transform_point3(*p);
                }
            }
            // A ring's vertices share a share: one partial turn and move
            // per ring.
            let mut ring = (f32::NAN, turn);
            for &(v, share) in &self.neck {
                if share != ring.0 {
                    ring = (
                        share,
                        moved(about(Quat::IDENTITY.slerp(q, share), NECK_PIVOT), share),
                    );
                }
                let p = &mut out[v as usize];
                *p = ring.1.transform_point3(*p);
            }
        }
    }

    /// Per vertex, the share of the head's turn it takes.
    pub(super) fn shares(&self) -> Vec<f32> {
        let mut out: Vec<f32> = self
            .full
            .iter()
            .map(|&f| if f { 1.0 } else { 0.0 })
            .collect();
        for &(v, share) in &self.neck {
            out[v as usize] = share;
        }
        out
    }

    /// The eyeball vertices of eye `k` (0 left, 1 right) and its centre.
    pub(super) fn eye(&self, k: usize) -> (&[u32], Vec3) {
        (&self.eyes[k], self.centres[k])
    }

    /// Turns eye `k`'s lids (and their skin) in `out` about the eye's
    /// horizontal axis: the upper by `upper`, the lower by `lower`
    /// (radians, positive up), each column by its share toward the
    /// corners, as gaze following does.
    pub(super) fn turn_lids(&self, k: usize, upper: f32, lower: f32, out: &mut [Vec3]) {
        let c = self.centres[k];
        for col in &self.lids[k] {
            let up = Shift {
                angle: col.corner * upper,
                radius: 0.0,
                x: 0.0,
            };
            let low = Shift {
                angle: col.corner * lower,
                radius: 0.0,
                x: 0.0,
            };
            col.shift(&up, &low, c, out);
        }
    }

    /// Per vertex, the rotation the head's turn `head` gives it: all of it
    /// above the neck, a share on the neck, none on the bust.
    pub(super) fn rotations(&self, head: crate::Head) -> Vec<Quat> {
        let q = head_rotation(head.yaw, head.pitch, head.roll);
        let mut out: Vec<Quat> = self
            .full
            .iter()
            .map(|&f| if f { q } else { Quat::IDENTITY })
            .collect();
        for &(v, share) in &self.neck {
            out[v as usize] = Quat::IDENTITY.slerp(q, share);
        }
        out
    }

    /// Turns each lid column about its eye's horizontal axis: gaze
    /// following (`pitch`, radians), then the blink.
    fn lids(&self, pitch: f32, blink: f32, out: &mut [Vec3]) {
        let (up_gain, low_gain) = if pitch < 0.0 {
            (UPPER_DOWN, LOWER_DOWN)
        } else {
            (UPPER_UP, LOWER_UP)
        };
        for (columns, &c) in self.lids.iter().zip(&self.centres) {
            let polar = |p: Vec3| {
                let (dy, dz) = (p.y - c.y, p.z - c.z);
                (dy.atan2(dz), dy.hypot(dz), p.x)
            };
            for col in columns {
                let (au, ru, xu) = polar(out[col.upper as usize]);
                let (al, rl, xl) = polar(out[col.lower as usize]);
                let mut gu = au + col.corner * up_gain * pitch;
                let gl = al + col.corner * low_gain * pitch;
                // Gaze never closes the eye past the lower lid.
                gu = gu.max(gl);
                let meet = gl + MEET * (gu - gl);
                // Closing, the margins also come to one distance from the
                // eye's axis and one x, so that at 1 they meet exactly.
                let (rm, xm) = ((ru + rl) / 2.0, (xu + xl) / 2.0);
                let upper = Shift {
                    angle: (gu + blink * (meet - gu)) - au,
                    radius: blink * (rm - ru),
                    x: blink * (xm - xu),
                };
                let lower = Shift {
                    angle: (gl + blink * (meet - gl)) - al,
                    radius: blink * (rm - rl),
                    x: blink * (xm - xl),
                };
                col.shift(&upper, &lower, c, out);
            }
        }
    }
}

impl LidColumn {
    /// Moves the column's upper margin and skin by `upper`, its lower by
    /// `lower`, about the eye centre `c`.
    fn shift(&self, upper: &Shift, lower: &Shift, c: Vec3, out: &mut [Vec3]) {
        upper.apply(out, c, self.upper, 1.0);
        lower.apply(out, c, self.lower, 1.0);
        for &(v, w) in &self.upper_skin {
            upper.apply(out, c, v, w);
        }
        for &(v, w) in &self.lower_skin {
            lower.apply(out, c, v, w);
        }
    }
}

/// A lid vertex's move: a turn about its eye's horizontal axis (radians,
/// positive upward at the front), a change of its distance from that
/// axis, and of its `x` (cm).
struct Shift {
    angle: f32,
    radius: f32,
    x: f32,
}

impl Shift {
    /// Moves vertex `v` by `share` of the shift, about the eye centre `c`.
    fn apply(&self, out: &mut [Vec3], c: Vec3, v: u32, share: f32) {
        let p = &mut out[v as usize];
        let (dy, dz) = (p.y - c.y, p.z - c.z);
        let r = dy.hypot(dz);
        if r <= 0.0 {
            return;
        }
        // Turned by `share` of the angle, then moved along the radius.
        let (s, k) = (share * self.angle).sin_cos();
        let scale = (r + share * self.radius) / r;
        p.y = c.y + scale * (dy * k + dz * s);
        p.z = c.z + scale * (dz * k - dy * s);
        p.x += share * self.x;
    }
}

/// The turn `q` about the point `c`, as an affine map (a matrix is
/// cheaper than a quaternion per vertex).
fn about(q: Quat, c: Vec3) -> Affine3A {
    glam::Affine3A::from_rotation_translation(q, c) * glam::Affine3A::from_translation(-c)
}

/// How much of its margin's turn a lid vertex `d` cm from the margin
/// takes: all of it at the margin, fading out by `reach`; toward the
/// canthi (`taper` below 1) it fades out sooner, so the still skin
/// beyond the corners joins without a step.
fn follow(d: f32, reach: f32, taper: f32) -> f32 {
    let near = 1.0 - smoothstep(0.0, 0.3, d);
    (1.0 - smoothstep(0.0, reach, d)) * (taper + (1.0 - taper) * near)
}

/// The head's rotation for yaw, pitch and roll in degrees (see
/// [`crate::Head`]): yaw about `+y` toward `+x`, then pitch up, then roll
/// of the top toward `+x`.
pub fn head_rotation(yaw: f32, pitch: f32, roll: f32) -> Quat {
    Quat::from_rotation_y(yaw.to_radians())
        * Quat::from_rotation_x(-pitch.to_radians())
        * Quat::from_rotation_z(-roll.to_radians())
}
