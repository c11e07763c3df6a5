"""Evaluate exported FLL rule collections with pyfuzzylite (the reference).

Usage: python pyfuzzylite_eval.py FLL_DIR JOB.json OUT.json

JOB.json maps a collection stem (e.g. "blend-sadness-fear") to a list of
input rows (one value per input variable, in the file's order). OUT.json
maps the same stems to lists of output rows (one value per output variable,
in the file's order). Each collection is evaluated in one vectorised call.
"""

import json
import sys

import fuzzylite as fl
import numpy as np


def main() -> None:
    fll_dir, job_path, out_path = sys.argv[1:4]
    assert fl.__version__ == "8.0.6", f"expected pyfuzzylite 8.0.6, found {fl.__version__}"
    with open(job_path) as f:
        job = json.load(f)
    result = {}
    for stem, rows in job.items():
        with open(f"{fll_dir}/{stem}.fll") as f:
            engine = fl.FllImporter().from_string(f.read())
        x = np.array(rows, dtype=float).reshape(len(rows), len(engine.input_variables))
        for i, v in enumerate(engine.input_variables):
            v.value = x[:, i]
        engine.process()
        n = len(rows)
        # An output no rule concludes keeps a scalar (its default): broadcast it.
        y = np.column_stack(
            [np.broadcast_to(np.atleast_1d(v.value), (n,)) for v in engine.output_variables]
        )
        result[stem] = y.tolist()
    with open(out_path, "w") as f:
        json.dump(result, f)


if __name__ == "__main__":
    main()
