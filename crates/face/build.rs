//! `FACE_BUILD_ID`: a hash of everything the built face depends on (this
//! crate's and the model crate's sources, and the locked dependency
//! versions), so that a face cached on disk by an earlier build is never
//! taken for this build's.

use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn main() {
    let here = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let mut inputs = Vec::new();
    files(&here.join("src"), &mut inputs);
    files(&here.join("../model/src"), &mut inputs);
    inputs.push(here.join("../../Cargo.lock"));
    inputs.sort();
    // FNV-1a, 64 bits, over each file's name and bytes.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in &inputs {
        println!("cargo:rerun-if-changed={}", p.display());
        let name = p
            .strip_prefix(&here)
            .unwrap_or(p)
            .to_string_lossy()
            .into_owned();
        for b in name.bytes().chain(std::fs::read(p).unwrap_or_default()) {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rustc-env=FACE_BUILD_ID={h:016x}");
}
