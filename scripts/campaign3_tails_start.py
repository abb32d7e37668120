"""Part 4c of campaign 3 (data/campaign3/tails_start): part 4's slow speed-up at H = 96,
mu = 0.32 looked into. The same scene from three starts (I = 0.04 as part 4, 0.06, 0.025), and
the grain structure of each against strain (scripts/structure_over_strain.py over the runs'
trajectories: the per-frame measures are committed as structure_scene*.csv, the trajectories
are not). Used by scripts/campaign3_report.py; every number from the committed files."""
import csv
import os

import h5py
import matplotlib.pyplot as plt
import numpy as np
from scipy.optimize import least_squares

from campaign3_rbc_law import fitted_laws

FINISHED = ("steady", "transient", "stopped")
WINDOW = 12.0  # strains per window, as part 4's drift figures
MEASURES = (("psi6", "mean modulus of psi_6"), ("crystalline", "share with psi_6's modulus > 0.7"),
            ("coordination", "contacts per grain"), ("anisotropy", "contact-fabric anisotropy"),
            ("wall_diameter", "mean diameter within 4 d of the walls / the middle half's"))


def inertial_series(path):
    """The run's series (strain, I = V / (H sqrt(N / rho))) and, at each snapshot, its strain,
    the middle half's porosity and shear rate as an inertial number (|y - H/2| < H/4; the rate a
    line fitted to the snapshot's velocity profile there, times sqrt(rho / N))."""
    with h5py.File(path, "r") as f:
        s = f["series"]
        strain, V, H, time = s["strain"][:], s["top_velocity_x"][:], s["thickness"][:], s["time"][:]
        N = f["summary"].attrs["normal_stress"]
        snap = f["snapshots"]
        y, phi, vx, snap_time = snap["y"][:], snap["porosity"][:], snap["velocity_x"][:], snap["time"][:]
    scale = np.sqrt(N / (4 / np.pi))
    middle = np.abs(y - np.mean(H) / 2) < np.mean(H) / 4
    rate = np.polyfit(y[middle], vx[:, middle].T, 1)[0] / scale
    return dict(strain=strain, inertial=V / H / scale, snap_strain=np.interp(snap_time, time, strain),
                phi_middle=phi[:, middle].mean(axis=1), inertial_middle=rate)


def window_mean(x, values, lo, hi, blocks=4):
    """Mean of `values` over lo <= x < hi, its error the scatter of `blocks` consecutive blocks."""
    edges = np.linspace(lo, hi, blocks + 1)
    means = [np.mean(values[(x >= a) & (x < b)]) for a, b in zip(edges[:-1], edges[1:])]
    return float(np.mean(means)), float(np.std(means, ddof=1) / np.sqrt(blocks))


def read_structure(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def rbc_slope(rbc_runs):
    """d phi / d ln I between the steady RBC runs of part 5a at I = 1e-2 and 0.1 (seed means):
    the layer's own porosity law near the I of these runs."""
    by_I = {}
    for r in rbc_runs.values():
        if r["state"] == "steady" and r["scene"]["loading"].get("inertial_number") in (1e-2, 0.1):
            by_I.setdefault(r["scene"]["loading"]["inertial_number"], []).append((r["I"], r["phi"]))
    if len(by_I) < 2:
        return None, 0
    (I1, p1), (I2, p2) = (np.mean(by_I[k], axis=0) for k in sorted(by_I))
    return (p2 - p1) / np.log(I2 / I1), sum(len(v) for v in by_I.values())


def start_dependence(plan, runs, thickness):
    """The spread of I over the starts at one thickness, in the last 12 strains of runs that went
    at least 36 strains: (span / mean, mean, runs, shortest strain), or None below two such runs."""
    last = []
    for i, r in runs.items():
        if r["state"] in FINISHED and plan[i]["layer.thickness"] == thickness:
            d = inertial_series(r["path"])
            end = float(d["strain"][-1])
            if end >= 36:
                last.append((window_mean(d["strain"], d["inertial"], end - 12, end)[0], end))
    if len(last) < 2:
        return None
    values = [v for v, _ in last]
    return (max(values) - min(values)) / np.mean(values), float(np.mean(values)), len(last), min(e for _, e in last)


def relaxation_fit(series, start=12.0, width=4.0, shared_rate=True):
    """One steady I and one relaxation strain for every start: I(g) = I_inf + A_k exp(-(g - start) /
    g_r) fitted by least squares to each run's means over `width` strains from `start` on.
    (I_inf, its error, g_r, its error, rms residual, points, amplitudes by start); errors from the
    Jacobian, scaled by the residual variance (the block means are correlated: a rough guide).
    With shared_rate False each start has its own g_k (g_r and its error are then dicts by start):
    momentum diffusion's g_r grows with I (momentum_diffusion_strain), so a start above the steady
    I relaxes more slowly than one below it."""
    data = []
    for d in series.values():
        edges = np.arange(start, d["strain"][-1] + 1e-9, width)
        centre = 0.5 * (edges[:-1] + edges[1:])
        data.append((centre, np.array([np.mean(d["inertial"][(d["strain"] >= a) & (d["strain"] < b)])
                                       for a, b in zip(edges[:-1], edges[1:])])))
    guess = float(np.mean([y[-1] for _, y in data]))
    rates = 1 if shared_rate else len(data)

    def residual(p):
        return np.concatenate([p[0] + p[1 + rates + k] * np.exp(-(x - start) / p[1 + (0 if shared_rate else k)]) - y
                               for k, (x, y) in enumerate(data)])

    fit = least_squares(residual, [guess] + [50.0] * rates + [y[0] - guess for _, y in data])
    dof = len(fit.fun) - len(fit.x)
    err = np.sqrt(np.diag(np.linalg.inv(fit.jac.T @ fit.jac) * np.sum(fit.fun**2) / dof))
    if shared_rate:
        g_r, g_err = fit.x[1], err[1]
    else:
        g_r, g_err = dict(zip(series, fit.x[1:1 + rates])), dict(zip(series, err[1:1 + rates]))
    return (fit.x[0], err[0], g_r, g_err, float(np.sqrt(np.mean(fit.fun**2))), len(fit.fun),
            dict(zip(series, fit.x[1 + rates:])))


def relaxation_curve(fit, scene, strain, start=12.0):
    """The fitted I of one start (`scene`) at `strain`, for either form of relaxation_fit's answer."""
    g_r = fit[2][scene] if isinstance(fit[2], dict) else fit[2]
    return fit[0] + fit[6][scene] * np.exp(-(strain - start) / g_r)


def momentum_diffusion_strain(thickness, inertial, porosity, a, b):
    """Shear strain over which a layer under constant shear stress relaxes to its steady flow, if
    only momentum diffusion with the local law sets it: the slowest mode of rho (1 - phi) dv/dt =
    d tau / dy with tau = N mu(I) (no slip at the bottom, tau fixed at the top) decays in
    t_r = 4 H^2 rho (1 - phi) / (pi^2 mu'(I) d sqrt(rho N)); times the shear rate I sqrt(N / rho) / d:
    g_r = (4 / pi^2) (1 - phi) (H / d)^2 I / mu'(I), independent of N; mu'(I) = a b I^(b - 1) (Eq. 5)."""
    slope = a * b * inertial ** (b - 1)
    return 4 / np.pi**2 * (1 - porosity) * thickness**2 * inertial / slope, slope


def continuum_relaxation(thickness, mu, normal_stress, law):
    """gouge's continuum on the same scene (local Eq. 5 with `law` = (mu_qs, a, b), SBC, IDA from
    rest with inertia and dilatancy): the relaxation strain of its late approach, from the slope of
    log |V - V_end| / V_end against strain where that lies in [1e-5, 1e-2]; None if it did not
    settle."""
    import gouge  # the Python module of this build (PYTHONPATH=build/python)

    scene = {"layer": {"thickness": thickness},
             "loading": {"mode": "stress", "stress_ratio": mu, "normal_stress": normal_stress},
             "laws": {"mu_qs": law[0], "mu_a": law[1], "mu_b": law[2]}}
    r = gouge.solve(scene, model="local", transient=True)
    strain, V = np.asarray(r.series["strain"]), np.asarray(r.series["top_velocity_x"])
    deviation = np.abs(V - V[-1]) / V[-1]
    late = (deviation < 1e-2) & (deviation > 1e-5)
    if r.state != "steady" or late.sum() < 5:
        return None
    return -1 / np.polyfit(strain[late], np.log(deviation[late]), 1)[0], r.inertial_number


def per_start_text(series, starts, shared_I_inf):
    """The same fit with a relaxation strain per start (relaxation_fit with shared_rate False):
    a sentence, with each start named by its I (`starts`: scene -> start I), set against the
    shared-rate fit's I_inf."""
    I_inf, I_err, g_k, g_err, rms, points, _ = relaxation_fit(series, shared_rate=False)
    rates = ", ".join(f"{g_k[i]:.0f} +- {g_err[i]:.0f} from I = {starts[i]:g}" for i in sorted(series))
    return (f" With a relaxation strain per start instead (momentum diffusion's g_r grows with I, so the starts need "
            f"not share one): I_inf = {I_inf:.4f} +- {I_err:.4f}, g_k = {rates} (rms residual {rms:.4f}); the two "
            f"forms' I_inf differ by {abs(I_inf - shared_I_inf):.4f}: an extrapolation's form is part of "
            "its answer.")


def relaxation_text(H, series, relaxation, law, starts=None):
    """The fitted relaxation (relaxation_fit's answer, or None) against momentum diffusion's
    estimate; with `starts` (scene -> start I), the fit with a relaxation strain per start beside it."""
    if relaxation is None:
        return []
    I_inf, I_err, g_r, g_err, rms, points, _ = relaxation
    out = ["", f"Fitted over the {len(series)} starts at once (one steady I and one relaxation strain g_r, each start "
           "its own amplitude: I = I_inf + A_k exp(-(strain - 12) / g_r), means of 4 strains from strain 12 on, "
           f"{points} points): I_inf = {I_inf:.4f} +- {I_err:.4f}, g_r = {g_r:.0f} +- {g_err:.0f} strains (rms "
           f"residual {rms:.4f} in I; errors from the fit's Jacobian, a rough guide: the means are correlated)."]
    if starts is not None:
        out[-1] += per_start_text(series, starts, I_inf)
    if law is not None:
        phi = float(np.mean([d["phi_middle"][d["snap_strain"] >= d["strain"][-1] - 12].mean() for d in series.values()]))
        predicted, slope = momentum_diffusion_strain(H, I_inf, phi, law[0], law[1])
        continuum_law = (law[2], law[0], law[1])  # (mu_qs, a, b)
        out[-1] += (f" Momentum diffusion alone predicts g_r = (4/pi^2) (1 - phi) (H/d)^2 I / mu'(I) = {predicted:.0f} "
                    f"strains (at I_inf, phi = {phi:.4f} of the middle halves' last 12 strains, mu'(I) = {slope:.3f} "
                    f"from Eq. 5 as fitted over part 5a's I >= 1e-3 runs: a = {law[0]:.4f}, b = {law[1]:.4f}): "
                    f"the fitted g_r is {g_r / predicted:.2f} times this.")
        continuum = continuum_relaxation(H, 0.32, 1e-3, continuum_law)
        if continuum:
            out[-1] += (f" gouge's continuum on this scene (`gouge solve --transient`, the local law with the same "
                        f"Eq. 5, from rest): g_r = {continuum[0]:.0f} strains at its steady I = {continuum[1]:.4f}.")
    return out


def rbc_law_slope_parameters(rbc_fits):
    """(a, b, mu_qs) of Eq. 5 fitted by `gouge fit` over part 5a's steady L = 48 runs at I >= 1e-3, or
    None."""
    for label, _, fit in rbc_fits:
        if label == "I >= 1e-3":
            laws = fitted_laws(fit)
            if "mu_a" in laws and "mu_b" in laws:
                return laws["mu_a"][0], laws["mu_b"][0], laws["mu_qs"][0]
    return None


def part4c_text(plan, runs, directory, rbc_runs, rbc_fits, figure_stem):
    """Part 4c's section: per thickness, I and the middle half's porosity from each start, the
    grain structure, and a figure `figure_stem`_H<thickness>.png."""
    done = {i: r for i, r in runs.items() if r["state"] in FINISHED}
    thicknesses = sorted({int(p["layer.thickness"]) for p in plan}, reverse=True)
    out = ["### Part 4c, the slow speed-up looked into (data/campaign3/tails_start; figures "
           + ", ".join(f"{figure_stem}_H{H}.png" for H in thicknesses) + ")", "",
           "Part 4's H = 96, mu = 0.32 run (L = 96, seed 1) again, from three starts, and the same at H = 48: "
           + "; ".join(f"H = {H}: I = " + ", ".join(f"{q['run.initial_inertial_number']:g}" for q in plan
                                                   if q["layer.thickness"] == H) for H in thicknesses)
           + f"; {len(done)} of {len(plan)} runs finished. Scene 0 is part 4's run itself: its series, snapshots "
           "and profiles are part 4's bit for bit (a check: trajectory frames change nothing)."]
    slope, n_rbc = rbc_slope(rbc_runs)
    law = rbc_law_slope_parameters(rbc_fits)
    fitted = {}
    for H in thicknesses:
        group = {i: r for i, r in done.items() if plan[i]["layer.thickness"] == H}
        if not group:
            out += ["", f"H = {H}: not run yet."]
            continue
        series, windows_of, text = inertia_table(plan, group, slope, n_rbc)
        relaxation = relaxation_fit(series) if len(series) >= 2 else None
        starts = {i: plan[i]["run.initial_inertial_number"] for i in series}
        out += ["", f"#### H = {H}"] + text + relaxation_text(H, series, relaxation, law, starts)
        if relaxation:
            fitted[H] = relaxation[2:4]
        out += first_pass_text(plan, [i for i, q in enumerate(plan) if q["layer.thickness"] == H], directory)
        structure = {i: read_structure(f"{directory}/structure_scene{i}.csv") for i in group
                     if os.path.exists(f"{directory}/structure_scene{i}.csv")}
        if structure:
            out += structure_table(plan, structure, windows_of)
        figure_part4c(plan, series, structure, relaxation, f"{figure_stem}_H{H}.png", H)
    if len(fitted) >= 2:
        (H1, (g1, e1)), (H2, (g2, e2)) = sorted(fitted.items(), reverse=True)[:2]
        ratio = g1 / g2
        out += ["", f"The relaxation strain grows with the thickness: g_r(H = {H1}) / g_r(H = {H2}) = {ratio:.2f} +- "
                f"{ratio * np.hypot(e1 / g1, e2 / g2):.2f}, against (H1/H2)^2 = {(H1 / H2) ** 2:.0f} from momentum "
                "diffusion (at equal I and mu'; the I_inf differ a little). A constant-stress run needs several g_r "
                f"to forget its start; by the same scaling H = {2 * H1}'s g_r at this mu would be ~{4 * g1:.0f} "
                "strains (an extrapolation, not measured)."]
    return out


def first_pass_text(plan, group, directory):
    """The runs' first pass, kept in `directory`/until_steady: each run until the steady-state test
    said steady (or its cap), as every other campaign run, before it went on to its full strain."""
    first = {}
    for i in sorted(group):
        path = f"{directory}/until_steady/scene{i}.h5"
        if os.path.exists(path):
            with h5py.File(path, "r") as f:
                a = f["summary"].attrs
                state = a["state"].decode() if isinstance(a["state"], bytes) else str(a["state"])
                first[i] = (state, float(a["strain"]), float(a["inertial_number"]),
                            float(a.get("inertial_number_err", np.nan)))
    if not first:
        return []
    out = ["", "First pass (kept in until_steady/): each run until the steady-state test said steady or its cap, "
           "as every other campaign run, before it went on to the full strain:", "",
           "| start I | state (strain) | I | error |", "|---|---|---|---|"]
    for i, (state, strain, inertial, err) in first.items():
        out.append(f"| {plan[i]['run.initial_inertial_number']:g} | {state} ({strain:.0f}) | {inertial:.4f} | "
                   f"{err:.4f} |")
    steady = [(plan[i]["run.initial_inertial_number"], v[2], v[3]) for i, v in first.items() if v[0] == "steady"]
    if len(steady) >= 2:
        (s1, a, ea), (s2, b, eb) = min(steady, key=lambda x: x[1]), max(steady, key=lambda x: x[1])
        z = (b - a) / np.hypot(ea, eb)
        out += ["", f"Two starts judged steady at I = {a:.4f} (from {s1:g}) and {b:.4f} (from {s2:g}), "
                f"{100 * (b / a - 1):.0f}% apart ({z:.1f} combined standard errors): "
                + ("a verdict of steady does not rule out a slow approach of this kind; what a run reports still "
                   "carries its start." if z > 3 else "within their errors.")]
    return out


def inertia_table(plan, group, slope, n_rbc):
    """I of the layer and of its middle half, and the middle half's porosity, strains 12-24 against
    the last 12, one row per start; whether the starts approach one another."""
    rows = ["", "| start I | state (strain) | I, strains 12-24 | I, last 12 | change | middle half's I, change | "
            "middle half's porosity, 12-24 -> last 12 | expected from the RBC runs' phi(I) |",
            "|---|---|---|---|---|---|---|---|"]
    series, windows_of, porosity_z = {}, {}, []
    for i, r in sorted(group.items()):
        d = series[i] = inertial_series(r["path"])
        end = float(d["strain"][-1])
        windows = [(12, 24), (end - 12, end)]
        (a, ea), (b, eb) = (window_mean(d["strain"], d["inertial"], *w) for w in windows)
        (ma, _), (mb, _) = (window_mean(d["snap_strain"], d["inertial_middle"], *w) for w in windows)
        (pa, epa), (pb, epb) = (window_mean(d["snap_strain"], d["phi_middle"], *w) for w in windows)
        windows_of[i] = (a, b, end)
        expected = f"{slope * np.log(mb / ma):+.4f}" if slope is not None else "no RBC runs"
        if slope is not None:
            porosity_z.append((pb - pa - slope * np.log(mb / ma)) / np.hypot(epa, epb))
        rows.append(f"| {plan[i]['run.initial_inertial_number']:g} | {r['state']} ({end:.0f}) | {a:.4f} +- {ea:.4f} | "
                    f"{b:.4f} +- {eb:.4f} | {100 * (b / a - 1):+.1f}% | {ma:.4f} -> {mb:.4f} "
                    f"({100 * (mb / ma - 1):+.1f}%) | {pa:.4f} -> {pb:.4f} ({pb - pa:+.4f} +- "
                    f"{np.hypot(epa, epb):.4f}) | {expected} |")
    rows += convergence_text(plan, windows_of)
    if slope is not None:
        rows += ["", "I from the top wall's velocity; errors: the scatter of 4 blocks of 3 strains in each window. "
                 "The middle half's I from its shear rate. Expected porosity change: d phi / d ln I of part 5a's "
                 f"steady RBC runs at I = 1e-2 and 0.1 ({n_rbc} runs, seed means: {slope:.4f}) times the change of "
                 "the middle half's ln I. Measured minus expected, in standard errors of the measured change: "
                 + ", ".join(f"{z:+.1f}" for z in porosity_z)
                 + (": within 3 in every run, so the middle half's porosity follows the layer's own phi(I) as it "
                    "speeds up or slows down." if max(abs(z) for z in porosity_z) < 3 else ".")]
    return series, windows_of, rows


def structure_table(plan, structure, windows_of):
    """The structure measures, strains 12-24 against the last 12, and which moved beyond 3 errors."""
    out = ["", "The grain structure (scripts/structure_over_strain.py, free grains of each trajectory frame), "
           "strains 12-24 against the last 12 (frames in each window; mean +- standard error of the frames):", "",
           "| start I | frames | " + " | ".join(label for _, label in MEASURES) + " |",
           "|---|---|" + "---|" * len(MEASURES)]
    beyond = {}
    for i, s in sorted(structure.items()):
        end = float(s["strain"][-1])
        first, last = (s["strain"] >= 12) & (s["strain"] < 24), s["strain"] >= end - 12
        cells = []
        for key, label in MEASURES:
            a, b = s[key][first], s[key][last]
            change = b.mean() - a.mean()
            err = np.hypot(np.std(a, ddof=1) / np.sqrt(len(a)), np.std(b, ddof=1) / np.sqrt(len(b)))
            cells.append(f"{a.mean():.4f} -> {b.mean():.4f} ({change:+.4f} +- {err:.4f})")
            if abs(change) > 3 * err:
                beyond.setdefault(key, []).append((plan[i]["run.initial_inertial_number"], change, err))
        out.append(f"| {plan[i]['run.initial_inertial_number']:g} | {first.sum()}, {last.sum()} | "
                   + " | ".join(cells) + " |")
    labels = dict(MEASURES)
    quiet = [label for key, label in MEASURES if key not in beyond]
    out += ["", "Changes beyond 3 standard errors: "
            + ("; ".join(f"{labels[key]}: " + ", ".join(f"from I = {start:g} {c:+.4f} +- {e:.4f}" for start, c, e in v)
                         for key, v in beyond.items()) if beyond else "none")
            + ". Within 3: " + (", ".join(quiet) if quiet else "none") + " (3-6 frames a window: rough errors)."]
    if "wall_diameter" in beyond:
        largest = max(abs(c) for _, c, _ in beyond["wall_diameter"])
        changes = [abs(100 * (w[1] / w[0] - 1)) for w in windows_of.values()]
        out[-1] += (f" The small grains gathering at the walls (at most {100 * largest:.1f}% in their mean "
                    "diameter) would move the local I there by about as much (I is proportional to d at a given "
                    f"shear rate), against changes of {min(changes):.0f}-{max(changes):.0f}% in the layer's I: "
                    "they do not account for them.")
    return out


def block_means(x, values, width=4.0):
    edges = np.arange(0, x[-1] + 1e-9, width)
    centre = 0.5 * (edges[:-1] + edges[1:])
    return centre, np.array([np.mean(values[(x >= a) & (x < b)]) for a, b in zip(edges[:-1], edges[1:])])


def convergence_text(plan, windows_of):
    """Whether the runs from different starts approach one another: the span of their I in the
    first window against the last, and which way each one moves."""
    # Only runs whose two windows do not overlap (a run judged steady at 24 strains has one window).
    windows_of = {i: w for i, w in windows_of.items() if w[2] >= 36}
    if len(windows_of) < 2:
        return []
    first = [w[0] for w in windows_of.values()]
    last = [w[1] for w in windows_of.values()]
    span_first, span_last = max(first) - min(first), max(last) - min(last)
    moves = "; ".join(f"from I = {plan[i]['run.initial_inertial_number']:g} {'rising' if b > a else 'falling'} "
                      f"({100 * (b / a - 1):+.1f}%)" for i, (a, b, _) in sorted(windows_of.items()))
    verdict = ("they approach one another, from both sides: one steady I between them, not reached in 144 strains"
               if span_last < span_first and max(w[1] - w[0] for w in windows_of.values()) > 0 > min(
                   w[1] - w[0] for w in windows_of.values())
               else "they approach one another" if span_last < span_first else "they do not approach one another")
    return ["", f"Across the {len(windows_of)} starts, I spans {span_first:.4f} at strains 12-24 and {span_last:.4f} "
            f"in the last 12 strains: {verdict} ({moves})."]


def figure_part4c(plan, series, structure, relaxation, path, thickness):
    """(a) I of the layer (top wall, solid) and of its middle half (dashed), (b) the middle half's
    porosity, (c) the hexatic order, (d) the size ratio at the walls, each against strain."""
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    (ax_i, ax_phi), (ax_psi, ax_d) = axes
    colours = {}
    for i, d in sorted(series.items()):
        label = f"start I = {plan[i]['run.initial_inertial_number']:g}"
        line, = ax_i.plot(*block_means(d["strain"], d["inertial"]), "o-", ms=3, label=label + ", layer (top wall)")
        colours[i] = line.get_color()
        ax_i.plot(*block_means(d["snap_strain"], d["inertial_middle"]), "s--", ms=3, color=colours[i],
                  label=label + ", middle half")
        ax_phi.plot(*block_means(d["snap_strain"], d["phi_middle"]), "o-", ms=3, color=colours[i], label=label)
        if relaxation:
            g = np.linspace(12, d["strain"][-1], 100)
            ax_i.plot(g, relaxation_curve(relaxation, i, g), "k-", lw=0.8,
                      label="fit: one I_inf, one g_r" if i == min(series) else None)
    for i, s in sorted(structure.items()):
        label = f"start I = {plan[i]['run.initial_inertial_number']:g}"
        ax_psi.plot(s["strain"], s["psi6"], ".-", ms=3, lw=0.7, color=colours.get(i), label=label)
        ax_d.plot(s["strain"], s["wall_diameter"], ".-", ms=3, lw=0.7, color=colours.get(i), label=label)
    ax_i.set_ylabel("I, means of 4 strains")
    ax_i.set_title(f"H = {thickness}, L = 96, mu = 0.32, N = 1e-3"
                   + (f": g_r = {relaxation[2]:.0f} strains" if relaxation else ""))
    ax_phi.set_ylabel("porosity of the middle half, means of 4 strains")
    ax_psi.set_ylabel("mean modulus of psi_6 (free grains)")
    ax_d.set_ylabel("mean diameter within 4 d of the walls / middle half's")
    for ax in axes.flat:
        ax.set_xlabel("shear strain")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
