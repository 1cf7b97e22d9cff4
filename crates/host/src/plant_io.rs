//! The [`HardwareIo`] of a plant (or a robot driver) at the other end of a [`UdpLink`]:
//! each read takes the newest sample that arrived, each write sends the command with the
//! sample it answers, and the age of that sample when the command leaves is recorded.
//!
//! Times: a sample carries its measurement instant on CLOCK_MONOTONIC and in the plant's
//! loop time, so the plant's loop time maps to the host's by a constant offset (both
//! clocks are CLOCK_MONOTONIC of one machine); a robot driver whose clock differs would
//! map its timestamps here.

use regrasp_control::HardwareIo;
use regrasp_rtloop::{Distribution, monotonic_ns};

use crate::codec::Codec;
use crate::link::UdpLink;
use crate::wire::{COMMAND_MAGIC, Message, flags};

pub struct PlantIo<K: Codec> {
    link: UdpLink,
    codec: K,
    newest: Message,
    has_sample: bool,
    /// CLOCK_MONOTONIC at the newest sample's arrival (the watchdog's reference).
    newest_arrival_ns: u64,
    /// CLOCK_MONOTONIC minus host loop time (set at the first read).
    host_origin_ns: Option<u64>,
    tick_t_ns: i64,
    sent: u64,
    safe_stopped: bool,
    /// Age of the sample a command answers, when the command is sent.
    pub measurement_age: Distribution,
}

impl<K: Codec> PlantIo<K> {
    pub fn new(link: UdpLink, codec: K) -> Self {
        Self {
            link,
            codec,
            newest: Message::new(0),
            has_sample: false,
            newest_arrival_ns: 0,
            host_origin_ns: None,
            tick_t_ns: 0,
            sent: 0,
            safe_stopped: false,
            measurement_age: Distribution::new(),
        }
    }

    pub fn link(&self) -> &UdpLink {
        &self.link
    }

    /// Takes in what arrived; true when a new sample did.
    pub fn poll(&mut self) -> bool {
        match self.link.poll_newest() {
            Some(m) => {
                self.newest = m;
                self.has_sample = true;
                self.newest_arrival_ns = monotonic_ns();
                true
            }
            None => false,
        }
    }

    pub fn has_sample(&self) -> bool {
        self.has_sample
    }

    /// The plant said its trial is over.
    pub fn ended(&self) -> bool {
        self.has_sample && self.newest.has(flags::END)
    }

    /// Time since the newest sample arrived (ns), on CLOCK_MONOTONIC.
    pub fn silence_ns(&self, now_mono_ns: u64) -> u64 {
        now_mono_ns.saturating_sub(self.newest_arrival_ns)
    }

    /// Plant loop time minus host loop time (ns), a constant once both are known (the
    /// first read): the plant maps the controller's reported instants to its own record.
    pub fn plant_minus_host_ns(&self) -> Option<i64> {
        let plant_origin = self.newest.t_measured_ns as i64 - self.newest.t_loop_ns;
        self.host_origin_ns.filter(|_| self.has_sample).map(|host| host as i64 - plant_origin)
    }

    pub fn safe_stopped(&self) -> bool {
        self.safe_stopped
    }

    /// Sends a hello (before the loop starts: tells the plant where the host is).
    pub fn hello(&mut self) {
        let mut m = Message::new(COMMAND_MAGIC);
        m.flags = flags::HELLO;
        m.t_sent_ns = monotonic_ns();
        self.link.send(&m);
    }

    fn to_loop_ns(&self, origin: u64) -> impl Fn(i64) -> i64 + use<K> {
        // plant loop time + plant origin = monotonic = host loop time + host origin.
        let plant_origin = self.newest.t_measured_ns as i64 - self.newest.t_loop_ns;
        let offset = plant_origin - origin as i64;
        move |plant_t| plant_t + offset
    }

    fn send(&mut self, flags_bits: u32, fill: impl FnOnce(&K, &mut Message)) {
        let mut m = Message::new(COMMAND_MAGIC);
        m.flags = flags_bits;
        m.seq = self.sent;
        m.t_loop_ns = self.tick_t_ns;
        m.t_measured_ns = self.newest.t_measured_ns;
        m.ref_seq = self.newest.seq;
        fill(&self.codec, &mut m);
        m.t_sent_ns = monotonic_ns();
        if self.has_sample {
            self.measurement_age.record(m.t_sent_ns.saturating_sub(self.newest.t_measured_ns));
        }
        self.link.send(&m);
        self.sent += 1;
    }
}

impl<K: Codec> HardwareIo for PlantIo<K> {
    type Measurements = K::Measurements;
    type Command = K::Command;

    fn read(&mut self, t_ns: i64) -> K::Measurements {
        self.poll();
        let origin = *self.host_origin_ns.get_or_insert_with(|| monotonic_ns().saturating_sub(t_ns.max(0) as u64));
        self.tick_t_ns = t_ns;
        let to_loop = self.to_loop_ns(origin);
        self.codec.measurements(&self.newest.payload, to_loop)
    }

    fn write(&mut self, command: &K::Command) {
        self.send(0, |codec, m| codec.command(command, &mut m.payload));
    }

    fn safe_stop(&mut self) {
        self.safe_stopped = true;
        self.send(flags::SAFE_STOP, |_, _| {});
    }
}
