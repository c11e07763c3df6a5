//! The face's own ARKit blendshapes, for `export --targets arkit`: one
//! displacement field per ARKit name, so that an ARKit-driven rig given
//! the weights `expression::arkit` reports shows fuzzyface's face.
//!
//! `expression::arkit` is linear in the FMCV before its clamp: `w = A c`
//! with `A` the 52 x 18 read-back map (each column measured as
//! `arkit(0.5 e_m) / 0.5`, below every clamp). Its least-squares inverse
//! `B = (AᵀA + λI)⁻¹ Aᵀ` (ridge `λ` = [`RIDGE`]) gives each shape `j` the
//! FMCV `B[:, j]`, and the shape is that FMCV's deformation, linear in the
//! fields: `D_j = Σ_m B[m, j] d_m`, with `d_m` muscle `m`'s fields on both
//! sides and, for the jaw, its rotation's displacement per unit jaw value
//! (taken at [`JAW_SAMPLE`]). Then `Σ_j w_j D_j = Σ_m (B A c)_m d_m`,
//! which is the face's own displacement where `B A = I`: the error is where
//! the ARKit basis cannot tell muscles apart, where a weight clamps at 1,
//! and the jaw's curvature (`tests/cli/rigs.rs` measures it).

use face::{Face, Fmcv, Muscle, Pose, Side};
use glam::Vec3;

/// Ridge term of the least-squares inverse (in weight units squared).
pub const RIDGE: f64 = 1e-3;

/// Jaw value at which the jaw's rotation is linearised.
pub const JAW_SAMPLE: f32 = 0.5;

/// The 52 ARKit shapes as sparse displacements in cm: `(name, vertices,
/// displacements)`, in Apple's order.
pub fn shapes(face: &Face) -> Vec<(&'static str, Vec<u32>, Vec<Vec3>)> {
    let b = inverse();
    let n = face.mesh().positions.len();
    // Each component's dense displacement at contraction 1.
    let mut unit: Vec<Vec<Vec3>> = Vec::with_capacity(18);
    for m in Muscle::ALL {
        let mut d = vec![Vec3::ZERO; n];
        if m.is_jaw() {
            let mut a = Pose::NEUTRAL;
            a.jaw = JAW_SAMPLE;
            for (v, (p, r)) in face
                .deform(&a)
                .iter()
                .zip(&face.mesh().positions)
                .enumerate()
            {
                d[v] = (*p - *r) / JAW_SAMPLE;
            }
        } else {
            for side in Side::BOTH {
                let f = face.field(m, side);
                for (&v, x) in f.vertices.iter().zip(&f.displacements) {
                    d[v as usize] += *x;
                }
            }
        }
        unit.push(d);
    }
    expression::ARKIT
        .iter()
        .enumerate()
        .map(|(j, &name)| {
            let (mut vs, mut ds) = (Vec::new(), Vec::new());
            for v in 0..n {
                let mut x = Vec3::ZERO;
                for (m, d) in unit.iter().enumerate() {
                    if b[m][j] != 0.0 {
                        x += d[v] * b[m][j] as f32;
                    }
                }
                if x.length() > 1e-6 {
                    vs.push(v as u32);
                    ds.push(x);
                }
            }
            (name, vs, ds)
        })
        .collect()
}

/// `A`: column `m` is the ARKit weights of muscle `m` at 0.5, per unit.
fn forward() -> [[f64; 18]; 52] {
    let mut a = [[0.0; 18]; 52];
    for (m, muscle) in Muscle::ALL.iter().enumerate() {
        let f = Fmcv::NEUTRAL
            .with(*muscle, 0.5)
            .expect("0.5 is a contraction");
        for (j, (_, w)) in expression::arkit(&f).iter().enumerate() {
            a[j][m] = w / 0.5;
        }
    }
    a
}

/// `B = (AᵀA + λI)⁻¹ Aᵀ`, 18 x 52.
// Index loops, to read as the algebra does.
#[allow(clippy::needless_range_loop)]
pub fn inverse() -> [[f64; 52]; 18] {
    let a = forward();
    // M = AᵀA + λI and the right-hand sides Aᵀ, solved by Gauss-Jordan
    // elimination with partial pivoting (M is symmetric positive definite).
    let mut m = [[0.0; 18]; 18];
    let mut rhs = [[0.0; 52]; 18];
    for r in 0..18 {
        for c in 0..18 {
            m[r][c] = (0..52).map(|j| a[j][r] * a[j][c]).sum::<f64>();
        }
        m[r][r] += RIDGE;
        for j in 0..52 {
            rhs[r][j] = a[j][r];
        }
    }
    for col in 0..18 {
        let pivot = (col..18)
            .max_by(|&x, &y| m[x][col].abs().total_cmp(&m[y][col].abs()))
            .expect("rows remain");
        m.swap(col, pivot);
        rhs.swap(col, pivot);
        let p = m[col][col];
        for c in 0..18 {
            m[col][c] /= p;
        }
        for j in 0..52 {
            rhs[col][j] /= p;
        }
        for r in 0..18 {
            if r != col && m[r][col] != 0.0 {
                let k = m[r][col];
                for c in 0..18 {
                    m[r][c] -= k * m[col][c];
                }
                for j in 0..52 {
                    rhs[r][j] -= k * rhs[col][j];
                }
            }
        }
    }
    rhs
}

/// The FMCV a pose shows (both sides' mean), for its ARKit weights.
pub fn fmcv_of(a: &Pose) -> Fmcv {
    let mut v = [0.0f64; 18];
    for m in Muscle::ALL {
        v[m.index()] = if m.is_jaw() {
            a.jaw as f64
        } else {
            (a.get(m, Side::Left) as f64 + a.get(m, Side::Right) as f64) / 2.0
        };
    }
    Fmcv::new(v.map(|x| if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) }))
        .expect("clamped values are contractions")
}
