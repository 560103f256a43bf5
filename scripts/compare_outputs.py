#!/usr/bin/env python3
"""Compares what two builds of smc print for every shipped example: `smc design --json` and
`smc simulate --json` of each plants/*/examples/*.toml, and `smc reproduce --json`. Numbers
must agree to a relative 1e-12 (absolute below 1e-300), everything else exactly; keys that
name a build (paths, times, versions) are skipped.

    scripts/compare_outputs.py OLD_BUILD_DIR NEW_BUILD_DIR

Exits 1 listing each difference, 0 when every output agrees."""
import glob, json, math, os, subprocess, sys

SKIP = {"seconds", "wall_seconds", "elapsed", "version", "plugin", "path", "config_source",
        "flight_seconds", "time", "threads"}


def run(build, args, cwd):
    r = subprocess.run([os.path.join(build, "bin", "smc")] + args, cwd=cwd,
                       capture_output=True, text=True, timeout=600)
    try:
        return r.returncode, json.loads(r.stdout) if r.stdout.strip() else None
    except json.JSONDecodeError:
        return r.returncode, r.stdout


def diff(a, b, where, out):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in SKIP:
                continue
            if k not in a or k not in b:
                out.append(f"{where}.{k}: only in {'new' if k in b else 'old'}")
                continue
            diff(a[k], b[k], f"{where}.{k}", out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{where}: {len(a)} entries against {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            diff(x, y, f"{where}[{i}]", out)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and \
            not isinstance(a, bool) and not isinstance(b, bool):
        if a == b or (math.isnan(a) and math.isnan(b)):
            return
        if abs(a - b) > 1e-12 * max(abs(a), abs(b), 1e-300 / 1e-12):
            out.append(f"{where}: {a!r} against {b!r}")
    elif a != b:
        out.append(f"{where}: {str(a)[:80]!r} against {str(b)[:80]!r}")


def main():
    old, new = (os.path.abspath(p) for p in sys.argv[1:3])
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    jobs = []
    for f in sorted(glob.glob(os.path.join(root, "plants", "*", "examples", "*.toml"))):
        rel = os.path.relpath(f, root)
        jobs += [(["design", rel, "--json"], rel + " design"),
                 (["simulate", rel, "--json"], rel + " simulate")]
    jobs.append((["reproduce", "--json"], "reproduce"))
    failed = 0
    for args, name in jobs:
        (ra, a), (rb, b) = run(old, args, root), run(new, args, root)
        out = []
        if ra != rb:
            out.append(f"exit {ra} against {rb}")
        diff(a, b, "", out)
        print(f"{'same' if not out else 'DIFFERENT'}  {name}  (exit {ra})")
        for line in out[:10]:
            print("    " + line)
        failed += bool(out)
    print(f"{len(jobs) - failed} of {len(jobs)} outputs agree")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
