"""The plant's end of the host's transport: the message layout the Rust host reads
(``crates/host/src/wire.rs``: 240 bytes, little-endian) and the command counts."""

from __future__ import annotations

import numpy as np

from regrasp.experiments.realtime_wire import (
    COMMAND_MAGIC,
    END,
    MESSAGE_SIZE,
    SAMPLE_MAGIC,
    Counters,
    Message,
)


def test_layout_is_the_hosts() -> None:
    payload = np.arange(24, dtype=float)
    m = Message(SAMPLE_MAGIC, END, 7, -3, 2**40, 2**40 + 5, 6, payload)
    data = m.encode()
    assert len(data) == MESSAGE_SIZE == 240
    assert data[:4] == b"RGS1"
    assert int.from_bytes(data[8:16], "little") == 7
    assert int.from_bytes(data[16:24], "little", signed=True) == -3
    assert np.frombuffer(data[48:], "<f8").tolist() == payload.tolist()
    back = Message.decode(data)
    assert (back.seq, back.t_loop_ns, back.t_sent_ns, back.ref_seq) == (7, -3, 2**40 + 5, 6)


def test_commands_lost_reordered_and_late_are_counted() -> None:
    c = Counters()
    for seq in [*range(10), *range(30, 40)]:
        assert c.accept(Message(COMMAND_MAGIC, seq=seq, t_sent_ns=0), 10, 1_000_000)
    assert (c.received, c.lost) == (20, 20)
    assert not c.accept(Message(COMMAND_MAGIC, seq=35, t_sent_ns=0), 10, 1_000_000)
    assert (c.out_of_order, c.lost) == (1, 19)
    assert c.accept(Message(COMMAND_MAGIC, seq=40, t_sent_ns=0), 5_000_000, 1_000_000)
    assert c.late == 1
