//! Rendering a posed face: camera presets and a reusable frame renderer.

use std::sync::Arc;

use clap::ValueEnum;
use face::{Activation, Face};
use glam::Vec3;
use render::{Camera, Image, Options, Renderer, Scene};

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

    pub fn camera(self) -> Camera {
        let target = Vec3::new(0.0, -1.6, 2.0);
        match self {
            View::Front => Camera::orbit(target, 80.0, 0.0, 2.0, 19.0),
            View::ThreeQuarter => Camera::orbit(target, 80.0, 35.0, 6.0, 19.0),
        }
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
        FaceRenderer::new(Arc::new(Face::new()))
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

    /// Renders the face posed by `activation`.
    pub fn render(&mut self, activation: &Activation, view: View, options: &Options) -> Image {
        self.face.deform_into(activation, &mut self.positions);
        let mesh = self.face.mesh();
        self.face
            .normals_into(activation, &self.positions, &mut self.normals);
        self.face.shade_into(activation, &mut self.colors);
        let scene = Scene {
            positions: &self.positions,
            normals: &self.normals,
            colors: &self.colors,
            triangles: &mesh.triangles,
            one_sided: mesh.one_sided,
        };
        self.renderer.render(&scene, &view.camera(), options)
    }
}
