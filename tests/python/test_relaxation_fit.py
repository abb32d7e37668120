"""scripts/campaign3_tails_start.py's relaxation_fit and scripts/campaign3_bracket.py's forecast,
on synthetic constant-stress runs whose steady I and relaxation strains are known: two starts,
one below and one above I_inf, as gouge's runs record I (one value per 0.25 strain, with noise)."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                "scripts"))
from campaign3_tails_start import relaxation_fit  # noqa: E402
from campaign3_bracket import forecast_text, truncated  # noqa: E402

I_INF = 0.040


def synthetic_runs(rates, amplitudes=(-0.012, 0.015), end=432.0, noise=2e-4, seed=3):
    """{scene: series} with I = I_INF + A exp(-(strain - 12) / g) plus white noise."""
    rng = np.random.default_rng(seed)
    strain = np.arange(0.0, end + 1e-9, 0.25)
    return {k: dict(strain=strain, inertial=I_INF + a * np.exp(-(strain - 12) / g) + noise * rng.standard_normal(
        strain.size)) for k, (g, a) in enumerate(zip(rates, amplitudes))}


def test_one_rate_recovers_a_shared_relaxation():
    # 144 strains of two starts relaxing over 60 strains each: I_inf to 1% (the noise, averaged over
    # the 4-strain means, is ~0.1% of I; 1% leaves room for the correlated fit), g to 5%.
    I_inf, _, g_r, _, rms, *_ = relaxation_fit({k: truncated(d, 144) for k, d in synthetic_runs((60, 60)).items()})
    assert abs(I_inf / I_INF - 1) < 0.01
    assert abs(g_r / 60 - 1) < 0.05
    assert rms < 1e-4


def test_a_rate_per_start_recovers_unequal_relaxations():
    # The lower start relaxes over 50 strains, the upper over 140 (as momentum diffusion's g_r ~ I
    # orders them): the per-start form recovers both and I_inf; one shared g cannot, and leaves a
    # larger residual.
    runs = {k: truncated(d, 144) for k, d in synthetic_runs((50, 140)).items()}
    I_inf, _, g_k, _, rms_per_start, *_ = relaxation_fit(runs, shared_rate=False)
    assert abs(I_inf / I_INF - 1) < 0.01
    assert abs(g_k[0] / 50 - 1) < 0.05 and abs(g_k[1] / 140 - 1) < 0.1
    *_, rms_shared, _, _ = relaxation_fit(runs)
    assert rms_shared > 1.5 * rms_per_start


def test_forecast_from_the_first_144_strains_matches_a_run_that_follows_the_form():
    # Runs that follow the per-start form exactly to 432 strains: that form, fitted to 144 only,
    # forecasts their last 12 strains to within 1%.
    plan = [{"loading.normal_stress": 1e-3, "loading.stress_ratio": 0.32, "run.initial_inertial_number": s}
            for s in (0.025, 0.06)]
    series = {(1e-3, 0.32): synthetic_runs((50, 140))}
    rows = [r for r in forecast_text(series, plan, 144.0) if r.startswith("| 0.001")]
    assert len(rows) == 2
    for row in rows:
        per_start = row.split("|")[-2]
        assert abs(float(per_start.split("(")[1].rstrip("%) "))) < 1.0
