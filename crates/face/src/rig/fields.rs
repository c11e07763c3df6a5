//! Building the muscle fields: each muscle's dense displacement field,
//! smoothed over the skin, mirrored to the right side, and the fixes that
//! keep lips sealed and lids on the eyeball; and the jaw weights.

use glam::Vec3;
use model::Muscle;

use crate::mesh::{Layout, Mesh, Side, Tag};
use crate::muscles::{brow_sheet, lip_press_sheet, mask_weight, orbit_sheet, parts, Mask};
use crate::shape::{eye_centre, eye_rho, smoothstep, MOUTH_HALF_WIDTH, MOUTH_Y};

/// Dense field of one muscle: the sum of its linear parts, masked, with
/// displacements on the lids reduced to their part tangent to the sphere
/// round the eyeball.
pub(super) fn muscle_field(muscle: Muscle, side: Side, mesh: &Mesh, layout: &Layout) -> Vec<Vec3> {
    let n = mesh.positions.len();
    let mut out = vec![Vec3::ZERO; n];
    let s = side.sign();
    if muscle == Muscle::OrbicularisOris {
        for (v, slot) in out.iter_mut().enumerate().take(layout.skin_count) {
            if matches!(
                mesh.tags[v],
                Tag::UpperLip | Tag::LowerLip | Tag::Skin | Tag::Chin
            ) {
                *slot = lip_press_sheet(s, mesh.positions[v]);
            }
        }
    }
    if matches!(
        muscle,
        Muscle::DepressorSupercilii | Muscle::CorrugatorSupercilii | Muscle::DepressorGlabellae
    ) {
        for (v, slot) in out.iter_mut().enumerate().take(layout.skin_count) {
            let d = brow_sheet(muscle, s, mesh.positions[v]);
            if d != Vec3::ZERO {
                *slot = d * mask_weight(Mask::BrowAndLid, s, mesh, layout, v);
            }
        }
    }
    if muscle == Muscle::OrbicularisOculiOrbitalis {
        for (v, slot) in out.iter_mut().enumerate().take(layout.skin_count) {
            let d = orbit_sheet(s, mesh.positions[v]);
            if d != Vec3::ZERO {
                *slot = d * mask_weight(Mask::Orbit, s, mesh, layout, v);
            }
        }
    }
    for part in parts(muscle, side) {
        for (v, slot) in out.iter_mut().enumerate().take(layout.skin_count) {
            let p = mesh.positions[v];
            let d = part.displacement(p);
            if d == Vec3::ZERO {
                continue;
            }
            let w = mask_weight(part.mask, s, mesh, layout, v);
            *slot += d * w;
        }
    }
    out
}

/// Passes of neighbour averaging applied to every muscle field. Waters'
/// zones end in creases (the angular and radial factors and the masks
/// have corners); averaging over the mesh smooths those out, so the skin
/// stretches gently and no pose folds it (the fold test checks).
pub(super) const SMOOTHING_PASSES: usize = 24;

/// For each vertex, the vertex at its mirror image through `x = 0` (the
/// mesh is built symmetric; a vertex without one maps to itself).
pub(super) fn mirror_map(mesh: &Mesh) -> Vec<u32> {
    let key = |p: Vec3| {
        (
            (p.x * 1e4).round() as i64,
            (p.y * 1e4).round() as i64,
            (p.z * 1e4).round() as i64,
        )
    };
    // Sorted by (position key, tag, index): the first vertex at a key is
    // the one a lookup finds (a table filled in index order keeps it).
    let mut at: Vec<((i64, i64, i64), Tag, u32)> = mesh
        .positions
        .iter()
        .enumerate()
        .map(|(v, p)| (key(*p), mesh.tags[v], v as u32))
        .collect();
    at.sort_unstable_by_key(|e| (e.0, e.1 as u8, e.2));
    mesh.positions
        .iter()
        .enumerate()
        .map(|(v, p)| {
            let want = (key(Vec3::new(-p.x, p.y, p.z)), mesh.tags[v] as u8);
            let k = at.partition_point(|e| (e.0, e.1 as u8) < want);
            match at.get(k) {
                Some(e) if (e.0, e.1 as u8) == want => e.2,
                _ => v as u32,
            }
        })
        .collect()
}

/// Skin vertex neighbours over the one-sided (skin) triangles. The slits
/// are not bridged: their two rows share no triangle.
pub(super) fn skin_neighbours(mesh: &Mesh, skin_count: usize) -> Vec<Vec<u32>> {
    let mut n: Vec<Vec<u32>> = vec![Vec::new(); skin_count];
    for t in &mesh.triangles[..mesh.one_sided] {
        for k in 0..3 {
            let (a, b) = (t[k] as usize, t[(k + 1) % 3]);
            if a < skin_count && (b as usize) < skin_count {
                if !n[a].contains(&b) {
                    n[a].push(b);
                }
                if !n[b as usize].contains(&(a as u32)) {
                    n[b as usize].push(a as u32);
                }
            }
        }
    }
    n
}

/// Jacobi passes of `d <- (d + mean of neighbours) / 2`.
///
/// A pass moves a displacement one ring further, so only the vertices
/// within `passes` rings of a non-zero one can change: the passes visit
/// those alone, in the same order and with the same sums as passes over
/// every vertex (the rest are zero before and after; a `-0` among them
/// becomes `+0`, as a pass over it would leave it).
pub(super) fn smooth_field(field: &mut [Vec3], neighbours: &[Vec<u32>], passes: usize) {
    let n = neighbours.len();
    // Ring distance from the support, up to `passes`.
    let mut ring = vec![u32::MAX; n];
    let mut frontier: Vec<u32> = (0..n as u32)
        .filter(|&v| field[v as usize] != Vec3::ZERO)
        .collect();
    for &v in &frontier {
        ring[v as usize] = 0;
    }
    for r in 1..=passes as u32 {
        let mut next = Vec::new();
        for &v in &frontier {
            for &u in &neighbours[v as usize] {
                if ring[u as usize] == u32::MAX {
                    ring[u as usize] = r;
                    next.push(u);
                }
            }
        }
        frontier = next;
    }
    // By ring: pass p changes only the vertices within p rings (further
    // ones see zeros all round and stay zero), so it visits a prefix.
    let mut active: Vec<usize> = (0..n)
        .filter(|&v| ring[v] != u32::MAX && !neighbours[v].is_empty())
        .collect();
    active.sort_by_key(|&v| ring[v]);
    // Vec3A: the same lane-wise f32 arithmetic, in SIMD registers.
    let mut work: Vec<glam::Vec3A> = field[..n].iter().map(|&d| d.into()).collect();
    let mut next = vec![glam::Vec3A::ZERO; n];
    let mut reach = 0usize;
    for p in 1..=passes as u32 {
        while reach < active.len() && ring[active[reach]] <= p {
            reach += 1;
        }
        let visit = &active[..reach];
        for &v in visit {
            let nb = &neighbours[v];
            let mean = nb.iter().map(|&u| work[u as usize]).sum::<glam::Vec3A>() / nb.len() as f32;
            next[v] = (work[v] + mean) * 0.5;
        }
        for &v in visit {
            work[v] = next[v];
        }
    }
    for &v in &active {
        field[v] = work[v].into();
    }
    if passes > 0 {
        for v in (0..n).filter(|&v| ring[v] == u32::MAX && !neighbours[v].is_empty()) {
            field[v] = Vec3::ZERO;
        }
    }
}

/// On and around the lids, keeps only the part of each displacement
/// tangent to the sphere round the eyeball.
pub(super) fn tangent_on_lids(out: &mut [Vec3], mesh: &Mesh, layout: &Layout) {
    for (v, slot) in out.iter_mut().enumerate().take(layout.skin_count) {
        if *slot == Vec3::ZERO {
            continue;
        }
        let p = mesh.positions[v];
        for eye in [1.0f32, -1.0] {
            let rho = eye_rho(eye, p.x, p.y);
            if rho < 1.6 && p.z > 0.0 {
                // Keep only the part tangent to the sphere round the eye:
                // any sum of tangent moves leaves the vertex at least as
                // far from the eye centre as at rest. Fully on the lids,
                // fading out over the skin around them so the field has
                // no seam.
                let keep = 1.0 - smoothstep(0.95, 1.6, rho);
                let n = (p - eye_centre(eye)).normalize();
                *slot -= n * (slot.dot(n) * keep);
            }
        }
    }
}

/// Muscles at the mouth corners (zygomatic major, triangularis, risorius,
/// the corner parts of orbicularis oris) move the two lip margins alike,
/// so they keep the lips sealed; only the jaw and the muscles of one lip
/// part them.
pub(super) fn seal_lips(
    fields: &mut [Vec<Vec3>],
    layout: &Layout,
    neighbours: &[Vec<u32>],
    mirror: &[u32],
) {
    // Across the sealed slit the two copies of a rim vertex are one point
    // of the skin: joined, a few passes of averaging spread the corner
    // muscles' pull on the rim into both lips, so the rows next to the
    // rim do not lag behind it (they would fold with the jaw).
    let mut joined = neighbours.to_vec();
    for &(u, l) in &layout.mouth_rim {
        let (u, l) = (u as usize, l as usize);
        let (nu, nl) = (neighbours[u].clone(), neighbours[l].clone());
        joined[u].extend(nl);
        joined[l].extend(nu);
    }
    let corner_muscles = [
        Muscle::ZygomaticMajor,
        Muscle::Triangularis,
        Muscle::Risorius,
        Muscle::OrbicularisOris,
    ];
    // Both copies of each rim vertex take their mean: the lips move alike.
    let seal = |f: &mut [Vec3], press: bool| {
        for &(u, l) in &layout.mouth_rim {
            let (u, l) = (u as usize, l as usize);
            let mut mean = (f[u] + f[l]) * 0.5;
            if press {
                // The press closes both lips onto the lip line, which
                // stays where it is.
                mean.y = 0.0;
            }
            f[u] = mean;
            f[l] = mean;
        }
    };
    for m in corner_muscles {
        if m == Muscle::OrbicularisOris {
            for s in 0..2 {
                seal(&mut fields[m.index() * 2 + s], true);
            }
            continue;
        }
        // Sealed, smoothed across the slit and sealed again on the left,
        // then mirrored to the right, so the face stays symmetric.
        let f = &mut fields[m.index() * 2];
        seal(f, false);
        smooth_field(f, &joined, SEAL_PASSES);
        seal(f, false);
        fields[m.index() * 2 + 1] = mirrored(&fields[m.index() * 2], mirror);
    }
}

/// The right side's field from the left's: vertex `v` takes the
/// displacement of its mirror image, mirrored through `x = 0`.
pub(super) fn mirrored(field: &[Vec3], mirror: &[u32]) -> Vec<Vec3> {
    (0..field.len())
        .map(|v| {
            let d = field[mirror[v] as usize];
            Vec3::new(-d.x, d.y, d.z)
        })
        .collect()
}

/// Passes of averaging across the sealed mouth slit (see `seal_lips`).
pub(super) const SEAL_PASSES: usize = 6;

/// The lips touch at rest: a muscle that moves the lower lip's margin up
/// carries the upper margin with it, so no contraction makes the lower lip
/// pass above the upper.
/// The lift spreads up the upper lip's column, fading over
/// `CARRY_REACH` cm, so the lip is pushed up rather than creased.
pub(super) fn carry_upper_lip(fields: &mut [Vec<Vec3>], mesh: &Mesh, layout: &Layout) {
    const CARRY_REACH: f32 = 1.2;
    let mut lift = vec![0.0f32; COLUMN_LIMIT];
    for f in fields.iter_mut() {
        lift.iter_mut().for_each(|x| *x = 0.0);
        let mut any = false;
        for &(u, l) in &layout.mouth_rim {
            let (u, l) = (u as usize, l as usize);
            if f[l].y > f[u].y {
                lift[layout.column[u] as usize] = f[l].y - f[u].y;
                any = true;
            }
        }
        if !any {
            continue;
        }
        for (v, d) in f.iter_mut().enumerate().take(layout.skin_count) {
            let col = layout.column[v] as usize;
            if col >= lift.len() || lift[col] == 0.0 || layout.lower_lip_side[v] {
                continue;
            }
            let h = mesh.positions[v].y - MOUTH_Y;
            if (-0.05..CARRY_REACH).contains(&h) {
                d.y += lift[col] * (1.0 - smoothstep(0.0, CARRY_REACH, h));
            }
        }
    }
}

/// More than the skin grid's column count.
pub(super) const COLUMN_LIMIT: usize = 1024;

/// The eyelid margins may close the eye to at most 90 % of its opening
/// when every closing muscle is fully contracted, so the lids never cross.
/// A closing field is scaled down column by column where needed: fully on
/// the rims and lids, fading out over the skin beyond them, so the lids and
/// the skin round them move without a step (which would fold the skin).
pub(super) fn limit_lid_closure(fields: &mut [Vec<Vec3>], mesh: &Mesh, layout: &Layout) {
    // Per column, its front skin vertices in order (what the loop over
    // every skin vertex below would pick out).
    let mut by_column: std::collections::HashMap<_, Vec<usize>> = std::collections::HashMap::new();
    for v in 0..layout.skin_count {
        if mesh.positions[v].z >= 0.0 {
            by_column.entry(layout.column[v]).or_default().push(v);
        }
    }
    for rim in &layout.eye_rims {
        for &(u, l) in rim {
            let (u, l) = (u as usize, l as usize);
            let gap = mesh.positions[u].y - mesh.positions[l].y;
            let closure: f32 = fields
                .iter()
                .map(|f| (-f[u].y).max(0.0) + f[l].y.max(0.0))
                .sum();
            if closure <= 0.9 * gap {
                continue;
            }
            let scale = 0.9 * gap / closure;
            let col = layout.column[u];
            let (upper_y, lower_y) = (mesh.positions[u].y, mesh.positions[l].y);
            let column = by_column.get(&col).map_or(&[][..], Vec::as_slice);
            for f in fields.iter_mut() {
                if (-f[u].y).max(0.0) + f[l].y.max(0.0) <= 0.0 {
                    continue;
                }
                for &v in column {
                    // Fully on the rims and the lids, fading out over the
                    // skin beyond, so lid and skin move without a step.
                    let y = mesh.positions[v].y;
                    let from_rim = if layout.lower_lid_side[v] {
                        lower_y - y
                    } else {
                        y - upper_y
                    };
                    let far = smoothstep(0.45, 1.2, from_rim);
                    f[v] *= scale + (1.0 - scale) * far;
                }
            }
        }
    }
}

/// Jaw weights: 1 on the chin, lower lip and lower teeth; falling smoothly
/// to 0 toward the cheeks and nothing above the lip line.
pub(super) fn jaw_weights(mesh: &Mesh, layout: &Layout) -> (Vec<u32>, Vec<f32>) {
    let mut vs = Vec::new();
    let mut ws = Vec::new();
    for (v, (&p, &tag)) in mesh.positions.iter().zip(&mesh.tags).enumerate() {
        let w = match tag {
            Tag::LowerTeeth => 1.0,
            Tag::Mouth => smoothstep(MOUTH_Y - 0.1, MOUTH_Y - 1.2, p.y),
            Tag::Skin | Tag::LowerLip | Tag::UpperLip | Tag::Chin | Tag::Scalp => {
                let ax = p.x.abs();
                let lateral = 1.0 - smoothstep(4.5, 7.0, ax);
                let back = smoothstep(-6.0, -2.0, p.z);
                // The upper lip near the corners follows a little, so
                // the opening is an oval rather than a grin.
                let corner = smoothstep(0.45 * MOUTH_HALF_WIDTH, MOUTH_HALF_WIDTH, ax)
                    * (1.0 - smoothstep(MOUTH_HALF_WIDTH, 1.6 * MOUTH_HALF_WIDTH, ax));
                let near = 1.0 - smoothstep(0.0, 0.9, p.y - MOUTH_Y);
                let upper = 0.4 * corner * near * back;
                let d = MOUTH_Y - p.y;
                // Along the lower lip the weight falls from 1 at the
                // middle to about a half at the corners: the corners
                // come down with the jaw, less than the middle.
                let k = 1.0 - smoothstep(0.0, 1.5 * MOUTH_HALF_WIDTH, ax);
                let rim = 0.45 + 0.55 * k;
                let vertical = rim + (1.0 - rim) * smoothstep(0.0, 2.8, d);
                let fade = 1.0 - smoothstep(1.0 * MOUTH_HALF_WIDTH, 2.2 * MOUTH_HALF_WIDTH, ax);
                let lower = vertical * fade.max(smoothstep(0.5, 3.5, d)) * lateral * back;
                // The slit separates the lips; beyond the corners the skin
                // is whole, so the two sides blend across the lip line over
                // a band that widens away from the corner.
                // At the corner itself both sides meet halfway.
                let hard = if layout.lower_lip_side[v] { 1.0 } else { 0.0 };
                let beyond = ax - MOUTH_HALF_WIDTH;
                let meet = 1.0 - smoothstep(0.0, 0.6, (p.y - MOUTH_Y).abs());
                let t = if beyond <= 0.0 {
                    hard + (0.5 - hard) * meet * smoothstep(-0.5, 0.0, beyond)
                } else {
                    let band = 0.15 + 0.6 * beyond;
                    let soft = smoothstep(band, -band, p.y - MOUTH_Y);
                    soft + (0.5 - soft) * meet * (1.0 - smoothstep(0.0, 0.4, beyond))
                };
                if tag == Tag::Scalp {
                    0.0
                } else {
                    upper + (lower - upper) * t
                }
            }
            _ => 0.0,
        };
        if w > 0.0 {
            vs.push(v as u32);
            ws.push(w);
        }
    }
    (vs, ws)
}
