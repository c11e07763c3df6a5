use face::shape::*;
fn main() {
    for y in [-1.6f32, -1.2, -0.8, -0.4, 0.0, 0.4, 0.8, 1.2, 1.6, 2.0] {
        let mut line = format!("y {y:5.1}:");
        for x in [1.2f32, 1.6, 2.0, 2.4, 3.1, 3.8, 4.2, 4.6, 5.0] {
            let z = front_surface(x, y).unwrap();
            let e = eye_centre(1.0);
            let r = EYE_RADIUS + LID_GAP;
            let d2 = (x - e.x).powi(2) + (y - e.y).powi(2);
            let zl = if d2 < r * r {
                e.z + (r * r - d2).sqrt()
            } else {
                f32::NAN
            };
            line += &format!(" {z:5.2}/{zl:5.2}");
        }
        println!("{line}");
    }
}
