"""fuzzyface from Python: an agent's emotions as a face.

An emotion state vector (ESV) goes through the paper's mode selection and
fuzzy rules (Bui, Heylen, Poel and Nijholt, 2001) to a facial muscle
contraction vector (FMCV: 17 muscles and the jaw), which drives the
procedural face. Every function here is the command line's own
computation, so its answers equal ``fuzzyface fmcv --json``, ``explain
--json`` and ``render`` exactly.

    import fuzzyface
    face = fuzzyface.fmcv({"happiness": 0.8})      # mode, emotions, fmcv
    batch = fuzzyface.fmcv_batch(esvs)              # (N, 6) -> (N, 18)
    image = fuzzyface.render({"anger": 0.7})        # (512, 512, 3) uint8

Bad input raises :class:`FuzzyfaceError`, a :class:`ValueError`.
"""

import json as _json
import os as _os
from typing import NamedTuple as _NamedTuple

from . import fll
from ._native import FuzzyfaceError, Timeline, __version__
from . import _native

__all__ = [
    "FuzzyfaceError",
    "EMOTIONS",
    "emotion_names",
    "output_names",
    "fmcv",
    "fmcv_batch",
    "explain",
    "render",
    "Timeline",
    "Frame",
    "animate",
    "dataset",
    "fll",
    "__version__",
]

#: The six basic emotions, in the ESV's (and an ESV array's) column order.
EMOTIONS = ("sadness", "happiness", "anger", "fear", "disgust", "surprise")


def emotion_names():
    """Every emotion's name, in an ESV array's column order: the six, then
    the declared ones (pain, contempt, embarrassment, pride, amusement)."""
    return _native.emotion_names()


def output_names(output="fmcv"):
    """The column names of :func:`fmcv_batch`'s answer for ``output``."""
    return _native.output_names(output)


def _esv(esv):
    if esv is None:
        return {}
    if not isinstance(esv, dict):
        raise FuzzyfaceError(f"esv: expected a dict of emotion name to intensity, found {type(esv).__name__}")
    return esv


def fmcv(esv, *, output="fmcv", strict_paper=False, rules=None, style=None):
    """The face for one ESV, as ``fuzzyface fmcv --json`` prints it: a dict
    with ``mode``, ``emotions`` and, by ``output``, ``fmcv`` (the 18 values
    by muscle id), ``au`` (FACS action units), ``arkit`` (the 52 ARKit
    blendshapes) or all three; ``sides`` where the two sides differ.

    ``esv`` maps any declared emotion's name to an intensity in [0, 1].
    ``strict_paper`` is the paper's hard mode switch; ``rules`` a rule
    directory; ``style`` a style file or a built-in's name."""
    return _native.fmcv(_esv(esv), output, strict_paper, _path(rules), _path(style))


def fmcv_batch(esv, *, output="fmcv", strict_paper=False, rules=None, style=None):
    """Many ESVs at once: an ``(N, 6)`` array (columns :data:`EMOTIONS`), or
    ``(N, 11)`` with the declared emotions (:func:`emotion_names`), to an
    ``(N, 18)`` array of FMCVs (m1..m17, then the jaw), or with ``output``
    ``"au"`` or ``"arkit"`` the action units or the 52 ARKit weights
    (:func:`output_names`). The GIL is released and all cores work."""
    import numpy as np

    array = np.asarray(esv, dtype=np.float64)
    if array.ndim != 2:
        raise FuzzyfaceError(f"esv: expected a 2-dimensional array (N, 6), found {array.ndim} dimensions")
    return _native.fmcv_batch(array, output, strict_paper, _path(rules), _path(style))


def explain(esv, *, muscles=None, all=False, strict_paper=False, rules=None, style=None):
    """Why ``esv`` gives its FMCV, rule by rule: the structure ``fuzzyface
    explain --json`` prints (the mode selection, the collections mixed and,
    per muscle, every fired rule, the aggregated set and its centroid).
    ``muscles`` names the muscles to explain (default: every muscle not at
    rest); ``all`` lists the rules that did not fire too."""
    if isinstance(muscles, str):
        muscles = [muscles]
    return _json.loads(
        _native.explain_json(_esv(esv), muscles, all, strict_paper, _path(rules), _path(style))
    )


def render(esv=None, fmcv=None, *, size=512, view="front", supersample=3, transparent=False,
           strict_paper=False, rules=None, style=None, gaze=None, head=None, blink=None):
    """The face drawn as ``fuzzyface render`` draws it, as a NumPy array of
    ``uint8``: ``(size, size, 3)``, or ``(size, size, 4)`` with
    ``transparent``. Give ``esv`` (a dict, as for :func:`fmcv`) or ``fmcv``
    (a dict of muscle, ``NAME:left`` or ``NAME:right`` to contraction);
    neither draws the neutral face. ``view`` is ``front`` or
    ``three-quarter``; ``supersample`` 1 to 4 samples per axis. The living
    face's still pose, as ``render --gaze --head --blink``: ``gaze=(yaw,
    pitch)`` and ``head=(yaw, pitch, roll)`` in degrees (positive yaw
    toward the subject's left, positive pitch up), ``blink`` 0 open to 1
    closed."""
    return _native.render(
        None if esv is None else _esv(esv), fmcv, size, view, supersample, transparent,
        strict_paper, _path(rules), _path(style),
        None if gaze is None else tuple(map(float, gaze)),
        None if head is None else tuple(map(float, head)),
        None if blink is None else float(blink),
    )


class Frame(_NamedTuple):
    """One frame of :func:`animate`: its time in seconds, its image (a
    ``(size, size, 3)`` array of ``uint8``) and its values, the line
    ``fuzzyface animate --fmcv-out`` writes for it (``frame``, ``time``,
    ``mode``, ``emotions``, the felt and displayed ESV, ``speech``, the
    living face's ``state``, ``gaze``, ``blink``, ``head`` and ``breath``,
    and ``fmcv``, ``au`` or ``arkit`` by ``output``)."""

    time: float
    image: "object"
    values: dict


def animate(timeline, *, fps=25, size=256, view="front", supersample=2, still=False, output="fmcv",
            strict_paper=False, rules=None, style=None):
    """The frames of a timeline (a :class:`Timeline`, or a path to a TOML
    timeline or a BML block), as ``fuzzyface animate`` makes them, one
    :class:`Frame` at a time: each image is drawn when it is taken.
    ``still`` turns off the living face's own motion."""
    if isinstance(timeline, (str, _os.PathLike)):
        timeline = Timeline.from_file(str(timeline))
    frames = _native.animate(timeline, fps, size, view, supersample, still, output,
                             strict_paper, _path(rules), _path(style))
    for time, image, line in frames:
        yield Frame(time, image, _json.loads(line))


def dataset(count, seed, out, *, shard=(0, 1), size=256):
    """Writes shard ``shard = (I, K)`` of the data set of ``count`` labelled
    faces of ``seed`` into the directory ``out``, as ``fuzzyface dataset
    --count N --seed S --shard I/K --out DIR`` does (the same bytes): a
    WebDataset tar of ``NNNNNNNN.png`` and ``NNNNNNNN.json`` per sample and
    its manifest. Sample i depends on the seed and i alone. Returns the
    tar's path. The GIL is released and every core renders."""
    return str(_native.dataset(int(count), int(seed), str(out), tuple(shard), int(size)))


def _path(p):
    return None if p is None else str(p)
