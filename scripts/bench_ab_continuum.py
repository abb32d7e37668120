#!/usr/bin/env python3
"""Two builds of gouge side by side on `gouge bench continuum --no-reference`.

Runs the two binaries in turn (A B A B ...) for a number of rounds, reads each run's CPU seconds
(the steady SBC and RBC solves with their outputs, the start-up at each rtol, the full start-up,
the command line's path) and prints, per figure, the median over the rounds of each build, the
ratio of the medians, and the ratio within each round (a slow spell of the shared machine hits
both builds of a round alike).

Usage: scripts/bench_ab_continuum.py BEFORE AFTER [--rounds 3] [--label TEXT]
"""
import argparse
import re
import statistics
import subprocess


def figures(text):
    """{name: seconds} from one run's table."""
    out = {}
    section = None
    for line in text.splitlines():
        if line.startswith("steady SBC, mu"):
            section = "sbc"
        elif line.startswith("steady RBC, V"):
            section = "rbc"
        elif line.startswith("start-up from rest"):
            section = "start-up rtol"
        elif line.startswith("targets"):
            section = None
        words = line.split()
        if section in ("sbc", "rbc") and words and words[0].isdigit():
            out[f"{section} +outputs {words[0]:>5}"] = float(words[4])
        elif section == "start-up rtol" and words and re.fullmatch(r"1e-0\d", words[0]):
            out[f"start-up rtol {words[0]}"] = float(words[2])
        elif line.startswith("full start-up"):
            out["full start-up, strain 20"] = float(words[-2])
        elif line.startswith("run_continuum, called again"):
            out["run_continuum (warm), SBC 256"] = float(line.split("process")[1].split()[0])
        elif line.startswith("core solve (alternating"):
            out["core solve, SBC 256"] = float(line.split(")")[1].split()[0])
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--label", default="")
    args = parser.parse_args()
    runs = {"before": [], "after": []}
    for _ in range(args.rounds):
        for which, binary in (("before", args.before), ("after", args.after)):
            text = subprocess.run([binary, "bench", "continuum", "--no-reference"], capture_output=True, text=True,
                                  check=True).stdout
            runs[which].append(figures(text))
    names = [n for n in runs["after"][0] if n in runs["before"][0]]
    if args.label:
        print(f"change: {args.label}")
    print(f"{'figure (CPU s)':34} {'before s':>11} {'after s':>11} {'before/after':>13}   ratios of the rounds")
    for name in names:
        b = [r[name] for r in runs["before"]]
        a = [r[name] for r in runs["after"]]
        rounds = " ".join(f"{x / y:.2f}" for x, y in zip(b, a))
        print(f"{name:34} {statistics.median(b):11.3e} {statistics.median(a):11.3e} "
              f"{statistics.median(b) / statistics.median(a):13.2f}   {rounds}")


if __name__ == "__main__":
    main()
