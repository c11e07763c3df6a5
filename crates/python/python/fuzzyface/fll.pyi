from os import PathLike
from typing import List, Optional, Union

import numpy as np
import numpy.typing as npt

class Engine:
    def __init__(self, native: object) -> None: ...
    """A fuzzylite engine read from FLL."""

    @staticmethod
    def from_file(path: Union[str, PathLike[str]], *, defuzzifier: Optional[str] = None, tolerance: float = 0.0) -> "Engine":
        """Reads an FLL file; an error names its line and column."""
    @staticmethod
    def from_string(text: str, *, defuzzifier: Optional[str] = None, tolerance: float = 0.0) -> "Engine":
        """Reads FLL text; an error names `<string>` and its line and column."""
    @property
    def name(self) -> str: ...
    @property
    def input_names(self) -> List[str]: ...
    @property
    def output_names(self) -> List[str]: ...
    def evaluate(self, inputs: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """(N, inputs) rows to (N, outputs), in order; NaN where fuzzylite gives NaN.

        The GIL is released. Where no output is lock-previous and no Function
        term reads an output, the rows are split across threads (the same
        values as one row at a time)."""
