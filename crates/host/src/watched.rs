//! A [`ControllerTask`] in front of a [`PlantIo`], with the link's watchdog: before each
//! run it takes in what arrived, finishes the loop when the plant's trial is over, and
//! makes a safe stop (rtloop's [`RtloopError::StaleData`]) when no sample has arrived for
//! longer than the limit, as libfranka stops when its packets stop.

use regrasp_control::{Controller, ControllerTask};
use regrasp_rtloop::{Fault, Period, RtloopError, Task, TaskOutcome, Verdict, monotonic_ns};

use crate::codec::Codec;
use crate::plant_io::PlantIo;

pub struct Watched<C: Controller, K: Codec> {
    pub task: ControllerTask<C, PlantIo<K>>,
    stale_limit_ns: u64,
    /// The watchdog's fault, when it fired.
    pub stale: Option<RtloopError>,
}

impl<C, K> Watched<C, K>
where
    C: Controller,
    K: Codec<Measurements = C::Measurements, Command = C::Command>,
{
    pub fn new(task: ControllerTask<C, PlantIo<K>>, stale_limit_ns: u64) -> Self {
        Self { task, stale_limit_ns, stale: None }
    }
}

impl<C, K> Task for Watched<C, K>
where
    C: Controller,
    K: Codec<Measurements = C::Measurements, Command = C::Command>,
{
    fn run(&mut self, t_ns: u64, period: Period) -> TaskOutcome {
        let io = self.task.io_mut();
        io.poll();
        if io.ended() {
            return TaskOutcome::Finish;
        }
        let silence = io.silence_ns(monotonic_ns());
        if silence > self.stale_limit_ns {
            let e = RtloopError::StaleData { t_now_ns: t_ns, age_ns: silence, limit_ns: self.stale_limit_ns };
            self.stale = Some(e);
            return TaskOutcome::Fault(e);
        }
        self.task.run(t_ns, period)
    }

    fn complete(&mut self, verdict: Verdict) {
        self.task.complete(verdict);
    }

    fn safe_stop(&mut self, fault: &Fault) {
        self.task.safe_stop(fault);
    }
}
