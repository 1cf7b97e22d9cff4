//! One trial of the host: wait for the plant's first sample (saying hello until it
//! comes), run the controller as a [`Watched`] task on rtloop's wall clock (a compute
//! budget, libfranka's 20-overruns-in-a-row safe stop, the stale-data watchdog) until
//! the plant ends its trial, and report the loop's and the link's figures as JSON.

use std::error::Error;

use regrasp_control::{Controller, ControllerTask};
use regrasp_rtloop::{
    Loop, LoopConfig, OverrunPolicy, Rate, RealtimeRequest, RealtimeStatus, Stop, TaskReport, TaskSpec, WallClock,
    WallConfig, monotonic_ns, sleep_until_monotonic,
};
use serde_json::{Value, json};

use crate::codec::Codec;
use crate::link::UdpLink;
use crate::plant_io::PlantIo;
use crate::watched::Watched;

/// How the host runs a trial.
#[derive(Debug, Clone)]
pub struct SessionConfig {
    pub period_ns: u64,
    /// Compute budget of one tick (ns).
    pub budget_ns: u64,
    /// Safe stop when no sample arrived for longer than this (ns).
    pub stale_limit_ns: u64,
    /// How long to wait for the plant's first sample (ns).
    pub wait_first_ns: u64,
    /// The loop stops after this long at most (ns), if the plant never ends its trial.
    pub max_duration_ns: u64,
    pub realtime: RealtimeRequest,
    pub spin_ns: u64,
}

impl Default for SessionConfig {
    fn default() -> Self {
        Self {
            period_ns: 1_000_000,
            budget_ns: 1_000_000,
            stale_limit_ns: 20_000_000,
            wait_first_ns: 30_000_000_000,
            max_duration_ns: 120_000_000_000,
            realtime: RealtimeRequest::default(),
            spin_ns: 0,
        }
    }
}

/// Says hello every 5 ms until the first sample arrives.
fn wait_for_plant<K: Codec>(io: &mut PlantIo<K>, wait_ns: u64) -> Result<(), Box<dyn Error>> {
    let give_up = monotonic_ns() + wait_ns;
    while !io.poll() {
        if monotonic_ns() > give_up {
            return Err(format!("no sample from the plant within {} s", wait_ns as f64 * 1e-9).into());
        }
        io.hello();
        sleep_until_monotonic(monotonic_ns() + 5_000_000)?;
    }
    Ok(())
}

/// The realtime settings' fate, each refusal said on stderr with its reason.
pub fn say_realtime(status: &RealtimeStatus) {
    for (what, grant) in status.items() {
        if let regrasp_rtloop::Grant::Refused { .. } = grant {
            eprintln!(
                "regrasp-host: {what} {grant}; the loop runs without it (give the process CAP_SYS_NICE / \
                 an rtprio and memlock limit in limits.conf, or run it as root, to have it)"
            );
        }
    }
}

/// Runs `controller` against the plant at the other end of `link`; `diagnostics` reads
/// the controller's own counters for the report.
pub fn run<C, K>(
    controller: C,
    codec: K,
    link: UdpLink,
    config: &SessionConfig,
    diagnostics: fn(&C) -> Value,
) -> Result<Value, Box<dyn Error>>
where
    C: Controller,
    K: Codec<Measurements = C::Measurements, Command = C::Command>,
{
    if link.payload_len() != K::PAYLOAD_LEN {
        return Err(
            format!("the link carries {} f64 a message, the codec {}", link.payload_len(), K::PAYLOAD_LEN).into()
        );
    }
    let mut io = PlantIo::new(link, codec);
    wait_for_plant(&mut io, config.wait_first_ns)?;
    let mut task = Watched::new(ControllerTask::new(controller, io), config.stale_limit_ns);
    let mut lp = Loop::new(LoopConfig::default())?;
    let spec = TaskSpec::new("control", Rate::from_period_ns(config.period_ns)?)
        .budget_ns(config.budget_ns)
        .policy(OverrunPolicy::LIBFRANKA);
    lp.add_task(spec)?;
    let wall = WallConfig { spin_ns: config.spin_ns, realtime: config.realtime.clone(), strict: false };
    let mut clock = WallClock::new(wall);
    let summary = lp.run(&mut clock, config.max_duration_ns, &mut (), &mut [&mut task])?;
    say_realtime(clock.realtime_status());
    let (stop, fault) = match summary.stop {
        Stop::Duration => ("duration", Value::Null),
        Stop::Finished { .. } => ("finished", Value::Null),
        Stop::Fault(f) => ("fault", serde_json::to_value(f)?),
    };
    let io = task.task.io();
    let report = lp.report(0).ok_or("the loop lost its task")?;
    Ok(json!({
        "stop": stop,
        "fault": fault,
        "stale": task.stale.map(|e| e.to_string()),
        "controller_error": task.task.error().map(|e| e.to_string()),
        "safe_stop_sent": io.safe_stopped(),
        "end_ns": summary.end_ns,
        "plant_minus_host_ns": io.plant_minus_host_ns(),
        "realtime": clock.realtime_status(),
        "control": serde_json::to_value(TaskReport::clone(&report))?,
        "measurement_age_ns": serde_json::to_value(&io.measurement_age)?,
        "link": io.link().counters(),
        "diagnostics": diagnostics(task.task.controller()),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::inhand::InHandCodec;
    use crate::wire::{MAX_PAYLOAD_LEN, SAMPLE_MAGIC};
    use regrasp_control::strategies::inhand::{InHandConfig, InHandController};

    #[test]
    fn a_link_of_another_message_size_than_the_codecs_is_refused() {
        let link =
            UdpLink::connect_sized("127.0.0.1:0", "127.0.0.1:9", SAMPLE_MAGIC, 1_000_000, MAX_PAYLOAD_LEN).unwrap();
        let controller = InHandController::new(InHandConfig::realistic_loop(0.0502)).unwrap();
        let e = run(controller, InHandCodec, link, &SessionConfig::default(), |_| Value::Null).unwrap_err().to_string();
        assert!(e.contains("26") && e.contains("24"), "{e}");
    }
}
