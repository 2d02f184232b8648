#!/usr/bin/env python3
"""Mutation score of the verification catalogue (docs/verification.md, mutation score).

Applies each plausible implementation error of verification/mutants/mutants.toml, one at a time, to a
copy of the source tree (the working tree is never touched), rebuilds `shearbox`, runs
`shearbox verify --json` for every registered contact law, and reports which catalogue cases kill the
mutant. A mutant is killed when a case fails or verify stops with an error (a crash or a time-out
counts, and is reported as such). Exit status: 0 every mutant killed; 1 a mutant survived, did not
apply (its `from` line is not in the file exactly once) or did not compile; 2 bad arguments, or the
unmutated tree does not pass its own catalogue.

  python3 scripts/mutation.py [--work DIR] [--only NAME ...] [--report FILE.md] [--json FILE.json]
  python3 scripts/mutation.py --check     # only that every mutant applies to this tree (no build)
"""
import argparse
import filecmp
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MUTANTS = os.path.join(ROOT, "verification", "mutants", "mutants.toml")


def tracked_files():
    """The files of the tree: git's list when this is a checkout, else everything outside build folders."""
    try:
        out = subprocess.run(["git", "-C", ROOT, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                             check=True, capture_output=True).stdout.decode()
        return [f for f in out.split("\0") if f and os.path.isfile(os.path.join(ROOT, f))]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for d, dirs, names in os.walk(ROOT):
            dirs[:] = [x for x in dirs if not x.startswith(("build", ".git"))]
            files += [os.path.relpath(os.path.join(d, n), ROOT) for n in names]
        return files


def sync_tree(src):
    """Copy the tree to src, rewriting only files whose content differs (so make rebuilds little). The
    copies get the time of the copy, not the original's: an older time than the objects built from the
    previous content would hide the change from make."""
    for f in tracked_files():
        a, b = os.path.join(ROOT, f), os.path.join(src, f)
        if os.path.exists(b) and filecmp.cmp(a, b, shallow=False):
            continue
        os.makedirs(os.path.dirname(b), exist_ok=True)
        shutil.copyfile(a, b)
        shutil.copymode(a, b)


def write_atomic(path, text):
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix=".mutation.")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


def build(build_dir, jobs, log):
    r = subprocess.run(["cmake", "--build", build_dir, "--target", "shearbox", "-j", str(jobs)],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    with open(log, "w") as fh:
        fh.write(r.stdout)
    return r.returncode == 0


def verify(exe, law, timeout):
    """(failed case names, problem): problem is None, 'exit N' without JSON, or 'timed out'."""
    try:
        r = subprocess.run([exe, "verify", "--law", law, "--json"], capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return [], f"timed out after {timeout} s"
    try:
        doc = json.loads(r.stdout)
    except json.JSONDecodeError:
        return [], f"exit {r.returncode} ({(r.stderr.strip().splitlines() or ['no message'])[-1][:120]})"
    failed = [c["name"] for c in doc["cases"] if not c["pass"]]
    return failed, None if failed or r.returncode == 0 else f"exit {r.returncode}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--work", default=os.path.join(ROOT, "build-mutation"),
                    help="scratch folder: the tree's copy and its build (default: build-mutation/)")
    ap.add_argument("--only", action="append", default=[], metavar="NAME", help="only these mutants (repeatable)")
    ap.add_argument("--report", help="write the Markdown table here (atomically)")
    ap.add_argument("--json", dest="json_out", help="write the results as JSON here (atomically)")
    ap.add_argument("--jobs", type=int, default=2, help="build jobs (default 2)")
    ap.add_argument("--check", action="store_true",
                    help="only check that every mutant applies to this tree (its `from` occurs once), no build")
    ap.add_argument("--timeout", type=float, default=600, help="seconds allowed to one `shearbox verify` (default 600)")
    args = ap.parse_args()

    with open(MUTANTS, "rb") as fh:
        mutants = tomllib.load(fh)["mutant"]
    names = [m["name"] for m in mutants]
    if len(set(names)) != len(names):
        sys.exit(f"mutation.py: {MUTANTS}: two mutants share a name")
    unknown = [n for n in args.only if n not in names]
    if unknown:
        print(f"mutation.py: --only {unknown[0]}: no such mutant; the mutants are: {', '.join(names)}", file=sys.stderr)
        return 2
    if args.only:
        mutants = [m for m in mutants if m["name"] in args.only]
    if args.check:
        bad = []
        for m in mutants:
            with open(os.path.join(ROOT, m["file"])) as fh:
                count = fh.read().count(m["from"])
            if count != 1 or m["from"] == m["to"]:
                bad.append(f"{m['name']}: `from` occurs {count} times in {m['file']}" if count != 1
                           else f"{m['name']}: `to` equals `from`")
        for b in bad:
            print(f"mutation.py: {b}", file=sys.stderr)
        print(f"{len(mutants) - len(bad)} of {len(mutants)} mutants apply to this tree")
        return 1 if bad else 0

    src, bld = os.path.join(args.work, "src"), os.path.join(args.work, "build")
    sync_tree(src)
    if not os.path.exists(os.path.join(bld, "CMakeCache.txt")):
        subprocess.run(["cmake", "-S", src, "-B", bld, "-DCMAKE_BUILD_TYPE=Release", "-DSHEARBOX_MPI=OFF",
                        "-DSHEARBOX_PYTHON=OFF"], check=True, stdout=subprocess.DEVNULL)
    exe = os.path.join(bld, "shearbox")
    logs = os.path.join(args.work, "logs")
    os.makedirs(logs, exist_ok=True)
    t0 = time.time()
    if not build(bld, args.jobs, os.path.join(logs, "unmutated.log")):
        print(f"mutation.py: the unmutated tree does not build; see {logs}/unmutated.log", file=sys.stderr)
        return 2
    laws = subprocess.run([exe, "verify", "--list-laws"], check=True, capture_output=True, text=True).stdout.split()
    laws = [l for l in laws if l and not l.endswith(":")]
    for law in laws:
        failed, problem = verify(exe, law, args.timeout)
        if failed or problem:
            print(f"mutation.py: the unmutated tree fails its own catalogue (law {law}): "
                  f"{problem or ', '.join(failed[:5])}", file=sys.stderr)
            return 2
    print(f"unmutated tree: builds and passes the catalogue for {', '.join(laws)} ({time.time() - t0:.0f} s)", flush=True)

    results = []
    for k, m in enumerate(mutants, 1):
        path = os.path.join(src, m["file"])
        with open(path) as fh:
            original = fh.read()
        count = original.count(m["from"])
        row = {"name": m["name"], "file": m["file"], "why": m["why"], "killed": False, "by": [], "note": ""}
        t1 = time.time()
        if count != 1:
            row["status"] = "does not apply"
            row["note"] = f"`from` occurs {count} times in {m['file']}"
        else:
            try:
                with open(path, "w") as fh:
                    fh.write(original.replace(m["from"], m["to"]))
                if not build(bld, args.jobs, os.path.join(logs, m["name"] + ".log")):
                    row["status"] = "does not compile"
                    row["note"] = f"see {logs}/{m['name']}.log"
                else:
                    for law in laws:
                        failed, problem = verify(exe, law, args.timeout)
                        row["by"] += [f"{c} ({law})" for c in failed]
                        if problem:
                            row["note"] += f"{law}: {problem}; "
                    row["killed"] = bool(row["by"]) or bool(row["note"])
                    row["status"] = "killed" if row["killed"] else "SURVIVED"
            finally:
                with open(path, "w") as fh:
                    fh.write(original)
        row["seconds"] = round(time.time() - t1, 1)
        results.append(row)
        shown = ", ".join(row["by"][:3]) + (f" and {len(row['by']) - 3} more" if len(row["by"]) > 3 else "")
        print(f"[{k}/{len(mutants)}] {m['name']}: {row['status']} {shown} {row['note']}".rstrip(), flush=True)

    killed = sum(r["killed"] for r in results)
    lines = [f"Mutation score: {killed} of {len(results)} mutants killed (laws: {', '.join(laws)}).", "",
             "| mutant | file | the mistake | result | killed by (first 3 of N failing cases) |",
             "|---|---|---|---|---|"]
    for r in results:
        by = ", ".join(f"`{b}`" for b in r["by"][:3]) + (f" (of {len(r['by'])})" if r["by"] else "")
        lines.append(f"| `{r['name']}` | `{r['file']}` | {r['why']} | {r['status']} | {by or r['note']} |")
    table = "\n".join(lines) + "\n"
    print("\n" + table)
    if args.report:
        write_atomic(args.report, table)
    if args.json_out:
        write_atomic(args.json_out, json.dumps({"laws": laws, "killed": killed, "total": len(results),
                                                "mutants": results}, indent=1) + "\n")
    return 0 if killed == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
