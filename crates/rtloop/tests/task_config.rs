//! A task's schedule as plain data (`TaskConfig`), unique task names, the rate given as
//! exactly one of a frequency and a period, a fault's message, and a clock whose waits go
//! through a hook. Oracles: the builder API (`TaskSpec`, `Rate`) and counted calls.

use regrasp_rtloop::{
    Clock, Fault, FaultCause, Loop, LoopConfig, OverrunPolicy, PolicyName, Rate, RtloopError, SimClock, TaskConfig,
    TaskSpec, WaitThrough,
};

#[test]
fn a_task_config_makes_the_spec_the_builder_makes() {
    let config = TaskConfig {
        name: "control".into(),
        rate_hz: Some(700.0),
        budget_ns: Some(500_000),
        policy: PolicyName::Fault,
        max_consecutive_overruns: 5,
        order: 2,
        offset_ns: 10,
        ..TaskConfig::default()
    };
    let built = TaskSpec::new("control", Rate::from_hz(700).unwrap())
        .budget_ns(500_000)
        .policy(OverrunPolicy::Fault { max_consecutive: 5 })
        .order(2)
        .offset_ns(10);
    assert_eq!(config.spec().unwrap(), built);
    let by_period = TaskConfig { name: "p".into(), period_ns: Some(33_333_333), ..TaskConfig::default() };
    assert_eq!(by_period.spec().unwrap().rate, Rate::from_period_ns(33_333_333).unwrap());
    assert_eq!(TaskConfig::default().max_consecutive_overruns, 20, "libfranka's limit");
}

#[test]
fn the_rate_is_exactly_one_of_hz_and_period() {
    assert_eq!(Rate::from_hz_or_period(Some(1000.0), None), Rate::from_hz(1000));
    assert_eq!(Rate::from_hz_or_period(None, Some(1_000_000)), Rate::from_period_ns(1_000_000));
    for (hz, period, word) in [(None, None, "neither"), (Some(1.0), Some(1), "both")] {
        let e = Rate::from_hz_or_period(hz, period).unwrap_err();
        assert_eq!(e.to_string(), format!("give exactly one of rate_hz and period_ns, got {word}"));
    }
    let hold_without_budget =
        TaskConfig { name: "h".into(), rate_hz: Some(1.0), policy: PolicyName::Hold, ..TaskConfig::default() };
    assert!(hold_without_budget.spec().unwrap_err().to_string().contains("budget_ns must be set"));
}

#[test]
fn task_names_are_unique() {
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(TaskSpec::new("a", Rate::from_hz(1).unwrap())).unwrap();
    lp.add_task(TaskSpec::new("b", Rate::from_hz(1).unwrap())).unwrap();
    let e = lp.add_task(TaskSpec::new("b", Rate::from_hz(2).unwrap())).unwrap_err();
    assert_eq!(e, RtloopError::DuplicateTaskName { index: 1 });
    assert!(lp.spec(2).is_none(), "the refused task was not added");
}

#[test]
fn a_fault_is_described_by_the_failed_tasks_own_message() {
    let fault = Fault { task: Some(0), t_ns: 7, cause: FaultCause::Task(RtloopError::TaskFailed { code: 1 }) };
    assert_eq!(fault.kind(), "task");
    assert_eq!(fault.message_with(Some("task 'c' raised boom")), "fault at t = 7 ns: task 'c' raised boom");
    assert_eq!(fault.message_with(None), fault.to_string());
    let overruns = Fault { task: Some(0), t_ns: 9, cause: FaultCause::ConsecutiveOverruns { count: 3, limit: 3 } };
    assert_eq!((overruns.kind(), overruns.message_with(Some("ignored"))), ("overruns", overruns.to_string()));
}

#[test]
fn waits_go_through_the_hook_and_the_rest_to_the_clock() {
    let mut sim = SimClock::new();
    let mut waits = 0;
    {
        let mut clock = WaitThrough::new(&mut sim, |c: &mut SimClock, t_ns| {
            waits += 1;
            c.wait_until(t_ns)
        });
        assert!(clock.is_virtual());
        let mut lp = Loop::new(LoopConfig::default()).unwrap();
        lp.add_task(TaskSpec::new("t", Rate::from_hz(1000).unwrap())).unwrap();
        struct Nop;
        impl regrasp_rtloop::Task for Nop {
            fn run(&mut self, _t_ns: u64, _period: regrasp_rtloop::Period) -> regrasp_rtloop::TaskOutcome {
                regrasp_rtloop::TaskOutcome::Continue
            }
        }
        lp.run(&mut clock, 10_000_000, &mut (), &mut [&mut Nop]).unwrap();
    }
    assert_eq!(waits, 10, "one wait per instant");
    assert_eq!(sim.now_ns(), 9_000_000);
}

/// Regression (fuzzing): a trace capacity or task count beyond memory aborted the process
/// ("memory allocation of 40122178848 bytes failed"); it is an error naming the field.
#[test]
fn sizes_beyond_the_maxima_are_errors_not_aborts() {
    use regrasp_rtloop::scheduler::{MAX_TASKS, MAX_TRACE_CAPACITY};
    use regrasp_rtloop::{Loop, LoopConfig, RtloopError};
    for (config, field) in [
        (LoopConfig { trace_capacity: 1 << 40, ..LoopConfig::default() }, "trace_capacity"),
        (LoopConfig { trace_capacity: MAX_TRACE_CAPACITY + 1, ..LoopConfig::default() }, "trace_capacity"),
        (LoopConfig { max_tasks: usize::MAX, ..LoopConfig::default() }, "max_tasks"),
        (LoopConfig { max_tasks: MAX_TASKS + 1, ..LoopConfig::default() }, "max_tasks"),
    ] {
        match Loop::new(config) {
            Err(RtloopError::InvalidValue { name, .. }) => assert_eq!(name, field),
            other => panic!("expected an error naming {field}, got {:?}", other.map(|_| ())),
        }
    }
}
