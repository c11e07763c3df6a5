//! ESV -> FMCV -> deformed mesh and wrinkle colours -> shaded 512 x 512
//! frame, on one thread, and the deformation and the raster timed alone.
//! Supersample 3 is the default quality of `fuzzyface render` and
//! `figures`; 1 is one sample per pixel.
//!
//! `scripts/bench-frame` runs this and prints frames per second.

use divan::{black_box, Bencher};
use expression::{Emotion, Esv, System};
use face::{vertex_normals, Activation, Face};
use glam::Vec3;
use render::{Camera, Image, Options, Renderer, Scene};

fn main() {
    divan::main();
}

fn camera() -> Camera {
    Camera::orbit(Vec3::new(0.0, -1.6, 2.0), 80.0, 0.0, 2.0, 19.0)
}

fn esvs() -> Vec<Esv> {
    let mut v = Vec::new();
    for (k, e) in Emotion::ALL.iter().enumerate() {
        v.push(Esv::single(*e, 0.3 + 0.1 * k as f64).unwrap());
    }
    v
}

/// The whole frame: rules, deformation, wrinkle colours, normals, raster
/// and shading.
#[divan::bench(args = [1, 2, 3])]
fn frame(bencher: Bencher, supersample: u32) {
    let system = System::default();
    let face = Face::new();
    let mut renderer = Renderer::new();
    let mut scratch = system.scratch();
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut colors = Vec::new();
    let mut image = Image::new(512, 512);
    let mut options = Options::square(512);
    options.supersample = supersample;
    let esvs = esvs();
    let mut k = 0;
    bencher.bench_local(|| {
        let x = system.evaluate_with(&esvs[k % esvs.len()], &mut scratch);
        k += 1;
        let a = Activation::from_fmcv(&x.fmcv);
        face.deform_into(&a, &mut positions);
        face.shade_into(&a, &mut colors);
        face.normals_into(&a, &positions, &mut normals);
        let scene = Scene {
            positions: &positions,
            normals: &normals,
            colors: &colors,
            triangles: &face.mesh().triangles,
            one_sided: face.mesh().one_sided,
        };
        renderer.render_into(&scene, &camera(), &options, &mut image);
        black_box(&image);
    });
}

/// Deformation alone: FMCV -> posed positions and normals.
#[divan::bench]
fn deformation(bencher: Bencher) {
    let system = System::default();
    let face = Face::new();
    let fmcvs: Vec<_> = esvs().iter().map(|e| system.evaluate(e).fmcv).collect();
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut k = 0;
    bencher.bench_local(|| {
        let a = Activation::from_fmcv(&fmcvs[k % fmcvs.len()]);
        face.deform_into(&a, &mut positions);
        k += 1;
        face.normals_into(&a, &positions, &mut normals);
        black_box(&normals);
    });
}

/// Raster and shading alone, of a posed face.
#[divan::bench(args = [1, 2, 3])]
fn raster(bencher: Bencher, supersample: u32) {
    let system = System::default();
    let face = Face::new();
    let fmcv = system
        .evaluate(&Esv::single(Emotion::Happiness, 0.8).unwrap())
        .fmcv;
    let positions = face.pose(&fmcv);
    let mut normals = Vec::new();
    vertex_normals(&positions, &face.mesh().triangles, &mut normals);
    let mut renderer = Renderer::new();
    let mut image = Image::new(512, 512);
    let mut options = Options::square(512);
    options.supersample = supersample;
    bencher.bench_local(|| {
        let scene = Scene {
            positions: &positions,
            normals: &normals,
            colors: &face.mesh().colors,
            triangles: &face.mesh().triangles,
            one_sided: face.mesh().one_sided,
        };
        renderer.render_into(&scene, &camera(), &options, &mut image);
        black_box(&image);
    });
}
