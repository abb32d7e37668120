"""Part 2c of campaign 3 (data/campaign3/sbc_bracket): SBC at N = 1e-3 from a start below and
one above the same-N RBC runs' I, 144 strains each, so that the steady I is bracketed whatever the
start left in it; set against the same-N RBC law's I at that mu (the c_N question without
Eq. 6's form). Used by scripts/campaign3_report.py; every number from the committed files."""
from campaign3_tails_start import FINISHED, inertial_series, window_mean


def part2c_text(plan, runs, part2b, rbc_inertial):
    """`part2b`: part 2b's finished runs (started at the RBC runs' I); `rbc_inertial(mu, N)`: the
    same-N RBC law's I at mu with its 95% interval."""
    done = {i: r for i, r in runs.items() if r["state"] in FINISHED}
    out = ["### Part 2c, c_N's sign bracketed against the start (data/campaign3/sbc_bracket)", "",
           "SBC at N = 1e-3 (H = 96, L = 48, seed 1) started below and above the same-N RBC runs' I, each run the "
           f"whole 144 strains; {len(done)} of {len(plan)} finished. Where the two starts approach each other from "
           "both sides, the steady I lies between their last values.", ""]
    if not done:
        return out
    out += ["| mu | start I | state (strain) | I, strains 12-24 | I, last 12 | change |", "|---|---|---|---|---|---|"]
    ends = {}
    for i, r in sorted(done.items()):
        d = inertial_series(r["path"])
        end = float(d["strain"][-1])
        (a, ea), (b, eb) = (window_mean(d["strain"], d["inertial"], *w) for w in ((12, 24), (end - 12, end)))
        mu = plan[i]["loading.stress_ratio"]
        ends.setdefault(mu, []).append((plan[i]["run.initial_inertial_number"], a, b, eb))
        out.append(f"| {mu:g} | {plan[i]['run.initial_inertial_number']:g} | {r['state']} ({end:.0f}) | "
                   f"{a:.4f} +- {ea:.4f} | {b:.4f} +- {eb:.4f} | {100 * (b / a - 1):+.1f}% |")
    out += ["", "| mu | bracket (last 12 strains) | same-N RBC law's I [95%] | part 2b (started at the RBC runs' I) | "
            "verdict |", "|---|---|---|---|---|"]
    for mu, runs_at in sorted(ends.items()):
        best, (lo, hi) = rbc_inertial(mu, 1e-3)
        earlier = [r for r in part2b if abs(r["mu"] - mu) < 1e-9 and abs(r["N"] - 1e-3) < 1e-12 and r["seed"] == 1]
        earlier_text = (", ".join(f"{r['I']:.4f} ({r['state']} at {r['strain']:.0f})" for r in earlier)
                        if earlier else "none")
        if len(runs_at) < 2:
            out.append(f"| {mu:g} | one start finished | {best:.4f} [{lo:.4f}, {hi:.4f}] | {earlier_text} | "
                       "not bracketed yet |")
            continue
        low_start = min(runs_at)  # (start, first, last, err) of the lower start
        high_start = max(runs_at)
        both_sides = low_start[2] > low_start[1] and high_start[2] < high_start[1]
        lower, upper = sorted((low_start[2], high_start[2]))
        if not both_sides:
            verdict = "not bracketed: the two starts do not move toward each other"
        elif lo > upper:
            verdict = f"SBC slower than RBC whatever the start (I_SBC / I_RBC - 1 <= {upper / best - 1:+.3f})"
        elif hi < lower:
            verdict = f"SBC faster than RBC whatever the start (I_SBC / I_RBC - 1 >= {lower / best - 1:+.3f})"
        else:
            verdict = "not decided: the RBC law's interval overlaps the bracket"
        out.append(f"| {mu:g} | [{lower:.4f}, {upper:.4f}] | {best:.4f} [{lo:.4f}, {hi:.4f}] | {earlier_text} | "
                   f"{verdict} |")
    return out
