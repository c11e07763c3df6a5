//! The pose of the face without the rules: an pose -> posed
//! positions, wrinkle colours and normals (one thread). The whole frame,
//! rules to pixels, is `cargo bench -p fuzzyface --bench frame`.

use divan::{black_box, Bencher};
use face::{Face, Muscle, Pose};

fn main() {
    divan::main();
}

/// A smile and a surprised face with the jaw open.
fn poses() -> [Pose; 2] {
    let mut smile = Pose::NEUTRAL;
    for (m, v) in [
        (Muscle::ZygomaticMajor, 0.8),
        (Muscle::OrbicularisOculiOrbitalis, 0.5),
    ] {
        smile.set(m, None, v);
    }
    let mut surprise = Pose::NEUTRAL;
    for (m, v) in [
        (Muscle::FrontalisMedialis, 0.9),
        (Muscle::FrontalisLateralis, 0.9),
        (Muscle::LevatorPalpebraeSuperioris, 0.7),
        (Muscle::Jaw, 0.6),
    ] {
        surprise.set(m, None, v);
    }
    [smile, surprise]
}

#[divan::bench(args = [0, 1])]
fn deform(bencher: Bencher, which: usize) {
    let face = Face::new();
    let a = poses()[which];
    let mut positions = Vec::new();
    bencher.bench_local(|| {
        face.deform_into(&a, &mut positions);
        black_box(&positions);
    });
}

#[divan::bench(args = [0, 1])]
fn normals(bencher: Bencher, which: usize) {
    let face = Face::new();
    let a = poses()[which];
    let positions = face.deform(&a);
    let mut normals = Vec::new();
    bencher.bench_local(|| {
        face.normals_into(&a, &positions, &mut normals);
        black_box(&normals);
    });
}

#[divan::bench]
fn wrinkle_colours(bencher: Bencher) {
    let face = Face::new();
    let a = poses()[0];
    let mut colors = Vec::new();
    bencher.bench_local(|| {
        face.shade_into(&a, &mut colors);
        black_box(&colors);
    });
}
