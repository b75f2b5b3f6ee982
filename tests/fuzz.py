"""The fuzzers' longer campaign: tests/test_fuzz.py with a larger budget and a seed of its own.

    python tests/fuzz.py --scale 20             # 20 times the suite's examples, a random seed
    python tests/fuzz.py --scale 5 --seed 7     # again, the same cases

Prints pytest's summary, with the cases generated and how they ended. A failing case is
printed by hypothesis, shrunk, with the seed to reproduce it (``--seed``).
"""

from __future__ import annotations

import argparse
import os
import random
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scale", type=int, default=20, help="times the suite's examples")
    parser.add_argument("--seed", type=int, default=None, help="hypothesis' seed (random)")
    parser.add_argument("-k", default=None, help="only the fuzzers matching this (pytest -k)")
    args = parser.parse_args()
    seed = args.seed if args.seed is not None else random.randrange(2**32)
    print(f"fuzz.py: scale {args.scale}, seed {seed}", flush=True)
    env = {**os.environ, "FUZZ_SCALE": str(args.scale), "HYPOTHESIS_PROFILE": "fuzz"}
    command = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
               str(ROOT / "tests" / "test_fuzz.py"), f"--hypothesis-seed={seed}"]
    if args.k:
        command += ["-k", args.k]
    return subprocess.call(command, cwd=ROOT, env=env)


if __name__ == "__main__":
    sys.exit(main())
