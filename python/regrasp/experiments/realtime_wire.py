"""The plant's end of the controller host's transport (``crates/host``): the fixed
message of a sample and of a command (240 bytes; 256 for the four-finger hand, whose
payload is 26 f64: a link's payload length is its strategy's), and the counts of what
arrives.

Layout (little-endian), the same for both kinds: ``magic`` u32 (``b"RGS1"`` sample,
``b"RGC1"`` command), ``flags`` u32, ``seq`` u64, ``t_loop_ns`` i64 (the sender's loop
time), ``t_measured_ns`` u64 (CLOCK_MONOTONIC of the measurement; a command repeats its
sample's), ``t_sent_ns`` u64 (CLOCK_MONOTONIC at sending), ``ref_seq`` u64 (a command:
the sample it answers; a sample: the last command applied), ``payload`` n x f64 (the
strategy's measurements or command; n = 24 but for the four-finger hand's 26). ``time.monotonic_ns`` is CLOCK_MONOTONIC on Linux,
the host's clock."""

from __future__ import annotations

import functools
import socket
import struct
import time
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

__all__ = [
    "COMMAND_MAGIC",
    "END",
    "HELLO",
    "MESSAGE_SIZE",
    "MAX_PAYLOAD_LEN",
    "PAYLOAD_LEN",
    "SAFE_STOP",
    "SAMPLE_MAGIC",
    "Counters",
    "Message",
    "PlantLink",
    "message_size",
]

#: The default payload (f64) and the longest a strategy may declare (the host's ``wire.rs``).
PAYLOAD_LEN, MAX_PAYLOAD_LEN = 24, 26
_HEADER = struct.Struct("<IIQqQQQ")


@functools.cache
def _format(payload_len: int) -> struct.Struct:
    if not 0 <= payload_len <= MAX_PAYLOAD_LEN:
        raise ValueError(f"payload_len must be in [0, {MAX_PAYLOAD_LEN}], got {payload_len}")
    return struct.Struct(f"<IIQqQQQ{payload_len}d")


def message_size(payload_len: int = PAYLOAD_LEN) -> int:
    """Bytes of a message of ``payload_len`` f64."""
    return _format(payload_len).size


MESSAGE_SIZE = message_size(PAYLOAD_LEN)
SAMPLE_MAGIC = int.from_bytes(b"RGS1", "little")
COMMAND_MAGIC = int.from_bytes(b"RGC1", "little")
#: Sample flag: the trial is over. Command flags: the host says hello; its safe stop.
END, HELLO, SAFE_STOP = 1, 1 << 1, 1 << 2


@dataclass
class Message:
    magic: int
    flags: int = 0
    seq: int = 0
    t_loop_ns: int = 0
    t_measured_ns: int = 0
    t_sent_ns: int = 0
    ref_seq: int = 0
    payload: npt.NDArray[np.float64] = field(default_factory=lambda: np.zeros(PAYLOAD_LEN))

    def encode(self) -> bytes:
        """The message, its payload's length as it is (24, or the strategy's)."""
        return _format(len(self.payload)).pack(
            self.magic,
            self.flags,
            self.seq,
            self.t_loop_ns,
            self.t_measured_ns,
            self.t_sent_ns,
            self.ref_seq,
            *self.payload.tolist(),
        )

    @classmethod
    def decode(cls, data: bytes, payload_len: int = PAYLOAD_LEN) -> Message:
        size = message_size(payload_len)
        if len(data) != size:
            raise ValueError(f"message size must be {size} bytes, got {len(data)}")
        magic, flags, seq, t_loop, t_measured, t_sent, ref_seq, *payload = _format(payload_len).unpack(data)
        return cls(magic, flags, seq, t_loop, t_measured, t_sent, ref_seq, np.array(payload))


@dataclass
class Counters:
    """What the plant saw of the commands coming in (as the host counts samples)."""

    received: int = 0
    lost: int = 0
    out_of_order: int = 0
    duplicates: int = 0
    late: int = 0
    malformed: int = 0
    max_transit_ns: int = 0
    newest_seq: int | None = None

    def accept(self, m: Message, arrived_ns: int, late_ns: int) -> bool:
        """Counts ``m``; True when it is the newest command so far."""
        self.received += 1
        transit = arrived_ns - m.t_sent_ns
        self.max_transit_ns = max(self.max_transit_ns, transit)
        self.late += transit > late_ns
        if self.newest_seq is not None and m.seq == self.newest_seq:
            self.duplicates += 1
            return False
        if self.newest_seq is not None and m.seq < self.newest_seq:
            self.out_of_order += 1
            self.lost = max(0, self.lost - 1)
            return False
        if self.newest_seq is not None:
            self.lost += m.seq - self.newest_seq - 1
        self.newest_seq = m.seq
        return True


class PlantLink:
    """The plant's UDP socket: bound on ``port`` (0: any free one), it learns the host's
    address from the host's hello and sends it samples; non-blocking receive of commands.
    Messages carry ``payload_len`` f64 both ways (the strategy's)."""

    def __init__(self, port: int = 0, *, late_ns: int = 1_000_000, payload_len: int = PAYLOAD_LEN) -> None:
        self.socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.socket.bind(("127.0.0.1", port))
        self.late_ns = late_ns
        self.payload_len = payload_len
        self.size = message_size(payload_len)
        self.host: tuple[str, int] | None = None
        self.counters = Counters()
        self.safe_stop_seen = False
        self.seq = 0

    @property
    def port(self) -> int:
        return int(self.socket.getsockname()[1])

    def wait_for_host(self, timeout_s: float) -> None:
        """Blocks until the host's hello (its address); raises TimeoutError after ``timeout_s``."""
        self.socket.settimeout(timeout_s)
        try:
            while self.host is None:
                data, sender = self.socket.recvfrom(self.size + 1)
                m = Message.decode(data, self.payload_len)
                if m.magic == COMMAND_MAGIC and m.flags & HELLO:
                    self.host = sender
        except TimeoutError:
            raise TimeoutError(f"no hello from the controller host within {timeout_s} s") from None
        finally:
            if self.host is not None:
                self.socket.setblocking(False)

    def publish(self, t_loop_ns: int, t_measured_ns: int, payload: npt.NDArray[np.float64], flags: int = 0) -> None:
        """Sends sample ``seq`` (counted from 0) of plant time ``t_loop_ns``."""
        if self.host is None:
            raise RuntimeError("publish before the host said hello")
        if len(payload) != self.payload_len:
            raise ValueError(f"payload must hold {self.payload_len} values on this link, got {len(payload)}")
        ref = self.counters.newest_seq if self.counters.newest_seq is not None else 0
        m = Message(SAMPLE_MAGIC, flags, self.seq, t_loop_ns, t_measured_ns, time.monotonic_ns(), ref, payload)
        self.socket.sendto(m.encode(), self.host)
        self.seq += 1

    def newest_command(self) -> Message | None:
        """The newest in-order command among those waiting (others counted), or None."""
        newest = None
        while True:
            try:
                data = self.socket.recv(self.size + 1)
            except BlockingIOError:
                return newest
            arrived = time.monotonic_ns()
            try:
                m = Message.decode(data, self.payload_len)
            except ValueError:
                self.counters.malformed += 1
                continue
            if m.magic != COMMAND_MAGIC or m.flags & HELLO:
                continue  # a hello repeated before the first sample reached the host
            self.safe_stop_seen |= bool(m.flags & SAFE_STOP)
            if self.counters.accept(m, arrived, self.late_ns):
                newest = m

    def close(self) -> None:
        self.socket.close()
