"""The campaign's writer thread: finished trials reach the store in the order they
finished, all of them before the campaign returns or raises (an interrupted campaign
keeps every trial that finished), and a failure to write is raised in the campaign's
thread instead of being lost with the thread."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from _campaign_toys import noisy_square
from regrasp.campaign import RunStore, TrialSpec, run_campaign
from regrasp.campaign.executors import run_trial_safely
from regrasp.campaign.writer import MAX_PENDING, TrialWriter
from regrasp.core.seeds import trial_seed
from regrasp.core.trial import TrialResult

SPECS = [TrialSpec(i, {"x": i}, {"x": i}, trial_seed(7, i)) for i in range(8)]


def store(root: Path) -> RunStore:
    return RunStore(root, config={"toy": 1}, key_columns=("x",), metric_columns=("value",))


def _result(x: int) -> TrialResult:
    return TrialResult(key={"x": x}, success=True, metrics={"value": float(x)}, series={"v": np.full(4, float(x))})


def test_trials_are_written_in_order_and_all_by_close(tmp_path: Path) -> None:
    s = store(tmp_path / "run")
    writer = TrialWriter(s)
    order = [5, 0, 7, 2, 6, 1, 4, 3]
    for i in order:
        writer.append(i, 100 + i, _result(i))
    writer.close()
    lines = (s.root / "trials.csv").read_text().splitlines()[1:]
    assert [int(line.split(",")[0]) for line in lines] == order  # finishing order
    for i in order:
        np.testing.assert_array_equal(s.series(i)["v"], np.full(4, float(i)))
    writer.close()  # a second close does nothing


class _Broken(RunStore):
    def append(self, index: int, seed: int, result: TrialResult) -> None:
        if index == 2:
            raise OSError("disk full")
        super().append(index, seed, result)


def test_a_failed_write_is_raised_in_the_campaign_and_nothing_after_it_is_written(tmp_path: Path) -> None:
    s = _Broken(tmp_path / "run", config={"toy": 1}, key_columns=("x",), metric_columns=("value",))
    writer = TrialWriter(s)
    with pytest.raises(OSError, match="disk full"):
        for i in range(2 + MAX_PENDING + 3):
            writer.append(i, i, _result(i))
        writer.close()
    writer_rows = sorted(s.stored())
    assert writer_rows[:2] == [0, 1] and 2 not in writer_rows
    with pytest.raises(OSError, match="disk full"):
        writer.close()  # the error stays raised


def test_an_interrupted_campaign_keeps_every_finished_trial(tmp_path: Path) -> None:
    class Interrupting:
        """An executor whose campaign is interrupted after five trials finished."""

        def results(self, trial_fn, specs) -> Iterator:  # type: ignore[no-untyped-def]
            for n, spec in enumerate(specs):
                if n == 5:
                    raise KeyboardInterrupt
                yield spec, run_trial_safely(trial_fn, spec)

    s = store(tmp_path / "run")
    with pytest.raises(KeyboardInterrupt):
        run_campaign(SPECS, noisy_square, s, progress=False, executor=Interrupting())  # type: ignore[arg-type]
    assert sorted(s.stored()) == [0, 1, 2, 3, 4]
    # Resuming runs the rest only, and the result is the uninterrupted campaign's.
    assert run_campaign(SPECS, noisy_square, s, workers=1, progress=False) == 3
    reference = store(tmp_path / "reference")
    run_campaign(SPECS, noisy_square, reference, workers=1, progress=False)
    assert (s.root / "trials.csv").read_bytes() == (reference.root / "trials.csv").read_bytes()
