"""Any fuzzylite engine, from FLL, evaluated by fuzzyface's engine (which
passes pyfuzzylite's own example suite):

    from fuzzyface import fll
    engine = fll.Engine.from_file("ObstacleAvoidance.fll")
    engine.input_names, engine.output_names
    engine.evaluate([[0.25], [0.75]])   # (N, inputs) -> (N, outputs)
"""

from . import _native

__all__ = ["Engine"]


class Engine:
    """A fuzzylite engine read from FLL (:meth:`from_file`,
    :meth:`from_string`). ``defuzzifier`` replaces every output's, as
    ``fll eval --defuzz`` does (``exact``, or fuzzylite's ``Centroid 1000``
    and the like); ``tolerance`` is the activation tolerance in [0, 1)."""

    __slots__ = ("_engine",)

    def __init__(self, native):
        if not isinstance(native, _native.Engine):
            raise TypeError("make an Engine with Engine.from_file or Engine.from_string")
        self._engine = native

    @classmethod
    def from_file(cls, path, *, defuzzifier=None, tolerance=0.0):
        """Reads an FLL file; an error names its line and column."""
        return cls(_native.Engine.from_file(str(path), defuzzifier=defuzzifier, tolerance=float(tolerance)))

    @classmethod
    def from_string(cls, text, *, defuzzifier=None, tolerance=0.0):
        """Reads FLL text; an error names ``<string>`` and its line and column."""
        return cls(_native.Engine.from_string(text, defuzzifier=defuzzifier, tolerance=float(tolerance)))

    @property
    def name(self):
        """The engine's name."""
        return self._engine.name

    @property
    def input_names(self):
        """The input variables' names, in the columns' order."""
        return self._engine.input_names

    @property
    def output_names(self):
        """The output variables' names, in the answer's columns' order."""
        return self._engine.output_names

    def evaluate(self, inputs):
        """Evaluates an ``(N, inputs)`` array (anything NumPy turns into
        one; a single row may be 1-dimensional) row by row in order, to an
        ``(N, outputs)`` array of ``float64``; NaN where fuzzylite gives
        NaN. The GIL is released."""
        import numpy as np

        array = np.asarray(inputs, dtype=np.float64)
        if array.ndim == 1:
            array = array.reshape(1, -1)
        if array.ndim != 2:
            raise _native.FuzzyfaceError(
                f"inputs: expected an array of shape (N, {len(self.input_names)}), found {array.ndim} dimensions")
        return self._engine.evaluate(array)

    def __repr__(self):
        return repr(self._engine)
