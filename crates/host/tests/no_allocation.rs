//! The host's tick allocates nothing: the watchdog, the link's receive of every waiting
//! datagram, the controller and the command's send, counted on the tick's thread.

mod common;

use common::FakePlant;
use regrasp_control::ControllerTask;
use regrasp_control::strategies::inhand::{InHandConfig, InHandController};
use regrasp_host::strategy::inhand::InHandCodec;
use regrasp_host::wire::SAMPLE_MAGIC;
use regrasp_host::{PlantIo, UdpLink, Watched};
use regrasp_rtloop::alloc_counter::{CountingAllocator, count_allocations};
use regrasp_rtloop::{Period, Task, TaskOutcome, Verdict};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn a_tick_allocates_nothing() {
    let mut plant = FakePlant::bind();
    let link = UdpLink::connect("127.0.0.1:0", plant.url(), SAMPLE_MAGIC, 1_000_000).unwrap();
    let mut io = PlantIo::new(link, InHandCodec);
    io.hello();
    plant.accept();
    plant.send(0, 0, 0);
    while !io.poll() {}
    let controller = InHandController::new(InHandConfig::realistic_loop(0.0502)).unwrap();
    let mut task = Watched::new(ControllerTask::new(controller, io), 1_000_000_000);
    let period = Period { nominal_ns: 1_000_000, elapsed_ns: 1_000_000, measured_ns: 1_000_000 };
    // The first tick resets the controller; count from the second on.
    assert_eq!(task.run(0, period), TaskOutcome::Continue);
    task.complete(Verdict::Apply);
    for k in 1..500u64 {
        plant.send(k, 0, 0);
        let (outcome, allocations) = count_allocations(|| {
            let outcome = task.run(k * 1_000_000, period);
            task.complete(Verdict::Apply);
            outcome
        });
        assert_eq!(outcome, TaskOutcome::Continue);
        assert_eq!(allocations, 0, "tick {k}");
    }
    assert_eq!(task.task.io().link().counters().received, 500);
    assert!(!plant.commands().is_empty());
}
