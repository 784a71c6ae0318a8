#!/usr/bin/env python3
"""clang-tidy over coflow's own sources, with a result cache (deploy/scripts/tidy.sh).

One clang-tidy run per translation unit of BUILD_DIR's compile_commands.json whose file is
under a component folder. A pass over every file takes about 30 min on two cores, so each
file's findings are kept in a cache keyed by what decides them: clang-tidy's version, the
repository's .clang-tidy, the compile command and the preprocessed source (the file and
every header it includes). A file whose key is in the cache is not checked again. The
checkout's and the build folder's paths are replaced by placeholders before hashing, so
that another clone (CI's) hits the same entries. A crashed clang-tidy is a finding and is
never cached.

Prints one line per finding (a header's finding once, however many files include it) and a
total; exit 1 on any finding, 2 on a usage error.
Usage: tidy.py [BUILD_DIR [PATH...]]  (PATHs relative to the checkout: only files under them)
"""

import hashlib
import json
import os
import re
import shlex
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

COMPONENTS = ("agent", "planner", "sim", "mocap_bridge", "hardware_bridge", "runtime", "tools")
FINDING = re.compile(r"^(\S+):(\d+):(\d+): (warning|error): (.*)$")
CHECK_TAIL = re.compile(r"\[[A-Za-z0-9.,-]+\]$")


def fail(message):
    print(f"coflow tidy: {message}", file=sys.stderr)
    sys.exit(2)


def compiler_arguments(entry):
    """The compile command as a list, without ccache in front."""
    args = entry["arguments"] if "arguments" in entry else shlex.split(entry["command"])
    if args and os.path.basename(args[0]) == "ccache":
        args = args[1:]
    return args


def preprocess_arguments(args):
    """The same compiler call, writing the preprocessed source to stdout."""
    out, skip = [], False
    for arg in args:
        if skip:
            skip = False
            continue
        if arg == "-o":
            skip = True
            continue
        if arg == "-c" or arg.startswith("-MF") or arg in ("-MD", "-MMD"):
            continue
        if arg in ("-MT", "-MQ"):
            skip = True
            continue
        out.append(arg)
    # Comments are kept (-C): a NOLINT, or a comment that moves a finding's line, is a
    # change. Line markers are kept too; their paths are normalised before hashing.
    return out + ["-E", "-C"]


def parse_findings(text, root):
    """Finding lines of one clang-tidy output: a message of several lines is cut to its first
    line plus its [check]; paths are made relative to the checkout."""
    findings, open_line = [], None
    for line in text.splitlines():
        if FINDING.match(line):
            if open_line is not None:
                findings.append(open_line)
            open_line = None
            if line.endswith("]"):
                findings.append(line)
            else:
                open_line = line
        elif open_line is not None:
            tail = CHECK_TAIL.search(line)
            if tail:
                findings.append(f"{open_line} {tail.group(0)}")
                open_line = None
    if open_line is not None:
        findings.append(open_line)
    prefix = str(root) + "/"
    return [f[len(prefix):] if f.startswith(prefix) else f for f in findings]


class Tidy:
    def __init__(self, root, build, cache):
        self.root, self.build, self.cache = root, build, cache
        version = subprocess.run(["clang-tidy", "--version"], capture_output=True, text=True,
                                 check=True).stdout
        config = (root / ".clang-tidy").read_bytes()
        self.salt = hashlib.sha256(version.encode() + b"\0" + config).hexdigest()
        self.checked = 0
        self.cached = 0

    def normalise(self, data):
        # The build folder first: it may lie inside the checkout.
        data = data.replace(str(self.build).encode(), b"@BUILD@")
        return data.replace(str(self.root).encode(), b"@ROOT@")

    def key(self, entry, args):
        pre = subprocess.run(preprocess_arguments(args), cwd=entry["directory"],
                             capture_output=True, check=False)
        if pre.returncode != 0:
            return None  # clang-tidy will say why; such a file is never cached
        h = hashlib.sha256(self.salt.encode())
        # Optimisation and debug levels change no finding (what they define is in the
        # preprocessed source); the rest (warnings, standard) may.
        kept = [a for a in args if not (a.startswith("-g") or a.startswith("-O"))]
        h.update(self.normalise(" ".join(kept).encode()))
        h.update(b"\0")
        h.update(self.normalise(pre.stdout))
        return h.hexdigest()

    def check(self, entry):
        args = compiler_arguments(entry)
        key = self.key(entry, args)
        path = self.cache / f"{key}.json" if key else None
        if path is not None and path.exists():
            self.cached += 1
            return json.loads(path.read_text())
        run = subprocess.run(["clang-tidy", "-p", str(self.build), "--quiet", entry["file"]],
                             capture_output=True, text=True, check=False)
        findings = parse_findings(run.stdout, self.root)
        if run.returncode < 0:
            rel = os.path.relpath(entry["file"], self.root)
            findings.append(f"{rel}: clang-tidy terminated by signal {-run.returncode}")
        elif run.returncode != 0 and not findings:
            rel = os.path.relpath(entry["file"], self.root)
            first = (run.stderr.strip().splitlines() or ["no message"])[-1]
            findings.append(f"{rel}: clang-tidy failed ({first})")
        elif path is not None:
            tmp = path.with_suffix(f".tmp{os.getpid()}")
            tmp.write_text(json.dumps(findings))
            tmp.replace(path)
        self.checked += 1
        return findings


def main():
    root = Path(__file__).resolve().parents[2]
    build = Path(sys.argv[1]).resolve() if len(sys.argv) > 1 else root / "build"
    database = build / "compile_commands.json"
    if not database.is_file():
        fail(f"no {database} (run deploy/scripts/build.sh first)")
    cache = Path(os.environ.get("COFLOW_TIDY_CACHE",
                                Path.home() / ".cache" / "coflow-tidy")).resolve()
    cache.mkdir(parents=True, exist_ok=True)
    wanted = re.compile("^" + re.escape(str(root)) + "/(" + "|".join(COMPONENTS) + ")/")
    entries = [e for e in json.loads(database.read_text()) if wanted.match(e["file"])]
    entries = list({e["file"]: e for e in entries}.values())
    if len(sys.argv) > 2:  # only the files under these folders or paths (a developer's pass)
        only = [str((root / p).resolve()) for p in sys.argv[2:]]
        entries = [e for e in entries if any(e["file"].startswith(o) for o in only)]
    if not entries:
        fail(f"no component sources in {database}")
    tidy = Tidy(root, build, cache)
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        results = list(pool.map(tidy.check, entries))
    findings = sorted({f for per_file in results for f in per_file})
    for finding in findings:
        print(finding)
    print(f"coflow tidy: {len(findings)} finding(s) in {len(entries)} files "
          f"({tidy.checked} checked, {tidy.cached} unchanged since a cached pass)")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
