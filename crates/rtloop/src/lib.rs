//! Deterministic multi-rate scheduler of `regrasp`: integer-nanosecond clocks, tasks at
//! exact rates, timing budgets, delay lines, watchdogs and statistics.
