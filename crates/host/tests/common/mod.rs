//! A stand-in plant for the host's tests: a UDP socket that answers the host's hello
//! with in-hand samples (the hand at its grasp, no camera) on a schedule the test sets.

#![allow(dead_code)]

use std::net::{SocketAddr, UdpSocket};
use std::time::Duration;

use nalgebra::{Vector2, Vector4};
use regrasp_host::wire::{COMMAND_MAGIC, MESSAGE_SIZE, Message, SAMPLE_MAGIC, flags};
use regrasp_kinematics::{PlanarFinger, Side};
use regrasp_rtloop::{monotonic_ns, sleep_until_monotonic};

/// The joints of the hand grasping a 50.2 mm cube.
pub fn grasp_joints() -> Vector4<f64> {
    let (left, right) = (PlanarFinger::paper(Side::Left), PlanarFinger::paper(Side::Right));
    let ql = left.tip_center_ik(&Vector2::new(0.086, 0.0336), left.side().grasping_elbow()).unwrap();
    let qr = right.tip_center_ik(&Vector2::new(0.086, -0.0336), right.side().grasping_elbow()).unwrap();
    Vector4::new(ql[0], ql[1], qr[0], qr[1])
}

pub struct FakePlant {
    pub socket: UdpSocket,
    pub host: Option<SocketAddr>,
    pub origin_ns: u64,
    pub seq: u64,
    buf: [u8; MESSAGE_SIZE],
}

impl FakePlant {
    pub fn bind() -> Self {
        let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        socket.set_read_timeout(Some(Duration::from_millis(1))).unwrap();
        Self { socket, host: None, origin_ns: 0, seq: 0, buf: [0; MESSAGE_SIZE] }
    }

    pub fn url(&self) -> String {
        self.socket.local_addr().unwrap().to_string()
    }

    /// Waits for the host's hello.
    pub fn accept(&mut self) {
        let mut rx = [0u8; MESSAGE_SIZE];
        while self.host.is_none() {
            if let Ok((n, from)) = self.socket.recv_from(&mut rx) {
                let m = Message::decode(&rx[..n], COMMAND_MAGIC).unwrap();
                assert!(m.has(flags::HELLO));
                self.host = Some(from);
            }
        }
        self.origin_ns = monotonic_ns();
    }

    /// Sample `k` (1 ms apart); `stale_by_ns` backdates its send time.
    pub fn send(&mut self, k: u64, flag_bits: u32, stale_by_ns: u64) {
        let mut m = Message::new(SAMPLE_MAGIC);
        m.flags = flag_bits;
        m.seq = k;
        m.t_loop_ns = (k * 1_000_000) as i64;
        m.t_measured_ns = self.origin_ns + k * 1_000_000;
        m.t_sent_ns = monotonic_ns() - stale_by_ns;
        m.payload[..4].copy_from_slice(grasp_joints().as_slice());
        m.encode(&mut self.buf);
        self.socket.send_to(&self.buf, self.host.unwrap()).unwrap();
        self.seq = k;
    }

    /// Sleeps until sample `k`'s instant.
    pub fn wait(&self, k: u64) {
        sleep_until_monotonic(self.origin_ns + k * 1_000_000).unwrap();
    }

    /// Every command waiting (non-blocking after the first 1 ms timeout).
    pub fn commands(&self) -> Vec<(u64, Message)> {
        let mut out = Vec::new();
        let mut rx = [0u8; MESSAGE_SIZE];
        while let Ok((n, _)) = self.socket.recv_from(&mut rx) {
            out.push((monotonic_ns(), Message::decode(&rx[..n], COMMAND_MAGIC).unwrap()));
        }
        out
    }
}
