//! The event trace of a loop: a running FNV-1a 64 hash over every event, and the first
//! events kept in a buffer preallocated at construction.
//!
//! Each event is hashed as four little-endian u64 words:
//! `kind | flags << 8 | task << 16 | missed << 32`, `release_ns`, `start_ns`, `compute_ns`.
//! FNV-1a is a published hash, so the hash can be recomputed from the kept events by any
//! program (the Python tests do).

use std::hash::Hasher;

use fnv::FnvHasher;

/// What happened.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum EventKind {
    /// A task ran.
    Run = 0,
    /// A release was skipped (`SkipNext` after an overrun).
    Skip = 1,
    /// The loop faulted at `release_ns`.
    Fault = 2,
}

/// Flag bits of an event.
pub mod flags {
    pub const OVERRUN: u8 = 1;
    pub const LATE: u8 = 2;
    pub const HELD: u8 = 4;
    pub const SKIP_NEXT: u8 = 8;
    pub const FINISH: u8 = 16;
    pub const FAULT: u8 = 32;
}

/// The task index of a fault that belongs to no task (plant, clock).
pub const NO_TASK: u16 = u16::MAX;

/// One event of the trace.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TraceEvent {
    pub kind: EventKind,
    pub flags: u8,
    pub task: u16,
    /// Releases missed just before this run (late wake-up).
    pub missed: u32,
    pub release_ns: u64,
    pub start_ns: u64,
    pub compute_ns: u64,
}

impl TraceEvent {
    /// The four words hashed for this event.
    pub fn words(&self) -> [u64; 4] {
        [
            self.kind as u64 | (self.flags as u64) << 8 | (self.task as u64) << 16 | (self.missed as u64) << 32,
            self.release_ns,
            self.start_ns,
            self.compute_ns,
        ]
    }
}

/// The hash of all events and the first `capacity` of them.
#[derive(Debug, Clone)]
pub struct Trace {
    /// The FNV state (which is the hash so far).
    hash: u64,
    events: Vec<TraceEvent>,
    total: u64,
}

impl Trace {
    pub fn with_capacity(capacity: usize) -> Self {
        Self { hash: FnvHasher::default().finish(), events: Vec::with_capacity(capacity), total: 0 }
    }

    #[inline]
    pub fn record(&mut self, event: TraceEvent) {
        let mut hasher = FnvHasher::with_key(self.hash);
        for w in event.words() {
            hasher.write(&w.to_le_bytes());
        }
        self.hash = hasher.finish();
        self.total += 1;
        if self.events.len() < self.events.capacity() {
            self.events.push(event); // within capacity: never reallocates
        }
    }

    /// FNV-1a 64 over every event so far (the offset basis when none).
    pub fn hash(&self) -> u64 {
        self.hash
    }

    /// The events kept (the first `capacity`).
    pub fn events(&self) -> &[TraceEvent] {
        &self.events
    }

    /// Events recorded in all, kept or not.
    pub fn total(&self) -> u64 {
        self.total
    }
}
