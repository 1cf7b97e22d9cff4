"""The identification's consistent fit: scipy.optimize.least_squares (MINPACK's
Levenberg-Marquardt, what ``regrasp.identification`` uses) against the hand-written
Levenberg-Marquardt it replaced, side by side on the same problems.

    python benches/identification_lm.py

The problems are the throw-and-catch campaign's: both passes of
``identify_on_plant`` on the ViperX with the campaign's default prior (each pass's
normal equations captured as the identification builds them). Each solver minimises
the same objective, ½ pᵀ N p - rᵀ p over physically consistent p, from the same start.
For each pass and solver it reports the wall time, the cost's gap above the
unconstrained (linear) optimum (smaller is better; 0 would mean the consistency
constraint costs nothing), and for the last pass the model's errors against the true
arm on fresh validation data (the campaign's own check). The last line printed is one
JSON object with those figures.
"""

from __future__ import annotations

import json
import time
from typing import Any

import numpy as np

from regrasp import identification as idn
from regrasp.experiments.throwcatch.campaign import validation_data
from regrasp.plants import vx300s

Array = np.ndarray


def handwritten_fit(normal: Array, rhs: Array, start: Array, n: int, iterations: int = 100) -> Array:
    """The previous implementation (regrasp before scipy): Levenberg-Marquardt on the
    normal equations' quadratic cost, a diagonal damping, a step accepted when the cost
    falls, stopped after ``iterations`` or a relative improvement under 1e-10."""
    theta = idn._theta_start(start, n)

    def cost(p: Array) -> float:
        c = float(0.5 * p @ normal @ p - rhs @ p)
        return c if np.isfinite(c) else np.inf

    p = idn._params_from_theta(theta, n)
    f = cost(p)
    mu = 1e-3
    with np.errstate(over="ignore", invalid="ignore"):
        for _ in range(iterations):
            jac = idn._params_jacobian(theta, n)
            grad = jac.T @ (normal @ p - rhs)
            hess = jac.T @ normal @ jac
            while True:
                step = np.linalg.solve(hess + mu * np.diag(np.diag(hess) + 1e-12), -grad)
                trial = idn._params_from_theta(theta + step, n)
                f_trial = cost(trial)
                if f_trial < f:
                    theta, p, improvement, f = theta + step, trial, f - f_trial, f_trial
                    mu = max(mu / 3.0, 1e-9)
                    break
                mu *= 10.0
                if mu > 1e12:
                    return p
            if improvement <= 1e-10 * abs(f):
                break
    return p


def capture_problems() -> tuple[list[tuple[Array, Array, Array, int]], Any, Any]:
    """The normal equations of both identification passes, the prior and the truth."""
    problems: list[tuple[Array, Array, Array, int]] = []
    library_fit = idn._consistent_fit

    def recording(normal: Array, rhs: Array, start: Array, n: int, *args: Any) -> Array:
        problems.append((normal.copy(), rhs.copy(), start.copy(), n))
        return library_fit(normal, rhs, start, n, *args)

    idn._consistent_fit = recording  # type: ignore[assignment]
    try:
        plant = vx300s.Vx300s()
        truth = plant.chain()
        prior = idn.perturbed_prior(truth, relative_error=0.2, seed=1)
        idn.identify_on_plant(plant, prior, passes=2, duration=20.0, seed=0)
    finally:
        idn._consistent_fit = library_fit  # type: ignore[assignment]
    return problems, prior, truth


def main() -> None:
    problems, prior, truth = capture_problems()
    validation = validation_data(vx300s.Vx300s(), truth)
    solvers = {"scipy_least_squares": idn._consistent_fit, "handwritten_lm": handwritten_fit}
    out: dict[str, Any] = {}
    for name, fit in solvers.items():
        passes = []
        for normal, rhs, start, n in problems:
            t0 = time.perf_counter()
            p = fit(normal, rhs, start, n)
            wall = time.perf_counter() - t0
            cost = float(0.5 * p @ normal @ p - rhs @ p)
            linear = float(0.5 * start @ normal @ start - rhs @ start)
            passes.append({"wall_s": wall, "cost": cost, "gap_above_linear": cost - linear})
        e = idn.identification_error(truth, prior.with_parameters(p), validation)
        out[name] = {
            "passes": passes,
            "torque_rel_rms": e.torque.tolist(),
            "mass_matrix_rel": e.mass_matrix,
            "gravity_rel": e.gravity,
        }
        gaps = ", ".join(f"{q['gap_above_linear']:.3f} in {q['wall_s']:.2f} s" for q in passes)
        print(
            f"{name:>20}: cost gap above the linear optimum per pass {gaps}; last pass against the truth: "
            f"torque rel RMS {np.round(e.torque, 3).tolist()}, H {e.mass_matrix:.4f}, g {e.gravity:.4f}"
        )
    print(json.dumps(out))


if __name__ == "__main__":
    main()
