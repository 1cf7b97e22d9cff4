//! Faults at the transport, end to end through the host's session on the wall clock
//! against a stand-in plant: a dropped burst of samples (counted lost, no stop), late
//! samples (counted late), and a plant that stops publishing (the watchdog's safe stop
//! within its limit, the safe-stop command sent).

mod common;

use std::thread;

use common::FakePlant;
use regrasp_control::strategies::inhand::{InHandConfig, InHandController};
use regrasp_host::UdpLink;
use regrasp_host::session::{self, SessionConfig};
use regrasp_host::strategy::inhand::{self, InHandCodec};
use regrasp_host::wire::{SAMPLE_MAGIC, flags};
use regrasp_rtloop::monotonic_ns;
use serde_json::Value;

fn host(plant: &str, stale_limit_ns: u64) -> thread::JoinHandle<Value> {
    let link = UdpLink::connect("127.0.0.1:0", plant, SAMPLE_MAGIC, 1_000_000).unwrap();
    let config = SessionConfig { stale_limit_ns, wait_first_ns: 5_000_000_000, ..SessionConfig::default() };
    thread::spawn(move || {
        let controller = InHandController::new(InHandConfig::realistic_loop(0.0502)).unwrap();
        session::run(controller, InHandCodec, link, &config, inhand::diagnostics).unwrap()
    })
}

#[test]
fn a_plant_that_stops_publishing_is_a_safe_stop_within_the_watchdogs_limit() {
    let mut plant = FakePlant::bind();
    let limit_ns = 20_000_000;
    let h = host(&plant.url(), limit_ns);
    plant.accept();
    for k in 0..100 {
        plant.wait(k);
        plant.send(k, 0, 0);
    }
    let last_sent = monotonic_ns();
    let mut safe_stop_at = None;
    while safe_stop_at.is_none() && monotonic_ns() < last_sent + 1_000_000_000 {
        // When the host sent it, on the same CLOCK_MONOTONIC.
        safe_stop_at = plant.commands().into_iter().find(|(_, m)| m.has(flags::SAFE_STOP)).map(|(_, m)| m.t_sent_ns);
    }
    let report = h.join().unwrap();
    let after = safe_stop_at.expect("a safe-stop command") - last_sent;
    assert_eq!(report["stop"], "fault", "{report}");
    assert!(report["stale"].as_str().unwrap().contains("stale data"), "{report}");
    assert_eq!(report["safe_stop_sent"], true);
    // The limit, counted from the tick that took the last sample in (at most a period
    // after it was sent), plus at most a period to the tick that sees the silence, and
    // 3 ms of slack for a loaded test machine.
    assert!(after >= limit_ns && after < limit_ns + 5_000_000, "safe stop {after} ns after the last sample");
}

#[test]
fn a_dropped_burst_and_late_samples_are_counted_without_a_stop() {
    let mut plant = FakePlant::bind();
    let h = host(&plant.url(), 50_000_000);
    plant.accept();
    for k in 0..200 {
        plant.wait(k);
        match k {
            50..70 => {}                             // a burst of 20 samples never sent
            100..105 => plant.send(k, 0, 5_000_000), // sent "5 ms ago": late on arrival
            199 => plant.send(k, flags::END, 0),
            _ => plant.send(k, 0, 0),
        }
    }
    let report = h.join().unwrap();
    assert_eq!(report["stop"], "finished", "{report}");
    assert_eq!(report["link"]["lost"], 20, "{report}");
    assert_eq!(report["link"]["late"], 5, "{report}");
    assert_eq!(report["safe_stop_sent"], false);
    assert!(report["control"]["runs"].as_u64().unwrap() >= 190, "{report}");
    // The samples' age when the commands left: at least a tick's phase, well under the
    // burst's 20 ms at the median.
    assert!(report["measurement_age_ns"]["p50"].as_u64().unwrap() < 2_000_000, "{report}");
    assert!(report["measurement_age_ns"]["max"].as_u64().unwrap() >= 20_000_000, "{report}");
}
