#!/usr/bin/python3
"""Runs pmjtrace render on every hostile case of scripts/make_hostile_scenes.py and checks that
each is refused with a clear message or rendered with finite pixels, as its manifest says.

Usage: hostile_scenes_test.py PMJTRACE REPOSITORY [--only NAME,...] [--keep DIR] [--jobs N]
                              [--timeout SEC] [--memory-limit auto|address-space|sanitizer|none]

Every case runs with a timeout (20 s) and a memory limit, and must: end by itself (no signal,
no timeout, no sanitizer report, no std::bad_alloc), exit with the status expected (2 for a
refusal, 0 for a render), print less than 10 KB on stderr, leave no *.partial file beside the
output, and write no output when it refuses. A refusal's message must contain the manifest's
substrings; a render's EXR must hold no NaN or infinite pixel, plus the case's own checks.
It prints one line per case, PASS or FAIL with what happened, then `N passed, M failed`, and
exits with status 1 if any case failed.

The memory limit. A plain build runs under RLIMIT_AS of 4 GB (set in the child before exec),
so that an allocation of tens of GB fails at once, as std::bad_alloc, instead of being
granted by overcommit and touched page by page. A build with AddressSanitizer (or MSan or
TSan) cannot run under RLIMIT_AS, nor under RLIMIT_DATA: both count the terabytes of shadow
memory the runtime reserves at start, and it aborts ("ReserveShadowMemoryRange failed").
For those the limit is the sanitizer allocator's own: max_allocation_size_mb=2048 (a larger
single allocation is reported, with its stack, and aborts) and hard_rss_limit_mb=4096,
prepended to the *SAN_OPTIONS in the environment, so that options given there win.
--memory-limit auto (the default; or the environment variable PMJTRACE_TEST_MEMORY_LIMIT)
picks the second when the binary contains a sanitizer runtime's entry point (__asan_init,
__msan_init, __tsan_init, __hwasan_init), the first otherwise.

-o /dev/null. The binary writes OUTPUT.partial and renames it over OUTPUT; as root that would
replace /dev/null itself. As root the case therefore runs on a character device of the test's
own with /dev/null's numbers (1, 3) in the work folder, which the binary cannot tell from
/dev/null but by its path; as another user, on /dev/null itself when /dev is not writable.

The module's run_manifest() serves gltf_corpus_test.py as well.
"""

import argparse
import concurrent.futures
import hashlib
import json
import os
import re
import resource
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TIMEOUT_SECONDS = 20
MEMORY_LIMIT_BYTES = 4_000_000_000
STDERR_LIMIT_BYTES = 10 * 1024
SANITIZER_ENTRY_POINTS = (b"__asan_init", b"__msan_init", b"__tsan_init", b"__hwasan_init")
SANITIZER_OPTIONS = ("ASAN_OPTIONS", "MSAN_OPTIONS", "TSAN_OPTIONS", "HWASAN_OPTIONS")
SANITIZER_LIMITS = "max_allocation_size_mb=2048:hard_rss_limit_mb=4096:allocator_may_return_null=0"
# Lines that report a crash or a sanitizer finding, the most telling first. An assertion is
# reported as FILE:LINE and the assertion, without the function signature between them.
REPORT_PATTERNS = (r"ERROR: \w+Sanitizer.*", r"runtime error:.*", r"WARNING: \w+Sanitizer.*",
                   r"(?P<file>[^\s:]+:\d+): .*(?P<assertion>Assertion .* failed)", r"terminate called.*",
                   r".*what\(\):.*")
CHANNELS = "R,G,B,A.R,A.G,A.B,B.R,B.G,B.B"


# --- running the binary ---

def memory_mode(binary, requested):
    """The memory limit to apply: "address-space", "sanitizer" or "none"."""
    if requested != "auto":
        return requested
    try:
        content = Path(binary).read_bytes()
    except OSError:
        return "address-space"
    return "sanitizer" if any(name in content for name in SANITIZER_ENTRY_POINTS) else "address-space"


def child_environment(mode):
    env = dict(os.environ)
    # glibc reserves 64 MB of address space per malloc arena, one per thread on many cores.
    env.setdefault("MALLOC_ARENA_MAX", "2")
    if mode == "sanitizer":
        for name in SANITIZER_OPTIONS:
            env[name] = SANITIZER_LIMITS + (":" + env[name] if env.get(name) else "")
    return env


def limit_address_space():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT_BYTES, MEMORY_LIMIT_BYTES))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def limited(command, mode):
    """The command and the function to run in the child before it, under the memory limit:
    util-linux's prlimit, which sets the limits and execs the command in the same process (a
    preexec_fn is not safe beside the threads that run the cases), or else a preexec_fn."""
    if mode != "address-space":
        return command, None
    prlimit = shutil.which("prlimit")
    if prlimit:
        return [prlimit, f"--as={MEMORY_LIMIT_BYTES}", "--core=0", "--", *command], None
    return command, limit_address_space


class Outcome:
    def __init__(self, returncode, stderr, seconds, timed_out):
        self.returncode, self.stderr, self.seconds, self.timed_out = returncode, stderr, seconds, timed_out


def run(command, mode, timeout):
    """Runs command under the memory limit in a process group of its own (setsid); on timeout
    kills the whole group."""
    command, preexec = limited([str(c) for c in command], mode)
    start = time.monotonic()
    process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, env=child_environment(mode),
                               start_new_session=True, preexec_fn=preexec)
    try:
        _, err = process.communicate(timeout=timeout)
        timed_out = False
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        _, err = process.communicate()
        timed_out = True
    return Outcome(process.returncode, err.decode("utf-8", "replace"), time.monotonic() - start, timed_out)


# --- reading what it wrote and said ---

def exr_stats(path):
    """The R, G, B means and the NaN and infinity counts over the image and class layers of an
    EXR (oiiotool --printstats); a string saying why on failure."""
    for channels in (CHANNELS, "R,G,B"):
        result = subprocess.run(["oiiotool", str(path), "--ch", channels, "--printstats"],
                                capture_output=True, text=True)
        if result.returncode == 0:
            break
    else:
        return f"oiiotool cannot read the EXR: {first_line(result.stderr)}"

    def numbers(label):
        match = re.search(rf"Stats {label}:\s*([^\n(]*)", result.stdout)
        if not match:
            return None
        return [float(x) for x in match.group(1).split()]
    averages, nans, infs = numbers("Avg"), numbers("NanCount"), numbers("InfCount")
    if averages is None or nans is None or infs is None:
        return "oiiotool --printstats printed no statistics"
    return {"mean": averages[:3], "nan": int(sum(nans)), "inf": int(sum(infs))}


def first_line(text):
    lines = [line for line in text.splitlines() if line.strip()]
    return shorten(lines[0]) if lines else "no message"


def shorten(text, width=200):
    text = text.strip()
    return text if len(text) <= width else text[:width - 3] + "..."


def progress_line(line):
    return re.match(r"\s*(\[[#.]*\] )?pass \d+", line) is not None


def message_of(stderr):
    """What pmjtrace said, without its progress lines."""
    return "\n".join(line for line in stderr.splitlines() if line.strip() and not progress_line(line))


def warning_lines(stderr):
    return [line for line in stderr.splitlines() if "warning" in line.lower()]


def error_lines(stderr):
    return [line for line in message_of(stderr).splitlines() if "warning" not in line.lower()]


def crash_report(stderr):
    """What stderr says about a crash: the report line if there is one, else its first line."""
    for pattern in REPORT_PATTERNS:
        match = re.search(pattern, stderr)
        if match:
            if "assertion" in match.groupdict():
                return shorten(f"{match['file']}: {match['assertion']}")
            return shorten(match.group(0))
    message = message_of(stderr)
    return first_line(message) if message else "nothing on stderr"


def sanitizer_report(stderr):
    match = re.search(r"(ERROR: \w+Sanitizer.*|runtime error:.*|WARNING: \w+Sanitizer.*)", stderr)
    return shorten(match.group(0)) if match else None


def contains(text, wanted):
    """Whether text contains the string wanted, or one of the list of alternatives wanted
    (case-insensitively)."""
    options = wanted if isinstance(wanted, list) else [wanted]
    return any(option.lower() in text.lower() for option in options)


def describe(wanted):
    return " or ".join(f"'{w}'" for w in wanted) if isinstance(wanted, list) else f"'{wanted}'"


# --- one case ---

def default_args(defaults, args):
    """The defaults, less those options that args gives itself."""
    out, given = [], set(a for a in args if a.startswith("-"))
    for k in range(0, len(defaults), 2):
        if defaults[k] not in given:
            out += defaults[k:k + 2]
    return out


def prepare_output(case, corpus, work):
    """The -o path, a note on it, and a problem if the case cannot run here."""
    output = case.get("output")
    if output == "/dev/null":
        folder = work / "dev"
        folder.mkdir(parents=True, exist_ok=True)
        device = folder / "null"
        if os.geteuid() == 0:
            try:
                os.mknod(device, stat.S_IFCHR | 0o666, os.makedev(1, 3))
                return device, "a character device 1,3 of the test's own (running as root)", None
            except OSError as e:
                return None, None, f"cannot make a stand-in for /dev/null as root ({e.strerror})"
        if os.access("/dev", os.W_OK):
            return None, None, "/dev is writable: not risking /dev/null"
        return Path("/dev/null"), "/dev/null", None
    if output:
        return corpus / output, None, None
    folder = work / "out" / case["name"]
    folder.mkdir(parents=True, exist_ok=True)
    return folder / "render.exr", None, None


def check_case(binary, case, corpus, work, defaults, mode, timeout):
    """Runs one case; returns (passed, line, the R, G, B means if it rendered)."""
    name = case["name"]
    output, output_note, impossible = prepare_output(case, corpus, work)
    if impossible:
        return False, f"FAIL {name}: not run: {impossible}", None
    existed = output.exists() or output.is_symlink()
    link_target = os.readlink(output) if output.is_symlink() else None
    scene = corpus / case["file"]
    command = [binary, "render", scene, *default_args(defaults, case["args"]), *case["args"], "-o", output]
    try:
        outcome = run(command, mode, timeout)
    except OSError as e:
        return False, f"FAIL {name}: cannot run {binary}: {e.strerror}", None
    problems, happened, mean = [], "", None
    stderr = outcome.stderr

    if outcome.timed_out:
        happened = f"killed by timeout after {timeout:g} s (last said: {crash_report(stderr)})"
        problems.append("timeout")
    elif outcome.returncode < 0:
        signame = signal.Signals(-outcome.returncode).name
        happened = f"{signame} after {outcome.seconds:.1f} s: {crash_report(stderr)}"
        problems.append(f"killed by {signame}")
    else:
        happened = f"exit {outcome.returncode} after {outcome.seconds:.1f} s"
    report = sanitizer_report(stderr)
    if report:
        problems.append(f"sanitizer: {report}")
    if "bad_alloc" in stderr:
        problems.append("std::bad_alloc: an allocation beyond the memory limit was attempted")
    if len(stderr.encode()) > STDERR_LIMIT_BYTES:
        problems.append(f"{len(stderr.encode())} bytes on stderr (limit {STDERR_LIMIT_BYTES})")
    if output.parent == Path("/dev"):
        partial = ["null.partial"] if Path("/dev/null.partial").exists() else []
    else:
        partial = sorted(p.name for p in output.parent.glob("*.partial"))
    if partial:
        problems.append(f"left {', '.join(partial)} behind")

    expect = case["expect"]
    status = outcome.returncode
    if not outcome.timed_out and status >= 0:
        allowed = {"refuse": (2,), "render": (0,), "either": (0, 2)}[expect]
        if status not in allowed:
            problems.append(f"exit status {status}, expected {' or '.join(map(str, allowed))}"
                            + (" (CLI11's own status)" if 100 <= status <= 120 else ""))
        if status == 2:
            happened += ": " + first_line("\n".join(error_lines(stderr)) or stderr)
            message = message_of(stderr)
            for wanted in case["message"]:
                if not contains(message, wanted):
                    problems.append(f"the message does not name {describe(wanted)}")
            if "message<1000" in case.get("checks", []):
                length = len("\n".join(error_lines(stderr)))
                if length >= 1000:
                    problems.append(f"the message is {length} characters long")
            if not existed and (output.exists() or output.is_symlink()):
                problems.append("refused, yet wrote the output")
        elif status == 0:
            stats = exr_stats(output) if output.is_file() else "exit 0 but no EXR written"
            problems += check_render(case, stats, stderr)
            if isinstance(stats, dict):
                mean = stats["mean"]
                happened += ": rendered, mean " + " ".join(f"{m:.3g}" for m in mean)
            warnings = warning_lines(stderr)
            if warnings:
                happened += f"; {len(warnings)} warning(s): {shorten(warnings[0], 160)}"
        else:
            happened += f": {crash_report(stderr)}"

    problems += check_files(case, corpus, output, link_target, output_note)
    note = f" [-o {output_note}]" if output_note else ""
    happened = happened.replace(f"{corpus}/", "")  # the temporary folder says nothing
    if problems:
        return False, f"FAIL {name}: {'; '.join(problems)} -- {happened}{note}", mean
    return True, f"PASS {name}: {happened}{note}", mean


def compare_pictures(cases, results):
    """Fails each case whose means differ from those of its same_as case by more than 10%."""
    means = {case["name"]: result[2] for case, result in zip(cases, results)}
    out = []
    for case, (passed, line, mean) in zip(cases, results):
        reference = case.get("same_as")
        if reference and mean is not None and means.get(reference) is not None:
            expected = means[reference]
            if any(abs(m - e) > 0.1 * abs(e) + 1e-6 for m, e in zip(mean, expected)):
                problem = (f"means differ from {reference}'s " + " ".join(f"{e:.3g}" for e in expected) +
                           " (the same picture, stored another way)")
                line = (line.replace("PASS", "FAIL", 1).replace(": ", f": {problem} -- ", 1) if passed
                        else line.replace(" -- ", f"; {problem} -- ", 1))
                passed = False
        out.append((passed, line, mean))
    return out


def check_render(case, stats, stderr):
    """The problems of a render, from its EXR's statistics (exr_stats) and its stderr."""
    problems = []
    if isinstance(stats, str):
        return [stats]
    if stats["nan"] or stats["inf"]:
        problems.append(f"{stats['nan']} NaN and {stats['inf']} infinite pixel values")
    warnings = warning_lines(stderr)
    for wanted in case.get("warning", []):
        if not any(contains(line, wanted) for line in warnings):
            problems.append(f"no warning names {describe(wanted)}")
    policy = case.get("warnings")
    if policy == "none" and warnings:
        problems.append(f"unexpected warning: {shorten(warnings[0], 160)}")
    if policy == "one" and len(warnings) != 1:
        problems.append(f"{len(warnings)} warnings, not one")
    if policy in ("named", "one"):
        stray = [w for w in warnings if not all(contains(w, wanted) for wanted in case.get("warning", []))]
        if stray:
            problems.append(f"a warning not about {', '.join(map(describe, case['warning']))}: "
                            f"{shorten(stray[0], 160)}")
    mean = stats["mean"]
    checks = case.get("checks", [])
    if "nonzero-mean" in checks and not (sum(mean) > 0):
        problems.append("the image is black")
    if "lit" in checks and not (sum(mean) > 0) and not warnings:
        problems.append("the image is black and no warning says why")
    if "grey" in checks:
        spread = max(mean) - min(mean)
        if spread > 0.05 * max(mean) + 1e-6:
            problems.append("R, G, B means differ: " + " ".join(f"{m:.4g}" for m in mean) + " (not grey)")
    return problems


def check_files(case, corpus, output, link_target, output_note):
    problems = []
    for path, digest in case.get("unchanged", {}).items():
        try:
            if hashlib.sha256((corpus / path).read_bytes()).hexdigest() != digest:
                problems.append(f"{path} was changed")
        except OSError:
            problems.append(f"{path} is gone")
    if "symlink-kept" in case.get("checks", []):
        if not output.is_symlink():
            problems.append(f"the symlink {output.name} was replaced")
        elif os.readlink(output) != link_target:
            problems.append(f"the symlink {output.name} points elsewhere")
    if case.get("output") == "/dev/null":
        try:
            st = os.lstat(output)
            if not stat.S_ISCHR(st.st_mode) or st.st_rdev != os.makedev(1, 3):
                problems.append(f"{output_note} was replaced")
        except OSError:
            problems.append(f"{output_note} was removed")
    return problems


# --- the whole manifest ---

def run_manifest(description, generator, defaults, argv=None):
    """Parses the command line, generates the corpus with scripts/GENERATOR into a temporary
    folder, runs every case, prints the results; returns the exit status."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("pmjtrace", type=Path)
    parser.add_argument("repository", type=Path)
    parser.add_argument("--only", help="comma-separated case names to run")
    parser.add_argument("--keep", type=Path, help="write the corpus and the outputs into this folder and keep them")
    parser.add_argument("--jobs", type=int, default=min(4, os.cpu_count() or 1), help="cases run at once")
    parser.add_argument("--timeout", type=float, default=TIMEOUT_SECONDS, help="seconds per case")
    parser.add_argument("--memory-limit", choices=("auto", "address-space", "sanitizer", "none"),
                        default=os.environ.get("PMJTRACE_TEST_MEMORY_LIMIT", "auto"))
    args = parser.parse_args(argv)
    binary = args.pmjtrace.resolve()
    if not os.access(binary, os.X_OK):
        print(f"FAIL: {args.pmjtrace} is not an executable")
        return 1
    mode = memory_mode(binary, args.memory_limit)
    temporary = None
    if args.keep:
        work = args.keep.resolve()
        if work.exists():
            shutil.rmtree(work)
        work.mkdir(parents=True)
    else:
        temporary = tempfile.TemporaryDirectory(prefix="pmjtrace-corpus-")
        work = Path(temporary.name)
    try:
        corpus = work / "corpus"
        made = subprocess.run([sys.executable, str(args.repository / "scripts" / generator), str(corpus)],
                              capture_output=True, text=True)
        if made.returncode != 0:
            print(f"FAIL: {generator} failed: {made.stderr.strip()}")
            return 1
        cases = json.loads((corpus / "cases.json").read_text())["cases"]
        if args.only:
            wanted = args.only.split(",")
            unknown = [n for n in wanted if n not in {c["name"] for c in cases}]
            if unknown:
                print(f"FAIL: no case named {', '.join(unknown)}")
                return 1
            cases = [c for c in cases if c["name"] in wanted]
        limit = {"address-space": f"RLIMIT_AS {MEMORY_LIMIT_BYTES / 1e9:g} GB",
                 "sanitizer": f"sanitizer allocator limits ({SANITIZER_LIMITS})", "none": "none"}[mode]
        print(f"{len(cases)} cases from {generator}; timeout {args.timeout:g} s; memory limit: {limit}")
        with concurrent.futures.ThreadPoolExecutor(max(1, args.jobs)) as pool:
            futures = [pool.submit(check_case, binary, case, corpus, work, defaults, mode, args.timeout)
                       for case in cases]
            results = compare_pictures(cases, [f.result() for f in futures])
        for _, line, _ in results:
            print(line)
        failed = sum(1 for passed, _, _ in results if not passed)
        print(f"{len(results) - failed} passed, {failed} failed")
        return 1 if failed else 0
    finally:
        if temporary:
            temporary.cleanup()


if __name__ == "__main__":
    sys.exit(run_manifest(__doc__.split("\n\n")[0], "make_hostile_scenes.py", ["--res", "8x8", "--spp", "1"]))
