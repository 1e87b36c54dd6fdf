"""Shared fixtures: the program of this build (CAGEBENCH_EXE, set by CTest) and the source tree
(CAGEBENCH_SOURCE_DIR), and a comparison of JSON documents that leaves out measured times."""

import json
import os
import subprocess

import pytest

SOURCE = os.environ.get("CAGEBENCH_SOURCE_DIR",
                        os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
EXE = os.environ.get("CAGEBENCH_EXE", os.path.join(SOURCE, "build", "bench", "cagebench"))


def scene(name):
    return os.path.join(SOURCE, "scenes", name + ".json")


class Cli:
    """Runs the program: (exit code, stdout, stderr)."""

    def __call__(self, *args, check=True):
        r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode not in (0, 3):
            raise AssertionError(f"cagebench {' '.join(map(str, args))}: {r.returncode}: {r.stderr}")
        return r.returncode, r.stdout, r.stderr

    def json(self, *args):
        code, out, err = self(*args, "--json")
        return json.loads(out)


@pytest.fixture
def cli():
    return Cli()


# Keys whose values are measured (wall times, rates), not computed: they differ between any two
# runs of the same work.
TIMED = ("timing_ms", "wall_ms", "trial_ms", "seconds", "states_per_second", "time_per_cage_ms",
         "median_escape_s", "time_s", "ms", "elapsed_s", "timings", "duration_ms")


def untimed(value):
    """`value` without the measured times (keys in TIMED or ending in _ms or _s)."""
    if isinstance(value, dict):
        return {k: untimed(v) for k, v in value.items()
                if k not in TIMED and not k.endswith("_ms") and not k.endswith("_s")}
    if isinstance(value, list):
        return [untimed(v) for v in value]
    return value
