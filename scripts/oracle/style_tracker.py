"""A style learned from a face tracker's readings of rendered faces.

The end-to-end check of `fuzzyface style fit` with ARKit examples:

1. fuzzyface renders ESVS (seeded: one or two emotions) under a hidden
   style (HIDDEN below, written to DIR/hidden.toml), and the rest face;
2. MediaPipe's FaceLandmarker reads each render; the example is the ESV
   with the tracker's ARKit weights less the rest face's (at least 0),
   over the shapes it reads (not UNREADABLE);
3. the same ESVs rendered under `paper` and read give the tracker's scale
   per shape on fuzzyface's face (`style fit --calibration`);
4. `fuzzyface style fit` learns a style from the examples (a quarter held
   out), calibrated;
5. the ESVs are rendered under the fitted style and read again.

Passes when the fitted style's renders read like the hidden style's: the
mean absolute difference of the readings, over the shapes read and the
ESVs, at most MAX_MAE, and below the paper style's.

Usage: style_tracker.py FUZZYFACE DIR [--check]
Writes DIR/results.json and prints a report.
"""

import json
import os
import random
import subprocess
import sys

os.environ.setdefault("GLOG_minloglevel", "2")
os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "3")

from living_tracker import UNREADABLE, read, tracker  # noqa: E402

MAX_MAE = 0.05
COUNT = 100
SIZE = "320"
EMOTIONS = ["sadness", "happiness", "anger", "fear", "disgust", "surprise"]
HIDDEN = """# The hidden style: strong happiness and surprise, damped anger, a
# wider jaw and brows, a capped smile.
name = "hidden"
[emotion.happiness]
gain = 1.6
gamma = 0.7
[emotion.anger]
gain = 0.6
gamma = 1.4
[emotion.surprise]
gain = 1.5
[emotion.sadness]
gain = 1.4
[muscle.jaw]
gain = 1.8
[muscle.frontalis_medialis]
gain = 1.5
[muscle.zygomatic_major]
ceiling = 0.5
"""


def esvs(n, seed):
    rng = random.Random(seed)
    out = []
    for k in range(n):
        a = rng.randrange(6)
        e = {EMOTIONS[a]: round(0.3 + 0.7 * rng.random(), 3)}
        if k % 2:
            b = (a + 1 + rng.randrange(5)) % 6
            e[EMOTIONS[b]] = round(0.2 + 0.6 * rng.random(), 3)
        out.append(e)
    return out


def render(bin_, esv, style, path):
    args = [bin_, "render", "--size", SIZE, "-o", path]
    for k, v in esv.items():
        args += [f"--{k}", str(v)]
    if style:
        args += ["--style", style]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)


def readings(lm, paths, rest):
    out = []
    for p in paths:
        got = read(lm, p)
        if got is None:
            sys.exit(f"style_tracker: no face found in {p}")
        out.append({k: max(0.0, v - rest.get(k, 0.0)) for k, v in got["shapes"].items()
                    if k not in UNREADABLE})
    return out


def mae(a, b):
    total, n = 0.0, 0
    for x, y in zip(a, b):
        for k in x:
            total += abs(x[k] - y[k])
            n += 1
    return total / n


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    check = "--check" in sys.argv
    if len(args) != 2:
        sys.exit("usage: style_tracker.py FUZZYFACE DIR [--check]")
    bin_, root = args
    os.makedirs(root, exist_ok=True)
    hidden = os.path.join(root, "hidden.toml")
    with open(hidden, "w") as f:
        f.write(HIDDEN)
    faces = esvs(COUNT, 7)
    lm = tracker()
    render(bin_, {}, None, os.path.join(root, "rest.png"))
    rest = read(lm, os.path.join(root, "rest.png"))["shapes"]

    def set_of(style, tag):
        paths = [os.path.join(root, f"{tag}-{k:02}.png") for k in range(len(faces))]
        for e, p in zip(faces, paths):
            render(bin_, e, style, p)
        return readings(lm, paths, rest)

    shown = set_of(hidden, "hidden")
    paper = set_of(None, "paper")

    def write(name, rows):
        path = os.path.join(root, name)
        with open(path, "w") as f:
            for e, r in zip(faces, rows):
                f.write(json.dumps({"esv": e, "arkit": r}) + "\n")
        return path
    examples = write("examples.jsonl", shown)
    # The tracker's scale on fuzzyface's own face, from the paper renders.
    calibration = write("calibration.jsonl", paper)
    fitted = os.path.join(root, "fitted.toml")
    fit = subprocess.run([bin_, "style", "fit", examples, "-o", fitted, "--holdout", "0.25",
                          "--calibration", calibration],
                         check=True, capture_output=True, text=True).stdout
    print(fit, end="")
    again = set_of(fitted, "fitted")
    m_fit, m_paper = mae(shown, again), mae(shown, paper)
    ok = m_fit <= MAX_MAE and m_fit < m_paper
    print(f"tracker readings of the fitted style's renders against the hidden style's: MAE {m_fit:.4f} "
          f"(the paper style's: {m_paper:.4f}; at most {MAX_MAE} and below the paper's wanted) "
          f"over {len(faces)} faces and {len(shown[0])} shapes: {'ok' if ok else 'FAIL'}")
    json.dump({"fitted": m_fit, "paper": m_paper, "faces": len(faces), "fit": fit},
              open(os.path.join(root, "results.json"), "w"), indent=1)
    if check and not ok:
        sys.exit(1)


if __name__ == "__main__":
    main()
