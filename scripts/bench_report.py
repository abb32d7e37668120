#!/usr/bin/python3
"""The DEM benchmark section of docs/validation.md, from committed output only.

Reads data/bench/dem.txt and dem_epyc.txt (the output of `gouge bench dem` on two machines,
each preceded by '#' lines that say on which machine and commit it ran; two_cores*.txt, from
scripts/two_cores.sh, the same machines' whole-process ceilings) and data/bench/dem_changes.txt (whole-process timings of one
`gouge dem` run by the engine before and after each change, side by side), and writes the
"bench-dem" section: both verbatim, then each target checked against the figures.

Usage: /usr/bin/python3 scripts/bench_report.py
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from doc_section import replace_section  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TABLE_ROW = re.compile(r"^(\S.*?)\s{2,}(\d+)\s+([\d.e+-]+)\s+([\d.e+-]+)\s+([\d.]+)\s+([\d.e+-]+)\s+([\d.]+)\s+(\S+)\s+(\S+)\s+([\d.]+)$")
# p-steps/s and / plain by the strain's steps, then (when printed) by all steps, settling included.
WHOLE_ROW = re.compile(r"^(gouge dem, .*?|plain loop)\s+([\d.e+-]+)\s+([\d.]+)(?:\s+([\d.e+-]+)\s+([\d.]+))?$")


def read(name):
    with open(os.path.join(ROOT, name)) as f:
        return f.read()


def parse_table(text):
    rows = []
    for line in text.splitlines():
        m = TABLE_ROW.match(line)
        if m:
            scene, grains, one, scalar, _, two, two_one, lammps, ratio, ns = m.groups()
            rows.append({"scene": scene.strip(), "grains": int(grains), "one": float(one), "scalar": float(scalar),
                         # from the rates, not the table's rounded column (a 1.897 prints 1.90)
                         "two": float(two), "two_one": float(two) / float(one),
                         "lammps": float(lammps) if lammps != "n/a" else None,
                         "ratio": float(ratio) if ratio != "n/a" else None, "ns": float(ns)})
    matched = [m for m in map(WHOLE_ROW.match, text.splitlines()) if m]
    plain = next((float(m.group(2)) for m in matched if m.group(1).strip() == "plain loop"), None)
    # (rate, rate / plain, all-steps rate / plain): the ratios from the rates, not the rounded columns.
    whole = {m.group(1).strip(): (float(m.group(2)), float(m.group(2)) / plain if plain else float(m.group(3)),
                                  (float(m.group(4)) / plain if plain else float(m.group(5))) if m.group(4) else None)
             for m in matched}
    # Two one-thread copies of a scene stepped at once, against one alone (the two cores' ceiling).
    copies = re.search(r"^(.+?): two one-thread copies stepped at once ([\d.]+)x one alone", text, re.M)
    for row in rows:
        if copies and row["scene"] == copies.group(1).strip():
            row["copies"] = float(copies.group(2))
    return rows, whole


def verdict(ok):
    return "met" if ok else "**not met**"


def split_runs(text):
    """The runs of `gouge bench dem` in one file: each starts at its 'gouge bench dem:' line."""
    runs, current = [], None
    for line in text.splitlines():
        if line.startswith("gouge bench dem:"):
            current = []
            runs.append(current)
        if current is not None:
            current.append(line)
    return ["\n".join(r) for r in runs]


def targets(rows, whole, previous=None, ceiling=None):
    out = []
    with_lammps = [r for r in rows if r["ratio"] is not None]
    if with_lammps:
        worst = min(with_lammps, key=lambda r: r["ratio"])
        listed = ", ".join(f"{r['ratio']:.2f}x ({r['grains']} grains)" for r in with_lammps)
        out.append(f"- One thread against LAMMPS on one core, target >= 3x on every scene: {listed}; "
                   f"{verdict(worst['ratio'] >= 3.0)}.")
    else:
        out.append("- One thread against LAMMPS: not run (LAMMPS was not installed).")
    ns = [r["ns"] for r in rows]
    spread = max(ns) / min(ns) - 1.0
    out.append(f"- Cost per particle-step over {rows[0]['grains']}-{rows[-1]['grains']} grains: "
               f"{min(ns):.1f}-{max(ns):.1f} ns, the dearest {100 * spread:.0f}% above the cheapest "
               f"(target within 25%: {verdict(spread <= 0.25)}).")
    paper = next((r for r in rows if r["scene"].startswith("paper")), None)
    if paper:
        out.append(f"- Two threads on the paper scene: {paper['two_one']:.3f}x one thread "
                   f"(target >= 1.9x: {verdict(paper['two_one'] >= 1.9)}, from one run of the table); on the "
                   "other scenes " + ", ".join(f"{r['two_one']:.2f}x ({r['grains']})" for r in rows if r is not paper)
                   + ".")
        if previous:
            old = next((r for r in previous if r["scene"].startswith("paper")), None)
            if old:
                out.append(f"  The table before the fused sweeps (data/bench/dem_d81b58e.txt) read "
                           f"{old['two_one']:.2f}x there, one thread {old['one']:.3e} and two {old['two']:.3e} "
                           f"particle-steps/s, against {paper['one']:.3e} and {paper['two']:.3e} here (since then "
                           "one thread, and each member of a team, moves each grain inside its contact sweep).")
        if "copies" in paper:
            c = paper["copies"]
            out.append(f"  In the same run two one-thread copies of the paper scene stepped at once gave {c:.3f}x one "
                       f"alone (median of the rounds' ratios): the most a team of two can gain on this machine; two "
                       f"threads reached {100 * paper['two_one'] / c:.0f}% of it.")
        if ceiling:
            listed = ", ".join(f"{c[0]:.3f}x ({c[2]} pairs, {c[1]})" for c in ceiling)
            worst = max(c[0] for c in ceiling)
            out.append(f"  This machine's two cores: two one-thread `gouge dem` processes side by side took {listed} "
                       f"the wall time of one alone (medians; data/bench/two_cores.txt), so on two threads a whole "
                       f"run can gain at most {2 / worst:.2f}x-{2 / min(c[0] for c in ceiling):.2f}x.")
    fast = next((v for k, v in whole.items() if k.startswith("gouge dem") and "scalar" not in k and k.endswith("1")),
                None)
    if fast:
        at = " at the target, from one run of the table: not clear of it" if 2.0 <= (fast[2] or 0) < 2.05 else ""
        settled = (f"; {fast[2]:.2f}x counting the settling steps too (the process steps them; "
                   f"{verdict(fast[2] >= 2.0)} by that count{at})") if fast[2] is not None else ""
        out.append(f"- The whole `gouge dem` run on one thread against the plain loop's steps, the strain's steps "
                   f"counted: {fast[1]:.2f}x (target >= 2x: {verdict(fast[1] >= 2.0)}){settled}.")
    one = next((v for k, v in whole.items() if k.endswith("threads 1") and "scalar" not in k), None)
    two = next((v for k, v in whole.items() if k.endswith("threads 2")), None)
    auto = next((v for k, v in whole.items() if k.endswith("threads auto")), None)
    if one and two and auto:
        best = max(one[0], two[0])
        out.append(f"- `--threads auto` (trial included) against the better fixed count on the same run: "
                   f"{auto[0] / best:.2f} of its rate.")
    return out


# Each machine's runs with the whole-process two-core measurement taken on that machine
# (scripts/two_cores.sh); the runs of one file ran on one machine, named in its '#' lines.
MACHINES = [("data/bench/dem.txt", "data/bench/two_cores.txt"),
            ("data/bench/dem_epyc.txt", "data/bench/two_cores_epyc.txt")]


def ratio_rows(text, label):
    """[(median, 'min-max', rounds)] of scripts/two_cores.sh's rows that start with `label`."""
    found = []
    for line in text.splitlines():
        m = re.match(r"^" + re.escape(label) + r"\s+(\d+)\s+([\d.]+) \(([\d.]+-[\d.]+)\)$", line)
        if m:
            found.append((float(m.group(2)), m.group(3), int(m.group(1))))
    return found


def two_core_ceiling(text):
    """Two one-thread processes side by side: their time over one alone's."""
    return ratio_rows(text, "two processes side by side / one alone")


def team_speedup(text):
    """One one-thread process's time over one two-thread process's."""
    return ratio_rows(text, "one alone / one two-thread process")


def machine_section(bench_name, cores_name, previous):
    """The verbatim runs of one machine's file and each run checked against the targets."""
    bench = read(bench_name)
    cores = read(cores_name) if os.path.exists(os.path.join(ROOT, cores_name)) else ""
    ceiling = two_core_ceiling(cores) or None
    runs = split_runs(bench)
    if not runs or not all(parse_table(r)[0] for r in runs):
        raise SystemExit(f"{bench_name}: no table rows found")
    checked = []
    for k, run in enumerate(runs):
        rows, whole = parse_table(run)
        if len(runs) > 1:
            checked.append(f"Run {k + 1} of {len(runs)}:")
        checked += [line.replace("data/bench/two_cores.txt", cores_name) for line in targets(rows, whole, previous,
                                                                                            ceiling)]
    team = team_speedup(cores)
    if team:
        listed = ", ".join(f"{t[0]:.3f}x ({t[2]} rounds, {t[1]})" for t in team)
        checked.append(f"Whole processes on this machine ({cores_name}, in turn with the pairs above): one two-thread "
                       f"`gouge dem` process ran {listed} faster than one one-thread process.")
    pinned = ratio_rows(cores, "slower pinned core / faster pinned core")
    if pinned:
        listed = ", ".join(f"{t[0]:.3f}x ({t[2]} rounds, {t[1]})" for t in pinned)
        checked.append(f"A one-thread process pinned to each core in turn: the slower core took {listed} the faster's "
                       "time (a team, split by a fixed cost model, runs at its slower member's pace).")
    return ["`" + bench_name + "`:", "", "```", bench.rstrip(), "```", "",
            "Against the targets" + (f" (each run of the table on its own; {len(runs)} runs)" if len(runs) > 1 else "")
            + ":", *checked, ""]


def main():
    changes = read("data/bench/dem_changes.txt")
    previous, _ = parse_table(read("data/bench/dem_d81b58e.txt"))
    body = []
    for bench_name, cores_name in MACHINES:
        if os.path.exists(os.path.join(ROOT, bench_name)):
            body += machine_section(bench_name, cores_name, previous)
    lines = ["<!-- bench-dem:begin (generated by scripts/bench_report.py from data/bench; do not edit) -->",
             "## Benchmark", "",
             "`gouge bench dem` as committed in data/bench (rerun: `build/coupling/gouge bench dem`, about",
             "12 minutes, LAMMPS from `scripts/setup.sh --bench`), one file per machine, with the machine and",
             "commit each run ran on; `scripts/two_cores.sh` measures what two cores give to whole processes.", "",
             *body,
             "What each change gave: one whole `gouge dem` process on the same scene by the engine before and",
             "after the change, alternated (data/bench/dem_changes.txt; the ratio is before / after, pair by",
             "pair, so above 1 is faster):", "", "```", changes.rstrip(), "```",
             "<!-- bench-dem:end -->", ""]
    path = os.path.join(ROOT, "docs/validation.md")
    doc = read("docs/validation.md")
    if "<!-- bench-dem:begin" not in doc:  # the hand-written section this one replaces
        start = doc.index("## Benchmark\n")
        stop = doc.index("## Sanitizers and fuzzing")
        with open(path, "w") as f:
            f.write(doc[:start] + "<!-- bench-dem:begin -->\n<!-- bench-dem:end -->\n\n" + doc[stop:])
    replace_section(path, "bench-dem", "\n".join(lines))


if __name__ == "__main__":
    main()
