//! Small numeric helpers of the rasterizer, most in four SIMD lanes
//! (glam's `Vec4`): every lane does the same operations in the same order
//! as the scalar code would, so results do not depend on the lane width.

use glam::Vec4;

pub(crate) const NONE: u32 = u32::MAX;

/// Bounding boxes up to this many samples wide are rasterized a row at a
/// time, wider ones by spans.
pub(crate) const SMALL: usize = 8;

/// Sample offsets along a row, in the lanes of the small-box path.
pub(crate) const LANES: [Vec4; 2] = [Vec4::new(0.0, 1.0, 2.0, 3.0), Vec4::new(4.0, 5.0, 6.0, 7.0)];

/// `floor` without a library call (SSE2 has no rounding instruction);
/// screen coordinates are far inside the `i32` range once culled.
#[inline]
pub(crate) fn floor(x: f32) -> isize {
    let i = x as isize;
    if (i as f32) > x {
        i - 1
    } else {
        i
    }
}

#[inline]
pub(crate) fn ceil(x: f32) -> isize {
    -floor(-x)
}

/// `x^n` in four lanes, by repeated squaring (`powi` is a library call
/// that loops).
#[inline]
pub(crate) fn pow_int4(mut x: Vec4, n: i32) -> Vec4 {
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
pub(crate) fn corner(screen: &[Vec4], tris: &[[u32; 3]], ids: [usize; 4], j: usize) -> [Vec4; 4] {
    let at = |k: usize| screen[tris[ids[k]][j] as usize];
    let p = [at(0), at(1), at(2), at(3)];
    std::array::from_fn(|c| Vec4::new(p[0][c], p[1][c], p[2][c], p[3][c]))
}

/// The colours at corner `j` of four triangles, one per lane: red, green
/// and blue.
#[inline(always)]
pub(crate) fn corner_color(
    colors: &[[f32; 3]],
    tris: &[[u32; 3]],
    ids: [usize; 4],
    j: usize,
) -> [Vec4; 3] {
    let at = |k: usize| colors[tris[ids[k]][j] as usize];
    let p = [at(0), at(1), at(2), at(3)];
    std::array::from_fn(|c| Vec4::new(p[0][c], p[1][c], p[2][c], p[3][c]))
}

/// 1.5 x 2^23: adding it to an `f32` of magnitude below 2^22 leaves that
/// number rounded to an integer in the low mantissa bits.
pub(crate) const ROUND: f32 = 12_582_912.0;

/// [`floor`] in four lanes, exact for magnitudes below 2^22 (4 million);
/// larger ones are clamped to that, as the box bounds are clamped to the
/// image afterwards. Float operations only: a float-to-integer conversion
/// of a lane is a saturating scalar sequence each.
#[inline]
pub(crate) fn floor4(x: Vec4) -> Vec4 {
    let x = x.clamp(Vec4::splat(-4e6), Vec4::splat(4e6));
    let r = (x + Vec4::splat(ROUND)) - Vec4::splat(ROUND);
    r - Vec4::select(r.cmpgt(x), Vec4::ONE, Vec4::ZERO)
}

/// The lanes of `v`, whole numbers in `[0, 2^22)`, as integers (read from
/// the bits, as in [`floor4`]).
#[inline]
pub(crate) fn whole4(v: Vec4) -> [usize; 4] {
    (v + Vec4::splat(ROUND))
        .to_array()
        .map(|x| (x.to_bits() & 0x3f_ffff) as usize)
}

#[inline]
pub(crate) fn ceil4(x: Vec4) -> Vec4 {
    -floor4(-x)
}
