"""Whatever a caller passes, the module raises ValueError with the command line's message,
and the interpreter survives."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest

import pmjtrace
from conftest import SCENE

BAD_SEQUENCE_CALLS = [
    (lambda: pmjtrace.points("nope", 4), "nope"),
    (lambda: pmjtrace.points("pmj02", -1), "count"),
    (lambda: pmjtrace.points("pmj02", 2**27), "count"),
    (lambda: pmjtrace.points("pmj02", 4, seed=-1), "seed"),
    (lambda: pmjtrace.points("pmj02", 4, seed=2**64), "seed"),
    (lambda: pmjtrace.points("pmj02", 4, seed=1.5), "seed"),
    (lambda: pmjtrace.points("pmj02", 4, seed=True), "seed"),
    (lambda: pmjtrace.points("pmj02", 4, dimension=-1), "dimension"),
    (lambda: pmjtrace.points("pmj02", 4, domain=2**64), "domain"),
    (lambda: pmjtrace.points("pmj02", 4, start=2**32 - 2), "start"),
    (lambda: pmjtrace.classes("pmj02", "4"), "count"),
    (lambda: pmjtrace.sample("pmj02", 1, 0, 0, np.array([0.5, 1.5])), "indices"),
    (lambda: pmjtrace.sample("pmj02", 1, 0, 0, np.array([True])), "indices"),
    (lambda: pmjtrace.sample("pmj02", 1, 0, 0, np.array([0, -1])), "-1"),
    (lambda: pmjtrace.sample("pmj02", 1, 0, 0, np.array([2**32])), "4294967296"),
    (lambda: pmjtrace.sample("pmj02", 1, 0, 0, np.array([2**64 - 1], dtype=np.uint64)), "indices"),
    (lambda: pmjtrace.sample("pmj02", 1, 0, 0, ["a", "b"]), "indices"),
    (lambda: pmjtrace.sample("pmj02", 1, 0, 0, None), "indices"),
]

BAD_RENDERS = [
    ({"spp": 0}, "--spp"),
    ({"spp": "abc"}, "--spp"),
    ({"spp": -4}, "--spp"),
    ({"res": "0x0"}, "--res"),
    ({"res": (10,)}, "--res"),
    ({"sequence": "nope"}, "--sequence"),
    ({"exposure": float("nan")}, "--exposure"),
    ({"seed": -3}, "--seed"),
    ({"adaptive": 0.1, "min_spp": 6}, "multiple of 4"),
    ({"pairing": "diagonal"}, "--pairing"),
    ({"no_such_option": 1}, "no-such-option"),
    ({"fixed_pixel": "yes"}, "yes"),
    ({"o": "x.exr"}, "o: set by"),
    ({"resume": "/nonexistent/file.exr"}, "file.exr"),
    ({"sample_range": (0, 0)}, "--sample-range"),
]


@pytest.mark.parametrize("call,says", BAD_SEQUENCE_CALLS)
def test_bad_sequence_arguments_raise_value_error(call, says):
    with pytest.raises(ValueError, match=says.replace("-", r"\-")):
        call()


@pytest.mark.parametrize("options,says", BAD_RENDERS)
def test_bad_render_options_raise_the_command_lines_message(options, says, tmp_path):
    out = tmp_path / "bad.exr"
    with pytest.raises(ValueError, match=says.replace("-", r"\-")):
        pmjtrace.render(SCENE, output=out, **{"res": (8, 8), **options})
    assert not out.exists()


def test_bad_files_and_images(tmp_path):
    with pytest.raises(ValueError, match="missing.gltf"):
        pmjtrace.render(tmp_path / "missing.gltf", spp=1)
    broken = tmp_path / "broken.gltf"
    broken.write_text('{"asset": {"version": "2.0"}')
    with pytest.raises(ValueError, match="broken.gltf"):
        pmjtrace.render(broken, spp=1)
    with pytest.raises(ValueError, match="missing.exr"):
        pmjtrace.read_exr(tmp_path / "missing.exr")
    not_exr = tmp_path / "not.exr"
    not_exr.write_text("not an EXR")
    with pytest.raises(ValueError, match="not.exr"):
        pmjtrace.read_exr(not_exr)
    r = pmjtrace.render(SCENE, spp=1, res=(4, 4))
    with pytest.raises(ValueError, match="nowhere"):
        r.write(tmp_path / "nowhere" / "x.exr")
    with pytest.raises(ValueError, match="missing-ref.exr"):
        pmjtrace.compare(SCENE, tmp_path / "missing-ref.exr", sequences=["pmj02"], spp=[1])
    with pytest.raises(ValueError, match="shape"):
        pmjtrace.rmse(np.zeros((4, 4, 3)), np.zeros((4, 5, 3)))
    with pytest.raises(ValueError):
        pmjtrace.rmse(r, "not an image")


def test_the_interpreter_survives_every_bad_call():
    """The same calls in a child interpreter, which must exit normally."""
    script = textwrap.dedent(f"""
        import numpy as np, pmjtrace
        calls = [
            lambda: pmjtrace.points("pmj02", 2**40),
            lambda: pmjtrace.sample("pmj02", 1, 0, 0, np.full((3, 0, 2), 7)),
            lambda: pmjtrace.sample("pmj02", 1, 0, 0, np.array(5)),
            lambda: pmjtrace.sample("pmj02", 1, 0, 0, object()),
            lambda: pmjtrace.render({str(SCENE)!r}, spp=10**9, res=(100000, 100000)),
            lambda: pmjtrace.render({str(SCENE)!r}, threads=-1),
            lambda: pmjtrace.read_exr(""),
            lambda: pmjtrace.compare({str(SCENE)!r}, {str(SCENE)!r}),
        ]
        for call in calls:
            try:
                call()
            except (ValueError, TypeError):
                pass
        print("survived")
    """)
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0 and "survived" in result.stdout, result.stderr[-2000:]
