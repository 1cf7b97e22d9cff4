"""The plant's end of the host's transport: the message layout the Rust host reads
(``crates/host/src/wire.rs``: 240 bytes, little-endian) and the command counts."""

from __future__ import annotations

import numpy as np
import pytest

from regrasp.experiments.realtime_wire import (
    COMMAND_MAGIC,
    END,
    MAX_PAYLOAD_LEN,
    MESSAGE_SIZE,
    SAMPLE_MAGIC,
    Counters,
    Message,
    message_size,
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


def test_the_four_finger_payload_is_longer_and_round_trips_bit_for_bit() -> None:
    payload = np.array([*np.linspace(-1.0, 1.0, MAX_PAYLOAD_LEN - 3), -0.0, np.nan, 5e-324])
    data = Message(COMMAND_MAGIC, 0, 3, 1, 2, 3, 2, payload).encode()
    assert len(data) == message_size(MAX_PAYLOAD_LEN) == 256
    back = Message.decode(data, MAX_PAYLOAD_LEN)
    assert back.payload.tobytes() == payload.tobytes()
    with pytest.raises(ValueError, match="256 bytes"):
        Message.decode(data[:240], MAX_PAYLOAD_LEN)
    with pytest.raises(ValueError, match="240 bytes"):
        Message.decode(data)
