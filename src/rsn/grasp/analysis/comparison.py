"""Two protocols on paired scenes: rates, differences, McNemar, the t-test, batch spread.

The pair compared is ``protocols = (first, second)``: RG against OLG (the paper's, the
default) or RG against ARG (the adaptive controller: does RG lift several instruments more
often, and succeed more often, than ARG?). Keys below are written for ``("rg", "olg")``;
for another pair they read ``<first>_minus_<second>``.

A pair is one scene (study, instrument, added angle, scene id) run under both protocols with
the same pose noise (:data:`rsn.grasp.analysis.outcomes.PAIR_KEY`); trials without a partner are
left out and counted (``unpaired``). On the pairs:

* each protocol's success and false-alarm rates with Wilson intervals; false alarms per trial
  and per success (the paper's 6/46 is per success);
* ``rg_minus_olg``: the paired difference of the per-trial rates, with Newcombe's paired
  interval; ``mcnemar_p``: the exact one-sided McNemar test in the paper's direction (RG
  succeeds more often; for false alarms, RG lifts several instruments more often);
* ``t_test_p``: the paper's paired one-tailed t-test over the per-type success rates;
* ``scalpel_share``: the share of all false alarms (both protocols) whose target was the
  light instrument the paper names (62 % on the scalpel), with its Wilson interval;
* ``batch_spread``: RG − OLG success per scene batch, its range and standard deviation.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from rsn.grasp.analysis.outcomes import PAIR_KEY
from rsn.grasp.analysis.protocol_summary import failure_counts, misalignment, wilson_ci
from rsn.seeding import rng
from rsn.stats import (
    low_high,
    mcnemar_p,
    paired_difference_interval,
    per_type_t_test,
    percentile_interval,
)

COMPARED = ("rg", "olg")  # the paper's comparison: RG first, so differences are RG - OLG


def paired_comparison(
    rows: pd.DataFrame,
    *,
    confidence: float = 0.95,
    light_instrument: str = "scalpel",
    protocols: tuple[str, str] = COMPARED,
) -> tuple[dict, dict]:
    """The headline comparison of RG and OLG on the paired scenes of `rows`, and its detail.

    Parameters
    ----------
    rows : pandas.DataFrame
        Trials of one study (:func:`rsn.grasp.analysis.outcomes.trial_outcomes` rows).
    confidence : float, keyword-only
        Coverage of every interval.
    light_instrument : str, keyword-only
        The type whose share of the false alarms is reported.
    protocols : (str, str), keyword-only
        The pair compared, first against second (module docstring).

    Returns
    -------
    headline : dict
        ``n_per_protocol, success, mcnemar_p, t_test_p, false_alarms, misalignment_deg,
        failures, batch_spread`` (module docstring).
    detail : dict
        ``unpaired``, ``per_instrument`` and ``per_batch`` rates.
    """
    first, second = protocols
    rows = rows[rows["protocol"].isin(protocols)]
    pairs, unpaired = _pairs(rows, protocols)
    paired = rows[rows.set_index(list(PAIR_KEY)).index.isin(pairs.index)]
    by_protocol = {p: paired[paired["protocol"] == p] for p in protocols}
    success = _paired_outcome(pairs, "success", protocols, confidence=confidence)
    per_type = {
        instrument: {p: float(group[f"success_{p}"].mean()) for p in protocols}
        for instrument, group in pairs.groupby(level="instrument", sort=True)
    }
    headline = {
        "n_per_protocol": len(pairs),
        "success": {k: v for k, v in success.items() if k != "mcnemar_p"},
        "mcnemar_p": success["mcnemar_p"],
        "t_test_p": per_type_t_test(
            [v[first] for v in per_type.values()], [v[second] for v in per_type.values()]
        ),
        "false_alarms": _false_alarms(
            pairs, paired, protocols, confidence=confidence, light_instrument=light_instrument
        ),
        "misalignment_deg": {p: misalignment(by_protocol[p]) for p in protocols},
        "failures": {p: failure_counts(by_protocol[p]) for p in protocols},
    }
    per_batch = [
        {"batch": int(batch), **_batch_rates(group, protocols)}
        for batch, group in pairs.groupby("batch", sort=True)
    ]
    headline["batch_spread"] = _spread(per_batch, protocols)
    detail = {"unpaired": unpaired, "per_instrument": per_type, "per_batch": per_batch}
    return headline, detail


def per_type_p(rows: pd.DataFrame) -> float | None:
    """The paper's test on every trial of `rows` (paired or not): the one-tailed paired t-test
    of RG > OLG over the per-type success rates of the types both protocols picked."""
    rates = rows.groupby(["instrument", "protocol"])["success"].mean().unstack("protocol")
    if not set(COMPARED) <= set(rates.columns):
        return None
    rates = rates.dropna(subset=list(COMPARED))
    return per_type_t_test(rates["rg"].to_numpy(float), rates["olg"].to_numpy(float))


def sensitivity_curve(rows: pd.DataFrame, *, confidence: float = 0.95) -> list[dict]:
    """RG and OLG success against the orientation error added to the pose estimate.

    Parameters
    ----------
    rows : pandas.DataFrame
        Trials of the sensitivity study, each level's scenes paired across the protocols.

    Returns
    -------
    list of dict
        One per ``added_angle_deg`` (ascending): ``{added_angle_deg, n_per_protocol,
        rg: {count, rate, ci}, olg: {...}, rg_minus_olg, rg_minus_olg_ci, mcnemar_p}``.
    """
    curve = []
    rows = rows[rows["protocol"].isin(COMPARED)]
    for angle, group in rows.groupby("added_angle_deg", sort=True):
        pairs, _ = _pairs(group, COMPARED)
        curve.append(
            {
                "added_angle_deg": float(angle),
                "n_per_protocol": len(pairs),
                **_paired_outcome(pairs, "success", COMPARED, confidence=confidence),
            }
        )
    return curve


def dose_response(
    rows: pd.DataFrame,
    *,
    target_rate: float,
    confidence: float,
    resamples: int,
    seed: int,
) -> dict | None:
    """A logistic curve of success against added orientation error, per protocol.

    ``P(success) = 1 / (1 + exp(-(a + b x)))`` by maximum likelihood on the trials (x in
    degrees), and the added error at which OLG's curve falls to `target_rate` (the paper's
    0.64): ``x* = (logit(target_rate) - a) / b``. Intervals: percentile bootstrap over the
    scenes, resampled within each level (the scenes are the unit: a scene's protocols are
    paired), `resamples` draws from ``rng(seed, "grasp", "dose-response")``.

    Parameters
    ----------
    rows : pandas.DataFrame
        Trials of the sensitivity study (``added_angle_deg``, ``protocol``, ``success`` and
        the scene key).

    Returns
    -------
    dict or None
        ``{levels, protocol: {intercept, slope, fitted: [rate per level], slope_ci},
        olg_error_at_paper_rate, olg_error_at_paper_rate_ci, target_rate}``; ``x*`` is None
        when OLG's fitted curve does not fall (slope >= 0) or never reaches `target_rate`
        within four times the largest level. None without two levels.
    """
    rows = rows[rows["protocol"].isin(COMPARED)]
    levels = sorted(rows["added_angle_deg"].unique()) if len(rows) else []
    if len(levels) < 2:
        return None
    pairs = {angle: _pairs(group, COMPARED)[0] for angle, group in rows.groupby("added_angle_deg")}
    stream = rng(seed, "grasp", "dose-response")

    def fit_all(samples: dict) -> dict:
        out = {}
        for protocol in COMPARED:
            x = np.concatenate([np.full(len(p), a) for a, p in samples.items()])
            y = np.concatenate([p[f"success_{protocol}"].to_numpy(float) for p in samples.values()])
            out[protocol] = _logistic(x, y)
        return out

    point = fit_all(pairs)
    draws = []
    for _ in range(resamples):
        sample = {a: p.iloc[stream.integers(0, len(p), len(p))] for a, p in pairs.items()}
        draws.append(fit_all(sample))

    def band(values):
        # A resample's fit may have no crossing: the band is over the resamples that have one,
        # and none when fewer than half do.
        values = [v for v in values if v is not None and np.isfinite(v)]
        if len(values) < 0.5 * resamples:
            return None
        return list(percentile_interval(values, confidence=confidence))

    limit = 4 * max(levels)
    crossing = _crossing(point["olg"], target_rate, limit)
    result = {"levels": [float(a) for a in levels], "target_rate": target_rate}
    for protocol in COMPARED:
        a, b = point[protocol]
        result[protocol] = {
            "intercept": a,
            "slope": b,
            "fitted": [float(1 / (1 + np.exp(-(a + b * x)))) for x in levels],
            "slope_ci": band([d[protocol][1] for d in draws]),
        }
    result["olg_error_at_paper_rate"] = crossing
    result["olg_error_at_paper_rate_ci"] = band(
        [_crossing(d["olg"], target_rate, limit) for d in draws]
    )
    return result


def _logistic(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    # Maximum likelihood by Newton's method (a small ridge keeps a separable sample finite).
    design = np.column_stack([np.ones_like(x), x])
    beta = np.zeros(2)
    for _ in range(50):
        p = 1 / (1 + np.exp(-(design @ beta)))
        gradient = design.T @ (y - p) - 1e-6 * beta
        hessian = design.T @ (design * (p * (1 - p))[:, None]) + 1e-6 * np.eye(2)
        step = np.linalg.solve(hessian, gradient)
        beta += step
        if np.abs(step).max() < 1e-10:
            break
    return float(beta[0]), float(beta[1])


def _crossing(coefficients: tuple[float, float], rate: float, limit: float) -> float | None:
    a, b = coefficients
    if b >= 0:
        return None
    x = (np.log(rate / (1 - rate)) - a) / b
    return float(x) if 0 <= x <= limit else None


def _paired_outcome(pairs: pd.DataFrame, outcome: str, protocols, *, confidence: float) -> dict:
    first, second = protocols
    hit_first, hit_second = (pairs[f"{outcome}_{p}"].to_numpy(bool) for p in protocols)
    n = len(pairs)
    table = np.array(
        [
            [np.sum(hit_first & hit_second), np.sum(hit_first & ~hit_second)],
            [np.sum(~hit_first & hit_second), np.sum(~hit_first & ~hit_second)],
        ]
    )
    difference = paired_difference_interval(table, confidence=confidence)
    return {
        **{
            protocol: {
                "count": int(hits.sum()),
                "rate": float(hits.mean()) if n else None,
                "ci": wilson_ci(int(hits.sum()), n, confidence=confidence),
            }
            for protocol, hits in ((first, hit_first), (second, hit_second))
        },
        f"{first}_minus_{second}": float(hit_first.mean() - hit_second.mean()) if n else None,
        f"{first}_minus_{second}_ci": low_high(difference),
        "mcnemar_p": mcnemar_p(int(table[0, 1]), int(table[1, 0])) if n else None,
    }


def _false_alarms(
    pairs: pd.DataFrame, paired: pd.DataFrame, protocols, *, confidence: float, light_instrument
) -> dict:
    per_trial = _paired_outcome(pairs, "false_alarm", protocols, confidence=confidence)
    difference = "{}_minus_{}".format(*protocols)
    block = {}
    for protocol in protocols:
        count = per_trial[protocol]["count"]
        successes = int(pairs[f"success_{protocol}"].sum())
        block[protocol] = {
            "count": count,
            "per_trial": per_trial[protocol]["rate"],
            "per_trial_ci": per_trial[protocol]["ci"],
            "per_success": count / successes if successes else None,
            "per_success_ci": wilson_ci(count, successes, confidence=confidence),
        }
    alarms = paired[paired["false_alarm"]]
    light = int((alarms["instrument"] == light_instrument).sum())
    return {
        **block,
        difference: per_trial[difference],
        f"{difference}_ci": per_trial[f"{difference}_ci"],
        "mcnemar_p": per_trial["mcnemar_p"],
        "total": len(alarms),
        "light_instrument": light_instrument,
        f"{light_instrument}_share": light / len(alarms) if len(alarms) else None,
        f"{light_instrument}_share_ci": wilson_ci(light, len(alarms), confidence=confidence),
    }


def _pairs(rows: pd.DataFrame, protocols) -> tuple[pd.DataFrame, int]:
    # One row per scene with both protocols: success_*, false_alarm_* and the scene's batch.
    wide = rows.pivot_table(
        index=list(PAIR_KEY),
        columns="protocol",
        values=["success", "false_alarm", "batch"],
        aggfunc="first",
    )
    wide.columns = [f"{value}_{protocol}" for value, protocol in wide.columns]
    for column in (f"{v}_{p}" for v in ("success", "false_alarm", "batch") for p in protocols):
        if column not in wide:
            wide[column] = np.nan
    complete = wide[[f"success_{p}" for p in protocols]].notna().all(axis=1)
    pairs = wide[complete].copy()
    for column in ("success", "false_alarm"):
        for protocol in protocols:
            pairs[f"{column}_{protocol}"] = pairs[f"{column}_{protocol}"].astype(bool)
    pairs["batch"] = pairs[f"batch_{protocols[0]}"].astype(int)
    unpaired = int((~complete).sum())
    return pairs, unpaired


def _batch_rates(pairs: pd.DataFrame, protocols) -> dict:
    first, second = (float(pairs[f"success_{p}"].mean()) for p in protocols)
    difference = "{}_minus_{}".format(*protocols)
    return {
        "pairs": len(pairs),
        protocols[0]: first,
        protocols[1]: second,
        difference: first - second,
    }


def _spread(per_batch: list[dict], protocols) -> dict:
    name = "{}_minus_{}".format(*protocols)
    differences = np.array([batch[name] for batch in per_batch])
    if not len(differences):
        return {"batches": 0}
    return {
        "batches": len(per_batch),
        f"{name}_min": float(differences.min()),
        f"{name}_max": float(differences.max()),
        f"{name}_range": float(np.ptp(differences)),
        f"{name}_std": float(np.std(differences, ddof=1)) if len(differences) > 1 else None,
    }
