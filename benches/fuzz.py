"""The long fuzz profile of the binding: every public entry point of ``regrasp._native``
under generated arguments, with the strategies and the oracle of the test suite
(tests/_fuzz_targets.py).

    python benches/fuzz.py --examples 60 --max-before 200   # the long profile, ~10^6 calls
    python benches/fuzz.py --examples 50 --entries PlanarFinger.rolling_ik

Each example is a random sequence of calls on one object (or one call of a function or
constructor), every call judged by the oracle. The fuzzing runs in a child process, so
that a crash (a signal, an abort) is counted, not lost; a call that hangs for
``--hang-seconds`` ends the child and is counted as a crash too.

Prints one line per entry point, then, last, one JSON object: ``calls`` (inputs tried),
``examples``, ``entry_points``, ``failures`` (entry points whose oracle failed, with the
smallest failing call), ``crashes``, ``seconds`` and ``calls_per_s``.
"""

from __future__ import annotations

import argparse
import faulthandler
import json
import pathlib
import subprocess
import sys
import time
from typing import Any

TESTS = pathlib.Path(__file__).resolve().parent.parent / "tests"


def child(args: argparse.Namespace) -> None:
    sys.path.insert(0, str(TESTS))
    from hypothesis import HealthCheck, given, settings

    from _fuzz_targets import TARGETS, FuzzFailure, call_sequence, is_constructor_like, judge

    entries = args.entries or sorted(TARGETS)
    counts = {"calls": 0, "examples": 0}
    for entry in entries:
        counts.update(calls=0, examples=0)

        # A function or constructor makes one call an example, a method a sequence.
        single = is_constructor_like(entry)
        examples = args.examples * args.single_factor if single else args.examples

        @settings(
            max_examples=examples,
            deadline=None,
            suppress_health_check=list(HealthCheck),
            database=None,
            derandomize=False,
        )
        @given(calls=call_sequence(entry, max_before=args.max_before, min_before=args.max_before // 2))
        def fuzz(calls: list[Any]) -> None:
            faulthandler.dump_traceback_later(args.hang_seconds, exit=True)
            try:
                for call in calls:
                    counts["calls"] += 1
                    judge(call)
            finally:
                faulthandler.cancel_dump_traceback_later()
            counts["examples"] += 1

        start = time.perf_counter()
        failure = None
        try:
            fuzz()
        except FuzzFailure as e:
            failure = str(e)[:2000]
        except Exception as e:  # the harness itself broke: counted, not hidden
            failure = f"harness error {type(e).__name__}: {e}"[:2000]
        record = {"entry": entry, **counts, "seconds": time.perf_counter() - start, "failure": failure}
        print(json.dumps(record), flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=200, help="examples per entry point")
    parser.add_argument("--max-before", type=int, default=12, help="calls before the fuzzed one, at most")
    parser.add_argument("--hang-seconds", type=float, default=60.0)
    parser.add_argument(
        "--single-factor", type=int, default=20, help="examples of a function or constructor, per --examples"
    )
    parser.add_argument("--entries", nargs="*", help="only these entry points")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(args)
        return
    command = [sys.executable, __file__, "--child", "--examples", str(args.examples)]
    command += ["--max-before", str(args.max_before), "--hang-seconds", str(args.hang_seconds)]
    command += ["--single-factor", str(args.single_factor)]
    if args.entries:
        command += ["--entries", *args.entries]
    start = time.perf_counter()
    records: list[dict[str, Any]] = []
    crashes: list[str] = []
    with subprocess.Popen(command, stdout=subprocess.PIPE, text=True) as proc:
        assert proc.stdout is not None
        for line in proc.stdout:
            if line.startswith("{"):
                record = json.loads(line)
                records.append(record)
                status = "FAIL" if record["failure"] else "ok"
                print(
                    f"{record['entry']:40s} {record['calls']:8d} calls {record['seconds']:7.1f} s  {status}",
                    flush=True,
                )
                if record["failure"]:
                    print(f"  {record['failure']}", flush=True)
    if proc.returncode != 0:
        crashes.append(f"the fuzzing process ended with code {proc.returncode} after {len(records)} entry points")
    seconds = time.perf_counter() - start
    calls = sum(r["calls"] for r in records)
    failures = [{"entry": r["entry"], "failure": r["failure"]} for r in records if r["failure"]]
    for f in failures:
        print(f"FAILURE {f['entry']}: {f['failure']}")
    summary = {
        "calls": calls,
        "examples": sum(r["examples"] for r in records),
        "entry_points": len(records),
        "failures": len(failures),
        "failed": failures,
        "crashes": len(crashes),
        "crashed": crashes,
        "seconds": round(seconds, 1),
        "calls_per_s": round(calls / seconds, 1) if seconds > 0 else 0.0,
    }
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
