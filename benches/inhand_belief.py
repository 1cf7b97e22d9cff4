"""The in-hand controller's belief of the cube's angle against ground truth, and where
its rotation waits for the camera: ``python benches/inhand_belief.py --rule RULE --fps F
--latency S --seeds 20 21 ...``.

Per trial it captures the native controller (to read its counters) and the recorded
series, and prints, per camera and rule:

* success, the rotating phase's ticks held for a stale frame (``stale``: the newest frame
  older than ``max_camera_age_ns``) or an uncertain estimate (``uncertain``), and the
  median rotating time;
* the angle error |belief - truth| (deg) of the controller's belief (the estimator's with
  ``--rule estimator``, the extrapolated frame's with ``vision_timed``, the frame's with
  ``paper``) and of the newest visible frame's angle, p50 / p99: over every rotating
  tick before the release, at the release decision and at the catch decision.

Development and calibration only run on campaign seeds 20-39 (the estimator's
calibration seeds); the evaluation seeds are run once by ``regrasp run``.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from regrasp import _native
from regrasp.experiments.inhand import campaign
from regrasp.experiments.inhand import trial as inhand_trial
from regrasp.experiments.inhand.config import InHandConfig

ROTATING, RELEASING, CATCHING = 1, 2, 3


def _capturing(made: list[Any], native: dict[str, Any]) -> Any:
    def build(config: Any) -> Any:
        c = _native.InHandController({**config, **native})
        made.append(c)
        return c

    return build


def _unwrapped_to(truth: np.ndarray, wrapped: np.ndarray) -> np.ndarray:
    """A frame's angle (modulo 90 deg) on the branch nearest the truth: its error alone."""
    q = math.pi / 2
    return wrapped + np.round((truth - wrapped) / q) * q


def run(
    rule: str,
    fps: float,
    latency: float,
    seeds: Sequence[int],
    repetitions: int,
    native: dict[str, Any] | None = None,
    estimator: dict[str, float] | None = None,
) -> list[dict[str, Any]]:
    """One record per trial: success, counters, and the belief's and frame's errors;
    ``native`` overrides fields of the controller's native config (a diagnosis only)."""
    made: list[Any] = []
    inhand_trial.InHandController = _capturing(made, native or {})  # type: ignore[attr-defined]
    out = []
    for seed in seeds:
        config = InHandConfig(
            seed=seed,
            repetitions=repetitions,
            catch_rule=rule,
            camera={"fps": fps, "latency": latency},
            estimator=estimator or {},
        )
        for spec in campaign.paper_specs(config):
            result = inhand_trial.run_trial(spec.params, spec.seed)
            controller = made[-1]
            s = result.series
            phase = s["phase"].astype(int)
            truth = s["theta"]
            belief = np.abs(np.degrees(s["belief_theta"] - truth))
            frame = np.abs(np.degrees(_unwrapped_to(truth, s["camera_theta"]) - truth))
            rotating = phase == ROTATING
            diag = controller.diagnostics()
            at = {}
            for name, ph in (("release", RELEASING), ("catch", CATCHING)):
                hits = np.flatnonzero(phase == ph)
                at[name] = int(hits[0]) if hits.size else None
            out.append(
                {
                    "success": result.success,
                    "failure": result.failure,
                    "stale": diag["stale_ticks"],
                    "uncertain": diag.get("uncertain_ticks", 0),
                    "rotating_ticks": int(rotating.sum()),
                    "release_rate": float(np.degrees(s["omega"][at["release"]])) if at["release"] is not None else None,
                    "release_angle": float(np.degrees(truth[at["release"]])) if at["release"] is not None else None,
                    "final_angle": float(np.degrees(truth[-1])),
                    "spin_friction": _spin_friction(s, at["release"], at["catch"], spec.params.object.size),
                    "belief_rotating": belief[rotating],
                    "frame_rotating": frame[rotating],
                    **{f"belief_{k}": (belief[i] if i is not None else None) for k, i in at.items()},
                    **{f"frame_{k}": (frame[i] if i is not None else None) for k, i in at.items()},
                }
            )
    return out


def _spin_friction(s: dict[str, np.ndarray], release: int | None, catch: int | None, size: float) -> float | None:
    """The free spin's friction coefficient (deceleration x side / g) the truth shows
    from 5 ms after the release (the tips gone) to the catch: a line through its rate."""
    if release is None or catch is None or catch - release < 15:
        return None
    k = slice(release + 5, catch)
    slope = np.polyfit(s["t"][k], np.abs(s["omega"][k]), 1)[0]
    return float(-slope * size / 9.80665)


def _p(values: Sequence[float] | np.ndarray) -> str:
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], dtype=float)
    if not v.size:
        return "-"
    return f"{np.percentile(v, 50):.2f} / {np.percentile(v, 99):.2f}"


def _p50(values: Sequence[float | None]) -> str:
    v = [x for x in values if x is not None]
    return f"{np.median(v):.3g}" if v else "-"


def report(rule: str, fps: float, latency: float, records: list[dict[str, Any]]) -> None:
    n, k = len(records), sum(r["success"] for r in records)
    stale = sum(r["stale"] for r in records)
    uncertain = sum(r["uncertain"] for r in records)
    rot = sum(r["rotating_ticks"] for r in records)
    failures: dict[str, int] = {}
    for r in records:
        if not r["success"]:
            failures[str(r["failure"])] = failures.get(str(r["failure"]), 0) + 1
    print(
        f"{rule:12s} {fps:5g} fps {1e3 * latency:4g} ms: {k}/{n} ok; rotating ticks {rot} "
        f"(stale-held {stale}, uncertain-held {uncertain}, median per trial "
        f"{np.median([r['rotating_ticks'] for r in records]):.0f}); failures {failures}"
    )
    rows = (
        ("before release (every rotating tick)", "rotating", True),
        ("at the release decision", "release", False),
        ("at the catch decision", "catch", False),
    )
    fail = [r for r in records if not r["success"]]
    print(
        f"    truth at the release: rate p50 {_p50([r['release_rate'] for r in records])} deg/s, angle p50 "
        f"{_p50([r['release_angle'] for r in records])} deg; final angle of the failures p50 "
        f"{_p50([r['final_angle'] for r in fail])} deg"
    )
    print(f"    free spin friction (truth, release to catch) p50 {_p50([r['spin_friction'] for r in records])}")
    for label, key, stacked in rows:
        if stacked:
            b = np.concatenate([r[f"belief_{key}"] for r in records]) if records else []
            f = np.concatenate([r[f"frame_{key}"] for r in records]) if records else []
        else:
            b = [r[f"belief_{key}"] for r in records]
            f = [r[f"frame_{key}"] for r in records]
        print(f"    |error| p50 / p99 deg {label:38s} belief {_p(b):>13s}   newest frame {_p(f):>13s}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--rule", nargs="+", default=["vision_timed", "paper", "estimator"])
    p.add_argument("--fps", type=float, nargs="+", default=[120.0])
    p.add_argument("--latency", type=float, nargs="+", default=[0.02])
    p.add_argument("--seeds", type=int, nargs="+", default=[20])
    p.add_argument("--repetitions", type=int, default=1)
    p.add_argument(
        "--max-camera-age-ms", type=float, default=None, help="diagnosis: the controller's max_camera_age_ns set so"
    )
    p.add_argument("--estimator", nargs="*", default=[], metavar="FIELD=VALUE", help="[estimator] fields")
    a = p.parse_args()
    estimator = {k: float(v) for k, v in (x.split("=") for x in a.estimator)}
    native = {} if a.max_camera_age_ms is None else {"max_camera_age_ns": int(a.max_camera_age_ms * 1e6)}
    for fps in a.fps:
        for latency in a.latency:
            for rule in a.rule:
                report(rule, fps, latency, run(rule, fps, latency, a.seeds, a.repetitions, native, estimator))


if __name__ == "__main__":
    main()
