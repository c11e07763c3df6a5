//! Renders the neutral face from several directions into one sheet, to look
//! at the whole head: `cargo run --release -p fuzzyface --example turn -- OUT.png`
use face::Pose;
use fuzzyface::scene::draw::FaceRenderer;
use glam::Vec3;
use render::{Camera, Image, Options};

fn main() {
    let out = std::env::args().nth(1).unwrap_or_else(|| "turn.png".into());
    let mut r = FaceRenderer::default();
    r.pose(&Pose::NEUTRAL);
    let yaws = [0.0, 45.0, 90.0, 135.0, 180.0];
    let size = 320;
    let mut sheet = Image::filled(size * yaws.len() as u32, size, [255, 255, 255]);
    let mut img = Image::new(size, size);
    for (k, yaw) in yaws.iter().enumerate() {
        let cam = Camera::orbit(Vec3::new(0.0, -3.0, 0.0), 95.0, *yaw, 8.0, 19.0);
        r.draw_into(&cam, &Options::square(size), &mut img);
        sheet.draw(&img, (k as u32 * size) as i64, 0);
    }
    sheet
        .save_png(std::path::Path::new(&out))
        .expect("writes the sheet");
}
