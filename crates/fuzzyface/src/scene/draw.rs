//! Rendering a posed face: camera presets and a reusable frame renderer.

use std::sync::Arc;

use crate::wire::viewer::{CameraJson, LightJson, LightingJson, ViewerSettings};
use clap::ValueEnum;
use face::{Face, Pose};
use glam::Vec3;
use render::{Background, Camera, Image, Options, Renderer, Scene};

/// Largest `size x supersample`: the renderer keeps 16 bytes per sample,
/// so this caps its buffers at 256 MiB.
pub const MAX_SAMPLES_PER_SIDE: u32 = 4096;

/// Render options of a face image; an error when `size x supersample` is
/// more than [`MAX_SAMPLES_PER_SIDE`].
pub fn options(size: u32, supersample: u32, transparent: bool) -> Result<Options, String> {
    if size * supersample > MAX_SAMPLES_PER_SIDE {
        return Err(format!(
            "size {size} x supersample {supersample} = {} samples per side is more than {MAX_SAMPLES_PER_SIDE}; lower the size or the supersampling",
            size * supersample
        ));
    }
    let mut o = Options::square(size);
    o.supersample = supersample;
    if transparent {
        o.background = Background::Transparent;
    }
    Ok(o)
}

/// Camera presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum View {
    /// Straight on, at eye height.
    Front,
    /// Turned 35 degrees toward the subject's left, slightly from above.
    ThreeQuarter,
}

impl View {
    pub fn id(self) -> &'static str {
        match self {
            View::Front => "front",
            View::ThreeQuarter => "three-quarter",
        }
    }

    /// Where the camera orbits: the one place the framing of renders,
    /// benchmarks and the browser viewer is defined.
    pub fn orbit(self) -> Orbit {
        let (yaw, pitch) = match self {
            View::Front => (0.0, 2.0),
            View::ThreeQuarter => (35.0, 6.0),
        };
        Orbit {
            target: Vec3::new(0.0, -1.6, 2.0),
            distance: 80.0,
            yaw,
            pitch,
            fov_y: 19.0,
        }
    }

    pub fn camera(self) -> Camera {
        let o = self.orbit();
        Camera::orbit(o.target, o.distance, o.yaw, o.pitch, o.fov_y)
    }
}

/// A camera orbiting `target` at `distance` (cm), turned `yaw` degrees
/// toward the subject's left and `pitch` degrees up, with a vertical field
/// of view of `fov_y` degrees (see [`render::Camera::orbit`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    pub target: Vec3,
    pub distance: f32,
    pub yaw: f32,
    pub pitch: f32,
    pub fov_y: f32,
}

/// The front view's orbit and the renderer's default lighting, as JSON for
/// the browser viewer, which draws with them.
pub fn viewer_settings() -> ViewerSettings {
    let o = View::Front.orbit();
    let l = render::Lighting::default();
    let v = |v: Vec3| [v.x, v.y, v.z].map(f64::from);
    ViewerSettings {
        camera: CameraJson {
            target: v(o.target),
            distance: o.distance.into(),
            yaw: o.yaw.into(),
            pitch: o.pitch.into(),
            fov_y: o.fov_y.into(),
        },
        lighting: LightingJson {
            key: LightJson {
                direction: v(l.key.direction),
                color: v(l.key.color),
            },
            fill: LightJson {
                direction: v(l.fill.direction),
                color: v(l.fill.color),
            },
            ambient: v(l.ambient),
            specular: l.specular.into(),
            shininess: l.shininess,
        },
    }
}

/// Poses and renders the face; keeps its buffers between frames.
pub struct FaceRenderer {
    face: Arc<Face>,
    renderer: Renderer,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    colors: Vec<Vec3>,
}

impl Default for FaceRenderer {
    fn default() -> Self {
        FaceRenderer::new(Arc::new(super::cache::face()))
    }
}

impl FaceRenderer {
    pub fn new(face: Arc<Face>) -> FaceRenderer {
        FaceRenderer {
            face,
            renderer: Renderer::new(),
            positions: Vec::new(),
            normals: Vec::new(),
            colors: Vec::new(),
        }
    }

    /// Renders the face posed by `pose`.
    pub fn render(&mut self, pose: &Pose, view: View, options: &Options) -> Image {
        self.pose(pose);
        let mut image = Image::new(options.width, options.height);
        self.draw_into(&view.camera(), options, &mut image);
        image
    }

    /// Poses the face: positions, normals and wrinkle colours, kept for
    /// [`FaceRenderer::draw_into`].
    pub fn pose(&mut self, pose: &Pose) {
        self.face.deform_into(pose, &mut self.positions);
        self.face
            .normals_into(pose, &self.positions, &mut self.normals);
        self.face.shade_into(pose, &mut self.colors);
    }

    /// Shows the mesh at `positions` (one per vertex, cm; an ARKit rig's
    /// pose, say): normals from those positions, the rest colours. Kept
    /// for [`FaceRenderer::draw_into`] like a pose.
    pub fn show_positions(&mut self, positions: &[Vec3]) {
        self.positions.clear();
        self.positions.extend_from_slice(positions);
        face::vertex_normals(
            &self.positions,
            &self.face.mesh().triangles,
            &mut self.normals,
        );
        self.face.shade_into(&Pose::NEUTRAL, &mut self.colors);
    }

    /// Renders the last pose (the rest face before any) into `image`.
    pub fn draw_into(&mut self, camera: &Camera, options: &Options, image: &mut Image) {
        self.draw_timed(camera, options, image, std::time::Instant::now);
    }

    /// [`FaceRenderer::draw_into`], returning the seconds spent in the
    /// renderer's visibility and shading passes.
    pub fn draw_timed(
        &mut self,
        camera: &Camera,
        options: &Options,
        image: &mut Image,
        now: impl Fn() -> std::time::Instant,
    ) -> (f64, f64) {
        if self.positions.is_empty() {
            self.pose(&Pose::NEUTRAL);
        }
        let mesh = self.face.mesh();
        let scene = Scene {
            positions: &self.positions,
            normals: &self.normals,
            colors: &self.colors,
            triangles: &mesh.triangles,
            one_sided: mesh.one_sided,
        };
        self.renderer
            .render_timed(&scene, camera, options, image, now)
    }
}
