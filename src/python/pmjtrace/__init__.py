"""pmjtrace from Python: the progressive sample sequences, renders and comparisons, as NumPy
arrays.

    import pmjtrace
    pmjtrace.sequences()                                  # [(name, summary), ...]
    xy = pmjtrace.points("pmj02", 256)                    # float32, shape (256, 2)
    c = pmjtrace.classes("pmj02", 256)                    # int8: 0 (class A) or 1 (class B)
    s = pmjtrace.sample("pmj02", 1, 0, 0, indices)        # any integer array of indices
    r = pmjtrace.render("scenes/cornell-box.gltf", spp=64, res=(128, 128))
    r.rgb, r.a, r.b, r.spp, r.error, r.metadata           # (H, W, 3) float32, ..., a dict
    r.write("cornell.exr")                                # `pmjtrace render --resume` continues it
    pmjtrace.read_exr("cornell.exr")                      # the same object
    rows = pmjtrace.compare(scene, "ref.exr", sequences=["random", "pmj02"], spp=[4, 16], seeds=4)
    pmjtrace.rmse(r.rgb, other.rgb)

Keyword arguments are the command line's options with dashes as underscores
(`max_depth=3` is `--max-depth 3`; `fixed_pixel=True` is `--fixed-pixel`; lists are joined
by commas; `res=(w, h)`, `shutter=(open, close)`, `sample_range=(start, count)`), and they are
checked by the command line's own parser: a bad one raises ValueError with its message.
"""

import csv
import math
import os
import tempfile

import numpy as np

from ._pmjtrace import Render, classes, points, read_exr, run, sample
from ._pmjtrace import sequences as _sequences

__all__ = ["Render", "classes", "compare", "points", "read_exr", "render", "rmse", "sample", "sequences"]


def sequences():
    """Every sequence as (name, summary), in the registry's order."""
    return _sequences()


def _option(name, value):
    """The command-line words of one keyword argument."""
    flag = "--" + name.replace("_", "-")
    if value is None or value is False:
        return []
    if value is True:
        return [flag]
    if name == "res" and isinstance(value, (tuple, list)):
        return [flag, "x".join(str(v) for v in value)]
    if name == "sample_range" and isinstance(value, (tuple, list)):
        return [flag, ":".join(str(v) for v in value)]
    if isinstance(value, (tuple, list, np.ndarray)):
        return [flag, ",".join(str(v) for v in value)]
    if isinstance(value, float) and not math.isfinite(value):
        return [flag, repr(value)]  # 'nan' or 'inf', which the parser refuses by name
    return [flag, str(value)]


def _arguments(command, positional, options, reserved):
    words = [command, *(str(p) for p in positional if p is not None)]
    for name, value in options.items():
        if name in reserved:
            raise ValueError(f"{name}: set by pmjtrace.{command} itself")
        words += _option(name, value)
    return words


def render(scene=None, *, output=None, progress=None, **options):
    """Renders SCENE (default: the shipped Cornell box) with the options of `pmjtrace render`
    and returns its Render. With `output` the EXR is kept there. `progress(report)` is called
    after each pass with a dict (pass, done, total, samples_per_second, eta_seconds,
    converged); returning False ends the render after that pass. Ctrl-C ends it after the
    pass in flight, as on the command line, and raises KeyboardInterrupt."""
    with tempfile.TemporaryDirectory(prefix="pmjtrace-") as folder:
        path = os.fspath(output) if output is not None else os.path.join(folder, "render.exr")
        args = _arguments("render", [scene], options, {"o", "debug_sample"}) + ["--output", path]
        run(args, progress)
        return read_exr(path)


_TEXT_COLUMNS = {"scene", "sequence"}


def compare(scene, reference, **options):
    """`pmjtrace compare SCENE --reference REFERENCE` with its options (sequences=[...],
    spp=[...], seeds=K, max_depth=..., adaptive=[...], ...): the CSV's rows as a NumPy
    structured array, a field per column (scene and sequence as text, the rest float64)."""
    with tempfile.TemporaryDirectory(prefix="pmjtrace-") as folder:
        table = os.path.join(folder, "compare.csv")
        args = _arguments("compare", [scene], options, {"csv", "reference"})
        run(args + ["--reference", os.fspath(reference), "--csv", table])
        with open(table, newline="") as f:
            rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError("compare wrote no rows")
    names = list(rows[0])
    width = {n: max(len(r[n]) for r in rows) for n in _TEXT_COLUMNS}
    dtype = [(n, f"U{width[n]}") if n in _TEXT_COLUMNS else (n, "f8") for n in names]
    return np.array([tuple(r[n] if n in _TEXT_COLUMNS else float(r[n]) for n in names) for r in rows], dtype=dtype)


def rmse(image, reference):
    """The root mean square difference of two images over pixels and channels, as compare
    measures it: arrays of one shape, or Renders (their rgb)."""
    a = np.asarray(image.rgb if isinstance(image, Render) else image, dtype=np.float64)
    b = np.asarray(reference.rgb if isinstance(reference, Render) else reference, dtype=np.float64)
    if a.shape != b.shape:
        raise ValueError(f"image and reference differ in shape: {a.shape} and {b.shape}")
    if a.size == 0:
        raise ValueError("empty images")
    return float(np.sqrt(np.mean((a - b) ** 2)))
