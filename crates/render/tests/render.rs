//! The rasterizer on small scenes whose answer is known.

use glam::Vec3;
use render::{draw_text, text_width, Background, Camera, Image, Options, Renderer, Scene};

struct Owned {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    colors: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
}

impl Owned {
    fn new() -> Owned {
        Owned {
            positions: vec![],
            normals: vec![],
            colors: vec![],
            triangles: vec![],
        }
    }
    /// A square in the plane z, facing +z, of half size h.
    fn square(mut self, z: f32, h: f32, color: Vec3) -> Owned {
        let base = self.positions.len() as u32;
        for (x, y) in [(-h, -h), (h, -h), (h, h), (-h, h)] {
            self.positions.push(Vec3::new(x, y, z));
            self.normals.push(Vec3::Z);
            self.colors.push(color);
        }
        self.triangles.push([base, base + 1, base + 2]);
        self.triangles.push([base, base + 2, base + 3]);
        self
    }
    fn scene(&self, one_sided: usize) -> Scene<'_> {
        Scene {
            positions: &self.positions,
            normals: &self.normals,
            colors: &self.colors,
            triangles: &self.triangles,
            one_sided,
        }
    }
}

fn camera() -> Camera {
    Camera::orbit(Vec3::ZERO, 10.0, 0.0, 0.0, 40.0)
}

fn opts(size: u32, ss: u32) -> Options {
    let mut o = Options::square(size);
    o.supersample = ss;
    o.background = Background::Solid([0, 0, 255]);
    // No highlight, so a red surface stays pure red.
    o.lighting.specular = 0.0;
    o
}

#[test]
fn a_square_covers_the_centre_and_not_the_corners() {
    let s = Owned::new().square(0.0, 1.0, Vec3::new(1.0, 0.0, 0.0));
    let img = Renderer::new().render(&s.scene(0), &camera(), &opts(64, 1));
    let c = img.pixel(32, 32);
    assert!(c[0] > 100 && c[1] == 0 && c[2] == 0, "{c:?}");
    assert_eq!(img.pixel(0, 0), [0, 0, 255, 255]);
    // The square spans 2 of the 2 * 10 * tan(20 deg) = 7.28 visible units:
    // about 17.6 of 64 pixels.
    let red = (0..64).filter(|&x| img.pixel(x, 32)[2] == 0).count();
    assert!((16..=19).contains(&red), "{red} pixels across");
}

#[test]
fn the_nearer_surface_wins_in_either_order() {
    let green = Vec3::new(0.0, 1.0, 0.0);
    let red = Vec3::new(1.0, 0.0, 0.0);
    let near_last = Owned::new().square(0.0, 1.0, red).square(1.0, 0.5, green);
    let near_first = Owned::new().square(1.0, 0.5, green).square(0.0, 1.0, red);
    let mut r = Renderer::new();
    let a = r.render(&near_last.scene(0), &camera(), &opts(64, 1));
    let b = r.render(&near_first.scene(0), &camera(), &opts(64, 1));
    assert!(a.pixel(32, 32)[1] > 100 && a.pixel(32, 32)[0] == 0);
    assert_eq!(a, b);
}

#[test]
fn back_faces_are_culled_only_in_the_one_sided_range() {
    // Seen from behind the square faces away.
    let s = Owned::new().square(0.0, 1.0, Vec3::ONE);
    let behind = Camera::orbit(Vec3::ZERO, 10.0, 180.0, 0.0, 40.0);
    let mut r = Renderer::new();
    let culled = r.render(&s.scene(2), &behind, &opts(32, 1));
    assert_eq!(culled.pixel(16, 16), [0, 0, 255, 255]);
    let both = r.render(&s.scene(0), &behind, &opts(32, 1));
    assert_ne!(both.pixel(16, 16), [0, 0, 255, 255]);
    let front = r.render(&s.scene(2), &camera(), &opts(32, 1));
    assert_ne!(front.pixel(16, 16), [0, 0, 255, 255]);
}

#[test]
fn supersampling_blends_edges_and_output_is_deterministic() {
    let s = Owned::new().square(0.0, 1.0, Vec3::ONE);
    // Rotate the square a little so its edges cross pixels.
    let cam = Camera::orbit(Vec3::ZERO, 10.0, 0.0, 0.0, 40.0);
    let mut rotated = Owned::new();
    for (p, n) in s.positions.iter().zip(&s.normals) {
        let a = 0.3f32;
        rotated.positions.push(Vec3::new(
            p.x * a.cos() - p.y * a.sin(),
            p.x * a.sin() + p.y * a.cos(),
            p.z,
        ));
        rotated.normals.push(*n);
        rotated.colors.push(Vec3::ONE);
    }
    rotated.triangles = s.triangles.clone();
    let mut r = Renderer::new();
    let hard = r.render(&rotated.scene(0), &cam, &opts(48, 1));
    let soft = r.render(&rotated.scene(0), &cam, &opts(48, 4));
    let levels = |img: &Image| {
        let mut v: Vec<u8> = img.rgba.chunks(4).map(|p| p[0]).collect();
        v.sort();
        v.dedup();
        v.len()
    };
    assert!(levels(&soft) > levels(&hard) + 5);
    assert_eq!(soft, r.render(&rotated.scene(0), &cam, &opts(48, 4)));
}

/// Supersampling is adaptive (all samples only where the pixel
/// neighbourhood shows an edge between surfaces), so an edge between two
/// surfaces, not only a silhouette, must blend them, and with one sample
/// per pixel it must not.
#[test]
fn edges_between_surfaces_blend_by_coverage() {
    let red = Vec3::new(1.0, 0.0, 0.0);
    let green = Vec3::new(0.0, 1.0, 0.0);
    // A big red square behind, a green one in front whose left edge falls
    // through the middle of a pixel column: 64 pixels span 7.28 units,
    // so x = -0.5 + k / 2 * 7.28 / 64 puts the edge on pixel boundaries
    // (k even) or centres (k odd).
    let px = 7.279_404 / 64.0;
    let edge_x = -4.0 * px + 0.5 * px; // through the middle of pixel 28
    let mut s = Owned::new().square(0.0, 3.0, red);
    let base = s.positions.len() as u32;
    for (x, y) in [(edge_x, -2.0), (2.0, -2.0), (2.0, 2.0), (edge_x, 2.0)] {
        s.positions.push(Vec3::new(x, y, 0.5));
        s.normals.push(Vec3::Z);
        s.colors.push(green);
    }
    s.triangles.push([base, base + 1, base + 2]);
    s.triangles.push([base, base + 2, base + 3]);
    // Orthographic enough: the camera is far and the field narrow.
    let cam = Camera::orbit(Vec3::ZERO, 10.0, 0.0, 0.0, 40.0);
    let img = Renderer::new().render(&s.scene(0), &cam, &opts(64, 4));
    let row = 20;
    let (left, mid, right) = (img.pixel(26, row), img.pixel(28, row), img.pixel(30, row));
    assert!(
        left[0] > 150 && left[1] == 0,
        "left of the edge is red: {left:?}"
    );
    assert!(
        right[1] > 150 && right[0] == 0,
        "right of the edge is green: {right:?}"
    );
    // The green square is nearer the camera, so its edge sits a little
    // off the computed column; the pixel there is a mix.
    let mixed = (26..=30)
        .map(|x| img.pixel(x, row))
        .filter(|p| p[0] > 40 && p[1] > 40)
        .count();
    assert!(mixed >= 1, "no blended pixel along the edge: {mid:?}");
    let hard = Renderer::new().render(&s.scene(0), &cam, &opts(64, 1));
    let mixed_hard = (26..=30)
        .map(|x| hard.pixel(x, row))
        .filter(|p| p[0] > 40 && p[1] > 40)
        .count();
    assert_eq!(mixed_hard, 0);
}

#[test]
fn transparent_background_and_png_round_trip() {
    let s = Owned::new().square(0.0, 1.0, Vec3::ONE);
    let mut o = opts(40, 2);
    o.background = Background::Transparent;
    let img = Renderer::new().render(&s.scene(0), &camera(), &o);
    assert_eq!(img.pixel(0, 0)[3], 0);
    assert_eq!(img.pixel(20, 20)[3], 255);
    let dir = std::env::temp_dir().join(format!("render-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("x.png");
    img.save_png(&path).unwrap();
    assert_eq!(Image::load_png(&path).unwrap(), img);
    let err = Image::load_png(&dir.join("missing.png")).unwrap_err();
    assert!(err.to_string().contains("missing.png"));
    // The cause is in the message and not also a `source`, so an error
    // chain (anyhow's `{:#}`) prints the OS error once.
    let err = img.save_png(&dir.join("no-such-dir/x.png")).unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("no-such-dir/x.png") && text.contains("os error 2"),
        "{text}"
    );
    assert!(std::error::Error::source(&err).is_none());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn labels_are_drawn_with_the_bitmap_font() {
    let mut img = Image::filled(100, 20, [255, 255, 255]);
    assert_eq!(text_width("AB", 2), 22);
    draw_text(&mut img, 2, 2, 2, "Hi 0.9", [0, 0, 0]);
    let dark = img.rgba.chunks(4).filter(|p| p[0] == 0).count();
    assert!(dark > 40, "{dark}");
    // Lower case is drawn as capitals.
    let mut a = Image::filled(20, 10, [255; 3]);
    let mut b = a.clone();
    draw_text(&mut a, 0, 0, 1, "a", [0; 3]);
    draw_text(&mut b, 0, 0, 1, "A", [0; 3]);
    assert_eq!(a, b);
}

/// A UV sphere of `radius` at `centre`, wound counter-clockwise seen from
/// outside, with smooth normals and a colour that runs from `a` at the
/// bottom to `b` at the top.
fn sphere(mut o: Owned, centre: Vec3, radius: f32, a: Vec3, b: Vec3) -> Owned {
    let (rings, segments) = (24u32, 48u32);
    let base = o.positions.len() as u32;
    for i in 0..=rings {
        let theta = std::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..=segments {
            let phi = std::f32::consts::TAU * j as f32 / segments as f32;
            let n = Vec3::new(
                theta.sin() * phi.sin(),
                theta.cos(),
                theta.sin() * phi.cos(),
            );
            o.positions.push(centre + n * radius);
            o.normals.push(n);
            o.colors.push(a.lerp(b, 0.5 + 0.5 * n.y));
        }
    }
    let row = segments + 1;
    for i in 0..rings {
        for j in 0..segments {
            let (p, q) = (base + i * row + j, base + (i + 1) * row + j);
            o.triangles.push([p, q, q + 1]);
            o.triangles.push([p, q + 1, p + 1]);
        }
    }
    o
}

/// Golden images of the renderer alone: a lit sphere partly behind a square,
/// at one sample and at 3 x 3 (adaptive) samples per pixel, compared byte
/// for byte with `crates/render/tests/golden`. `RENDER_BLESS=1` rewrites
/// them (look at them before committing).
#[test]
fn golden_images() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let bless = std::env::var_os("RENDER_BLESS").is_some();
    let o = sphere(
        Owned::new(),
        Vec3::new(-1.1, 0.2, -0.8),
        1.4,
        Vec3::new(0.75, 0.45, 0.35),
        Vec3::new(0.95, 0.8, 0.65),
    );
    let one_sided = o.triangles.len();
    let o = o.square(1.0, 0.9, Vec3::new(0.2, 0.45, 0.8));
    let camera = Camera::orbit(Vec3::ZERO, 10.0, 20.0, 10.0, 40.0);
    let mut failures = Vec::new();
    for ss in [1, 3] {
        let mut options = Options::square(96);
        options.supersample = ss;
        let image = Renderer::new().render(&o.scene(one_sided), &camera, &options);
        let path = dir.join(format!("sphere-square-ss{ss}.png"));
        if bless {
            std::fs::create_dir_all(&dir).unwrap();
            image.save_png(&path).unwrap();
            continue;
        }
        let want = Image::load_png(&path).unwrap();
        if want != image {
            let out = std::env::temp_dir().join(format!("render-sphere-square-ss{ss}.png"));
            image.save_png(&out).unwrap();
            failures.push(format!(
                "{} differs (new render at {})",
                path.display(),
                out.display()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{failures:#?}\nIf intended: RENDER_BLESS=1 cargo test -p fuzzyface-render golden"
    );
}
