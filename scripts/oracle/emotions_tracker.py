"""Reads the emotions beyond the six back with MediaPipe FaceLandmarker.

fuzzyface renders the rest face and each checked declared emotion at full intensity
(`render --emotion NAME=1`); the tracker reads each against rest. By
its blendshapes and landmarks:

- pain shows brow lowering (browDown, or the brows at least BROW_IOD of
  the inter-ocular distance lower over the eye corners than at rest)
  together with lid tightening (eyeSquint) or cheek raise (cheekSquint);
- contempt shows one mouth corner higher than the other: the two corners'
  heights (landmarks 61 and 291) differ by at least CORNER_IOD of the
  inter-ocular distance more than at rest, and the tracker's smile is
  one-sided (mouthSmile of one side at least SIDED times the other's);
- amusement shows a smile (mouthSmile) together with cheek raise
  (eyeSquint or cheekSquint) and the jaw open (jawOpen).

Usage: emotions_tracker.py FUZZYFACE DIR [--check]
Writes DIR/results.json and prints a report; with --check exits 1 when a
criterion fails.
"""

import json
import os
import subprocess
import sys

os.environ.setdefault("GLOG_minloglevel", "2")
os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "3")

import mediapipe as mp  # noqa: E402

from living_tracker import tracker  # noqa: E402

MIN = 0.05
SMILE = 0.2
JAW = 0.1
CORNER_IOD = 0.02
BROW_IOD = 0.03
SIDED = 2.0


def read(lm, path):
    result = lm.detect(mp.Image.create_from_file(path))
    if not result.face_landmarks:
        sys.exit(f"emotions_tracker: no face found in {path}")
    shapes = {c.category_name: c.score for c in result.face_blendshapes[0]}
    pts = result.face_landmarks[0]
    # The face's own left is the image's right: landmark 291 is its left
    # mouth corner, 61 its right; the eyes' outer corners 263 and 33.
    iod = abs(pts[263].x - pts[33].x)
    corners = (pts[291].y - pts[61].y) / iod  # > 0: the left corner lower
    # The brows' height over the eye corners (which the lids do not move).
    brow = sum(pts[i].y for i in (70, 63, 105, 66, 107, 300, 293, 334, 296, 336)) / 10
    eye = sum(pts[i].y for i in (33, 133, 263, 362)) / 4
    return shapes, corners, (eye - brow) / iod


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    check = "--check" in sys.argv
    if len(args) != 2:
        sys.exit("usage: emotions_tracker.py FUZZYFACE DIR [--check]")
    bin_, root = args
    os.makedirs(root, exist_ok=True)
    lm = tracker()

    def shot(name, flags):
        path = os.path.join(root, f"{name}.png")
        subprocess.run([bin_, "render", "--size", "384", "-o", path] + flags, check=True, stdout=subprocess.DEVNULL)
        return read(lm, path)

    rest, rest_corners, rest_brow = shot("rest", [])
    results, ok = {}, True

    def delta(shapes, *names):
        return sum(shapes[n] - rest[n] for n in names) / len(names)

    s, _, gap = shot("pain", ["--emotion", "pain=1"])
    brow, squint, cheek = delta(s, "browDownLeft", "browDownRight"), delta(s, "eyeSquintLeft", "eyeSquintRight"), delta(s, "cheekSquintLeft", "cheekSquintRight")
    lowered = rest_brow - gap
    passed = (brow >= MIN or lowered >= BROW_IOD) and max(squint, cheek) >= MIN
    results["pain"] = {"browDown": brow, "brow_lowered_iod": lowered, "eyeSquint": squint, "cheekSquint": cheek, "pass": passed}
    print(f"pain       browDown {brow:+.3f}, brows {lowered:+.3f} IOD lower over the eye corners, eyeSquint {squint:+.3f}, "
          f"cheekSquint {cheek:+.3f} (brow lowering, by browDown {MIN} or {BROW_IOD} IOD, with lid tightening or cheek raise "
          f"at least {MIN}): {'ok' if passed else 'FAIL'}")
    ok &= passed

    s, corners, _ = shot("contempt", ["--emotion", "contempt=1"])
    left, right = delta(s, "mouthSmileLeft"), delta(s, "mouthSmileRight")
    lift = rest_corners - corners  # > 0: the left corner rose relative to the right
    sided = max(left, right) >= SIDED * max(min(left, right), 1e-3) and max(left, right) >= MIN
    passed = abs(lift) >= CORNER_IOD and sided
    results["contempt"] = {"smileLeft": left, "smileRight": right, "corner_lift_iod": lift, "pass": passed}
    print(f"contempt   mouth corners {lift:+.3f} IOD apart (left over right, rest subtracted), "
          f"mouthSmile left {left:+.3f} right {right:+.3f} (one corner higher by {CORNER_IOD} IOD, "
          f"a one-sided smile): {'ok' if passed else 'FAIL'}")
    ok &= passed

    s, _, _ = shot("amusement", ["--emotion", "amusement=1"])
    smile = delta(s, "mouthSmileLeft", "mouthSmileRight")
    raise_ = max(delta(s, "eyeSquintLeft", "eyeSquintRight"), delta(s, "cheekSquintLeft", "cheekSquintRight"))
    jaw = delta(s, "jawOpen")
    passed = smile >= SMILE and raise_ >= MIN and jaw >= JAW
    results["amusement"] = {"mouthSmile": smile, "cheekRaise": raise_, "jawOpen": jaw, "pass": passed}
    print(f"amusement  mouthSmile {smile:+.3f}, cheek raise {raise_:+.3f}, jawOpen {jaw:+.3f} "
          f"(at least {SMILE}, {MIN}, {JAW}): {'ok' if passed else 'FAIL'}")
    ok &= passed
    json.dump(results, open(os.path.join(root, "results.json"), "w"), indent=1)
    if check and not ok:
        sys.exit(1)


if __name__ == "__main__":
    main()
