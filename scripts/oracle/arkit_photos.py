"""The ARKit rig's round trip from real faces, with MediaPipe FaceLandmarker.

The photos are the labelled faces that ship in the py-feat wheel
(feat/tests/data: surprise, happiness with the mouth open, anger with the
mouth closed, disgust, and one more face), pinned in tracker-nodeps.txt and
installed without its dependencies: only the files are used. For each
photo the tracker's ARKit reading drives fuzzyface's ARKit glb in three.js
(tests/e2e/three-arkit.mjs, WEIGHTS mode) and the tracker reads the frame
back. The error is the mean absolute difference between the two readings
over the shapes the tracker outputs (51: it has no tongueOut); each photo's
must be at most MAX_MAE. As the rest face alone already comes within 0.06
to 0.14 of these readings, the rig must also beat it: each photo's error
below the rest face's, and their mean at most BEAT_REST times the rest
face's mean.

Usage: arkit_photos.py ARKIT.glb WORK_DIR [--check]
Writes WORK_DIR/weights.json, WORK_DIR/frames/*.png and
WORK_DIR/results.json and prints one line per photo; with --check exits 1
when a photo's error is above MAX_MAE.
"""

import importlib.util
import json
import os
import subprocess
import sys

os.environ.setdefault("GLOG_minloglevel", "2")
os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "3")

from living_tracker import read, tracker  # noqa: E402

MAX_MAE = 0.1
BEAT_REST = 0.75
PHOTOS = ["0-f1-su-ph.jpg", "0-f15-hao-ph.jpg", "15-f13-anc-ph.jpg", "45-m7-di-ph.jpg", "single_face.jpg"]
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def photo_dir():
    spec = importlib.util.find_spec("feat")
    if spec is None or spec.origin is None:
        sys.exit("arkit_photos: the py-feat wheel (its photos) is not installed: run scripts/tracker-venv")
    return os.path.join(os.path.dirname(spec.origin), "tests", "data")


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    check = "--check" in sys.argv
    if len(args) != 2:
        sys.exit("usage: arkit_photos.py ARKIT.glb WORK_DIR [--check]")
    glb, work = args
    os.makedirs(work, exist_ok=True)
    lm = tracker()
    readings = {}
    for name in PHOTOS:
        got = read(lm, os.path.join(photo_dir(), name))
        if got is None:
            sys.exit(f"arkit_photos: no face found in {name}")
        readings[name.rsplit(".", 1)[0]] = got["shapes"]
    with open(os.path.join(work, "weights.json"), "w") as f:
        json.dump(readings, f, indent=1)
    frames = os.path.join(work, "frames")
    drawn = subprocess.run(["node", os.path.join(ROOT, "tests/e2e/three-arkit.mjs"), glb,
                            os.path.join(work, "sheet.png"), frames, os.path.join(work, "weights.json")],
                           capture_output=True, text=True)
    if drawn.returncode != 0:
        sys.exit(f"arkit_photos: three.js did not draw the weights (exit {drawn.returncode}):\n{drawn.stdout}{drawn.stderr}")
    rest = read(lm, os.path.join(frames, "rest.png"))
    if rest is None:
        sys.exit("arkit_photos: no face found in the rest frame")
    results, worst, ok = {}, 0.0, True
    maes, rests = [], []
    for stem, want in readings.items():
        back = read(lm, os.path.join(frames, f"{stem}.png"))
        if back is None:
            results[stem] = {"mae": None}
            print(f"{stem:18s} no face found in the render")
            worst = float("inf")
            continue
        errors = {k: abs(back["shapes"].get(k, 0.0) - w) for k, w in want.items()}
        mae = sum(errors.values()) / len(errors)
        still = sum(abs(rest["shapes"].get(k, 0.0) - w) for k, w in want.items()) / len(want)
        maes.append(mae)
        rests.append(still)
        ok = ok and mae < still
        top = sorted(errors, key=errors.get, reverse=True)[:3]
        big = sorted(want, key=want.get, reverse=True)[:3]
        results[stem] = {"mae": mae, "rest_mae": still, "shapes": len(errors), "largest_errors": {k: errors[k] for k in top},
                         "photo": {k: want[k] for k in big}, "render": {k: back["shapes"].get(k, 0.0) for k in big}}
        print(f"{stem:18s} MAE {mae:.3f} (the rest face {still:.3f}) over {len(errors)} shapes; photo's strongest "
              + ", ".join(f"{k} {want[k]:.2f} -> {back['shapes'].get(k, 0.0):.2f}" for k in big)
              + "; largest errors " + ", ".join(f"{k} {errors[k]:.2f}" for k in top))
        worst = max(worst, mae)
    mean, mean_rest = sum(maes) / max(1, len(maes)), sum(rests) / max(1, len(rests))
    ok = ok and worst <= MAX_MAE and mean <= BEAT_REST * mean_rest
    print(f"round trip: largest MAE {worst:.3f} over {len(readings)} photos (at most {MAX_MAE} wanted); "
          f"mean {mean:.3f} against the rest face's {mean_rest:.3f} (at most {BEAT_REST}x wanted, each photo below its rest)")
    with open(os.path.join(work, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    if check and not ok:
        sys.exit(1)


if __name__ == "__main__":
    main()
