//! Renders the neutral face from several directions into one sheet, to look
//! at the whole head: `cargo run --release -p render --example turn -- OUT.png`
use face::{vertex_normals, Activation, Face};
use glam::Vec3;
use render::{Camera, Image, Options, Renderer, Scene};

fn main() {
    let out = std::env::args().nth(1).unwrap_or_else(|| "turn.png".into());
    let face = Face::new();
    let a = Activation::NEUTRAL;
    let positions = face.deform(&a);
    let colors = face.shade(&a);
    let mut normals = Vec::new();
    vertex_normals(&positions, &face.mesh().triangles, &mut normals);
    let scene = Scene {
        positions: &positions,
        normals: &normals,
        colors: &colors,
        triangles: &face.mesh().triangles,
        one_sided: face.mesh().one_sided,
    };
    let yaws = [0.0, 45.0, 90.0, 135.0, 180.0];
    let size = 320;
    let mut sheet = Image::filled(size * yaws.len() as u32, size, [255, 255, 255]);
    let mut r = Renderer::new();
    for (k, yaw) in yaws.iter().enumerate() {
        let cam = Camera::orbit(Vec3::new(0.0, -3.0, 0.0), 95.0, *yaw, 8.0, 19.0);
        let img = r.render(&scene, &cam, &Options::square(size));
        sheet.draw(&img, (k as u32 * size) as i64, 0);
    }
    sheet
        .save_png(std::path::Path::new(&out))
        .expect("writes the sheet");
}
