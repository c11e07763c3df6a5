"""Time pyfuzzylite 8.0.6 on each of its own example engines.

Usage: python pyfuzzylite_examples_bench.py SECONDS [DIR]

For every examples/**/*.fll with an .fld (or every *.fll in DIR, with its
.fld beside it), evaluates the .fld's input rows one call at a time (as
fuzzyface fll bench does) for about SECONDS, and prints `name
evaluations/s`, one line per engine.
"""

import glob
import os
import sys
import time

import fuzzylite as fl


def main():
    seconds = float(sys.argv[1])
    base = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(fl.__file__), "examples")
    for path in sorted(glob.glob(os.path.join(base, "**", "*.fll"), recursive=True)):
        engine = fl.FllImporter().from_string(open(path).read())
        n = len(engine.input_variables)
        rows = []
        with open(path[:-4] + ".fld") as f:
            for line in f.readlines()[1:]:
                if line.strip() and not line.startswith("#"):
                    rows.append([float(w) for w in line.split()[:n]])
        done, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds:
            row = rows[done % len(rows)]
            for v, x in zip(engine.input_variables, row):
                v.value = x
            engine.process()
            done += 1
        rate = done / (time.perf_counter() - start)
        print(f"{os.path.relpath(path, base)} {rate:.1f}")


main()
