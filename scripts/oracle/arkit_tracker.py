"""Reads each sculpted ARKit target back with MediaPipe FaceLandmarker.

FRAMES_DIR holds three.js's frames of the ARKit glb (tests/e2e/three-arkit.mjs
writes them): rest.png and NAME.png for each of the 52 targets at weight 1.
The tracker outputs the same 52 names. For each target, the blendshape
whose score rose most from rest must be the target's own name, or one of
its group (GROUPS: shapes the tracker tells apart poorly, listed in
docs/src/rigs.md). The issue asks that at least MIN_READ of the 52 pass;
fewer do today, and the ones that do not are KNOWN_MISSES.

Usage: arkit_tracker.py FRAMES_DIR [--check]
Writes FRAMES_DIR/results.json and prints one line per target; with
--check exits 1 when a shape outside KNOWN_MISSES misses, or a known miss
passes (remove it from the list: the list stays exact, so the count only
rises). A shape's margin is its group's largest rise less the largest rise
outside it; --check looks past margins within NOISE of 0 (a renderer on
another CPU may draw a pixel differently), and the report marks them.
"""

import json
import os
import sys

os.environ.setdefault("GLOG_minloglevel", "2")
os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "3")

from living_tracker import read, tracker  # noqa: E402

MIN_READ = 45

# A margin this close to 0 (either way) does not fail --check.
NOISE = 0.02

# The shapes the tracker does not read as themselves today (2026-12-22,
# 37 of 52; docs/src/rigs.md says why for each).
KNOWN_MISSES = {
    "eyeBlinkLeft", "eyeBlinkRight", "browDownLeft", "jawForward", "jawLeft", "jawRight",
    "mouthFrownRight", "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft",
    "mouthUpperUpRight", "cheekPuff", "noseSneerLeft", "noseSneerRight", "tongueOut",
}

ARKIT = [
    "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft",
    "eyeSquintLeft", "eyeWideLeft", "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight",
    "eyeLookOutRight", "eyeLookUpRight", "eyeSquintRight", "eyeWideRight", "jawForward",
    "jawLeft", "jawRight", "jawOpen", "mouthClose", "mouthFunnel", "mouthPucker", "mouthLeft",
    "mouthRight", "mouthSmileLeft", "mouthSmileRight", "mouthFrownLeft", "mouthFrownRight",
    "mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft", "mouthStretchRight",
    "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper", "mouthPressLeft",
    "mouthPressRight", "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft",
    "mouthUpperUpRight", "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft",
    "browOuterUpRight", "cheekPuff", "cheekSquintLeft", "cheekSquintRight", "noseSneerLeft",
    "noseSneerRight", "tongueOut",
]


def twin(name):
    if name.endswith("Left"):
        return name[:-4] + "Right"
    if name.endswith("Right"):
        return name[:-5] + "Left"
    return name


# Where the tracker is weak, a shape may read as one of these (besides its
# twin, and for a sideways look the other eye's look the same way). Each
# group is a region whose shapes the tracker's model mixes up.
GROUP_LIST = [
    # The lips closing, pressing and rolling in.
    {"mouthClose", "mouthRollLower", "mouthRollUpper", "mouthPressLeft", "mouthPressRight",
     "mouthShrugLower", "mouthShrugUpper"},
    # The lips pushed forward.
    {"mouthPucker", "mouthFunnel"},
    # The mouth and jaw moved sideways.
    {"mouthLeft", "mouthRight", "jawLeft", "jawRight"},
    # The lip corners drawn back or out.
    {"mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft", "mouthStretchRight"},
    # The eye narrowed from below by the cheek (AU6): the tracker's
    # cheekSquint outputs never rise on this face (0.000 over every frame,
    # docs/src/rigs.md), and its eyeSquint is the cheek raise's trace.
    {"cheekSquintLeft", "cheekSquintRight", "eyeSquintLeft", "eyeSquintRight"},
]


def conjugate(name):
    """The other eye's look the same way: the tracker turns both eyes
    together, so one eye looking in reads as the other looking out."""
    for a, b in (("eyeLookInLeft", "eyeLookOutRight"), ("eyeLookOutLeft", "eyeLookInRight")):
        if name in (a, b):
            return {a, b}
    return set()


def group(name):
    out = {name, twin(name)} | conjugate(name)
    for g in GROUP_LIST:
        if name in g:
            out |= g
    return out


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    check = "--check" in sys.argv
    if len(args) != 1:
        sys.exit("usage: arkit_tracker.py FRAMES_DIR [--check]")
    root = args[0]
    lm = tracker()
    rest = read(lm, os.path.join(root, "rest.png"))
    if rest is None:
        sys.exit("arkit_tracker: no face found at rest")
    results, by_name, by_group = {}, 0, 0
    for name in ARKIT:
        got = read(lm, os.path.join(root, f"{name}.png"))
        if got is None:
            results[name] = {"read": None, "pass": False}
            print(f"{name:20s} no face found")
            continue
        deltas = {k: got["shapes"][k] - rest["shapes"].get(k, 0.0) for k in got["shapes"]}
        top = max(deltas, key=deltas.get)
        own = deltas.get(name, 0.0)
        how = "name" if top == name else "group" if top in group(name) else None
        by_name += how == "name"
        by_group += how == "group"
        g = group(name)
        # (The tracker outputs no tongueOut: its group's rise counts as 0.)
        margin = (max((v for k, v in deltas.items() if k in g), default=0.0)
                  - max(v for k, v in deltas.items() if k not in g))
        results[name] = {"top": top, "top_delta": deltas[top], "own_delta": own, "pass": how is not None, "by": how,
                         "margin": margin}
        near = "  (within noise)" if abs(margin) < NOISE else ""
        print(f"{name:20s} strongest {top:20s} {deltas[top]:+.3f}  own {own:+.3f}  {how or 'MISS'}{near}")
    passed = by_name + by_group
    print(f"{passed} of 52 read as themselves ({by_name} by name, {by_group} by group); at least {MIN_READ} wanted")
    json.dump({"results": results, "by_name": by_name, "by_group": by_group, "passed": passed},
              open(os.path.join(root, "results.json"), "w"), indent=1)
    margin = {n: results[n].get("margin", -1.0) for n in ARKIT}
    failures = [f"{n}: misses by {-margin[n]:.3f}, and is not in KNOWN_MISSES" for n in ARKIT
                if margin[n] <= -NOISE and n not in KNOWN_MISSES]
    failures += [f"{n}: reads as itself now (by {margin[n]:.3f}); remove it from KNOWN_MISSES in {__file__}"
                 for n in ARKIT if margin[n] >= NOISE and n in KNOWN_MISSES]
    if check and failures:
        print("FAILED:\n" + "\n".join(f"- {x}" for x in failures), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
