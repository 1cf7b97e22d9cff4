"""Times `PlanarFinger.rolling_ik` from Python against a plain numpy implementation of
the in-hand regrasping paper's eqs. 4-13 ("Dynamic In-Hand Regrasping Using a High-Speed
Robot Hand and High-Speed Vision") and against a no-op pyo3 call, interleaved in one run.

    python benches/rolling_ik.py

The last line printed is one JSON object: regrasp_ns, numpy_ns, ratio (numpy over
regrasp), noop_ns, overhead_ns (regrasp minus the no-op call) and, when
`cargo bench --bench rolling_ik` has run, rust_ns (criterion's median for the Rust solve).
"""

from __future__ import annotations

import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import regrasp._native as native
from _timing import criterion_median_ns, interleaved_median_ns
from regrasp.kinematics import PlanarFinger
from regrasp.reference.rolling_contact import rolling_ik as numpy_rolling_ik


def main() -> None:
    finger = PlanarFinger.paper("right")
    q1, q2, to = 0.25, -1.08, 0.1
    center = (0.104, 0.0)
    velocity = (0.0, 0.0, 20.0)
    center_np, velocity_np = np.array(center), np.array(velocity)
    expected = numpy_rolling_ik(0.0635, 0.0365, 0.0085, 0.045, 1, q1, q2, to, center_np, velocity_np)
    np.testing.assert_allclose(finger.rolling_ik(q1, q2, to, center, velocity), expected, rtol=1e-10)

    times = interleaved_median_ns(
        {
            "regrasp": lambda: finger.rolling_ik(q1, q2, to, center, velocity),
            "regrasp_ndarray": lambda: finger.rolling_ik(q1, q2, to, center_np, velocity_np),
            "numpy": lambda: numpy_rolling_ik(0.0635, 0.0365, 0.0085, 0.045, 1, q1, q2, to, center_np, velocity_np),
            "noop": native.noop,
        },
        number=5_000,
    )
    result = {
        "regrasp_ns": round(times["regrasp"], 1),
        "regrasp_ndarray_ns": round(times["regrasp_ndarray"], 1),
        "numpy_ns": round(times["numpy"], 1),
        "ratio": round(times["numpy"] / times["regrasp"], 2),
        "noop_ns": round(times["noop"], 1),
        "overhead_ns": round(times["regrasp"] - times["noop"], 1),
        "rust_ns": criterion_median_ns("rolling_ik"),
    }
    print(
        f"rolling_ik from Python  {result['regrasp_ns']:9.1f} ns (tuples), {result['regrasp_ndarray_ns']:.1f} ns (ndarrays)"
    )
    print(f"numpy reference         {result['numpy_ns']:9.1f} ns   ratio numpy/regrasp {result['ratio']:.1f}x")
    print(
        f"no-op pyo3 call         {result['noop_ns']:9.1f} ns   call overhead above it {result['overhead_ns']:.1f} ns"
    )
    if result["rust_ns"] is not None:
        print(f"Rust solve (criterion)  {result['rust_ns']:9.1f} ns")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
