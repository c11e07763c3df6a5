from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import fll as fll

__version__: str
EMOTIONS: tuple[str, ...]
_Path = Union[str, PathLike[str]]

class FuzzyfaceError(ValueError):
    """A bad input to fuzzyface: the message names it and what would be valid."""

def emotion_names() -> List[str]:
    """Every emotion's name, in an ESV array's column order: the six, then the declared."""

def output_names(output: str = "fmcv") -> List[str]:
    """The column names of `fmcv_batch`'s answer for `output` (fmcv, au or arkit)."""

def fmcv(
    esv: Mapping[str, float],
    *,
    output: str = "fmcv",
    strict_paper: bool = False,
    rules: Optional[_Path] = None,
    style: Optional[_Path] = None,
) -> Dict[str, Any]:
    """The face for one ESV, as `fuzzyface fmcv --json` prints it."""

def fmcv_batch(
    esv: npt.ArrayLike,
    *,
    output: str = "fmcv",
    strict_paper: bool = False,
    rules: Optional[_Path] = None,
    style: Optional[_Path] = None,
) -> npt.NDArray[np.float64]:
    """(N, 6) or (N, 11) ESVs to (N, 18) FMCVs, (N, 18) AUs or (N, 52) ARKit weights."""

def explain(
    esv: Mapping[str, float],
    *,
    muscles: Optional[Union[str, Sequence[str]]] = None,
    all: bool = False,
    strict_paper: bool = False,
    rules: Optional[_Path] = None,
    style: Optional[_Path] = None,
) -> Dict[str, Any]:
    """Why `esv` gives its FMCV: the structure `fuzzyface explain --json` prints."""

def render(
    esv: Optional[Mapping[str, float]] = None,
    fmcv: Optional[Mapping[str, float]] = None,
    *,
    size: int = 512,
    view: str = "front",
    supersample: int = 3,
    transparent: bool = False,
    strict_paper: bool = False,
    rules: Optional[_Path] = None,
    style: Optional[_Path] = None,
) -> npt.NDArray[np.uint8]:
    """The face as `fuzzyface render` draws it: (size, size, 3) uint8, or (size, size, 4) transparent."""
