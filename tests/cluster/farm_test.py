#!/usr/bin/python3
"""scripts/farm.py on a real Dask cluster: a `dask scheduler` and two `dask worker` processes
on 127.0.0.1. A split render and a small compare sweep equal their one-machine runs; a worker
killed in the middle of a task costs nothing (the task runs again on the other, and the image
is still exact); a task whose pmjtrace fails, by a bad scene or a crash, ends the job with
pmjtrace's message instead of hanging; and the default local cluster gives the same image.

Usage: farm_test.py PMJTRACE REPOSITORY
"""

import csv
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

pmjtrace, repository = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve()
farm = [sys.executable, str(repository / "scripts" / "farm.py")]
scene = repository / "scenes" / "cornell-box.gltf"
render_options = ["--res", "40x30", "--sequence", "pmj02", "--max-depth", "4"]
JOB_SECONDS = 300  # far beyond any of these jobs: reaching it means a hang
failures = []


def fail(message):
    print("FAIL:", message, flush=True)
    failures.append(message)


def identical(a, b):
    """Every channel of two EXRs, the exact state included, agrees bit for bit."""
    return subprocess.run(["idiff", "-a", "-fail", "0", "-failpercent", "0", "-warn", "0", str(a), str(b)],
                          capture_output=True).returncode == 0


def run_farm(arguments, **kwargs):
    return subprocess.run([*farm, *arguments], capture_output=True, text=True, timeout=JOB_SECONDS, **kwargs)


class Cluster:
    """A scheduler and two single-threaded workers, each its own process; their temporary
    folders in `work` (a killed worker leaves its task's folder behind)."""

    def __init__(self, work):
        self.file = work / "scheduler.json"
        env = {**os.environ, "TMPDIR": str(work)}
        quiet = {"stdout": subprocess.DEVNULL, "stderr": open(work / "cluster.log", "w"), "env": env}
        self.scheduler = subprocess.Popen(["dask", "scheduler", "--host", "127.0.0.1", "--port", "0",
                                           "--no-dashboard", "--scheduler-file", str(self.file)], **quiet)
        for _ in range(300):
            if self.file.exists() and self.file.stat().st_size:
                break
            time.sleep(0.1)
        self.workers = [subprocess.Popen(["dask", "worker", "--scheduler-file", str(self.file), "--nthreads", "1",
                                          "--no-nanny", "--no-dashboard", "--host", "127.0.0.1",
                                          "--name", f"worker-{k}"], **quiet) for k in range(2)]
        self.wait_for_workers(2)

    def wait_for_workers(self, count):
        from distributed import Client
        with Client(scheduler_file=str(self.file), timeout=60) as client:
            client.wait_for_workers(count, timeout=120)

    def options(self):
        return ["--scheduler-file", str(self.file)]

    def close(self):
        for p in [*self.workers, self.scheduler]:
            if p.poll() is None:
                p.terminate()
        for p in [*self.workers, self.scheduler]:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def one_machine_render(work, spp):
    out = work / f"one-{spp}.exr"
    subprocess.run([str(pmjtrace), "render", str(scene), *render_options, "--spp", str(spp), "-o", str(out)],
                   check=True, capture_output=True)
    return out


def split_render(cluster, work):
    out = work / "farm.exr"
    r = run_farm([*cluster.options(), "--pmjtrace", str(pmjtrace), "render", str(scene), "--spp", "24",
                  "--parts", "5", *render_options, "-o", str(out)])
    if r.returncode != 0:
        return fail(f"split render failed: {r.stderr.strip()[-2000:]}")
    if "tasks on" not in r.stdout:
        fail(f"no timing report: {r.stdout}")
    if not identical(out, one_machine_render(work, 24)):
        fail("24 spp in 5 ranges on the cluster differs from one render of 24 spp")


def compare_sweep(cluster, work):
    arguments = ["--only", "cornell-box", "--sequences", "random,pmj02", "--spp", "4,16", "--seeds", "2"]
    r = run_farm([*cluster.options(), "--pmjtrace", str(pmjtrace), "compare", "-o", str(work / "farm-compare"),
                  *arguments])
    if r.returncode != 0:
        return fail(f"compare sweep failed: {r.stderr.strip()[-2000:]}")
    subprocess.run([sys.executable, str(repository / "scripts" / "compare_scenes.py"), "-o", str(work / "compare"),
                    "--pmjtrace", str(pmjtrace), *arguments], check=True, capture_output=True)
    timings = {"seconds_mean", "samples_per_s", "cpu_seconds_mean"}

    def rows(path):  # as text, which also compares the nan cells
        with open(path, newline="") as f:
            return [{k: v for k, v in row.items() if k not in timings} for row in csv.DictReader(f)]

    farmed = rows(work / "farm-compare" / "cornell-box.csv")
    alone = rows(work / "compare" / "cornell-box.csv")
    if len(alone) != 4 or farmed != alone:
        fail(f"the farmed compare rows differ from compare_scenes.py's:\n{farmed}\n{alone}")
    if not (work / "farm-compare" / "compare_cornell-box.png").exists():
        fail("the farmed compare wrote no plot")


def killed_worker(cluster, work):
    """The first render task's pmjtrace waits for a gate file; the worker running it is killed
    while it waits; the job still completes, exactly."""
    gate, started = work / "gate", work / "started"
    wrapper = work / "gated-pmjtrace"
    wrapper.write_text(f"""#!/bin/sh
# The first render waits: it records its worker (its parent) and blocks until the gate opens.
if [ "$1" = render ] && mkdir "{work}/claimed" 2> /dev/null; then
  echo $PPID > "{started}.tmp" && mv "{started}.tmp" "{started}"
  while [ ! -e "{gate}" ]; do sleep 0.05; done
fi
exec "{pmjtrace}" "$@"
""")
    wrapper.chmod(0o755)
    out = work / "killed.exr"
    job = subprocess.Popen([*farm, *cluster.options(), "--pmjtrace", str(wrapper), "render", str(scene), "--spp",
                            "16", "--parts", "4", *render_options, "-o", str(out)],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        for _ in range(1200):
            if started.exists() or job.poll() is not None:
                break
            time.sleep(0.05)
        if not started.exists():
            job.kill()
            return fail(f"the gated task never started: {job.communicate()[1][-2000:]}")
        victim = int(started.read_text())
        worker_pids = {w.pid for w in cluster.workers}
        if victim not in worker_pids:
            fail(f"the gated task's parent {victim} is not a worker ({worker_pids})")
        os.kill(victim, signal.SIGKILL)
        if job.poll() is not None:
            fail("the job ended before its worker was killed")
        stdout, stderr = job.communicate(timeout=JOB_SECONDS)
    finally:
        gate.touch()  # lets the orphaned wrapper finish
        if job.poll() is None:
            job.kill()
    if job.returncode != 0:
        return fail(f"the job with a killed worker failed: {stderr.strip()[-2000:]}")
    if not identical(out, one_machine_render(work, 16)):
        fail("the render whose worker was killed differs from one render of 16 spp")


def failing_tasks(cluster, work):
    broken = work / "broken.gltf"
    broken.write_text('{"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 7}]}')
    start = time.monotonic()
    r = run_farm([*cluster.options(), "--pmjtrace", str(pmjtrace), "render", str(broken), "--spp", "8",
                  "--parts", "2", "--res", "8x8", "-o", str(work / "broken.exr")])
    if r.returncode == 0:
        fail("a render of a broken scene succeeded")
    elif "broken.gltf" not in r.stderr or "mesh" not in r.stderr:
        fail(f"the failed job does not give pmjtrace's message naming the file: {r.stderr.strip()[-2000:]}")
    if (work / "broken.exr").exists():
        fail("a failed job left an output")
    crashing = work / "crashing-pmjtrace"
    crashing.write_text('#!/bin/sh\n[ "$1" = render ] && kill -SEGV $$\nexec "%s" "$@"\n' % pmjtrace)
    crashing.chmod(0o755)
    r = run_farm([*cluster.options(), "--pmjtrace", str(crashing), "render", str(scene), "--spp", "8", "--parts", "2",
                  "--res", "8x8", "-o", str(work / "crashed.exr")])
    if r.returncode == 0 or "killed by signal 11" not in r.stderr:
        fail(f"a crashing renderer did not fail the job with its signal: {r.stderr.strip()[-2000:]}")
    print(f"failing jobs ended in {time.monotonic() - start:.1f} s", flush=True)


def local_cluster(work):
    out = work / "local.exr"
    r = run_farm(["--workers", "2", "--pmjtrace", str(pmjtrace), "render", str(scene), "--spp", "24", "--parts", "3",
                  *render_options, "-o", str(out)])
    if r.returncode != 0:
        return fail(f"render on the local cluster failed: {r.stderr.strip()[-2000:]}")
    if not identical(out, work / "one-24.exr"):
        fail("24 spp in 3 ranges on the local cluster differs from one render of 24 spp")


def main():
    with tempfile.TemporaryDirectory(prefix="farm-test-") as folder:
        work = Path(folder)
        cluster = Cluster(work)
        try:
            for test in (split_render, compare_sweep, failing_tasks, killed_worker):
                started = time.monotonic()
                test(cluster, work)
                print(f"{test.__name__}: {time.monotonic() - started:.1f} s", flush=True)
        finally:
            cluster.close()
        local_cluster(work)
    sys.exit(1 if failures else 0)


main()
