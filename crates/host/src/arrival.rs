//! When a datagram reached the socket, from the kernel's receive timestamp
//! (`SIOCGSTAMPNS`, CLOCK_REALTIME), on CLOCK_MONOTONIC: so a message's transit is its
//! network time, not how long it waited for the reader's next tick.

use std::os::fd::AsRawFd;

use regrasp_rtloop::monotonic_ns;

/// `SIOCGSTAMPNS` of 64-bit Linux (`SIOCGSTAMPNS_OLD`, a 16-byte timespec).
const SIOCGSTAMPNS: libc::c_ulong = 0x8907;

fn realtime_ns() -> u64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `ts` is a valid, writable timespec; CLOCK_REALTIME always exists.
    unsafe { libc::clock_gettime(libc::CLOCK_REALTIME, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// Has the kernel timestamp every datagram `socket` receives from now on: the first
/// `SIOCGSTAMPNS` turns stamping on (and fails, nothing having been stamped yet).
/// (`SO_TIMESTAMPNS` would give the stamp only to `recvmsg`'s control messages.)
pub fn enable(socket: &impl AsRawFd) {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: the fd is a live UDP socket; SIOCGSTAMPNS writes one timespec into `ts`.
    let _ = unsafe { libc::ioctl(socket.as_raw_fd(), SIOCGSTAMPNS as _, &mut ts) };
}

/// The arrival of the last datagram read from `socket` on CLOCK_MONOTONIC; now, where
/// the kernel gives no timestamp (the first datagrams after [`enable`]: the kernel turns
/// stamping on a moment later).
pub fn last_arrival_ns(socket: &impl AsRawFd) -> u64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: the fd is a live UDP socket; SIOCGSTAMPNS writes one timespec into `ts`.
    let rc = unsafe { libc::ioctl(socket.as_raw_fd(), SIOCGSTAMPNS as _, &mut ts) };
    let (mono, real) = (monotonic_ns(), realtime_ns());
    if rc != 0 {
        return mono;
    }
    let stamp = ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64;
    // CLOCK_REALTIME - CLOCK_MONOTONIC now maps the stamp (an arrival in the past).
    mono.saturating_sub(real.saturating_sub(stamp)).min(mono)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::net::UdpSocket;

    /// Sends a datagram, reads it 20 ms later: (sent, arrival, read).
    fn send_then_read_late() -> (u64, u64, u64) {
        let rx = UdpSocket::bind("127.0.0.1:0").unwrap();
        let tx = UdpSocket::bind("127.0.0.1:0").unwrap();
        enable(&rx);
        let sent = monotonic_ns();
        tx.send_to(&[1, 2, 3], rx.local_addr().unwrap()).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(20));
        let mut buf = [0u8; 8];
        rx.recv(&mut buf).unwrap();
        let read = monotonic_ns();
        (sent, last_arrival_ns(&rx), read)
    }

    #[test]
    fn the_arrival_is_when_the_datagram_came_not_when_it_was_read() {
        // A loaded machine may defer the kernel's receive work (and its stamp) past the
        // sleep, and the kernel turns stamping on a moment after it is asked to (the
        // first datagrams may come unstamped: their arrival is then the read); one attempt
        // in three with the stamp well before the read is the check
        // (a reader's clock instead of the kernel's would fail all three).
        let attempts: Vec<_> = (0..3).map(|_| send_then_read_late()).collect();
        assert!(
            attempts.iter().all(|&(sent, arrived, read)| sent <= arrived + 100_000 && arrived <= read + 1_000_000),
            "{attempts:?}"
        );
        assert!(attempts.iter().any(|&(_, arrived, read)| arrived + 15_000_000 < read), "{attempts:?}");
    }
}
