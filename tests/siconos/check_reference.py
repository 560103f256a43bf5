#!/usr/bin/python3
"""Checks that siconos_reference.json is what siconos_reference.py writes now.

Runs siconos_reference.py with this interpreter (Siconos 4.4 from Debian's
python3-siconos, so /usr/bin/python3) into a temporary file and compares it
with the committed reference, the data of tests/framework/sim/
siconos_match_test.cc.  Exit status:

  0   the same bytes; or, on a platform whose libm / BLAS round differently,
      the same cases, keys and integers with every number within --rtol
      (relative to max(1, |committed value|)); both are reported
  1   anything else (the generator or Siconos changed: regenerate the
      reference with siconos_reference.py and review the C++ test)
  77  Siconos is not installed (CTest: SKIP_RETURN_CODE 77)

Usage: /usr/bin/python3 check_reference.py [--reference FILE] [--rtol R]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def differences(new, ref, path, rtol, worst):
    """Yields where `new` and `ref` differ beyond rtol; records in worst[0]
    the largest relative difference of two numbers (and where)."""
    if isinstance(ref, bool) or isinstance(new, bool) or \
            isinstance(ref, str) or ref is None:
        if new != ref:
            yield "%s: %r != %r" % (path, new, ref)
        return
    if isinstance(ref, float) or isinstance(new, float):
        if not isinstance(new, (int, float)) or not isinstance(ref, (int, float)):
            yield "%s: %r != %r" % (path, new, ref)
            return
        e = abs(new - ref) / max(1.0, abs(ref))
        if e > worst[0][0]:
            worst[0] = (e, path)
        if e > rtol:
            yield "%s: %r != %r (relative %.2e)" % (path, new, ref, e)
        return
    if isinstance(ref, int):
        if new != ref or not isinstance(new, int):
            yield "%s: %r != %r" % (path, new, ref)
        return
    if isinstance(ref, list):
        if not isinstance(new, list) or len(new) != len(ref):
            yield "%s: a list of %s, the reference has %d" % (
                path, len(new) if isinstance(new, list) else "no", len(ref))
            return
        for i, (a, b) in enumerate(zip(new, ref)):
            yield from differences(a, b, "%s[%d]" % (path, i), rtol, worst)
        return
    if isinstance(ref, dict):
        if not isinstance(new, dict) or set(new) != set(ref):
            yield "%s: keys %s, the reference has %s" % (
                path, sorted(new) if isinstance(new, dict) else new, sorted(ref))
            return
        for k in ref:
            yield from differences(new[k], ref[k], "%s.%s" % (path, k), rtol,
                                   worst)
        return
    yield "%s: unexpected %r" % (path, ref)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reference",
                    default=os.path.join(HERE, "siconos_reference.json"))
    ap.add_argument("--rtol", type=float, default=1e-10,
                    help="numbers may differ by this much relative to "
                         "max(1, |value|) when the bytes differ (default "
                         "%(default)s; 0: the same bytes only)")
    args = ap.parse_args()
    try:
        import siconos.control  # noqa: F401  (python3-siconos)
        import siconos.kernel  # noqa: F401
    except ImportError as e:
        print("Siconos is not installed (%s): skipped; apt-get install "
              "python3-siconos, and run this with /usr/bin/python3" % e)
        return 77

    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "siconos_reference.json")
        run = subprocess.run([sys.executable,
                              os.path.join(HERE, "siconos_reference.py"),
                              "-o", out], capture_output=True, text=True)
        sys.stdout.write(run.stdout)
        sys.stderr.write(run.stderr)
        if run.returncode != 0:
            print("siconos_reference.py failed (exit %d)" % run.returncode)
            return 1
        with open(out, "rb") as f:
            new_bytes = f.read()
    with open(args.reference, "rb") as f:
        ref_bytes = f.read()
    if new_bytes == ref_bytes:
        print("the reference is what Siconos writes: the same %d bytes"
              % len(ref_bytes))
        return 0

    new, ref = json.loads(new_bytes), json.loads(ref_bytes)
    worst = [(0.0, None)]
    bad = list(differences(new, ref, "", args.rtol, worst))
    for line in bad[:20]:
        print("differs:", line)
    if bad:
        print("%d differences beyond rtol = %g: the committed reference is not "
              "what siconos_reference.py writes now; regenerate it and review "
              "siconos_match_test.cc" % (len(bad), args.rtol))
        return 1
    print("the bytes differ, but every number is within rtol = %g (largest "
          "relative difference %.2e at %s): this platform rounds differently"
          % (args.rtol, worst[0][0], worst[0][1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
