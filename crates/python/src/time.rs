//! Faces over time: `Timeline.from_file` and `animate`, each frame what
//! `fuzzyface animate` draws and its `--fmcv-out` line.

use std::path::PathBuf;

use numpy::PyArray3;
use pyo3::{pyclass, pyfunction, pymethods, Bound, Py, PyRef, PyRefMut, PyResult, Python};

use crate::error;
use crate::systems::system;

/// A timeline (TOML) or a BML block (`.xml`), checked when read.
#[pyclass(module = "fuzzyface", frozen)]
pub(crate) struct Timeline {
    path: PathBuf,
    duration: f64,
}

#[pymethods]
impl Timeline {
    /// Reads a timeline file (TOML) or a BML block (`.xml`); an error
    /// names the file, line and column.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Timeline> {
        let duration = if fuzzyface::params::flags::is_bml(&path) {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| error(format!("{}: cannot read: {e}", path.display())))?;
            let name = path.display().to_string();
            let block =
                expression::bml::Block::parse(&text, &name).map_err(|e| error(e.to_string()))?;
            let schedule = block.schedule().map_err(|e| error(e.to_string()))?;
            let set = expression::EmotionSet::built_in();
            block
                .realize_with(&schedule, &set.names())
                .map_err(|e| error(e.to_string()))?;
            schedule.end
        } else {
            expression::Timeline::load_with(&path, &expression::EmotionSet::built_in().names())
                .map_err(|e| error(e.to_string()))?
                .duration
        };
        Ok(Timeline { path, duration })
    }

    /// Its length in seconds.
    #[getter]
    fn duration(&self) -> f64 {
        self.duration
    }

    /// The file it was read from.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "Timeline({:?}, duration={})",
            self.path.display().to_string(),
            self.duration
        )
    }
}

/// The frames of an animation, rendered one by one as they are asked for.
#[pyclass(module = "fuzzyface")]
pub(crate) struct Animation {
    states: Vec<fuzzyface::scene::frames::FrameState>,
    next: usize,
    view: fuzzyface::scene::draw::View,
    options: render::Options,
    renderer: Option<fuzzyface::scene::draw::FaceRenderer>,
    sel: fuzzyface::wire::Outputs,
}

/// Every frame of `timeline` at `fps`, as `fuzzyface animate` makes them:
/// the states are computed at once (cheap), the images as they are taken.
#[pyfunction]
#[pyo3(signature = (timeline, fps = 25, size = 256, view = "front", supersample = 2, still = false, output = "fmcv", strict_paper = false, rules = None, style = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn animate(
    py: Python<'_>,
    timeline: &Bound<'_, Timeline>,
    fps: u32,
    size: u32,
    view: &str,
    supersample: u32,
    still: bool,
    output: &str,
    strict_paper: bool,
    rules: Option<PathBuf>,
    style: Option<String>,
) -> PyResult<Animation> {
    fuzzyface::params::fps(&fps.to_string()).map_err(|e| error(format!("fps: {e}")))?;
    let (view, options) = crate::faces::drawing(view, size, supersample, false)?;
    let sel = crate::faces::outputs(output)?;
    let system = system(strict_paper, rules.as_deref(), style.as_deref())?;
    let live = if still {
        expression::Liveliness::STILL
    } else {
        expression::Liveliness::default()
    };
    let path = timeline.get().path.clone();
    let states = py
        .detach(|| {
            fuzzyface::params::flags::timeline_states(
                &path,
                fps,
                &system,
                None,
                &Default::default(),
                live,
            )
        })
        .map_err(|e| error(format!("{e:#}")))?;
    Ok(Animation {
        states,
        next: 0,
        view,
        options,
        renderer: None,
        sel,
    })
}

#[pymethods]
impl Animation {
    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __len__(&self) -> usize {
        self.states.len()
    }

    /// The next frame: its time, its image (`(size, size, 3)` uint8) and
    /// the JSON of its `animate --fmcv-out` line.
    #[allow(clippy::type_complexity)]
    fn __next__(
        mut slf: PyRefMut<'_, Self>,
        py: Python<'_>,
    ) -> PyResult<Option<(f64, Py<PyArray3<u8>>, String)>> {
        let k = slf.next;
        let Some(s) = slf.states.get(k) else {
            return Ok(None);
        };
        let time = s.time;
        let line = fuzzyface::scene::frames::state_line(k, s, slf.sel);
        let pose = fuzzyface::scene::pose_of(s).with_motion(&s.motion);
        slf.next += 1;
        let (view, options) = (slf.view, slf.options);
        let renderer = slf
            .renderer
            .get_or_insert_with(fuzzyface::scene::draw::FaceRenderer::default);
        let img = py.detach(|| renderer.render(&pose, view, &options));
        let array = crate::faces::image_array(py, img, false)?;
        Ok(Some((time, array.unbind(), line)))
    }
}
