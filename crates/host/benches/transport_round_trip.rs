//! One sample -> command round trip over the host's transport, beside a bare loopback
//! UDP echo of the same message size, in the same run.
//!
//! * `host_transport`: the plant side (the bench's thread) encodes and sends an in-hand
//!   sample; the host side (a thread polling its [`PlantIo`]) takes it in (counters,
//!   kernel arrival stamp), decodes the measurements and sends an encoded command back;
//!   the plant side receives and decodes it.
//! * `bare_echo`: the same two threads and sockets, a 240-byte datagram echoed as it is.
//!
//! The far end of each polls a non-blocking socket (no wake-up latency in either), so the
//! difference is the transport's own work. Prints p50, p99, p99.9 and max of each
//! (rtloop's HDR histograms), and their ratios:
//!
//!     cargo bench -p regrasp-host --bench transport_round_trip [-- N]

use std::net::UdpSocket;
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};
use std::thread;

use regrasp_control::HardwareIo;
use regrasp_control::strategies::inhand::{HandJoints, InHandCommand, Phase};
use regrasp_host::strategy::inhand::InHandCodec;
use regrasp_host::wire::{COMMAND_MAGIC, MESSAGE_SIZE, Message, SAMPLE_MAGIC};
use regrasp_host::{PlantIo, UdpLink};
use regrasp_rtloop::{Distribution, monotonic_ns};

fn pair() -> (UdpSocket, String) {
    let plant = UdpSocket::bind("127.0.0.1:0").unwrap();
    let url = plant.local_addr().unwrap().to_string();
    (plant, url)
}

const IDLE: u8 = 0;
const ACTIVE: u8 = 1;
const STOP: u8 = 2;

/// Sleeps while the far end is idle (so that only the rig being timed spins a core);
/// false once it is to stop.
fn wait_active(state: &AtomicU8) -> bool {
    loop {
        match state.load(Ordering::Relaxed) {
            ACTIVE => return true,
            STOP => return false,
            _ => thread::sleep(std::time::Duration::from_micros(200)),
        }
    }
}

fn host_side(url: String, state: Arc<AtomicU8>) -> (thread::JoinHandle<()>, std::net::SocketAddr) {
    let link = UdpLink::connect("127.0.0.1:0", url, SAMPLE_MAGIC, 1_000_000).unwrap();
    let addr = link.local_addr().unwrap();
    let handle = thread::spawn(move || {
        let mut io = PlantIo::new(link, InHandCodec);
        let command =
            InHandCommand { torque: HandJoints::repeat(0.01), reference: HandJoints::zeros(), phase: Phase::Rotating };
        while wait_active(&state) {
            if io.poll() {
                let m = io.read(0);
                std::hint::black_box(m);
                io.write(&command);
            }
        }
    });
    (handle, addr)
}

fn echo_side(state: Arc<AtomicU8>, url: String) -> (thread::JoinHandle<()>, std::net::SocketAddr) {
    let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    socket.connect(url).unwrap();
    socket.set_nonblocking(true).unwrap();
    let addr = socket.local_addr().unwrap();
    let handle = thread::spawn(move || {
        let mut buf = [0u8; MESSAGE_SIZE];
        while wait_active(&state) {
            if let Ok(n) = socket.recv(&mut buf) {
                socket.send(&buf[..n]).unwrap();
            }
        }
    });
    (handle, addr)
}

fn sample(seq: u64) -> [u8; MESSAGE_SIZE] {
    let mut m = Message::new(SAMPLE_MAGIC);
    m.seq = seq;
    m.t_measured_ns = monotonic_ns();
    m.t_sent_ns = m.t_measured_ns;
    m.payload[..4].copy_from_slice(&[0.1, 0.2, 0.3, 0.4]);
    let mut bytes = [0u8; MESSAGE_SIZE];
    m.encode(&mut bytes);
    bytes
}

/// One timed round trip (ns) of each kind.
struct Rig {
    plant: UdpSocket,
    far: std::net::SocketAddr,
    handle: thread::JoinHandle<()>,
    state: Arc<AtomicU8>,
    decode: bool,
}

impl Rig {
    fn once(&self, seq: u64, buf: &mut [u8; MESSAGE_SIZE]) -> u64 {
        let bytes = sample(seq);
        let start = monotonic_ns();
        self.plant.send_to(&bytes, self.far).unwrap();
        let n = self.plant.recv(buf).unwrap();
        if self.decode {
            std::hint::black_box(Message::decode(&buf[..n], COMMAND_MAGIC).unwrap());
        }
        monotonic_ns() - start
    }
    fn activate(&self, on: bool) {
        self.state.store(if on { ACTIVE } else { IDLE }, Ordering::Relaxed);
    }
    fn close(self) {
        self.state.store(STOP, Ordering::Relaxed);
        self.handle.join().unwrap();
    }
}

fn rig(host: bool) -> Rig {
    let (plant, url) = pair();
    let state = Arc::new(AtomicU8::new(IDLE));
    let (handle, far) = if host { host_side(url, state.clone()) } else { echo_side(state.clone(), url) };
    Rig { plant, far, handle, state, decode: host }
}

fn main() {
    // `cargo bench` passes --bench; any number given sets the round trips per kind.
    let n: usize = std::env::args().skip(1).find_map(|a| a.parse().ok()).unwrap_or(20_000);
    let (transport, echo) = (rig(true), rig(false));
    let (mut t, mut e) = (Distribution::new(), Distribution::new());
    let mut buf = [0u8; MESSAGE_SIZE];
    // Blocks of 500 alternate between the two, so both see the same machine; only the
    // far end of the block being timed spins.
    for block in 0..n.div_ceil(500) {
        for (rig, d) in [(&transport, &mut t), (&echo, &mut e)] {
            rig.activate(true);
            for i in 0..500 {
                d.record(rig.once((block * 500 + i) as u64, &mut buf));
            }
            rig.activate(false);
        }
    }
    transport.close();
    echo.close();
    println!("round trip of a {MESSAGE_SIZE}-byte message over loopback UDP, {} each (us):", t.count());
    for (name, d) in [("host transport (sample -> command)", &t), ("bare UDP echo", &e)] {
        let us = |q: f64| d.quantile(q) as f64 * 1e-3;
        println!(
            "  {name:36} p50 {:7.2}  p99 {:7.2}  p99.9 {:7.2}  max {:8.2}",
            us(0.5),
            us(0.99),
            us(0.999),
            d.max() as f64 * 1e-3
        );
    }
    let ratio = |q: f64| t.quantile(q) as f64 / e.quantile(q) as f64;
    println!("  ratio transport / echo: p50 {:.2}, p99 {:.2}", ratio(0.5), ratio(0.99));
}
