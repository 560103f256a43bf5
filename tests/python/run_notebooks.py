#!/usr/bin/env python3
"""Executes the notebooks of examples/python with nbclient: a failing cell fails the run.

    run_notebooks.py [--write] NOTEBOOK...

Each runs in its own folder (examples/python), on this interpreter's kernel (ipykernel), so it
imports the smc of PYTHONPATH. --write stores the executed notebook with its outputs in place
(what the manual shows); without it the files are left as they are.
"""
import argparse
import pathlib
import sys

import os

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError


def main():
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")  # the kernel's debugger note
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="store the outputs in place")
    parser.add_argument("notebooks", nargs="+", type=pathlib.Path)
    args = parser.parse_args()
    failed = []
    for path in args.notebooks:
        notebook = nbformat.read(path, as_version=4)
        client = NotebookClient(notebook, timeout=600, kernel_name="python3",
                                resources={"metadata": {"path": str(path.parent.resolve())}})
        try:
            client.execute()
        except CellExecutionError as error:
            failed.append(path.name)
            print(f"{path.name}: a cell failed:\n{error}", file=sys.stderr)
            continue
        if args.write:
            nbformat.write(notebook, path)
        print(f"{path.name}: every cell ran")
    if failed:
        print("failed: " + ", ".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
