"""Faces over time from Python against `fuzzyface animate`: the same
--fmcv-out lines and the same frames' pixels, taken lazily."""

import json

import numpy as np
import pytest
from PIL import Image

import fuzzyface
from conftest import ROOT


def test_animate_equals_the_cli(cli, tmp_path):
    example = ROOT / "examples" / "timeline.toml"
    track = tmp_path / "track.jsonl"
    frames_dir = tmp_path / "frames"
    cli("animate", str(example), "--fps", "5", "--size", "64", "--output", "all",
        "--fmcv-out", str(track), "-o", str(frames_dir) + "/")
    want = [json.loads(line) for line in track.read_text().splitlines()]
    timeline = fuzzyface.Timeline.from_file(example)
    assert timeline.duration == pytest.approx(want[-1]["time"], abs=0.2)
    frames = list(fuzzyface.animate(timeline, fps=5, size=64, output="all"))
    assert [f.values for f in frames] == want
    for k in (0, len(frames) // 2, len(frames) - 1):
        png = np.asarray(Image.open(frames_dir / f"frame-{k:05d}.png").convert("RGB"))
        assert frames[k].image.shape == (64, 64, 3) and frames[k].image.dtype == np.uint8
        assert np.array_equal(frames[k].image, png), k
    # Lazily: the first frame comes without drawing the rest.
    it = fuzzyface.animate(str(example), fps=5, size=64, still=True)
    first = next(it)
    assert first.time == 0.0 and first.values["frame"] == 0


def test_a_bml_block_animates(cli, tmp_path):
    block = ROOT / "examples" / "greeting.xml"
    track = tmp_path / "track.jsonl"
    cli("animate", str(block), "--fps", "4", "--size", "32", "--still", "--fmcv-out", str(track), "-o", str(tmp_path / "a.gif"))
    want = [json.loads(line) for line in track.read_text().splitlines()]
    got = [f.values for f in fuzzyface.animate(block, fps=4, size=32, still=True)]
    assert got == want


def test_timeline_errors_name_the_place(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("duration = 2\n[[key]]\ntime = 0\nhappiness = 7\n")
    with pytest.raises(fuzzyface.FuzzyfaceError, match=r"bad\.toml:\d+:\d+"):
        fuzzyface.Timeline.from_file(bad)
    with pytest.raises(fuzzyface.FuzzyfaceError, match="no-such"):
        fuzzyface.Timeline.from_file(tmp_path / "no-such.toml")
    block = tmp_path / "b.xml"
    block.write_text('<bml id="b"><gaze id="g" target="the moon"/></bml>')
    with pytest.raises(fuzzyface.FuzzyfaceError, match=r"b\.xml:1:13"):
        fuzzyface.Timeline.from_file(block)
    good = fuzzyface.Timeline.from_file(ROOT / "examples" / "timeline.toml")
    with pytest.raises(fuzzyface.FuzzyfaceError, match="fps:"):
        next(fuzzyface.animate(good, fps=0))
    with pytest.raises(fuzzyface.FuzzyfaceError, match="output: unknown output"):
        next(fuzzyface.animate(good, output="png"))


def test_dataset_equals_the_cli(cli, tmp_path):
    for shard in [(0, 2), (1, 2)]:
        cli("dataset", "--count", "9", "--seed", "11", "--size", "40", "--shard", f"{shard[0]}/{shard[1]}",
            "--out", str(tmp_path / "cli"))
        tar = fuzzyface.dataset(9, 11, tmp_path / "py", shard=shard, size=40)
        name = f"shard-{shard[0]:05d}-of-{shard[1]:05d}"
        assert tar.endswith(name + ".tar")
        for ext in (".tar", ".json"):
            assert (tmp_path / "py" / (name + ext)).read_bytes() == (tmp_path / "cli" / (name + ext)).read_bytes()
    with pytest.raises(fuzzyface.FuzzyfaceError, match="shard: expected I/K"):
        fuzzyface.dataset(9, 11, tmp_path / "bad", shard=(2, 2))
    with pytest.raises(fuzzyface.FuzzyfaceError, match="count: expected a sample count"):
        fuzzyface.dataset(0, 11, tmp_path / "bad")
