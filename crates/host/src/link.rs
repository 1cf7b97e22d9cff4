//! One end of the loopback UDP link: a non-blocking socket connected to its peer, fixed
//! messages in and out, and every lost, late, out-of-order or malformed message counted.
//!
//! Why UDP and not shared memory: it is what a robot's real-time interface is (libfranka,
//! UR RTDE, KUKA FRI send fixed datagrams with sequence numbers), so the host that talks
//! to the plant server here talks to a robot driver the same way; a datagram is never
//! half-written (no sequence lock to get right); a plant that dies leaves no stale
//! memory behind, it just stops sending, which the watchdog sees. The price, a few
//! microseconds of the kernel's loopback path per message, is measured by the
//! `transport_round_trip` bench beside a bare echo.

use std::io;
use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};

use crate::wire::{MAX_MESSAGE_SIZE, Message, PAYLOAD_LEN, message_size};

/// What one end has seen of the messages coming in, and of its own sends.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct LinkCounters {
    /// Messages received and decoded (in order or not).
    pub received: u64,
    /// Sequence numbers skipped and never received (a late arrival takes its one back).
    pub lost: u64,
    /// Messages older than the newest one received (dropped: the newest counts).
    pub out_of_order: u64,
    /// A sequence number received twice.
    pub duplicates: u64,
    /// Messages whose arrival (the kernel's receive timestamp) came more than the link's
    /// `late_ns` after their send time.
    pub late: u64,
    /// Datagrams of the wrong size or kind.
    pub malformed: u64,
    /// Sends the kernel refused (a full buffer, no peer).
    pub send_errors: u64,
    /// The largest transit time seen (arrival minus send time, ns).
    pub max_transit_ns: u64,
}

/// A link to one peer. Receives messages of kind `magic`.
#[derive(Debug)]
pub struct UdpLink {
    socket: UdpSocket,
    magic: u32,
    late_ns: u64,
    /// f64 in a message's payload, both ways (the strategy's codec's).
    payload_len: usize,
    rx: [u8; MAX_MESSAGE_SIZE + 1],
    tx: [u8; MAX_MESSAGE_SIZE],
    newest_seq: Option<u64>,
    counters: LinkCounters,
}

impl UdpLink {
    /// A socket bound to `bind`, connected to `peer` (only its datagrams are received),
    /// receiving messages of kind `magic`; an arrival more than `late_ns` after its send
    /// time counts as late.
    pub fn connect(bind: impl ToSocketAddrs, peer: impl ToSocketAddrs, magic: u32, late_ns: u64) -> io::Result<Self> {
        Self::connect_sized(bind, peer, magic, late_ns, PAYLOAD_LEN)
    }

    /// [`connect`](Self::connect) for messages of `payload_len` f64 (at most
    /// [`MAX_PAYLOAD_LEN`](crate::wire::MAX_PAYLOAD_LEN)).
    pub fn connect_sized(
        bind: impl ToSocketAddrs,
        peer: impl ToSocketAddrs,
        magic: u32,
        late_ns: u64,
        payload_len: usize,
    ) -> io::Result<Self> {
        if payload_len > crate::wire::MAX_PAYLOAD_LEN {
            return Err(io::Error::new(io::ErrorKind::InvalidInput, format!("payload_len {payload_len} too long")));
        }
        let socket = UdpSocket::bind(bind)?;
        socket.connect(peer)?;
        socket.set_nonblocking(true)?;
        crate::arrival::enable(&socket);
        Ok(Self {
            socket,
            magic,
            late_ns,
            payload_len,
            rx: [0; MAX_MESSAGE_SIZE + 1],
            tx: [0; MAX_MESSAGE_SIZE],
            newest_seq: None,
            counters: LinkCounters::default(),
        })
    }

    pub fn local_addr(&self) -> io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    /// f64 in a message's payload on this link.
    pub fn payload_len(&self) -> usize {
        self.payload_len
    }

    pub fn counters(&self) -> &LinkCounters {
        &self.counters
    }

    /// Sends `message` (stamping nothing: the caller sets its times); false when the
    /// kernel refused it (counted).
    pub fn send(&mut self, message: &Message) -> bool {
        let size = message_size(self.payload_len);
        message.encode_sized(self.payload_len, &mut self.tx[..size]);
        match self.socket.send(&self.tx[..size]) {
            Ok(n) if n == size => true,
            _ => {
                self.counters.send_errors += 1;
                false
            }
        }
    }

    /// Reads every datagram waiting and returns the newest in-order message among them,
    /// if any came; older ones are counted and dropped. Never blocks.
    pub fn poll_newest(&mut self) -> Option<Message> {
        let mut newest = None;
        loop {
            let n = match self.socket.recv(&mut self.rx) {
                Ok(n) => n,
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => return newest,
                // ECONNREFUSED after a send to a peer not (yet) bound: nothing to read.
                Err(_) => return newest,
            };
            let arrived = crate::arrival::last_arrival_ns(&self.socket);
            match Message::decode_sized(&self.rx[..n], self.magic, self.payload_len) {
                Ok(m) => {
                    if self.accept(&m, arrived) {
                        newest = Some(m);
                    }
                }
                Err(_) => self.counters.malformed += 1,
            }
        }
    }

    /// Counts `m`, arrived at `arrived_ns`; true when it is the newest so far.
    pub fn accept(&mut self, m: &Message, arrived_ns: u64) -> bool {
        let c = &mut self.counters;
        c.received += 1;
        let transit = arrived_ns.saturating_sub(m.t_sent_ns);
        c.max_transit_ns = c.max_transit_ns.max(transit);
        if transit > self.late_ns {
            c.late += 1;
        }
        match self.newest_seq {
            Some(newest) if m.seq == newest => {
                c.duplicates += 1;
                false
            }
            Some(newest) if m.seq < newest => {
                c.out_of_order += 1;
                c.lost = c.lost.saturating_sub(1);
                false
            }
            previous => {
                if let Some(newest) = previous {
                    c.lost += m.seq - newest - 1;
                }
                self.newest_seq = Some(m.seq);
                true
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::SAMPLE_MAGIC;

    fn at(seq: u64, sent: u64) -> Message {
        let mut m = Message::new(SAMPLE_MAGIC);
        m.seq = seq;
        m.t_sent_ns = sent;
        m
    }

    fn link() -> UdpLink {
        UdpLink::connect("127.0.0.1:0", "127.0.0.1:9", SAMPLE_MAGIC, 1_000_000).unwrap()
    }

    #[test]
    fn a_dropped_burst_is_counted_lost() {
        let mut l = link();
        for seq in (0..10).chain(30..40) {
            assert!(l.accept(&at(seq, 0), 10));
        }
        assert_eq!(l.counters().lost, 20);
        assert_eq!(l.counters().received, 20);
    }

    #[test]
    fn a_reordered_message_is_out_of_order_not_lost() {
        let mut l = link();
        assert!(l.accept(&at(0, 0), 1));
        assert!(l.accept(&at(2, 0), 1));
        assert!(!l.accept(&at(1, 0), 1));
        assert!(!l.accept(&at(2, 0), 1));
        let c = l.counters();
        assert_eq!((c.lost, c.out_of_order, c.duplicates), (0, 1, 1));
    }

    #[test]
    fn a_late_message_is_counted_late_and_still_used() {
        let mut l = link();
        assert!(l.accept(&at(0, 0), 500_000));
        assert!(l.accept(&at(1, 0), 3_000_000));
        assert_eq!(l.counters().late, 1);
        assert_eq!(l.counters().max_transit_ns, 3_000_000);
    }
}
