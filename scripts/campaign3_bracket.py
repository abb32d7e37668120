"""Part 2c of campaign 3 (data/campaign3/sbc_bracket): SBC at N = 1e-6 .. 1e-3 from a start below
and one above the same-N RBC runs' I, 144 strains each, so that the steady I is bracketed whatever the
start left in it; set against the same-N RBC law's I at that mu (the c_N question without
Eq. 6's form). Used by scripts/campaign3_report.py; every number from the committed files."""
import matplotlib.pyplot as plt
import numpy as np

from campaign3_tails_start import (FINISHED, block_means, inertial_series, relaxation_curve, relaxation_fit,
                                   window_mean)


def figure_part2c(panels, path):
    """One panel per scene: I from each start (block means over 4 strains), the relaxation fits of
    both forms (one g, a g_k per start), the same-N RBC law's I with its 95% band, and the I the
    paper's Eq. 6 gives there; one legend for all panels, each panel's values in its title."""
    cols = min(3, len(panels))
    rows = -(-len(panels) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows + 0.8), squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, ((N, mu), series, starts, (shared, per_start), (best, lo, hi), paper_ratio) in zip(axes.flat, panels):
        for k, (i, d) in enumerate(sorted(series.items(), key=lambda item: starts[item[0]])):
            colour = f"C{k}"
            ax.plot(*block_means(d["strain"], d["inertial"]), "o", ms=2.5, color=colour,
                    label=("lower" if k == 0 else "upper") + " start (means of 4 strains)")
            g = np.linspace(12, d["strain"][-1], 100)
            ax.plot(g, relaxation_curve(shared, i, g), "-", lw=0.9, color=colour,
                    label="fit, one g (solid)" if k == 0 else None)
            ax.plot(g, relaxation_curve(per_start, i, g), "--", lw=0.9,
                    color=colour, label="fit, a g_k per start (dashed)" if k == 0 else None)
        ax.axhspan(lo, hi, color="0.85", label="same-N RBC law's I (95%)")
        ax.axhline(best, color="0.4", lw=0.8)
        ax.axhline(shared[0], color="k", ls=":", lw=1.0, label="I_inf, one g")
        ax.axhline(per_start[0], color="k", ls="-.", lw=0.8, label="I_inf, a g_k per start")
        ax.axhline(best * (1 + paper_ratio), color="C3", ls="--", lw=1.0, label="I_RBC (1 + Eq. 6's ratio, paper's c_N)")
        ax.set_title(f"N = {N:g}, mu = {mu:g}, starts " + " / ".join(f"{starts[i]:g}" for i in sorted(series, key=starts.get))
                     + f"\nI_inf {shared[0]:.4f} (one g), {per_start[0]:.4f} (g_k); Eq. 6 {paper_ratio:+.2f}", fontsize=8)
        ax.set_xlabel("strain")
    for row in axes:
        row[0].set_ylabel("I (SBC, top wall)")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=7, frameon=False)
    fig.suptitle("SBC from two starts, H = 96, L = 48, seed 1", fontsize=9)
    fig.tight_layout(rect=(0, 0.8 / (3.4 * rows + 0.8), 1, 1))
    fig.savefig(path, dpi=120)
    plt.close(fig)


FORMS = (True, False)  # relaxation_fit's two forms: shared_rate (one g) and a g_k per start


def start_table(plan, done):
    """Each finished run's I early (strains 12-24) and late (its last 12): table rows, the runs'
    (start, early, late, late's error) by scene (N, mu), and their series by scene."""
    rows = ["| N | mu | start I | state (strain) | I, strains 12-24 | I, last 12 | change |",
            "|---|---|---|---|---|---|---|"]
    ends, series_at = {}, {}
    for i, r in sorted(done.items()):
        d = inertial_series(r["path"])
        key = (plan[i]["loading.normal_stress"], plan[i]["loading.stress_ratio"])
        series_at.setdefault(key, {})[i] = d
        end = float(d["strain"][-1])
        (a, ea), (b, eb) = (window_mean(d["strain"], d["inertial"], *w) for w in ((12, 24), (end - 12, end)))
        ends.setdefault(key, []).append((plan[i]["run.initial_inertial_number"], a, b, eb))
        rows.append(f"| {key[0]:g} | {key[1]:g} | {plan[i]['run.initial_inertial_number']:g} | {r['state']} ({end:.0f}) | "
                    f"{a:.4f} +- {ea:.4f} | {b:.4f} +- {eb:.4f} | {100 * (b / a - 1):+.1f}% |")
    return rows, ends, series_at


def bracket_verdict(runs_at, lo, hi, best):
    """What the two starts' last values alone say against the RBC law's interval [lo, hi]."""
    low_start, high_start = min(runs_at), max(runs_at)  # (start, early, late, err)
    lower, upper = sorted((low_start[2], high_start[2]))
    if not (low_start[2] > low_start[1] and high_start[2] < high_start[1]):
        return lower, upper, "not bracketed: the two starts do not move toward each other"
    if lo > upper:
        return lower, upper, f"SBC slower than RBC whatever the start (I_SBC / I_RBC - 1 <= {upper / best - 1:+.3f})"
    if hi < lower:
        return lower, upper, f"SBC faster than RBC whatever the start (I_SBC / I_RBC - 1 >= {lower / best - 1:+.3f})"
    return lower, upper, "not decided: the RBC law's interval overlaps the bracket"


def extrapolation(series, starts, best, lo, hi, shared_rate):
    """relaxation_fit of one form and its I_inf / I_RBC - 1 with a 95% interval (the RBC law's 95%
    and I_inf's 2 errors, combined as independent): (fit, ratio, half-width, cell text); the g_k
    in the order of the starts (`starts`: scene -> start I)."""
    fit = relaxation_fit(series, shared_rate=shared_rate)
    I_inf, I_err, g_r, g_err, rms = fit[:5]
    half = (I_inf / best) * np.hypot(2 * I_err / I_inf, (hi - lo) / 2 / best)
    ratio = I_inf / best - 1
    rates = (f"{g_r:.0f} +- {g_err:.0f}" if shared_rate else
             " / ".join(f"{g_r[i]:.0f} +- {g_err[i]:.0f}" for i in sorted(series, key=starts.get)))
    return fit, ratio, half, (f"{I_inf:.4f} +- {I_err:.4f}; {rates}; rms {rms:.5f} | {ratio:+.3f} "
                              f"[{ratio - half:+.3f}, {ratio + half:+.3f}]")


def truncated(d, end):
    """A run's series up to strain `end`."""
    keep = d["strain"] < end
    return dict(d, strain=d["strain"][keep], inertial=d["inertial"][keep])


def forecast_text(series_at, plan, horizon=144.0):
    """Where a scene's runs went past `horizon` strains: each form fitted up to the horizon only,
    its forecast of each run's mean I over the run's last 12 strains against what the run did."""
    rows = []
    for key, series in sorted(series_at.items()):
        if len(series) < 2 or min(d["strain"][-1] for d in series.values()) < horizon + 24:
            continue
        early = {i: truncated(d, horizon) for i, d in series.items()}
        fits = [relaxation_fit(early, shared_rate=shared) for shared in FORMS]
        for i, d in sorted(series.items()):
            end = float(d["strain"][-1])
            measured, err = window_mean(d["strain"], d["inertial"], end - 12, end)
            g = np.linspace(end - 12, end, 50)
            forecasts = [np.mean(relaxation_curve(f, i, g)) for f in fits]
            rows.append(f"| {key[0]:g} | {key[1]:g} | {plan[i]['run.initial_inertial_number']:g} | {end:.0f} | "
                        f"{measured:.4f} +- {err:.4f} | " + " | ".join(
                            f"{x:.4f} ({100 * (x / measured - 1):+.1f}%)" for x in forecasts) + " |")
    if not rows:
        return []
    return ["", f"The forms tested: where a scene's runs went on past {horizon:.0f} strains, each form fitted up to "
            f"strain {horizon:.0f} only forecasts the runs' last 12 strains:", "",
            "| N | mu | start I | run's end (strain) | I, last 12 (measured) | forecast, one g | forecast, a g_k per start |",
            "|---|---|---|---|---|---|---|"] + rows


def sign_of(low, high):
    """The sign of I_SBC / I_RBC - 1 an interval decides, in words."""
    if low > 0:
        return "SBC faster than RBC"
    if high < 0:
        return "SBC slower than RBC"
    return "not decided (holds 0)"


def part2c_text(plan, runs, part2b, rbc_inertial, paper, figure=None):
    """`part2b`: parts 2 and 2b's runs (started at the RBC runs' I); `rbc_inertial(mu, N)`: the
    same-N RBC law's I at mu, its 95% interval and the law's mu_qs; `paper`: (c_N, k) of the paper's
    Eq. 6, whose ratio I_SBC / I_RBC - 1 = c_N N^k / (mu - mu_qs) is drawn beside the measured;
    `figure`: where the scenes' panels go (figure_part2c), if given."""
    done = {i: r for i, r in runs.items() if r["state"] in FINISHED}
    out = ["### Part 2c, c_N's sign bracketed against the start (data/campaign3/sbc_bracket, sbc_bracket_low_mu"
           + (f"; figure {figure}" if figure else "") + ")", "",
           "SBC (H = 96, L = 48, seed 1) started below and above the same-N RBC runs' I, each run the "
           f"whole 144 strains or more (its sweep file's run.strain); {len(done)} of {len(plan)} finished. Where the two starts approach each other from "
           "both sides, the steady I lies between their last values (if it is one and the approach is monotone). "
           "Where Eq. 6's I, with the RBC law's whole interval, lies outside the bracket, the runs reject Eq. 6 there "
           "without any fitted form of the approach.", ""]
    if not done:
        return out
    rows, ends, series_at = start_table(plan, done)
    out += rows
    out += ["", "| N | mu | bracket (last 12 strains) | same-N RBC law's I [95%] | parts 2, 2b (started at the RBC runs' I) | "
            "verdict of the bracket | Eq. 6 with the paper's c_N: ratio; I_RBC (1 + ratio) [95%] | Eq. 6 against the "
            "bracket |", "|---|---|---|---|---|---|---|---|"]
    extrapolated, panels = [], []
    for (N, mu), runs_at in sorted(ends.items()):
        best, (lo, hi), mu_qs = rbc_inertial(mu, N)
        paper_ratio = paper[0] * N ** paper[1] / (mu - mu_qs)
        earlier = [r for r in part2b if abs(r["mu"] - mu) < 1e-9 and abs(r["N"] / N - 1) < 1e-9 and r["seed"] == 1]
        earlier_text = (", ".join(f"{r['I']:.4f} ({r['state']} at {r['strain']:.0f})" for r in earlier)
                        if earlier else "none")
        if len(runs_at) < 2:
            out.append(f"| {N:g} | {mu:g} | one start finished | {best:.4f} [{lo:.4f}, {hi:.4f}] | {earlier_text} | "
                       f"not bracketed yet | {paper_ratio:+.3f} | |")
            continue
        lower, upper, verdict = bracket_verdict(runs_at, lo, hi, best)
        paper_lo, paper_hi = lo * (1 + paper_ratio), hi * (1 + paper_ratio)
        against = ("above the bracket" if paper_lo > upper else "below the bracket" if paper_hi < lower
                   else "overlaps the bracket")
        out.append(f"| {N:g} | {mu:g} | [{lower:.4f}, {upper:.4f}] | {best:.4f} [{lo:.4f}, {hi:.4f}] | {earlier_text} | "
                   f"{verdict} | {paper_ratio:+.3f}; {best * (1 + paper_ratio):.4f} [{paper_lo:.4f}, {paper_hi:.4f}] | "
                   f"{against} |")
        starts = {i: plan[i]["run.initial_inertial_number"] for i in series_at[(N, mu)]}
        forms = [extrapolation(series_at[(N, mu)], starts, best, lo, hi, shared) for shared in FORMS]
        extrapolated.append(((N, mu), forms, paper_ratio))
        panels.append(((N, mu), series_at[(N, mu)], starts, [f[0] for f in forms], (best, lo, hi), paper_ratio))
    if figure and panels:
        figure_part2c(panels, figure)
    if extrapolated:
        out += [""] + extrapolation_text(extrapolated)
    return out + forecast_text(series_at, plan, 96.0) + forecast_text(series_at, plan, 144.0)


def extrapolation_text(extrapolated):
    """The steady I extrapolated from both starts by each form, its ratio to the RBC law's I, and
    what the two forms together decide."""
    out = ["The steady I extrapolated over both starts: I = I_inf + A_k exp(-(strain - 12) / g), means of 4 strains "
           "from strain 12 on, with one g for both starts (as part 4c) or a g_k per start (momentum diffusion's g_r "
           "grows with I, so a start above the steady I relaxes more slowly than one below). I_inf / I_RBC - 1 is "
           "the c_N question without Eq. 6's form; the last column takes both forms' intervals together.", "",
           "| N | mu | one g: I_inf; g; rms | I_inf / I_RBC - 1 [95%] | a g_k per start (low / high): I_inf; g_k; rms | "
           "I_inf / I_RBC - 1 [95%] | both forms | sign | Eq. 6, paper's c_N |", "|---|---|---|---|---|---|---|---|---|"]
    unresolved, outside, form_split = [], [], []
    for (N, mu), forms, paper_ratio in extrapolated:
        (one, *_), (per_start, *_) = forms
        if abs(one[0] - per_start[0]) > 2 * np.hypot(one[1], per_start[1]):
            form_split.append(f"N = {N:g}, mu = {mu:g} ({one[0]:.4f} against {per_start[0]:.4f})")
        low = min(ratio - half for _, ratio, half, _ in forms)
        high = max(ratio + half for _, ratio, half, _ in forms)
        out.append(f"| {N:g} | {mu:g} | " + " | ".join(cell for *_, cell in forms)
                   + f" | [{low:+.3f}, {high:+.3f}] | {sign_of(low, high)} | {paper_ratio:+.3f} |")
        if not low <= paper_ratio <= high:
            outside.append(f"N = {N:g}, mu = {mu:g}")
        if (high - low) / 2 > abs(paper_ratio):
            unresolved.append(f"N = {N:g}, mu = {mu:g} (half-width {(high - low) / 2:.3f} against Eq. 6's "
                              f"{paper_ratio:+.3f})")
    out += ["", f"{len(extrapolated)} scenes, one seed each. The paper's Eq. 6 (c_N N^k / (mu - mu_qs), mu_qs of the "
            "same-N RBC law) lies outside both forms' interval at "
            + ("; ".join(outside) if outside else "none of them")
            + ". The two forms' I_inf differ by more than 2 combined errors at "
            + ("; ".join(form_split) if form_split else "none of them")
            + ": each form's interval holds its own fit's error, not the choice of form, and the bracket is the "
            "only result here that rests on no form."]
    if unresolved:
        out[-1] += (" Where the interval's half-width exceeds the ratio Eq. 6 predicts, these runs cannot tell Eq. 6 "
                    "from no SBC effect at all: " + "; ".join(unresolved) + ".")
    return out
