"""Part 2c of campaign 3 (data/campaign3/sbc_bracket): SBC at N = 1e-3 from a start below and
one above the same-N RBC runs' I, 144 strains each, so that the steady I is bracketed whatever the
start left in it; set against the same-N RBC law's I at that mu (the c_N question without
Eq. 6's form). Used by scripts/campaign3_report.py; every number from the committed files."""
import numpy as np

from campaign3_tails_start import FINISHED, inertial_series, relaxation_fit, window_mean


def part2c_text(plan, runs, part2b, rbc_inertial, paper):
    """`part2b`: part 2b's finished runs (started at the RBC runs' I); `rbc_inertial(mu, N)`: the
    same-N RBC law's I at mu, its 95% interval and the law's mu_qs; `paper`: (c_N, k) of the paper's
    Eq. 6, whose ratio I_SBC / I_RBC - 1 = c_N N^k / (mu - mu_qs) is drawn beside the measured."""
    done = {i: r for i, r in runs.items() if r["state"] in FINISHED}
    out = ["### Part 2c, c_N's sign bracketed against the start (data/campaign3/sbc_bracket)", "",
           "SBC (H = 96, L = 48, seed 1) started below and above the same-N RBC runs' I, each run the "
           f"whole 144 strains; {len(done)} of {len(plan)} finished. Where the two starts approach each other from "
           "both sides, the steady I lies between their last values.", ""]
    if not done:
        return out
    out += ["| N | mu | start I | state (strain) | I, strains 12-24 | I, last 12 | change |",
            "|---|---|---|---|---|---|---|"]
    ends, series_at, paper_outside = {}, {}, []
    for i, r in sorted(done.items()):
        d = inertial_series(r["path"])
        key = (plan[i]["loading.normal_stress"], plan[i]["loading.stress_ratio"])
        series_at.setdefault(key, {})[i] = d
        end = float(d["strain"][-1])
        (a, ea), (b, eb) = (window_mean(d["strain"], d["inertial"], *w) for w in ((12, 24), (end - 12, end)))
        ends.setdefault(key, []).append((plan[i]["run.initial_inertial_number"], a, b, eb))
        out.append(f"| {key[0]:g} | {key[1]:g} | {plan[i]['run.initial_inertial_number']:g} | {r['state']} ({end:.0f}) | "
                   f"{a:.4f} +- {ea:.4f} | {b:.4f} +- {eb:.4f} | {100 * (b / a - 1):+.1f}% |")
    out += ["", "| N | mu | bracket (last 12 strains) | same-N RBC law's I [95%] | part 2b (started at the RBC runs' I) | "
            "verdict | I_inf, g_r fitted over both starts | I_inf / I_RBC - 1 [95%] | Eq. 6 with the paper's c_N |",
            "|---|---|---|---|---|---|---|---|---|"]
    for (N, mu), runs_at in sorted(ends.items()):
        best, (lo, hi), mu_qs = rbc_inertial(mu, N)
        paper_ratio = paper[0] * N ** paper[1] / (mu - mu_qs)
        earlier = [r for r in part2b if abs(r["mu"] - mu) < 1e-9 and abs(r["N"] / N - 1) < 1e-9 and r["seed"] == 1]
        earlier_text = (", ".join(f"{r['I']:.4f} ({r['state']} at {r['strain']:.0f})" for r in earlier)
                        if earlier else "none")
        if len(runs_at) < 2:
            out.append(f"| {N:g} | {mu:g} | one start finished | {best:.4f} [{lo:.4f}, {hi:.4f}] | {earlier_text} | "
                       f"not bracketed yet | | | {paper_ratio:+.3f} |")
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
        I_inf, I_err, g_r, g_err, *_ = relaxation_fit(series_at[(N, mu)])
        # The ratio's interval: the RBC law's 95% and I_inf's 2 errors, combined as independent.
        half = (I_inf / best) * np.hypot(2 * I_err / I_inf, (hi - lo) / 2 / best)
        ratio = I_inf / best - 1
        paper_outside.append((f"N = {N:g}, mu = {mu:g}", not ratio - half <= paper_ratio <= ratio + half))
        out.append(f"| {N:g} | {mu:g} | [{lower:.4f}, {upper:.4f}] | {best:.4f} [{lo:.4f}, {hi:.4f}] | {earlier_text} | "
                   f"{verdict} | {I_inf:.4f} +- {I_err:.4f}, {g_r:.0f} +- {g_err:.0f} | {I_inf / best - 1:+.3f} "
                   f"[{I_inf / best - 1 - half:+.3f}, {I_inf / best - 1 + half:+.3f}] | {paper_ratio:+.3f} |")
    out += ["", "I_inf and g_r: I = I_inf + A_k exp(-(strain - 12) / g_r) over both starts (as part 4c), an "
            "extrapolation to the steady I that rests on that form; its ratio to the RBC law's I is the c_N question "
            "without Eq. 6's form. Eq. 6 with the paper's c_N: c_N N^k / (mu - mu_qs), mu_qs of the same-N RBC law."]
    if paper_outside:
        outside = [name for name, o in paper_outside if o]
        out[-1] += (f" The paper's value lies outside the extrapolation's interval at {'; '.join(outside)}"
                    if outside else " The paper's value lies inside the extrapolation's interval everywhere") + (
                    f" ({len(paper_outside)} scenes, one seed each; the extrapolation's interval does not hold the "
                    "uncertainty of the exponential form itself).")
    return out
