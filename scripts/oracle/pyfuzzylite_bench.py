"""Time pyfuzzylite on exported fuzzyface rule collections.

Usage: python pyfuzzylite_bench.py FLL_DIR RESOLUTION

Prints evaluations per second for one single-emotion and one blend
collection, per call (scalar inputs) and vectorised (numpy arrays).
"""

import sys
import time

import fuzzylite as fl
import numpy as np


def rate(engine, n_inputs, batch, repeats):
    rng = np.random.default_rng(1)
    x = rng.uniform(0.1, 1.0, size=(batch, n_inputs))
    start = time.perf_counter()
    for _ in range(repeats):
        for i, v in enumerate(engine.input_variables):
            v.value = x[:, i] if batch > 1 else float(x[0, i])
        engine.process()
    return batch * repeats / (time.perf_counter() - start)


def main():
    fll_dir, n = sys.argv[1], sys.argv[2]
    for stem, k in [("single-sadness", 1), ("blend-sadness-fear", 2)]:
        with open(f"{fll_dir}/{stem}.fll") as f:
            engine = fl.FllImporter().from_string(f.read())
        per_call = rate(engine, k, 1, 30)
        vector = rate(engine, k, 2000, 3)
        print(f"pyfuzzylite Centroid {n:>5} {stem:20} {per_call:10,.0f}/s per call {vector:12,.0f}/s vectorised")


main()
