"""What passing a mesh as NumPy arrays costs over the command line: the necks of a 20k-face mesh
(the dumbbell recipe at resolution 90: 19980 faces) through cagebench.necks((V, F)) and through
`cagebench necks FILE.off --json` run as a program (its start, reading the file, the work and
printing the JSON; the module's call writes the arrays to a file, runs the same command in a
child process and parses its JSON). Runs alternate; prints the medians and their ratio, and
exits 1 when the module costs more than 5 % over the program.

    PYTHONPATH=build/python python3 python/benchmarks/bench_arrays_vs_cli.py [--runs N]
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import cagebench

parser = argparse.ArgumentParser()
parser.add_argument("--runs", type=int, default=7)
parser.add_argument("--exe", default=os.environ.get("CAGEBENCH_EXE", "build/bench/cagebench"))
args = parser.parse_args()

with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "dumbbell.off")
    mesh = cagebench.object("dumbbell", resolution=90, out=path).mesh
    V, F = mesh.V, mesh.F
    assert len(F) >= 19980, len(F)
    module_s, cli_s = [], []
    for _ in range(args.runs):
        t = time.perf_counter()
        py = cagebench.necks((V, F), name="dumbbell")
        module_s.append(time.perf_counter() - t)
        t = time.perf_counter()
        out = subprocess.run([args.exe, "necks", path, "--json"], capture_output=True,
                             check=True).stdout
        cli = json.loads(out)
        cli_s.append(time.perf_counter() - t)
    assert py.to_dict()["necks"] == cli["necks"]
    m, c = statistics.median(module_s), statistics.median(cli_s)
    print(f"necks of {len(F)} faces, {args.runs} runs each: module (NumPy arrays) median "
          f"{1000 * m:.1f} ms, command line median {1000 * c:.1f} ms, ratio {m / c:.3f}")
    sys.exit(0 if m <= 1.05 * c else 1)
