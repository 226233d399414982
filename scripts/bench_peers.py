#!/usr/bin/python3
"""Compare pmjtrace's speed with Mitsuba 3's vectorised LLVM variant on the anchor scenes.

A benchmark to run by hand: not part of CI, run by no test. It renders
scenes/anchors/{cornell,smalllight,checker}.gltf the anchor scenes' way (256x256, 5 path
segments, no Russian roulette, box filter, one-sided Lambertian light quad, black background;
../shared/anchor-scenes/README.md) with pmjtrace (pmj02) and with Mitsuba 3's llvm_ad_rgb
variant (samplers multijitter and ldsampler; scripts/mitsuba_render.py converts the glTF
scene). It prints, per scene and thread count, samples per CPU-second, the CPU seconds to
reach an RMSE of 0.01 against tests/references/anchor-SCENE.exr (over all pixels and the R,
G, B channels of linear radiance; interpolated log-log between the bracketing spp, time
linear in spp), and pmjtrace's ratio to Mitsuba of each.

Set-up, once:
- a virtual environment (--venv) of this Python, with `pip install mitsuba`;
- Debian's libllvm19 for Dr.Jit's LLVM backend: apt-get installs it when this runs as root,
  otherwise the script prints the command. DRJIT_LIBLLVM_PATH points Mitsuba at it;
- the pmjtrace binary is copied into the output folder, so that a rebuild during the run does
  not change what is measured.

A repetition renders every scene, thread count, spp and renderer once, in that nesting (the
renderers' order rotates from one repetition to the next), with seed k in repetition k. Times
are medians over the repetitions, RMSEs means. The cores other work keeps busy are measured
from /proc/stat during every render. A render on two threads or more waits first while other
work keeps more than --max-other-load cores busy (over an idle second), and is redone (twice
at most) when other work took more than that during it; all the waiting stops once it adds
up to --max-wait seconds. The tables give the median of other work's load per block.

What is timed, in user+sys CPU seconds of every thread:
- pmjtrace, process: the whole `pmjtrace render` process (getrusage(RUSAGE_CHILDREN)):
  start-up, scene load, BVH build, the render in one pass (--pass-spp N), one EXR write.
- pmjtrace, net: the same less a 1-spp run of the same command (the fixed cost), times
  N/(N-1): N samples alone.
- Mitsuba: the mi.render call and its evaluation alone, inside the child process, with
  Dr.Jit's kernels already compiled (when the first render compiles one, the child renders
  again and times that). Python start-up, scene loading, compilation and the EXR write are
  outside it; the whole child process's CPU time is listed too.

Usage:
  scripts/bench_peers.py                          # 3 scenes, 1 and 2 threads, 3 repetitions: ~30 min
  scripts/bench_peers.py --quick                  # smoke: cornell at 16 and 64 spp, 1 thread, once
  scripts/bench_peers.py --scenes cornell --spp 16,64,256 --threads 2 --repeats 5
  scripts/bench_peers.py --pmjtrace-args "--intersection fast"
"""

import argparse
import dataclasses
import functools
import json
import os
import resource
import shlex
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

from compare_scenes import time_to_error
from script_support import (REPOSITORY, Failure, add_pmjtrace_argument, cpu_description, in_repository,
                            int_at_least, name_list)

# Mitsuba's ldsampler takes only powers of 4, and multijitter rounds most other counts up:
# every spp is a power of 4. The defaults bracket RMSE 0.01 for both renderers.
SCENE_SPP = {"cornell": [16, 64, 256], "smalllight": [256, 1024], "checker": [4, 16, 64]}
DEFAULTS = {"scenes": list(SCENE_SPP), "spp": None, "threads": [1, 2], "repeats": 3}
QUICK = {"scenes": ["cornell"], "spp": [16, 64], "threads": [1], "repeats": 1}
WIDTH = HEIGHT = 256
MAX_DEPTH = 5
PMJTRACE = "pmjtrace pmj02"
FIXED = "pmjtrace pmj02, 1 spp"
MITSUBA_SAMPLERS = ("multijitter", "ldsampler")
LLVM_PACKAGE = "libllvm19"
CHILD = REPOSITORY / "scripts" / "mitsuba_render.py"
IDLE_SAMPLE_SECONDS = 1
WAIT_STEP_SECONDS = 20
MAX_REDOS = 2


@dataclasses.dataclass
class Setup:
    pmjtrace: Path
    pmjtrace_described: str
    pmjtrace_args: list
    python: Path
    env: dict
    images: Path
    max_other_load: float
    max_wait: float
    waited: float = 0.0
    versions: dict = dataclasses.field(default_factory=dict)


# --- arguments ---

def spp_list(text):
    """An argparse type: comma-separated spp, each a power of 4 from 4 on."""
    values = [int(v) for v in text.split(",") if v]
    bad = [v for v in values if v < 4 or v & (v - 1) or (v.bit_length() - 1) % 2]
    if bad or not values:
        raise argparse.ArgumentTypeError(
            f"{bad[0] if bad else text!r}: each spp must be a power of 4 from 4 on (4, 16, 64, ...), "
            "the counts Mitsuba's ldsampler and multijitter take as they are")
    return values


def thread_list(text):
    return [int_at_least(1)(v) for v in text.split(",") if v]


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", type=name_list(list(SCENE_SPP), "scene"),
                        help="comma-separated anchor scenes (default: all three)")
    parser.add_argument("--spp", type=spp_list,
                        help="spp for every scene, powers of 4 (default: "
                             + "; ".join(f"{s} {','.join(map(str, n))}" for s, n in SCENE_SPP.items()) + ")")
    parser.add_argument("--threads", type=thread_list, help="comma-separated thread counts (default: 1,2)")
    parser.add_argument("--repeats", type=int_at_least(1), help="repetitions, medians over them (default: 3)")
    parser.add_argument("--quick", action="store_true",
                        help="smoke configuration: cornell at 16 and 64 spp, 1 thread, 1 repetition "
                             "(options given explicitly still apply)")
    parser.add_argument("--rmse", type=float, default=0.01, help="the error to reach (default: 0.01)")
    parser.add_argument("--venv", type=Path, default=REPOSITORY / "build" / "peers-venv",
                        help="virtual environment for Mitsuba, made if missing "
                             f"(default: {in_repository(REPOSITORY / 'build' / 'peers-venv')})")
    parser.add_argument("--output-dir", type=Path, default=REPOSITORY / "build" / "bench-peers",
                        help="images, results.json and the copy of pmjtrace "
                             f"(default: {in_repository(REPOSITORY / 'build' / 'bench-peers')})")
    parser.add_argument("--pmjtrace-args", type=shlex.split, default=[],
                        help='extra arguments for every pmjtrace render, as one string: '
                             '--pmjtrace-args "--intersection fast" (a single option: --pmjtrace-args=--opt)')
    parser.add_argument("--max-other-load", type=float, default=0.5,
                        help="cores other work may keep busy before a block on 2+ threads (default: 0.5)")
    parser.add_argument("--max-wait", type=float, default=600,
                        help="most seconds to wait for that over the whole run (default: 600)")
    add_pmjtrace_argument(parser)
    args = parser.parse_args(argv)
    for name, value in (QUICK if args.quick else DEFAULTS).items():
        if getattr(args, name) is None:
            setattr(args, name, value)
    return args


# --- set-up ---

def installed_llvm():
    """The path of libLLVM.so.19 from Debian's libllvm19, or None if it is not installed."""
    listing = subprocess.run(["dpkg", "-L", LLVM_PACKAGE], capture_output=True, text=True)
    if listing.returncode != 0:
        return None
    return next((line for line in listing.stdout.splitlines()
                 if Path(line).name.startswith("libLLVM.so.19")), None)


def llvm_library():
    """libLLVM.so.19's path; installs libllvm19 with apt-get first if it is missing and we are root."""
    path = installed_llvm()
    if path is None:
        install = ["apt-get", "install", "-y", "--no-install-recommends", LLVM_PACKAGE]
        if os.geteuid() != 0:
            raise Failure(f"Mitsuba's llvm_ad_rgb needs Debian's {LLVM_PACKAGE}: run "
                          f"`apt-get update && {' '.join(install)}` as root")
        print(f"installing {LLVM_PACKAGE} ...", flush=True)
        for command in (["apt-get", "update"], install):
            subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
        path = installed_llvm()
    if path is None:
        raise Failure(f"{LLVM_PACKAGE} is installed but holds no libLLVM.so.19")
    return path


def mitsuba_python(venv):
    """The Python of venv, with mitsuba in it: the venv is made and mitsuba installed if missing."""
    python = venv / "bin" / "python"
    if not python.exists():
        print(f"creating {venv} ...", flush=True)
        subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    if subprocess.run([str(python), "-c", "import mitsuba, numpy"], capture_output=True).returncode:
        print(f"pip install mitsuba into {venv} ...", flush=True)
        subprocess.run([str(venv / "bin" / "pip"), "install", "mitsuba", "numpy"], check=True)
    return python


def snapshot(binary, folder):
    """A copy of the pmjtrace binary in folder: what this run measures even if build/ changes."""
    if not Path(binary).is_file():
        raise Failure(f"no pmjtrace at {binary} (build it with `cmake --build build`)")
    copy = folder / "pmjtrace"
    shutil.copy2(binary, copy)
    return copy


def describe_binary(binary):
    """When binary was built, and the repository's commit now (-dirty: with local changes)."""
    built = time.strftime("%Y-%m-%d %H:%M", time.localtime(Path(binary).stat().st_mtime))
    commit = subprocess.run(["git", "-C", str(REPOSITORY), "describe", "--always", "--dirty"],
                            capture_output=True, text=True).stdout.strip() or "unknown"
    return f"built {built}, work tree at {commit}"


def make_setup(args):
    args.output_dir.mkdir(parents=True, exist_ok=True)
    images = args.output_dir / "images"
    images.mkdir(exist_ok=True)
    pmjtrace = snapshot(args.pmjtrace, args.output_dir)
    return Setup(pmjtrace=pmjtrace, pmjtrace_described=describe_binary(pmjtrace),
                 pmjtrace_args=args.pmjtrace_args,
                 python=mitsuba_python(args.venv),
                 env={**os.environ, "DRJIT_LIBLLVM_PATH": llvm_library()}, images=images,
                 max_other_load=args.max_other_load, max_wait=args.max_wait)


# --- the machine ---

def load_text():
    return " ".join(f"{v:.2f}" for v in os.getloadavg())


def cpu_jiffies():
    """(busy, total) jiffies of all cores since boot, from /proc/stat."""
    fields = [int(v) for v in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:9]]
    idle = fields[3] + fields[4]  # idle, iowait
    return sum(fields) - idle, sum(fields)


def busy_cores(since, own_cpu=0.0, wall=1.0):
    """Cores busy with other work since the cpu_jiffies() reading since: all busy cores less
    own_cpu CPU seconds spent in wall seconds."""
    busy0, total0 = since
    busy1, total1 = cpu_jiffies()
    return max(0.0, os.cpu_count() * (busy1 - busy0) / max(total1 - total0, 1) - own_cpu / wall)


def wait_for_quiet(setup):
    """Waits, within what is left of --max-wait, while other work keeps more than
    --max-other-load cores busy over an idle second."""
    while setup.waited < setup.max_wait:
        since = cpu_jiffies()
        time.sleep(IDLE_SAMPLE_SECONDS)
        busy = busy_cores(since)
        if busy <= setup.max_other_load:
            return
        pause = min(WAIT_STEP_SECONDS, setup.max_wait - setup.waited)
        print(f"  other work keeps {busy:.2f} cores busy (load {load_text()}): waiting {pause:.0f} s",
              flush=True)
        time.sleep(pause)
        setup.waited += pause


# --- renders ---

def scene_path(scene):
    return REPOSITORY / "scenes" / "anchors" / f"{scene}.gltf"


def children_cpu():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_child(command, env=None):
    """Runs command; returns its stdout, the CPU (user+sys) and wall seconds of the process,
    and the cores other work kept busy meanwhile."""
    command = [str(c) for c in command]
    jiffies, cpu, wall = cpu_jiffies(), children_cpu(), time.perf_counter()
    result = subprocess.run(command, capture_output=True, text=True, env=env)
    cpu, wall = children_cpu() - cpu, time.perf_counter() - wall
    if result.returncode != 0:
        message = result.stderr.strip().splitlines()
        raise Failure(f"{' '.join(command)} failed (exit {result.returncode}): "
                      f"{message[-1] if message else 'no message'}")
    return result.stdout, cpu, wall, busy_cores(jiffies, cpu, wall)


def pmjtrace_render(setup, scene, spp, threads, seed, output):
    """Times a whole pmjtrace render process."""
    _, cpu, wall, others = run_child([setup.pmjtrace, "render", scene_path(scene), "--res", f"{WIDTH}x{HEIGHT}",
                              "--max-depth", MAX_DEPTH, "--roulette-depth", 0, "--spp", spp,
                              "--pass-spp", spp, "--threads", threads, "--sequence", "pmj02",
                              "--seed", seed, *setup.pmjtrace_args, "-o", output])
    return {"cpu": cpu, "wall": wall, "process_cpu": cpu, "other_load": others}


def mitsuba_render(setup, scene, spp, threads, seed, output, sampler):
    """Times Mitsuba's render call in a child process; the process is timed too."""
    stdout, cpu, _, others = run_child([setup.python, CHILD, "render", scene_path(scene), "--spp", spp,
                                "--sampler", sampler, "--threads", threads, "--seed", seed,
                                "--max-depth", MAX_DEPTH, "--res", f"{WIDTH}x{HEIGHT}", "-o", output],
                               env=setup.env)
    report = json.loads(stdout.strip().splitlines()[-1])
    if report["sample_count"] != spp:
        raise Failure(f"Mitsuba's {sampler} took {report['sample_count']} samples per pixel for {spp}")
    setup.versions = {"Mitsuba": report["mitsuba"], "Dr.Jit": report["drjit"], "variant": report["variant"]}
    return {"cpu": report["cpu_seconds"], "wall": report["wall_seconds"], "process_cpu": cpu,
            "other_load": others, "warmed_up": report["warmed_up"]}


def renderers(repeat):
    """(name, render function) of every renderer, their order rotated by the repetition."""
    named = [(PMJTRACE, pmjtrace_render)] + [(f"Mitsuba {s}", functools.partial(mitsuba_render, sampler=s))
                                             for s in MITSUBA_SAMPLERS]
    shift = repeat % len(named)
    return named[shift:] + named[:shift]


def image_path(setup, scene, name, spp, threads):
    return setup.images / f"{scene}-{name.split(',')[0].replace(' ', '-')}-{spp}spp-{threads}t.exr"


def score(setup, scene, records):
    """Sets each record's rmse: its image against the scene's reference."""
    reference = REPOSITORY / "tests" / "references" / f"anchor-{scene}.exr"
    stdout, _, _, _ = run_child([setup.python, CHILD, "rmse", reference, *(r["image"] for r in records)],
                             env=setup.env)
    for record, rmse in zip(records, json.loads(stdout)):
        record["rmse"] = rmse


def render_quietly(setup, render, name, scene, spp, threads, seed):
    """Renders and prints the timing. On 2+ threads it waits for quiet first, and renders again
    (MAX_REDOS times at most) when other work took more than --max-other-load cores meanwhile."""
    image = image_path(setup, scene, name, spp, threads)
    for attempt in range(MAX_REDOS + 1):
        if threads >= 2:
            wait_for_quiet(setup)
        timing = render(setup, scene, spp, threads, seed, image)
        print(f"  {name:22} {spp:5} spp: {timing['cpu']:7.2f} CPU s, {timing['wall']:7.2f} wall s, "
              f"other work {timing['other_load']:.2f} cores", flush=True)
        if threads < 2 or timing["other_load"] <= setup.max_other_load or setup.waited >= setup.max_wait:
            break
    return {"renderer": name, "spp": spp, "image": str(image), "attempts": attempt + 1, **timing}


def run_block(setup, scene, threads, spps, repeat):
    """One repetition's renders of a scene on a thread count: pmjtrace's 1-spp run, then every
    spp with every renderer, scored. Returns their records."""
    seed = repeat + 1
    print(f"repetition {seed}, {scene}, {threads} thread(s): load {load_text()}", flush=True)
    common = {"scene": scene, "threads": threads, "seed": seed}
    records = [{**common, **render_quietly(setup, pmjtrace_render, FIXED, scene, 1, threads, seed)}]
    for spp in spps:
        for name, render in renderers(repeat):
            records.append({**common, **render_quietly(setup, render, name, scene, spp, threads, seed)})
    score(setup, scene, records[1:])
    return records


def run(setup, args):
    records = []
    for repeat in range(args.repeats):
        for scene in args.scenes:
            for threads in args.threads:
                records += run_block(setup, scene, threads, args.spp or SCENE_SPP[scene], repeat)
    return records


# --- tables ---

def medians(records):
    """By (scene, threads, renderer, spp): median CPU, wall and process CPU seconds, mean RMSE,
    median and largest load of other work."""
    groups = {}
    for r in records:
        groups.setdefault((r["scene"], r["threads"], r["renderer"], r["spp"]), []).append(r)
    return {key: {"cpu": statistics.median(r["cpu"] for r in rs),
                  "wall": statistics.median(r["wall"] for r in rs),
                  "process_cpu": statistics.median(r["process_cpu"] for r in rs),
                  "rmse": statistics.mean(r["rmse"] for r in rs) if "rmse" in rs[0] else None,
                  "other_load": statistics.median(r["other_load"] for r in rs),
                  "other_load_max": max(r["other_load"] for r in rs)}
            for key, rs in groups.items()}


def timings(summary, scene, threads, spps):
    """Per way of timing, its rows over spp in compare_scenes.time_to_error's form."""
    fixed = summary[(scene, threads, FIXED, 1)]

    def rows(renderer, cpu, wall):
        runs = [(n, summary[(scene, threads, renderer, n)]) for n in spps]
        return [{"spp": n, "rmse_mean": s["rmse"], "cpu_seconds_mean": cpu(n, s), "seconds_mean": wall(n, s)}
                for n, s in runs]

    def measured(key):
        return lambda n, s: s[key]

    def net(key):  # less the fixed cost, which a 1-spp run measures with one sample in it
        return lambda n, s: (s[key] - fixed[key]) * n / (n - 1)
    out = {f"{PMJTRACE}, process": rows(PMJTRACE, measured("cpu"), measured("wall")),
           f"{PMJTRACE}, net": rows(PMJTRACE, net("cpu"), net("wall"))}
    for sampler in MITSUBA_SAMPLERS:
        out[f"Mitsuba {sampler}"] = rows(f"Mitsuba {sampler}", measured("cpu"), measured("wall"))
    return out


def throughput(rows):
    """Million samples per CPU-second at the largest spp."""
    last = max(rows, key=lambda r: r["spp"])
    return WIDTH * HEIGHT * last["spp"] / last["cpu_seconds_mean"] * 1e-6


def to_target(rows, target):
    """(spp, CPU s, text) to reach the target RMSE, or None. The text marks with <= a target
    already met at the smallest spp, which bounds the figures from above."""
    reached = time_to_error(rows, target)
    if reached is None:
        return None
    bound = "<= " if min(rows, key=lambda r: r["spp"])["rmse_mean"] <= target else ""
    return reached[0], reached[1], f"{bound}{reached[1]:.2f} s at {bound}{reached[0]:.0f} spp"


def print_details(summary, scene, threads, spps):
    block = [s for (sc, t, _, _), s in summary.items() if (sc, t) == (scene, threads)]
    print(f"\n{scene}, {threads} thread(s) (other work kept "
          f"{statistics.median(s['other_load'] for s in block):.2f} cores busy: the median over the "
          f"configurations' medians; {max(s['other_load_max'] for s in block):.2f} at most)\n")
    print("| renderer | spp | CPU s | wall s | CPU/wall | child process CPU s | RMSE | Msamples per CPU-s |")
    print("|---|---|---|---|---|---|---|---|")
    fixed = summary[(scene, threads, FIXED, 1)]
    print(f"| {FIXED} (fixed cost) | 1 | {fixed['cpu']:.2f} | {fixed['wall']:.2f} | "
          f"{fixed['cpu'] / fixed['wall']:.2f} | {fixed['process_cpu']:.2f} | | |")
    for renderer in [PMJTRACE] + [f"Mitsuba {s}" for s in MITSUBA_SAMPLERS]:
        for n in spps:
            s = summary[(scene, threads, renderer, n)]
            print(f"| {renderer} | {n} | {s['cpu']:.2f} | {s['wall']:.2f} | {s['cpu'] / s['wall']:.2f} | "
                  f"{s['process_cpu']:.2f} | {s['rmse']:.4g} | {WIDTH * HEIGHT * n / s['cpu'] * 1e-6:.2f} |")


def print_summary(summary, args):
    target = args.rmse
    print(f"\nSummary: Msamples per CPU-s at the largest spp, and CPU s to RMSE {target:g}\n")
    print(f"| scene | threads | renderer, timing | Msamples per CPU-s | RMSE at the largest spp | to RMSE {target:g} |")
    print("|---|---|---|---|---|---|")
    ratios = []
    for scene in args.scenes:
        spps = args.spp or SCENE_SPP[scene]
        for threads in args.threads:
            ways = timings(summary, scene, threads, spps)
            for name, rows in ways.items():
                reached = to_target(rows, target)
                last = max(rows, key=lambda r: r["spp"])
                cell = reached[2] if reached else f"not reached at {last['spp']} spp"
                print(f"| {scene} | {threads} | {name} | {throughput(rows):.2f} | {last['rmse_mean']:.4g} | {cell} |")
            ratios += [(scene, threads, p, m, ways[p], ways[m]) for p in ways if p.startswith(PMJTRACE)
                       for m in ways if m.startswith("Mitsuba")]
    print(f"\npmjtrace over Mitsuba: CPU seconds to RMSE {target:g} (above 1: pmjtrace is slower) and "
          "Msamples per CPU-s (below 1: pmjtrace is slower)\n")
    print(f"| scene | threads | pmjtrace timing | Mitsuba sampler | CPU s to {target:g} | Msamples per CPU-s |")
    print("|---|---|---|---|---|---|")
    for scene, threads, p, m, prows, mrows in ratios:
        a, b = to_target(prows, target), to_target(mrows, target)
        time_ratio = f"{a[1] / b[1]:.2f}" if a and b and "<=" not in a[2] + b[2] else "not bracketed"
        print(f"| {scene} | {threads} | {p.split(', ')[1]} | {m.split(' ')[1]} | {time_ratio} | "
              f"{throughput(prows) / throughput(mrows):.2f} |")


def print_header(setup, args, load_before):
    print(f"\nCPU: {cpu_description()}, {os.cpu_count()} CPUs. Load average (1, 5, 15 min) before the run: "
          f"{load_before}; after: {load_text()}. Waited {setup.waited:.0f} s for other work.")
    print(f"pmjtrace: a copy of {args.pmjtrace} ({setup.pmjtrace_described}), "
          f"extra arguments: {' '.join(args.pmjtrace_args) or 'none'}. "
          + ", ".join(f"{k} {v}" for k, v in setup.versions.items())
          + f", LLVM {setup.env['DRJIT_LIBLLVM_PATH']}.")
    print(f"{WIDTH}x{HEIGHT}, {MAX_DEPTH} path segments, no Russian roulette, box filter; "
          f"{args.repeats} repetition(s) (seeds 1..{args.repeats}): CPU and wall seconds are medians, "
          "RMSE the mean, against tests/references/anchor-SCENE.exr.")
    print("Timed (user+sys CPU s): pmjtrace's rows, its whole `pmjtrace render` process, one pass "
          "(`process`; `net` less the 1-spp run, times N/(N-1)); Mitsuba's rows, its mi.render call "
          "alone with kernels compiled (the child process, with Python start-up, scene load and "
          "EXR write, in its own column).")


def main(argv):
    args = parse_arguments(argv)
    load_before = load_text()
    setup = make_setup(args)
    records = run(setup, args)
    (args.output_dir / "results.json").write_text(json.dumps(records, indent=1))
    summary = medians(records)
    print_header(setup, args, load_before)
    for scene in args.scenes:
        for threads in args.threads:
            print_details(summary, scene, threads, args.spp or SCENE_SPP[scene])
    print_summary(summary, args)


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except Failure as e:
        sys.exit(f"bench_peers.py: error: {e}")
    except subprocess.CalledProcessError as e:
        sys.exit(f"bench_peers.py: error: {e}")
