use std::io::Write;
use std::path::Path;

/// An 8-bit RGBA image, rows top to bottom, straight (not premultiplied)
/// alpha.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

/// Writing or reading a PNG failed. The message holds the cause (there is
/// no separate `source`, so a chain of errors prints it once).
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    #[error("cannot write {path}: {error}")]
    Io { path: String, error: std::io::Error },
    #[error("cannot encode PNG: {0}")]
    Encode(String),
    #[error("cannot decode PNG {path}: {message}")]
    Decode { path: String, message: String },
}

impl From<png::EncodingError> for PngError {
    fn from(e: png::EncodingError) -> PngError {
        PngError::Encode(e.to_string())
    }
}

impl Image {
    /// A transparent image.
    pub fn new(width: u32, height: u32) -> Image {
        Image {
            width,
            height,
            rgba: vec![0; width as usize * height as usize * 4],
        }
    }

    /// An opaque image of one colour.
    pub fn filled(width: u32, height: u32, rgb: [u8; 3]) -> Image {
        let mut img = Image::new(width, height);
        for px in img.rgba.chunks_exact_mut(4) {
            px.copy_from_slice(&[rgb[0], rgb[1], rgb[2], 255]);
        }
        img
    }

    pub(crate) fn resize(&mut self, width: u32, height: u32) {
        self.width = width;
        self.height = height;
        self.rgba.resize(width as usize * height as usize * 4, 0);
    }

    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let o = (y as usize * self.width as usize + x as usize) * 4;
        [
            self.rgba[o],
            self.rgba[o + 1],
            self.rgba[o + 2],
            self.rgba[o + 3],
        ]
    }

    /// Draws `src` with its top-left corner at `(x, y)`, alpha-blended.
    pub fn draw(&mut self, src: &Image, x: i64, y: i64) {
        for sy in 0..src.height as i64 {
            let ty = y + sy;
            if ty < 0 || ty >= self.height as i64 {
                continue;
            }
            for sx in 0..src.width as i64 {
                let tx = x + sx;
                if tx < 0 || tx >= self.width as i64 {
                    continue;
                }
                let s = src.pixel(sx as u32, sy as u32);
                let o = (ty as usize * self.width as usize + tx as usize) * 4;
                let a = s[3] as u32;
                for (k, &c) in s.iter().take(3).enumerate() {
                    let d = self.rgba[o + k] as u32;
                    self.rgba[o + k] = ((c as u32 * a + d * (255 - a) + 127) / 255) as u8;
                }
                let da = self.rgba[o + 3] as u32;
                self.rgba[o + 3] = (a + da * (255 - a) / 255) as u8;
            }
        }
    }

    /// Fills a rectangle with an opaque colour.
    pub fn fill_rect(&mut self, x: u32, y: u32, w: u32, h: u32, rgb: [u8; 3]) {
        for yy in y..(y + h).min(self.height) {
            for xx in x..(x + w).min(self.width) {
                let o = (yy as usize * self.width as usize + xx as usize) * 4;
                self.rgba[o..o + 4].copy_from_slice(&[rgb[0], rgb[1], rgb[2], 255]);
            }
        }
    }

    /// PNG bytes (RGBA, 8 bit).
    pub fn encode_png(&self) -> Result<Vec<u8>, PngError> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.width, self.height);
            enc.set_color(png::ColorType::Rgba);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc.write_header()?;
            w.write_image_data(&self.rgba)?;
        }
        Ok(out)
    }

    /// Writes a PNG file.
    pub fn save_png(&self, path: &Path) -> Result<(), PngError> {
        let bytes = self.encode_png()?;
        let io = |error| PngError::Io {
            path: path.display().to_string(),
            error,
        };
        let mut f = std::fs::File::create(path).map_err(io)?;
        f.write_all(&bytes).map_err(io)
    }

    /// Reads an 8-bit RGBA or RGB PNG file.
    pub fn load_png(path: &Path) -> Result<Image, PngError> {
        let err = |message: String| PngError::Decode {
            path: path.display().to_string(),
            message,
        };
        let file = std::fs::File::open(path).map_err(|e| err(e.to_string()))?;
        let decoder = png::Decoder::new(std::io::BufReader::new(file));
        let mut reader = decoder.read_info().map_err(|e| err(e.to_string()))?;
        let size = reader
            .output_buffer_size()
            .ok_or_else(|| err("image too large".into()))?;
        let mut buf = vec![0; size];
        let info = reader
            .next_frame(&mut buf)
            .map_err(|e| err(e.to_string()))?;
        if info.bit_depth != png::BitDepth::Eight {
            return Err(err(format!("bit depth {:?}, expected 8", info.bit_depth)));
        }
        let rgba = match info.color_type {
            png::ColorType::Rgba => buf[..info.buffer_size()].to_vec(),
            png::ColorType::Rgb => buf[..info.buffer_size()]
                .chunks_exact(3)
                .flat_map(|c| [c[0], c[1], c[2], 255])
                .collect(),
            other => return Err(err(format!("colour type {other:?}, expected RGB or RGBA"))),
        };
        Ok(Image {
            width: info.width,
            height: info.height,
            rgba,
        })
    }
}
