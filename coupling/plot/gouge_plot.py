#!/usr/bin/python3
"""`gouge plot`: the paper's kinds of figure from gouge result files (DEM and continuum).

Writes into the output folder:
  velocity_profiles.png   mean v/V against y/H, with instantaneous DEM profiles (Figs. 2a-b, 3a-b)
  com_velocity.png        centre-of-mass velocity / V against strain (Figs. 2c-d, 3c-d)
  friction.png            mu against I for RBC and SBC, Eq. 5 and the fitted law (Figs. 2e, 3e)
  porosity.png            phi against I, Eq. 8 and the fitted law (Fig. 6)
  porosity_profiles.png   porosity against y/H (Fig. 7)
  porosity_bands.png      porosity inside / outside fast zones against I, with I_c (Fig. 9b)
  work_precision.png      (--precision) error against CPU time, continuum and DEM, for mu and for the
                          velocity profile; with --compare the NGF-DEM difference as the model error
  stability_map.png       (--stability) which method converges, fails or is grid-dependent
  thickness_dependence.png (--sweep) SBC mu against I for several H from a continuum sweep (Fig. 8)
  dem_error.png           DEM error of mu against CPU time over system size and averaging strain
  thickness_dem.png       SBC DEM runs at several H: mu against I and against the centre's I_loc
                          (Fig. 8a-b), with the --sweep continuum lines of the same H when given
  fluctuations.png        std of boundary shear stress / N against I (Fig. 5)
Runs under /usr/bin/python3 (Debian's python3-matplotlib and python3-h5py)."""
import argparse, csv, json, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import h5py

import tomllib  # Python >= 3.11 (Debian 12's /usr/bin/python3)

PAPER = dict(mu_qs=0.258, mu_a=0.85, mu_b=0.81, phi_qs=0.1858, phi_a=0.224, phi_b=0.85, c_N=0.17)


def eq6_inertial(mu, N):
    """Eq. 6 with the paper's values: I = I_5(mu) (1 + c_N N^0.3 / (mu - mu_qs)), mu > mu_qs."""
    excess = mu - PAPER["mu_qs"]
    return (excess / PAPER["mu_a"]) ** (1 / PAPER["mu_b"]) * (1 + PAPER["c_N"] * N ** 0.3 / excess)


def read(path):
    f = h5py.File(path, "r")
    s = dict(f["summary"].attrs)
    toml = f["scene"].attrs["toml"]
    toml = toml.decode() if isinstance(toml, bytes) else toml
    scene = tomllib.loads(toml)
    mode = scene.get("loading", {}).get("mode", "rate")
    engine = f["scene"].attrs.get("engine", b"dem")
    engine = engine.decode() if isinstance(engine, bytes) else engine
    r = dict(path=path, name=os.path.splitext(os.path.basename(path))[0], mode=mode, engine=engine, summary=s, scene=scene,
             y=f["profiles/y"][:], v=f["profiles/velocity_x"][:], phi=f["profiles/porosity"][:])
    if "profiles/velocity_x_err" in f:
        r["v_err"] = f["profiles/velocity_x_err"][:]
    state = s.get("state", b"")
    r["state"] = state.decode() if isinstance(state, bytes) else str(state)
    r["H_nominal"] = scene.get("layer", {}).get("thickness", s["thickness"])
    if "snapshots/velocity_x" in f and f["snapshots/velocity_x"].shape[0] > 0:
        r["snap_v"] = f["snapshots/velocity_x"][:]
    if "series/strain" in f:
        r["strain"] = f["series/strain"][:]
        r["com"] = f["series/com_velocity_x"][:]
        r["fric"] = f["series/friction_boundary"][:]
    return r


def error_against_cpu(r):
    """DEM error against averaging strain: the standard error of 16 batch means of the boundary
    friction over the first part of the kept series, at the CPU time that part cost (RBC runs)."""
    if r["mode"] != "rate" or "fric" not in r:
        return None
    st, fr = r["strain"], r["fric"]
    keep = st >= r["summary"]["transient_strain"]
    st, fr = st[keep], fr[keep]
    if len(fr) < 64:
        return None
    xs, ys = [], []
    for frac in np.linspace(0.15, 1.0, 8):
        part = fr[: int(frac * len(fr))]
        batches = np.array_split(part, 16)
        se = np.std([b.mean() for b in batches], ddof=1) / np.sqrt(16)
        xs.append(r["summary"]["cpu_seconds"] * st[len(part) - 1] / r["strain"][-1])
        ys.append(se / part.mean())
    return xs, ys


def laws_from(path):
    if not path:
        return None
    with open(path, "rb") as fh:
        data = tomllib.load(fh)
    return data.get("laws", {})


SWEPT = [("layer.thickness", "H", "%g"), ("layer.length", "L", "%g"), ("loading.inertial_number", "I", "%.0e"),
         ("loading.normal_stress", "N", "%.0e"), ("loading.stress_ratio", "mu", "%g"), ("walls.spacing", "spacing", "%g"),
         ("run.seed", "seed", "%d"), ("model.kind", "model", "%s")]


def scene_value(r, key):
    table = r["scene"]
    for part in key.split("."):
        table = table.get(part, {}) if isinstance(table, dict) else {}
    return None if table == {} else table


def label_runs(runs):
    """Label each run by the scene keys that differ across the runs (the swept quantities), not
    by its file name; the first such key orders the runs and picks one colour per value."""
    varying = [(k, short, f) for k, short, f in SWEPT if len({str(scene_value(r, k)) for r in runs}) > 1]
    for r in runs:
        parts = []
        for k, short, f in varying:
            v = scene_value(r, k)
            if v is not None:
                parts.append("%s = %s" % (short, f % v if not isinstance(v, str) else v))
        if r["engine"] != "dem":
            parts.append(r["engine"])
        r["label"] = ", ".join(parts) if parts else r["name"]
        first = scene_value(r, varying[0][0]) if varying else None
        r["order"] = first if isinstance(first, (int, float)) else 0
    ordered = sorted(runs, key=lambda r: (r["order"], r["label"]))
    values = sorted({r["order"] for r in runs})
    cmap = plt.cm.viridis(np.linspace(0, 0.9, max(len(values), 1)))
    for r in runs:
        r["colour"] = cmap[values.index(r["order"])]
    return ordered, varying


REPORT = {}


def record(name, axes):
    """What a figure drew: per axes the limits, the data's range and the legend's labels, for
    the plot test (a figure must frame its data and label its curves by the swept values)."""
    entries = []
    for ax in axes:
        xs, ys = [], []
        for line in ax.get_lines():
            if getattr(line, "_gouge_data", False):
                x, y = np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)
                keep = np.isfinite(x) & np.isfinite(y)
                xs.extend(x[keep]), ys.extend(y[keep])
        legend = ax.get_legend()
        entries.append(dict(xlim=[float(v) for v in ax.get_xlim()], ylim=[float(v) for v in ax.get_ylim()],
                            xscale=ax.get_xscale(), yscale=ax.get_yscale(),
                            data_x=[float(min(xs)), float(max(xs))] if xs else None,
                            data_y=[float(min(ys)), float(max(ys))] if ys else None,
                            labels=[t.get_text() for t in legend.get_texts()] if legend else []))
    REPORT[name] = entries


def frame(ax, xs, ys, yerr=None, log_x=True):
    """Limits that enclose the data (with their error bars) and little more."""
    xs, ys = np.asarray(xs, float), np.asarray(ys, float)
    e = np.zeros_like(ys) if yerr is None else np.asarray(yerr, float)
    if log_x:
        ax.set_xscale("log")
        ax.set_xlim(xs.min() / 1.6, xs.max() * 1.6)
    else:
        span = max(xs.max() - xs.min(), 1e-12)
        ax.set_xlim(xs.min() - 0.08 * span, xs.max() + 0.08 * span)
    lo, hi = (ys - e).min(), (ys + e).max()
    pad = 0.08 * max(hi - lo, 1e-6)
    ax.set_ylim(lo - pad, hi + pad)


def data(line_or_container):
    """Mark plotted artists as data (not laws or guides) for record()."""
    lines = line_or_container if isinstance(line_or_container, list) else [line_or_container]
    for item in lines:
        if hasattr(item, "lines"):  # errorbar container
            item.lines[0]._gouge_data = True
        else:
            item._gouge_data = True
    return line_or_container


def panels(items, per_panel=8, width=4.2, height=3.6):
    """Axes for at most `per_panel` curves each (a figure with more curves is split)."""
    count = max(1, int(np.ceil(len(items) / per_panel)))
    cols = min(count, 3)
    rows = int(np.ceil(count / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    axes = axes.ravel()
    for ax in axes[count:]:
        ax.set_visible(False)
    chunks = [items[k * per_panel:(k + 1) * per_panel] for k in range(count)]
    return fig, list(axes[:count]), chunks


def velocity_profiles(runs, out):
    """Velocity profiles: slabs between the walls only, one colour per swept value, <= 8 a panel."""
    fig, axes, chunks = panels(runs)
    for ax, chunk in zip(axes, chunks):
        for r in chunk:
            V, H = r["summary"]["wall_velocity"], r["summary"]["thickness"]
            inside = (r["y"] >= 0) & (r["y"] <= H)
            if "snap_v" in r:
                for k in np.linspace(0, len(r["snap_v"]) - 1, min(4, len(r["snap_v"]))).astype(int):
                    ax.plot(r["snap_v"][k][inside] / V, r["y"][inside] / H, lw=0.5, alpha=0.35, color=r["colour"])
            data(ax.plot(r["v"][inside] / V, r["y"][inside] / H, "-" if r["engine"] == "dem" else "--", lw=1.5,
                         color=r["colour"], label=r["label"]))
        ax.set_xlabel("$v_x / V$"); ax.set_ylabel("$y / H$"); ax.set_ylim(0, 1); ax.legend(fontsize=6)
    axes[0].set_title("mean (thick) and instantaneous (thin) profiles", fontsize=8)
    fig.tight_layout(); fig.savefig(out("velocity_profiles.png"), dpi=130); record("velocity_profiles.png", axes)
    plt.close(fig)


def com_velocity(runs, out):
    """Centre-of-mass velocity of every DEM run against strain."""
    with_com = [r for r in runs if "com" in r and r["engine"] == "dem"]
    fig, axes, chunks = panels(with_com, height=3.0)
    for ax, chunk in zip(axes, chunks):
        for r in chunk:
            data(ax.plot(r["strain"], r["com"] / r["summary"]["wall_velocity"], lw=0.8, color=r["colour"],
                         label=r["label"]))
        ax.set_xlabel("strain"); ax.set_ylabel("$v_x^{COM} / V$"); ax.legend(fontsize=6)
    fig.tight_layout(); fig.savefig(out("com_velocity.png"), dpi=130); record("com_velocity.png", axes); plt.close(fig)


def abscissa(dem, varying):
    """Against I, or against L when the runs sweep the cell width at one I (system size): the
    x value of a run, the axis label, whether L is the axis, and each run's series (RBC and SBC
    apart, then by the swept quantity other than I, L, mu and the seed) with its colour."""
    Is = [r["summary"]["inertial_number"] for r in dem]
    by_length = any(k == "layer.length" for k, _, _ in varying) and dem and max(Is) < 1.3 * min(Is)
    x_of = (lambda r: float(scene_value(r, "layer.length"))) if by_length else (lambda r: r["summary"]["inertial_number"])
    x_label = "cell width $L$ (at I = %.2g)" % np.median(Is) if by_length else "$I$"
    # Series: RBC and SBC apart, then by the swept quantity other than I, L, mu and the seed.
    group_keys = [k for k, _, _ in varying if k not in ("loading.inertial_number", "layer.length", "loading.stress_ratio",
                                                            "run.seed")]
    def group_of(r):
        g = [r["mode"].replace("rate", "RBC").replace("stress", "SBC")]
        for k in group_keys[:1]:
            short, f = next((sh, fm) for kk, sh, fm in SWEPT if kk == k)
            g.append("%s = %s" % (short, f % scene_value(r, k)))
        return ", ".join(g)
    groups = sorted({group_of(r) for r in dem})
    colours = {g: c for g, c in zip(groups, plt.cm.tab10(np.arange(len(groups)) % 10))}
    return x_of, x_label, by_length, group_of, groups, colours


def law_figures(dem, fitted, axis, out):
    """mu(I) (Eq. 5) and phi(I) (Eq. 8) of the steady DEM runs, the paper's curves and the fit
    beside them, a linear-scale inset (against L: no curves)."""
    x_of, x_label, by_length, group_of, groups, colours = axis
    grid = np.logspace(-4, 0, 200)
    for key, ylabel, fname, qs, aa, bb, errkey in [("friction", r"$\mu$", "friction.png", "mu_qs", "mu_a", "mu_b", "friction_err"),
                                                   ("porosity", r"$\phi$", "porosity.png", "phi_qs", "phi_a", "phi_b", "porosity_err")]:
        fig, ax = plt.subplots(figsize=(5.5, 4.2))
        inset = None if by_length or not dem else ax.inset_axes([0.1, 0.52, 0.36, 0.4])
        for g in groups:
            sel = [r for r in dem if group_of(r) == g]
            for target, ms in ((ax, 5), (inset, 3)):
                if target is None:
                    continue
                # SBC measures I (its error on x); RBC measures mu and phi.
                xerr = None if "RBC" in g or by_length else [r["summary"].get("inertial_number_err", 0) for r in sel]
                data(target.errorbar([x_of(r) for r in sel], [r["summary"][key] for r in sel], xerr=xerr,
                                     yerr=[r["summary"].get(errkey, 0) for r in sel], fmt="o" if "RBC" in g else "s",
                                     ms=ms, mfc="none", capsize=2, elinewidth=1, zorder=3, color=colours[g],
                                     label="DEM %s (%d runs)" % (g, len(sel))))
        if dem and not by_length:
            xs = np.array([x_of(r) for r in dem])
            shown = grid[(grid >= xs.min() / 1.6) & (grid <= xs.max() * 1.6)]
            for target in (ax, inset):
                target.plot(shown, PAPER[qs] + PAPER[aa] * shown ** PAPER[bb], "k--", lw=1,
                            label="paper (Eq. %s)" % ("5" if key == "friction" else "8") if target is ax else None)
                if fitted and qs in fitted:
                    target.plot(shown, fitted[qs] + fitted[aa] * shown ** fitted[bb], "r-", lw=1,
                                label="fit (--laws)" if target is ax else None)
            if key == "friction":
                mus = np.linspace(PAPER["mu_qs"] + 1e-3, 0.6, 300)
                for N in sorted({r["summary"]["normal_stress"] for r in dem if r["mode"] == "stress"}):
                    I6 = eq6_inertial(mus, N)
                    keep = (I6 >= xs.min() / 1.6) & (I6 <= xs.max() * 1.6)
                    ax.plot(I6[keep], mus[keep], ":", lw=1.2, color="gray", label="Eq. 6, N = %g" % N)
            inset.set_xlim(0, xs.max() * 1.05)
            inset.tick_params(labelsize=6)
            inset.set_title("linear scale", fontsize=6)
        if dem:
            frame(ax, [x_of(r) for r in dem], [r["summary"][key] for r in dem],
                  [r["summary"].get(errkey, 0) for r in dem], log_x=not by_length)
            if inset is not None:
                ys = np.array([r["summary"][key] for r in dem])
                inset.set_ylim(ys.min() - 0.05 * np.ptp(ys) - 1e-4, ys.max() + 0.05 * np.ptp(ys) + 1e-4)
        ax.set_xlabel(x_label); ax.set_ylabel(ylabel); ax.legend(fontsize=6, loc="lower right")
        fig.tight_layout(); fig.savefig(out(fname), dpi=130); record(fname, [ax]); plt.close(fig)


def porosity_profiles(runs, out):
    """Porosity profiles: slabs between the walls, one colour per swept value, <= 8 a panel."""
    fig, axes, chunks = panels(runs, width=3.8, height=4.2)
    for ax, chunk in zip(axes, chunks):
        values = []
        for r in chunk:
            H = r["summary"]["thickness"]
            inside = (r["y"] >= 0) & (r["y"] <= H)
            data(ax.plot(r["phi"][inside], r["y"][inside] / H, lw=1, color=r["colour"], label=r["label"]))
            values.extend(r["phi"][inside])
        ax.set_xlabel(r"$\phi$ (slab)"); ax.set_ylabel("$y/H$"); ax.set_ylim(0, 1); ax.legend(fontsize=6)
        if values:
            ax.set_xlim(min(values) - 0.005, max(values) + 0.005)
    fig.tight_layout(); fig.savefig(out("porosity_profiles.png"), dpi=130); record("porosity_profiles.png", axes)
    plt.close(fig)


def fluctuations(dem, axis, out):
    """Shear-stress fluctuations (Fig. 5): colour by N, open circles RBC, filled squares SBC."""
    x_of, x_label, by_length = axis[:3]
    fig, ax = plt.subplots(figsize=(5, 4))
    normal = sorted({r["summary"]["normal_stress"] for r in dem})
    colour_N = {N: c for N, c in zip(normal, plt.cm.plasma(np.linspace(0, 0.8, max(len(normal), 1))))}
    shown = []
    for mode, marker, name in [("rate", "o", "RBC"), ("stress", "s", "SBC")]:
        for N in normal:
            sel = [r for r in dem if r["mode"] == mode and r["summary"]["normal_stress"] == N
                   and "shear_stress_fluctuation" in r["summary"]]
            if sel:
                data(ax.plot([x_of(r) for r in sel], [r["summary"]["shear_stress_fluctuation"] for r in sel], marker,
                             mfc="none" if mode == "rate" else colour_N[N], color=colour_N[N],
                             label="%s, N = %g (%d runs)" % (name, N, len(sel))))
                shown.extend(sel)
    if shown:
        frame(ax, [x_of(r) for r in shown], [r["summary"]["shear_stress_fluctuation"] for r in shown], log_x=not by_length)
        if not by_length:
            ax.set_yscale("log")
            ys = [r["summary"]["shear_stress_fluctuation"] for r in shown]
            ax.set_ylim(min(ys) / 1.5, max(ys) * 1.5)
    ax.set_xlabel(x_label); ax.set_ylabel(r"std$(\sigma_{xy}(H))/N$"); ax.legend(fontsize=6)
    fig.tight_layout(); fig.savefig(out("fluctuations.png"), dpi=130); record("fluctuations.png", [ax]); plt.close(fig)


def porosity_bands(dem, fitted, out):
    """Porosity inside and outside fast zones against I, with Eq. 8 and I_c (Fig. 9b); 1 if drawn."""
    grid = np.logspace(-4, 0, 200)
    sel = [r for r in dem if r["mode"] == "rate" and "porosity_inside_band" in r["summary"] and r["summary"]["porosity_inside_band"] > 0]
    if sel:
        laws = dict(PAPER)
        if fitted:
            laws.update({k: v for k, v in fitted.items() if k in PAPER})
        excess = (fitted or {}).get("critical_porosity_excess", 3.2e-3)
        ic = (excess / laws["phi_a"]) ** (1 / laws["phi_b"])
        fig, ax = plt.subplots(figsize=(5, 4))
        I = [r["summary"]["inertial_number"] for r in sel]
        ax.semilogx(I, [r["summary"]["porosity_inside_band"] for r in sel], "r*", label=r"inside ($\dot\gamma H/V > 1$)")
        ax.semilogx(I, [r["summary"]["porosity_outside_band"] for r in sel], "bo", mfc="none", label="outside")
        ax.semilogx(grid, laws["phi_qs"] + laws["phi_a"] * grid ** laws["phi_b"], "k--", lw=1, label="Eq. 8")
        ax.axhline(laws["phi_qs"] + excess, color="r", lw=0.8, label=r"$\phi_c$ (Eq. 12)")
        ax.axvline(ic, color="gray", lw=0.8, ls=":", label="$I_c$ = %.2g (Eq. 11%s)" % (ic, ", fit" if "critical_porosity_excess" in (fitted or {}) else ""))
        if "critical_porosity_excess" in (fitted or {}):
            ax.axvline((3.2e-3 / PAPER["phi_a"]) ** (1 / PAPER["phi_b"]), color="k", lw=0.6, ls="--", label="paper's $I_c$ = 6.75e-3")
        ax.set_xlabel("$I$"); ax.set_ylabel(r"$\phi$"); ax.set_ylim(0.17, 0.25); ax.legend(fontsize=6)
        fig.tight_layout(); fig.savefig(out("porosity_bands.png"), dpi=130); plt.close(fig)
        return 1
    return 0


def work_precision(precision, compare, dem, out):
    """Speed against accuracy for "mu at given I" and for the velocity profile: the continuum's
    grid/tolerance sweep (`gouge bench precision` CSV), the DEM runs, the model error."""
    rows = list(csv.DictReader(open(precision)))
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    for tol in sorted({r["residual_tolerance"] for r in rows}, key=float):
        sel = [r for r in rows if r["residual_tolerance"] == tol]
        ax.loglog([float(r["cpu_seconds"]) for r in sel], [max(float(r["relative_error"]), 1e-12) for r in sel], "o-",
                  ms=3, label="continuum NGF, Newton tol %s" % tol)
    # DEM points, one series per I (runs at different I answer different questions).
    for I_txt in sorted({"%.1e" % r["summary"]["inertial_number"] for r in dem if r["mode"] == "rate"}, key=float):
        pts = [(r["summary"]["cpu_seconds"], r["summary"]["friction_err"] / r["summary"]["friction"]) for r in dem
               if r["mode"] == "rate" and r["summary"].get("friction_err", 0) > 0
               and "%.1e" % r["summary"]["inertial_number"] == I_txt]
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "s", mfc="none", label="DEM, I = %s (1 SE)" % I_txt)
    # DEM error against averaging strain: standard error of 16 batch means of the boundary
    # friction over the first part of the kept series, at the CPU time that part cost.
    for r in dem:
        curve = error_against_cpu(r)
        if curve:
            ax.loglog(curve[0], curve[1], "k-", lw=0.6, alpha=0.6)
    ax.set_xlabel("CPU seconds per answer"); ax.set_ylabel(r"relative error in $\mu$"); ax.legend(fontsize=6)
    ax.set_title(r"$\mu$ at given $I$", fontsize=8)
    # The same for the velocity profile: RMS of v/V against the fine reference (continuum) and
    # the RMS standard error of the DEM's mean profile over the slabs.
    if "profile_rms_error" in rows[0]:
        for tol in sorted({r["residual_tolerance"] for r in rows}, key=float):
            sel = [r for r in rows if r["residual_tolerance"] == tol]
            ax2.loglog([float(r["cpu_seconds"]) for r in sel], [max(float(r["profile_rms_error"]), 1e-12) for r in sel],
                       "o-", ms=3, label="continuum NGF, Newton tol %s" % tol)
    pts = []
    for r in dem:
        if r["mode"] == "rate" and "v_err" in r:
            H, V = r["summary"]["thickness"], r["summary"]["wall_velocity"]
            inside = (r["y"] > 0) & (r["y"] < H)
            pts.append((r["summary"]["cpu_seconds"], np.sqrt(np.mean((r["v_err"][inside] / V) ** 2)),
                        "%.1e" % r["summary"]["inertial_number"]))
    for I_txt in sorted({p[2] for p in pts}, key=float):
        sel = [p for p in pts if p[2] == I_txt]
        ax2.loglog([p[0] for p in sel], [p[1] for p in sel], "s", mfc="none", label="DEM, I = %s (RMS of 1 SE)" % I_txt)
    if compare:
        # The continuum's model error against the DEM: below it, refining the grid buys nothing.
        c = dict(h5py.File(compare, "r")["comparison"].attrs)
        rel = abs(c["friction_model"] - c["friction_reference"]) / c["friction_reference"]
        ax.axhline(rel, color="r", ls="--", lw=0.8, label="NGF vs DEM (model error, %.1e)" % rel)
        ax2.axhline(c["profile_rms"], color="r", ls="--", lw=0.8, label="NGF vs DEM (model error, %.1e)" % c["profile_rms"])
        ax.legend(fontsize=6)
    ax2.set_xlabel("CPU seconds per answer"); ax2.set_ylabel("RMS error of $v_x/V$"); ax2.legend(fontsize=6)
    ax2.set_title("velocity profile", fontsize=8)
    fig.tight_layout(); fig.savefig(out("work_precision.png"), dpi=130); plt.close(fig)


def stability_map(stability, out):
    """Outcome of each continuum method over I (`gouge bench stability` CSV)."""
    rows = list(csv.DictReader(open(stability)))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    Is = sorted({float(r["inertial_number"]) for r in rows})
    code = {"converged": 0, "grid-dependent": 1, "failed": 2}
    M = np.full((len(methods), len(Is)), np.nan)
    for r in rows:
        # "... (32->128)": a quick map's transient rows, checked on the coarser pair of grids
        M[methods.index(r["method"]), Is.index(float(r["inertial_number"]))] = code[r["outcome"].split(" (")[0]]
    fig, ax = plt.subplots(figsize=(6, 3))
    cmap = matplotlib.colors.ListedColormap(["#4c9f70", "#e0a030", "#c0392b"])
    ax.imshow(M, cmap=cmap, vmin=-0.5, vmax=2.5, aspect="auto")
    ax.set_xticks(range(len(Is))); ax.set_xticklabels(["%.0e" % i for i in Is])
    ax.set_yticks(range(len(methods))); ax.set_yticklabels(methods, fontsize=7)
    ax.set_xlabel("$I$ (RBC, H = 48)")
    for (i, j), v in np.ndenumerate(M):
        ax.text(j, i, ["ok", "grid-dep.", "failed"][int(v)], ha="center", va="center", fontsize=7)
    fig.tight_layout(); fig.savefig(out("stability_map.png"), dpi=130); plt.close(fig)


def thickness_dependence(sweep, out):
    """mu(I) of a continuum SBC sweep over layer.thickness (cf. Fig. 8)."""
    grid = np.logspace(-4, 0, 200)
    rows = [r for r in csv.DictReader(open(sweep)) if r["state"] == "steady" and float(r["inertial_number"]) > 0]
    fig, ax = plt.subplots(figsize=(5, 4))
    for H in sorted({float(r["layer.thickness"]) for r in rows}):
        sel = sorted([r for r in rows if float(r["layer.thickness"]) == H], key=lambda r: float(r["friction"]))
        ax.semilogx([float(r["inertial_number"]) for r in sel], [float(r["friction"]) for r in sel], "o-", ms=3, label="H = %g" % H)
    ax.semilogx(grid, PAPER["mu_qs"] + PAPER["mu_a"] * grid ** PAPER["mu_b"], "k--", lw=1, label="Eq. 5")
    ax.set_xlabel("$I$"); ax.set_ylabel(r"$\mu$"); ax.set_xlim(1e-4, 0.3); ax.set_ylim(0.25, 0.42); ax.legend(fontsize=6)
    ax.set_title("SBC, NGF continuum: thickness dependence (cf. Fig. 8)", fontsize=8)
    fig.tight_layout(); fig.savefig(out("thickness_dependence.png"), dpi=130); plt.close(fig)


def dem_error(dem, out):
    """The DEM's statistical error against CPU time over system size (L at fixed H, I, N) and
    averaging strain: one curve per run, the final error as a point labelled with the grains; 1 if drawn."""
    groups = {}
    for r in dem:
        if r["mode"] == "rate" and r["summary"].get("friction_err", 0) > 0:
            key = ("%.2g" % r["summary"]["inertial_number"], "%g" % r["summary"]["normal_stress"], float(r["H_nominal"]))
            groups.setdefault(key, []).append(r)
    groups = {k: v for k, v in groups.items() if len({q["summary"]["grains"] for q in v}) >= 2}
    if groups:
        fig, ax = plt.subplots(figsize=(5.5, 4))
        for (I_txt, N_txt, H), sel in sorted(groups.items()):
            sel = sorted(sel, key=lambda q: q["summary"]["grains"])
            colours = plt.cm.plasma(np.linspace(0, 0.8, len(sel)))
            for r, c in zip(sel, colours):
                curve = error_against_cpu(r)
                if curve:
                    ax.loglog(curve[0], curve[1], "-", color=c, lw=0.8)
                q = r["summary"]
                ax.loglog(q["cpu_seconds"], q["friction_err"] / q["friction"], "o", color=c,
                          label="%d grains (I = %s, N = %s, H = %g)" % (q["grains"], I_txt, N_txt, H))
        xs = np.array(ax.get_xlim())
        q0 = min((r for v in groups.values() for r in v), key=lambda r: r["summary"]["cpu_seconds"])["summary"]
        ax.loglog(xs, q0["friction_err"] / q0["friction"] * np.sqrt(q0["cpu_seconds"] / xs), "k:", lw=1, label="slope -1/2")
        ax.set_xlabel("CPU seconds"); ax.set_ylabel(r"relative standard error of $\mu$ (RBC)")
        ax.set_title("DEM error against cost: system size (points) and averaging strain (lines)", fontsize=8)
        ax.legend(fontsize=6)
        fig.tight_layout(); fig.savefig(out("dem_error.png"), dpi=130); plt.close(fig)
        return 1
    return 0


def thickness_dem(runs, sweep, out):
    """Fig. 8 from the DEM: I from the wall velocity over H (a) and I_loc from the centre's shear
    rate (b), SBC runs at two or more H (open: transient), the continuum sweep as lines; 1 if drawn."""
    grid = np.logspace(-4, 0, 200)
    sbc = [r for r in runs if r["engine"] == "dem" and r["mode"] == "stress" and r["state"] in ("steady", "transient")]
    heights = sorted({float(r["H_nominal"]) for r in sbc})
    if len(heights) >= 2:
        # Fig. 8: I from the wall velocity over H (a) and I_loc from the centre's shear rate (b).
        sweep_rows = []
        if sweep:
                    sweep_rows = [r for r in csv.DictReader(open(sweep)) if r["state"] == "steady" and float(r["inertial_number"]) > 0]
        fig, axes = plt.subplots(1, 2, figsize=(9, 4), sharey=True)
        colours = plt.cm.viridis(np.linspace(0, 0.9, len(heights)))
        for H, c in zip(heights, colours):
            sel = sorted([r for r in sbc if float(r["H_nominal"]) == H], key=lambda r: r["summary"]["friction"])
            for ax, loc in zip(axes, (False, True)):
                for state, face in (("steady", c), ("transient", "none")):
                    pts = [r for r in sel if r["state"] == state]
                    if not pts:
                        continue
                    s_ = [r["summary"] for r in pts]
                    if loc:
                        xs = [q["bulk_shear_rate"] / np.sqrt(q["normal_stress"] / (4 / np.pi)) for q in s_]
                        err = [q.get("bulk_shear_rate_err", 0) / np.sqrt(q["normal_stress"] / (4 / np.pi)) for q in s_]
                    else:
                        xs = [q["inertial_number"] for q in s_]
                        err = [q.get("inertial_number_err", 0) for q in s_]
                    ax.errorbar(xs, [q["friction"] for q in s_], xerr=err, fmt="o", mfc=face, mec=c, ecolor=c, ms=5,
                                label=("H = %g" % H) if state == "steady" or not any(q["state"] == "steady" for q in sel) else None)
            cont = sorted([r for r in sweep_rows if float(r["layer.thickness"]) == H], key=lambda r: float(r["friction"]))
            if cont:
                axes[0].plot([float(r["inertial_number"]) for r in cont], [float(r["friction"]) for r in cont], "-", color=c, lw=1)
        for ax, label in zip(axes, ("$I$ (from $V/H$)", r"$I_\mathrm{loc}$ (centre of the layer)")):
            ax.semilogx(grid, PAPER["mu_qs"] + PAPER["mu_a"] * grid ** PAPER["mu_b"], "k--", lw=1, label="Eq. 5")
            mus = np.linspace(PAPER["mu_qs"] + 1e-3, 0.42, 200)
            for N in sorted({r["summary"]["normal_stress"] for r in sbc}):
                I6 = eq6_inertial(mus, N)
                ax.semilogx(I6, mus, "k:", lw=1, label="Eq. 6, N = %g" % N)
            ax.set_xlabel(label); ax.set_xlim(3e-3, 0.3); ax.set_ylim(0.25, 0.42)
        axes[0].set_ylabel(r"$\mu = \tau / N$"); axes[1].legend(fontsize=6)
        N_txt = ", ".join(sorted({"%g" % r["summary"]["normal_stress"] for r in sbc}))
        axes[0].set_title("DEM SBC, N = %s%s" % (N_txt, " (lines: continuum sweep)" if sweep_rows else ""), fontsize=8)
        axes[1].set_title("local inertial number (cf. Fig. 8b); open symbols: state transient", fontsize=8)
        fig.tight_layout(); fig.savefig(out("thickness_dem.png"), dpi=130); plt.close(fig)
        return 1
    return 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("files", nargs="+")
    ap.add_argument("-o", "--output", default="figures")
    ap.add_argument("--laws")
    ap.add_argument("--precision", help="CSV of `gouge bench precision --output`")
    ap.add_argument("--stability", help="CSV of `gouge bench stability --output`")
    ap.add_argument("--compare", help="comparison file of `gouge compare -o` (model error lines on the work-precision chart)")
    ap.add_argument("--sweep", help="table.csv of a continuum sweep over layer.thickness (SBC): Fig. 8")
    a = ap.parse_args()
    os.makedirs(a.output, exist_ok=True)
    runs = [read(p) for p in a.files]
    fitted = laws_from(a.laws)
    out = lambda n: os.path.join(a.output, n)

    runs, varying = label_runs(runs)
    swept = ", ".join(short for _, short, _ in varying) or "none"
    dem = [r for r in runs if r["engine"] == "dem" and r["state"] == "steady"]
    axis = abscissa(dem, varying)
    velocity_profiles(runs, out)
    com_velocity(runs, out)
    law_figures(dem, fitted, axis, out)
    porosity_profiles(runs, out)
    fluctuations(dem, axis, out)
    written = 6 + porosity_bands(dem, fitted, out)
    if a.precision:
        work_precision(a.precision, a.compare, dem, out)
        written += 1
    if a.stability:
        stability_map(a.stability, out)
        written += 1
    if a.sweep:
        thickness_dependence(a.sweep, out)
        written += 1
    written += dem_error(dem, out)
    written += thickness_dem(runs, a.sweep, out)
    with open(out("figures.json"), "w") as fh:
        json.dump(dict(swept=swept, figures=REPORT), fh, indent=1)
    print("plot: wrote %d figures to %s (swept: %s; what each drew: figures.json)" % (written, a.output, swept))


if __name__ == "__main__":
    sys.exit(main())
