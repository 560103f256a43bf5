#!/usr/bin/env python3
"""Writes tests/ctest_costs.txt, the scheduling hints of a fresh build folder's first ctest -j.

    /usr/bin/python3 scripts/ctest_costs.py build build-asan > tests/ctest_costs.txt

Reads each build folder's Testing/Temporary/CTestCostData.txt (CTest's running average of each
test's seconds there, into which it also folds a test's COST property: hints for the order, not
measurements) and keeps the tests of at least 1 s in any of them, with the largest of their
seconds, longest first, in CTest's own format (tests/CMakeLists.txt copies the file into a
build folder that has none).
"""
import pathlib
import sys


def costs(build):
    path = pathlib.Path(build) / "Testing" / "Temporary" / "CTestCostData.txt"
    if not path.is_file():
        sys.exit(f"ctest_costs: {path} does not exist; run ctest in {build} first")
    out = {}
    for line in path.read_text().splitlines():
        if line.startswith("---"):
            break
        fields = line.rsplit(" ", 2)
        if len(fields) != 3:
            sys.exit(f"ctest_costs: {path}: not a cost line: {line!r}")
        out[fields[0]] = float(fields[2])
    return out


def main(builds):
    if not builds:
        sys.exit("usage: scripts/ctest_costs.py BUILD_DIR [BUILD_DIR...] > tests/ctest_costs.txt")
    longest = {}
    for build in builds:
        for name, seconds in costs(build).items():
            longest[name] = max(longest.get(name, 0.0), seconds)
    for name, seconds in sorted(longest.items(), key=lambda kv: (-kv[1], kv[0])):
        if seconds >= 1.0:
            print(f"{name} 1 {seconds:.1f}")
    print("---")


if __name__ == "__main__":
    main(sys.argv[1:])
