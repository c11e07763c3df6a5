"""The EMFACS prototypes as the face tracker reads them (part of
face_tracker.py's report).

Each action unit gets a proxy the tracker measures: a blendshape, or where
the tracker's blendshape is dead on this face (browDown, cheekSquint,
noseSneer), a landmark movement. Its unit is what the proxy reads for the
AU's own muscle alone at 1.0 in the same set, so every AU's activation is
on one scale, clamped to [0, 1] (a unit is at least UNIT_MIN). A face scores for a prototype the mean
activation of the prototype's AUs less the mean of the other AUs; it reads
as neutral while no AU reaches NEUTRAL_AU. The prototypes are Friesen and
Ekman's EMFACS (1983), as docs/src/rigs.md lists them: happiness 6+12,
sadness 1+4+15, surprise 1+2+5+26, fear 1+2+4+5+20+26, anger 4+5+7+23,
disgust 9+10+15+16+17.
"""

import os

from PIL import Image, ImageDraw

# AU: (proxy kind, proxy name, the muscle whose reading is the unit).
PROXIES = {
    "AU1": ("shape", "browInnerUp", "m8"),
    "AU2": ("shape", "browOuterUp", "m9"),
    "AU4": ("landmark", "inner_brows_down", "m12"),
    "AU5": ("shape", "eyeWide", "m15"),
    "AU6": ("landmark", "cheeks_up", "m17"),
    "AU7": ("shape", "eyeSquint", "m16"),
    "AU9": ("landmark", "alae_up", "m10"),
    "AU10": ("shape", "mouthUpperUp", "m11"),
    "AU12": ("shape", "mouthSmile", "m1"),
    "AU15": ("shape", "mouthFrown", "m3"),
    "AU16": ("shape", "mouthLowerDown", "m5"),
    "AU17": ("shape", "mouthShrugLower", "m6"),
    "AU20": ("shape", "mouthStretch", "m4"),
    "AU23": ("shape", "mouthPress", "m7"),
    "AU26": ("shape", "jawOpen", "jaw"),
}
PROTOTYPES = {
    "happiness": ["AU6", "AU12"],
    "sadness": ["AU1", "AU4", "AU15"],
    "surprise": ["AU1", "AU2", "AU5", "AU26"],
    "fear": ["AU1", "AU2", "AU4", "AU5", "AU20", "AU26"],
    "anger": ["AU4", "AU5", "AU7", "AU23"],
    "disgust": ["AU9", "AU10", "AU15", "AU16", "AU17"],
}
# A face reads neutral while every AU's activation is under this.
NEUTRAL_AU = 0.2
# At 0.3 an emotion's own prototype must score at least this.
SUBTLE_MIN = 0.03
# At 0.6, say = show per emotion: r at least this.
R_EMOTION_MIN = 0.7
# (face, check) pairs that fail today: reported in full, tolerated by
# --check, and --check fails once one passes, so the list stays exact.
KNOWN_FAILING = {
    # Sadness's table drives m16 and m17 (AU7, AU6) as hard as its brows,
    # which the tracker reads as a squint; at 0.3 and 0.6 that outweighs
    # AU1+4+15.
    "sadness-0.3 subtle", "sadness-0.6 prototype",
    # At 1.0 anger's lip press reads as mouthRoll more than mouthPress,
    # and its AU4 + AU17 (with AU7 and AU15) read as sadness.
    "anger-1.0 prototype",
    # Fear's brows rise and spread like surprise's: the tracker sees no AU4.
    "fear-0.6 prototype", "fear-1.0 prototype",
}
# The least unit, per proxy kind, so a proxy the muscle barely moves
# cannot turn the tracker's noise into an action unit: a blendshape (the
# neutral face's largest reads 0.12) and a landmark movement (IOD).
UNIT_MIN = {"shape": 0.15, "landmark": 0.04}


def proxy_value(kind, name, read, rest, base_value, movements):
    if kind == "shape":
        return base_value(read["shapes"], name) - base_value(rest["shapes"], name)
    return movements(read["points"], rest["points"])[name]


def units(reads, base_value, movements):
    rest = reads["neutral"]
    out = {}
    for au, (kind, name, muscle) in PROXIES.items():
        v = proxy_value(kind, name, reads[muscle], rest, base_value, movements) if muscle in reads else 0.0
        out[au] = max(v, UNIT_MIN[kind])
    return out


def activations(read, rest, unit, base_value, movements):
    return {au: min(1.0, max(0.0, proxy_value(k, n, read, rest, base_value, movements) / unit[au]))
            for au, (k, n, _) in PROXIES.items()}


def scores(act):
    out = {}
    for emotion, aus in PROTOTYPES.items():
        others = [a for a in PROXIES if a not in aus]
        out[emotion] = sum(act[a] for a in aus) / len(aus) - sum(act[a] for a in others) / len(others)
    return out


def reading(act):
    """The prototype the activations read as: neutral while no AU reaches
    NEUTRAL_AU, else the best-scoring emotion."""
    if max(act.values()) < NEUTRAL_AU:
        return "neutral"
    s = scores(act)
    return max(s, key=s.get)


def report(items, reads, base_value, movements, per_kind, pearson):
    """Lines of the report and the failures (each "FACE CHECK: why")."""
    rest = reads["neutral"]
    unit = units(reads, base_value, movements)
    lines = ["", "## The EMFACS prototypes through the tracker's AU proxies", "",
             "Units (the proxy on its own muscle alone at 1.0): "
             + ", ".join(f"{au} {PROXIES[au][1]} {u:.3f}" for au, u in unit.items()), "",
             "| face | reads as | own score | best other | AUs at 0.3 or more |", "|---|---|---|---|---|"]
    failures = []
    faces = ["neutral"] + [it["name"] for it in items if it["kind"] in ("emotion", "subtle")]
    acts = {}
    for name in faces:
        if name not in reads:
            continue
        act = activations(reads[name], rest, unit, base_value, movements)
        acts[name] = act
        own = name.split("-")[0]
        s = scores(act)
        got = reading(act)
        strong = ", ".join(f"{a} {v:.2f}" for a, v in sorted(act.items(), key=lambda kv: -kv[1]) if v >= 0.3)
        if own == "neutral":
            lines.append(f"| neutral | {got} | | | {strong} |")
            if got != "neutral":
                failures.append(f"neutral prototype: reads as {got}")
            continue
        other = max((e for e in s if e != own), key=s.get)
        lines.append(f"| {name} | {got} | {s[own]:+.2f} | {other} {s[other]:+.2f} | {strong} |")
        level = name.split("-")[1]
        if level == "0.3":
            if s[own] < SUBTLE_MIN:
                failures.append(f"{name} subtle: its own prototype scores {s[own]:+.3f} (at least {SUBTLE_MIN})")
        elif got != own:
            failures.append(f"{name} prototype: reads as {got} ({s[own]:+.2f} for {own}, {s[other]:+.2f} for {other})")
    lines += ["", "Say = show per emotion at 0.6 (r at least "
              f"{R_EMOTION_MIN}): "]
    for e in PROTOTYPES:
        name = f"{e}-0.6"
        if name not in per_kind:
            continue
        r = pearson(*per_kind[name])
        lines[-1] += f"{e} {r:.2f}; "
        if r < R_EMOTION_MIN:
            failures.append(f"{name} say=show: r = {r:.2f} (at least {R_EMOTION_MIN})")
    return lines, failures, acts


def intensity_sheet(set_dir, acts, path):
    """Each basic emotion at 0.3, 0.6 and 1.0 (rows), with what the tracker
    reads under each face: the prototype it reads as and its AUs."""
    thumb, label = 200, 54
    levels = ["0.3", "0.6", "1.0"]
    emotions = list(PROTOTYPES)
    out = Image.new("RGB", (len(levels) * thumb, len(emotions) * (thumb + label)), (255, 255, 255))
    draw = ImageDraw.Draw(out)
    for row, e in enumerate(emotions):
        for col, level in enumerate(levels):
            name = f"{e}-{level}"
            x, y = col * thumb, row * (thumb + label)
            img = Image.open(os.path.join(set_dir, f"{name}.png")).convert("RGB")
            out.paste(img.resize((thumb, thumb), Image.LANCZOS), (x, y))
            act = acts.get(name)
            text = name
            if act is None:
                text += "\nno face found"
            else:
                top = [f"{a} {v:.2f}" for a, v in sorted(act.items(), key=lambda kv: -kv[1])[:4] if v >= 0.1]
                text += f": reads {reading(act)}\n" + (" ".join(top[:2]) or "no AU at 0.1") + "\n" + " ".join(top[2:])
            draw.multiline_text((x + 4, y + thumb + 2), text, fill=(0, 0, 0), spacing=2)
    out.save(path)
