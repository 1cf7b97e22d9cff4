"""The plant's end of the controller host's transport (``crates/host``): the fixed
240-byte message of a sample and of a command, and the counts of what arrives.

Layout (little-endian), the same for both kinds: ``magic`` u32 (``b"RGS1"`` sample,
``b"RGC1"`` command), ``flags`` u32, ``seq`` u64, ``t_loop_ns`` i64 (the sender's loop
time), ``t_measured_ns`` u64 (CLOCK_MONOTONIC of the measurement; a command repeats its
sample's), ``t_sent_ns`` u64 (CLOCK_MONOTONIC at sending), ``ref_seq`` u64 (a command:
the sample it answers; a sample: the last command applied), ``payload`` 24 x f64 (the
strategy's measurements or command). ``time.monotonic_ns`` is CLOCK_MONOTONIC on Linux,
the host's clock."""

from __future__ import annotations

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
    "PAYLOAD_LEN",
    "SAFE_STOP",
    "SAMPLE_MAGIC",
    "Counters",
    "Message",
    "PlantLink",
]

PAYLOAD_LEN = 24
_FORMAT = struct.Struct(f"<IIQqQQQ{PAYLOAD_LEN}d")
MESSAGE_SIZE = _FORMAT.size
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
        return _FORMAT.pack(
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
    def decode(cls, data: bytes) -> Message:
        if len(data) != MESSAGE_SIZE:
            raise ValueError(f"message size must be {MESSAGE_SIZE} bytes, got {len(data)}")
        magic, flags, seq, t_loop, t_measured, t_sent, ref_seq, *payload = _FORMAT.unpack(data)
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
    address from the host's hello and sends it samples; non-blocking receive of commands."""

    def __init__(self, port: int = 0, *, late_ns: int = 1_000_000) -> None:
        self.socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.socket.bind(("127.0.0.1", port))
        self.late_ns = late_ns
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
                data, sender = self.socket.recvfrom(MESSAGE_SIZE + 1)
                m = Message.decode(data)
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
        ref = self.counters.newest_seq if self.counters.newest_seq is not None else 0
        m = Message(SAMPLE_MAGIC, flags, self.seq, t_loop_ns, t_measured_ns, time.monotonic_ns(), ref, payload)
        self.socket.sendto(m.encode(), self.host)
        self.seq += 1

    def newest_command(self) -> Message | None:
        """The newest in-order command among those waiting (others counted), or None."""
        newest = None
        while True:
            try:
                data = self.socket.recv(MESSAGE_SIZE + 1)
            except BlockingIOError:
                return newest
            arrived = time.monotonic_ns()
            try:
                m = Message.decode(data)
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
