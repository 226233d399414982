#!/usr/bin/python3
"""Run pmjtrace renders and sweeps as tasks on Dask distributed: a render split into sample
ranges and merged exactly, a compare_scenes.py sweep, or a make_references.py run.

Each task runs the pmjtrace binary on its worker, in a folder of its own, on a copy of the
scene's files (and of the reference) that the task carries, so that workers need pmjtrace
but no shared file system. Its output comes back to this process, which writes what the
one-machine command would: `render` merges the ranges (`pmjtrace merge`, bit for bit one
render of all the samples), `compare` joins the CSV rows in compare_scenes.py's order and
plots them, `references` merges each scene's ranges and reduces them with `pmjtrace
reference`.

Without --scheduler a local cluster is started, one single-threaded worker per core. A
worker that dies takes no result with it: its task runs again elsewhere (Dask retries it up
to distributed.scheduler.allowed-failures times). A task whose pmjtrace fails ends the job
with pmjtrace's message.

Usage:
  scripts/farm.py render scenes/cornell-box.gltf --spp 1024 --parts 8 -o cornell.exr [render options]
  scripts/farm.py compare -o results --only cornell-box --sequences random,pmj02 --spp 4,16,64
  scripts/farm.py references --only cornell-box --spp 8192 --parts 16
  scripts/farm.py --scheduler tcp://HOST:8786 render ...   # an existing cluster (docs/scale-out.md)
"""

import argparse
import json
import logging
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from urllib.parse import unquote

import compare_scenes
import make_references
from script_support import (REPOSITORY, Failure, add_pmjtrace_argument, compare_flags, int_at_least,
                            load_references, name_list, read_compare_csv, reference_image, run_pmjtrace,
                            write_atomically)


# --- what runs on a worker: the standard library only, pickled with this script ---

def run_task(pmjtrace, files, arguments, outputs):
    """Runs `pmjtrace ARGUMENTS` in a fresh folder holding FILES (relative path: bytes) and
    returns the bytes of the OUTPUTS it wrote, with the wall and CPU seconds it took. Raises
    RuntimeError with pmjtrace's stderr when it fails."""
    import resource
    import socket
    import subprocess
    import tempfile
    import time
    from pathlib import Path

    with tempfile.TemporaryDirectory(prefix="pmjtrace-task-") as folder:
        for name, data in files.items():
            path = Path(folder) / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.monotonic()
        try:
            result = subprocess.run([pmjtrace, *arguments], cwd=folder, capture_output=True, text=True)
        except OSError as e:
            raise RuntimeError(f"on {socket.gethostname()}: cannot run {pmjtrace}: {e.strerror}") from None
        wall = time.monotonic() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if result.returncode != 0:
            how = (f"was killed by signal {-result.returncode}" if result.returncode < 0
                   else f"exited with {result.returncode}")
            raise RuntimeError(f"on {socket.gethostname()}: pmjtrace {' '.join(arguments)} {how}:\n"
                               f"{result.stderr.strip()}")
        return {"outputs": {name: (Path(folder) / name).read_bytes() for name in outputs},
                "wall": wall, "cpu": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
                "host": socket.gethostname()}


# --- the scene's files, carried by each task ---

def scene_files(scene):
    """The scene file and the external files it names (buffers, images), by the path each has
    relative to the folder pmjtrace runs in: the scene's path as given when it is relative and
    inside the current folder (so that the EXR records the name a one-machine run records),
    else its file name."""
    scene = Path(scene)
    given = Path(os.path.normpath(scene))
    relative = given if not given.is_absolute() and ".." not in given.parts else Path(scene.name)
    try:
        data = scene.read_bytes()
    except OSError as e:
        raise Failure(f"{scene}: {e.strerror}")
    files = {str(relative): data}
    for uri in external_uris(scene, data):
        path = scene.parent / uri
        try:
            files[str(relative.parent / uri)] = path.read_bytes()
        except OSError:
            pass  # pmjtrace names the missing file when it loads the scene
    return str(relative), files


def external_uris(scene, data):
    """The relative URIs of a glTF's buffers and images (pmjtrace refuses any other)."""
    try:
        if data[:4] == b"glTF":  # a GLB: the JSON chunk follows the 12-byte header and its own 8
            length = int.from_bytes(data[12:16], "little")
            document = json.loads(data[20:20 + length])
        else:
            document = json.loads(data)
    except (ValueError, UnicodeDecodeError):
        return []  # pmjtrace reports what is wrong with the file
    uris = []
    for item in [*document.get("buffers", []), *document.get("images", [])]:
        uri = item.get("uri") if isinstance(item, dict) else None
        if isinstance(uri, str) and not uri.startswith("data:") and ":" not in uri:
            uris.append(unquote(uri))
    return uris


# --- the cluster, the tasks, the progress ---

def connect(args):
    """A client of the given cluster, or of a new local one (closed with the client)."""
    from distributed import Client, LocalCluster
    if args.scheduler:
        return Client(args.scheduler)
    if args.scheduler_file:
        return Client(scheduler_file=str(args.scheduler_file))
    # Its workers' warnings about a failed task would repeat the message this script prints.
    cluster = LocalCluster(n_workers=args.workers or os.cpu_count(), threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.ERROR)
    return Client(cluster)


class Progress:
    """One bar for the job: tasks done, samples done, the time left at the rate so far."""

    def __init__(self, tasks, samples):
        self.tasks, self.samples = tasks, samples
        self.tasks_done = self.samples_done = 0
        self.start = time.monotonic()
        self.terminal = sys.stderr.isatty()

    def advance(self, samples):
        self.tasks_done += 1
        self.samples_done += samples
        elapsed = time.monotonic() - self.start
        eta = elapsed * (self.samples - self.samples_done) / self.samples_done if self.samples_done else 0.0
        width = 30
        filled = "#" * int(width * self.samples_done / self.samples)
        line = (f"[{filled:.<{width}}] {self.tasks_done}/{self.tasks} tasks, "
                f"{self.samples_done / 1e6:.1f}/{self.samples / 1e6:.1f} Msamples, ETA {eta:.0f} s")
        print(("\r" + line + "   ") if self.terminal else line, end="" if self.terminal else "\n",
              file=sys.stderr, flush=True)

    def finish(self):
        if self.terminal:
            print(file=sys.stderr)


def run_all(client, pmjtrace, tasks, on_result):
    """Submits TASKS (dicts: key, files, arguments, outputs, samples) and calls on_result(task,
    result) as each completes; the first failure cancels the rest and raises Failure."""
    from distributed import as_completed
    progress = Progress(len(tasks), sum(t["samples"] for t in tasks))
    futures = {}
    for task in tasks:
        future = client.submit(run_task, pmjtrace, task["files"], task["arguments"], task["outputs"],
                               key=task["key"], pure=False, retries=0)
        futures[future] = task
    try:
        for future in as_completed(futures):
            task = futures[future]
            try:
                result = future.result()
            except Exception as e:  # the task's own error, or a worker lost too often
                raise Failure(f"task {task['key']} failed: {e}") from None
            progress.advance(task["samples"])
            on_result(task, result)
    finally:
        progress.finish()
        client.cancel(list(futures))


def split(count, parts):
    """[0, count) as `parts` nearly equal ranges (start, count), none empty."""
    parts = min(parts, count)
    edges = [count * k // parts for k in range(parts + 1)]
    return [(a, b - a) for a, b in zip(edges, edges[1:])]


def image_pixels(arguments):
    """The pixel count of a render with these arguments, for the progress bar: from --res, or
    512 rows (the camera's aspect is not known here, so this is an estimate)."""
    if "--res" in arguments:
        w, h = arguments[arguments.index("--res") + 1].split("x")
        return int(w) * int(h)
    return 512 * 512


# Options that name a file the render reads besides the scene.
FILE_OPTIONS = ("--env",)


def option_files(arguments, base):
    """The arguments with each file they name (FILE_OPTIONS, relative to base) replaced by its
    file name, and those files' bytes by name: the EXR records the name alone, so that the
    worker's render records what a one-machine run does."""
    arguments, files = list(arguments), {}
    for k, argument in enumerate(arguments[:-1]):
        if argument in FILE_OPTIONS:
            path = Path(base) / arguments[k + 1]
            try:
                files[path.name] = path.read_bytes()
            except OSError as e:
                raise Failure(f"{argument} {arguments[k + 1]}: {e.strerror}")
            arguments[k + 1] = path.name
    return arguments, files


def range_tasks(key, scene, spp, parts, arguments, base):
    """The tasks rendering [0, spp) of a scene in `parts` ranges, each to part.exr; the
    arguments name files relative to base."""
    scene_argument, files = scene_files(scene)
    arguments, extra = option_files(arguments, base)
    files = {**files, **extra}
    pixels = image_pixels(arguments)
    return [{"key": f"{key}-{start}:{count}", "files": files, "outputs": ["part.exr"], "samples": pixels * count,
             "range": (start, count),
             "arguments": ["render", scene_argument, *arguments, "--sample-range", f"{start}:{count}",
                           "--threads", "1", "-o", "part.exr"]}
            for start, count in split(spp, parts)]


def merge_parts(pmjtrace, parts, spp, output):
    """Writes the merged render of the parts' EXR bytes to output; returns the merge's seconds."""
    start = time.monotonic()
    with tempfile.TemporaryDirectory() as folder:
        paths = []
        for (first, count), data in sorted(parts.items()):
            path = Path(folder) / f"part-{first}-{count}.exr"
            path.write_bytes(data)
            paths.append(str(path))
        run_pmjtrace(pmjtrace, ["merge", *paths, "-o", str(output), "--spp", str(spp)])
    return time.monotonic() - start


class Timing:
    """The tasks' wall and CPU seconds, and the job's."""

    def __init__(self):
        self.start = time.monotonic()
        self.walls, self.cpus, self.hosts = [], [], set()

    def add(self, result):
        self.walls.append(result["wall"])
        self.cpus.append(result["cpu"])
        self.hosts.add(result["host"])

    def report(self, merge_seconds):
        wall = time.monotonic() - self.start
        print(f"{len(self.walls)} tasks on {len(self.hosts)} host(s): job wall {wall:.2f} s, "
              f"task CPU {sum(self.cpus):.2f} s (per task: wall {sum(self.walls) / len(self.walls):.2f} s mean, "
              f"{max(self.walls):.2f} s max), merge {merge_seconds:.2f} s")


# --- the commands ---

# render options that the split itself decides, or that a split render cannot have.
SPLIT_OWNS = {"--sample-range", "--resume", "--adaptive", "-o", "--output", "--threads", "--spp", "--png",
              "--png-spp", "--time-limit", "--debug-sample"}


def farm_render(args, client):
    owned = [a for a in args.render_arguments if a.split("=")[0] in SPLIT_OWNS]
    if owned:
        raise Failure(f"{owned[0]}: farm.py render sets it itself or cannot split such a render")
    tasks = range_tasks("render", args.scene, args.spp, args.parts, args.render_arguments, Path.cwd())
    parts, timing = {}, Timing()

    def collect(task, result):
        parts[task["range"]] = result["outputs"]["part.exr"]
        timing.add(result)

    run_all(client, str(args.pmjtrace), tasks, collect)
    merge_seconds = merge_parts(args.pmjtrace, parts, args.spp, args.output)
    timing.report(merge_seconds)
    print(f"{args.output}: {args.spp} spp in {len(parts)} ranges")


def farm_compare(args, client):
    references = load_references()
    tasks = []
    for name in args.only:
        record = references[name]
        scene_argument, files = scene_files(REPOSITORY / record["scene"])
        flags, flag_files = option_files(compare_flags(record["flags"]), REPOSITORY)
        files = {**files, **flag_files, "reference.exr": reference_image(REPOSITORY, name).read_bytes()}
        w, h = record["resolution"].split("x")
        spp_total = sum(int(s) for s in args.spp.split(","))
        for sequence in args.sequences.split(","):
            tasks.append({"key": f"compare-{name}-{sequence}", "files": files, "outputs": ["rows.csv"],
                          "samples": int(w) * int(h) * spp_total * args.seeds, "name": name, "sequence": sequence,
                          "arguments": ["compare", scene_argument, "--reference", "reference.exr", "--csv",
                                        "rows.csv", "--sequences", sequence, "--spp", args.spp, "--seeds",
                                        str(args.seeds), *(["--adaptive", args.adaptive] if args.adaptive else []),
                                        *flags]})
    csvs, timing = {}, Timing()

    def collect(task, result):
        csvs[(task["name"], task["sequence"])] = result["outputs"]["rows.csv"].decode()
        timing.add(result)

    run_all(client, str(args.pmjtrace), tasks, collect)
    timing.report(0.0)
    args.output_dir.mkdir(parents=True, exist_ok=True)
    for name in args.only:
        # The rows compare_scenes.py writes: the scene as it names it, the sequences in order.
        scene_column = str(REPOSITORY / references[name]["scene"])
        lines = []
        for sequence in args.sequences.split(","):
            header, *rows = csvs[(name, sequence)].splitlines()
            lines = lines or [header]
            lines += [scene_column + row[row.index(","):] for row in rows]
        csv_path = args.output_dir / f"{name}.csv"
        write_atomically(csv_path, ("\n".join(lines) + "\n").encode())
        subprocess.run([sys.executable, str(REPOSITORY / "scripts" / "plot_compare.py"), str(csv_path), "-o",
                        str(args.output_dir)], check=True, stdout=subprocess.DEVNULL)
        rows = read_compare_csv(csv_path)
        compare_scenes.print_table(name, rows, args.rmse)
        compare_scenes.print_adaptive_table(name, rows)


def farm_references(args, client):
    tasks = []
    for name in args.only:
        scene, arguments = make_references.render_arguments(name)
        for task in range_tasks(f"reference-{name}", REPOSITORY / scene, args.spp, args.parts, arguments, REPOSITORY):
            tasks.append({**task, "name": name})
    parts, timing = {name: {} for name in args.only}, Timing()
    args.output_dir.mkdir(parents=True, exist_ok=True)
    record_file = args.output_dir / "references.json"
    records = json.loads(record_file.read_text()) if record_file.exists() else {}
    merge_seconds, seconds = 0.0, {}
    with tempfile.TemporaryDirectory() as work:
        def collect(task, result):
            nonlocal merge_seconds
            name = task["name"]
            parts[name][task["range"]] = result["outputs"]["part.exr"]
            seconds[name] = seconds.get(name, 0.0) + result["wall"]  # the record's: one thread's time
            timing.add(result)
            if len(parts[name]) < len(split(args.spp, args.parts)):
                return
            full = Path(work) / f"{name}.exr"
            merge_seconds += merge_parts(args.pmjtrace, parts.pop(name), args.spp, full)
            args.threads = 1
            records[name] = make_references.reduce_render(args, name, full, seconds[name])
            ordered = {n: records[n] for n in make_references.SCENES if n in records}
            write_atomically(record_file, (json.dumps(ordered, indent=2) + "\n").encode())
            write_atomically(args.output_dir / "README.md", make_references.readme(ordered).encode())
            if args.keep_renders:
                args.keep_renders.mkdir(parents=True, exist_ok=True)
                shutil.copy(full, args.keep_renders / full.name)

        run_all(client, str(args.pmjtrace), tasks, collect)
    timing.report(merge_seconds)


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="an existing cluster's scheduler, tcp://HOST:PORT")
    where.add_argument("--scheduler-file", type=Path, help="an existing cluster's scheduler file (dask scheduler "
                                                           "--scheduler-file)")
    parser.add_argument("--workers", type=int_at_least(1), help="local cluster: workers (default: one per core)")
    add_pmjtrace_argument(parser)
    commands = parser.add_subparsers(dest="command", required=True)

    render = commands.add_parser("render", help="one render split into sample ranges, merged exactly",
                                 description="Options after the scene that farm.py does not know go to "
                                             "pmjtrace render (--res, --sequence, --seed, --max-depth, ...).")
    render.add_argument("scene", type=Path)
    render.add_argument("--spp", type=int_at_least(1), required=True)
    render.add_argument("--parts", type=int_at_least(1), required=True, help="sample ranges (tasks)")
    render.add_argument("-o", "--output", type=Path, required=True)

    references = load_references()
    compare = commands.add_parser("compare", help="compare_scenes.py's sweep, a task per scene and sequence")
    compare.add_argument("-o", "--output-dir", type=Path, required=True)
    compare.add_argument("--only", type=name_list(references, "reference"), default=list(references))
    compare.add_argument("--sequences", default=compare_scenes.SEQUENCES)
    compare.add_argument("--spp", default=compare_scenes.SPP)
    compare.add_argument("--seeds", type=int_at_least(1), default=4)
    compare.add_argument("--adaptive", help="adaptive thresholds for compare --adaptive, comma-separated")
    compare.add_argument("--rmse", type=float, help="the error to reach (default: random's at the largest spp)")

    refs = commands.add_parser("references", help="make_references.py, each scene split into sample ranges")
    refs.add_argument("--only", type=name_list(make_references.SCENES, "scene"), default=list(make_references.SCENES))
    refs.add_argument("--spp", type=int_at_least(4), default=8192)
    refs.add_argument("--parts", type=int_at_least(1), default=8, help="sample ranges per scene (default: 8)")
    refs.add_argument("--output-dir", type=Path, default=REPOSITORY / "tests" / "references")
    refs.add_argument("--keep-renders", type=Path, help="keep the merged renders in this directory")

    args, rest = parser.parse_known_args(argv)
    if args.command == "render":
        args.render_arguments = rest
    elif rest:
        parser.error(f"unrecognized arguments: {' '.join(rest)}")
    return args


def main(argv):
    args = parse_args(argv)
    if not args.pmjtrace.exists():
        raise Failure(f"no pmjtrace at {args.pmjtrace} (build it with scripts/setup.sh or pass --pmjtrace)")
    args.pmjtrace = args.pmjtrace.resolve()
    client = connect(args)
    try:
        {"render": farm_render, "compare": farm_compare, "references": farm_references}[args.command](args, client)
    finally:
        cluster = client.cluster  # a local one, started here
        client.close()
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except Failure as e:
        sys.exit(f"farm.py: error: {e}")
    except subprocess.CalledProcessError as e:
        sys.exit(f"farm.py: error: {e}")
