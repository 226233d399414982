"""Renders, files and comparisons through the module, against the command line's."""

import csv
import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import pmjtrace
from conftest import SCENE, identical_exr

OPTIONS = {"res": (24, 16), "sequence": "sobol-owen", "seed": 3, "max_depth": 3}
CLI_OPTIONS = ["--res", "24x16", "--sequence", "sobol-owen", "--seed", "3", "--max-depth", "3"]


def test_a_render_equals_the_command_lines(cli, tmp_path):
    r = pmjtrace.render(SCENE, spp=16, output=tmp_path / "py.exr", **OPTIONS)
    cli("render", SCENE, "--spp", 16, *CLI_OPTIONS, "-o", tmp_path / "cli.exr")
    assert identical_exr(tmp_path / "py.exr", tmp_path / "cli.exr")
    from_file = pmjtrace.read_exr(tmp_path / "cli.exr")
    for layer in ("rgb", "a", "b", "spp"):
        assert np.array_equal(getattr(r, layer), getattr(from_file, layer)), layer
    assert r.rgb.shape == (16, 24, 3) and r.rgb.dtype == np.float32
    assert r.spp.shape == (16, 24) and (r.spp == 16).all()
    assert r.error is None
    m = r.metadata
    assert (m["sequence"], m["seed"], m["spp"], m["max_depth"], m["sample_ranges"]) == ("sobol-owen", 3, 16, 3,
                                                                                      [(0, 16)])
    # The image is the mean of the two classes' samples.
    assert np.allclose(r.rgb, (r.a + r.b) / 2, atol=1e-6)


def test_write_round_trips_and_resumes(cli, tmp_path):
    r = pmjtrace.render(SCENE, spp=8, **OPTIONS)
    r.write(tmp_path / "written.exr")
    again = pmjtrace.read_exr(tmp_path / "written.exr")
    assert np.array_equal(again.rgb, r.rgb) and again.metadata == r.metadata
    # A Python-written file resumes on the command line, and a Python resume equals one go.
    cli("render", SCENE, "--resume", tmp_path / "written.exr", "--spp", 32, "-o", tmp_path / "cli-resumed.exr")
    resumed = pmjtrace.render(SCENE, resume=tmp_path / "written.exr", spp=32, output=tmp_path / "py-resumed.exr")
    one_go = pmjtrace.render(SCENE, spp=32, output=tmp_path / "one.exr", **OPTIONS)
    assert identical_exr(tmp_path / "py-resumed.exr", tmp_path / "one.exr")
    assert identical_exr(tmp_path / "cli-resumed.exr", tmp_path / "one.exr")
    assert np.array_equal(resumed.rgb, one_go.rgb)


def test_adaptive_renders_carry_their_error(tmp_path):
    r = pmjtrace.render(SCENE, spp=32, adaptive=0.05, min_spp=8, **OPTIONS)
    assert r.error.shape == (16, 24) and np.isfinite(r.error).all()
    assert r.spp.min() >= 8 and r.spp.max() <= 32
    assert r.metadata["adaptive_threshold"] == 0.05


def test_progress_is_reported_each_pass_and_can_stop_the_render():
    reports = []
    pmjtrace.render(SCENE, spp=16, progress=reports.append, **OPTIONS)
    assert [p["done"] for p in reports] == [1, 2, 4, 8, 16]
    assert all(p["total"] == 16 and p["converged"] is None for p in reports)
    stopped = pmjtrace.render(SCENE, spp=64, progress=lambda p: p["done"] < 4, **OPTIONS)
    assert (stopped.spp == 4).all()

    def failing(report):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        pmjtrace.render(SCENE, spp=16, progress=failing, **OPTIONS)


def test_compare_rows_equal_the_command_lines(cli, tmp_path):
    reference = tmp_path / "ref.exr"
    cli("render", SCENE, "--spp", 64, "--max-depth", 3, "--res", "24x16", "-o", reference)
    rows = pmjtrace.compare(SCENE, reference, sequences=["random", "pmj02"], spp=[4, 16], seeds=2, max_depth=3)
    cli("compare", SCENE, "--reference", reference, "--sequences", "random,pmj02", "--spp", "4,16", "--seeds", 2,
        "--max-depth", 3, "--csv", tmp_path / "cli.csv")
    with open(tmp_path / "cli.csv", newline="") as f:
        expected = list(csv.DictReader(f))
    timings = {"seconds_mean", "samples_per_s", "cpu_seconds_mean"}
    assert len(rows) == len(expected) == 4
    for row, want in zip(rows, expected):
        for name, text in want.items():
            if name in timings:
                continue
            got = row[name]
            if name in ("scene", "sequence"):
                assert got == text
            else:
                assert (np.isnan(got) and text == "nan") or got == float(text), (name, got, text)
    # rmse is compare's measure: pmj02 seed 1 at 16 spp against a render of the same.
    a = pmjtrace.render(SCENE, spp=16, seed=1, max_depth=3, res=(24, 16))
    b = pmjtrace.render(SCENE, spp=64, max_depth=3, res=(24, 16))
    assert pmjtrace.rmse(a, b) == pytest.approx(np.sqrt(np.mean((a.rgb.astype(float) - b.rgb) ** 2)))
    assert pmjtrace.rmse(a, a) == 0.0


def test_ctrl_c_ends_a_render_after_its_pass_and_raises_keyboard_interrupt(tmp_path):
    """In a child interpreter: SIGINT while rendering gives KeyboardInterrupt, and the file
    holds whole passes; the interpreter then renders again, uninterrupted."""
    out = tmp_path / "interrupted.exr"
    script = textwrap.dedent(f"""
        import sys
        import pmjtrace
        try:
            pmjtrace.render({str(SCENE)!r}, spp=1000000, pass_spp=2, res=(64, 64), output={str(out)!r},
                            progress=lambda p: print("pass", p["done"], flush=True))
        except KeyboardInterrupt:
            print("interrupted", flush=True)
        r = pmjtrace.render({str(SCENE)!r}, spp=2, res=(8, 8))
        print("again", int(r.spp.min()), flush=True)
    """)
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                             text=True, env=os.environ)
    assert child.stdout.readline().startswith("pass")
    child.send_signal(signal.SIGINT)
    rest, _ = child.communicate(timeout=120)
    assert child.returncode == 0, rest
    assert "interrupted" in rest and "again 2" in rest
    spp = pmjtrace.read_exr(out).spp
    assert (spp == spp.flat[0]).all() and spp.flat[0] % 2 == 0
