//! The fixed binary message of the transport: one layout for a plant's sample and a
//! controller's command, as robot drivers use (libfranka's `RobotState`/`RobotCommand`,
//! UR's RTDE): a header with a sequence number and timestamps, then a fixed payload of
//! f64 whose meaning each strategy's codec defines. Little-endian, 240 bytes (24 f64 of
//! payload) for every strategy but the four-finger hand, whose 13 encoders and 4 x 3
//! F/T channels (25 values) and 13 torques with its 12 grasping parameters (26) do not
//! fit: its messages carry 26 f64, 256 bytes (the payload's length is the strategy's
//! [`Codec::PAYLOAD_LEN`](crate::Codec::PAYLOAD_LEN), fixed for a link; a datagram of
//! another size is malformed).
//!
//! | offset | field           | sample                                | command                            |
//! |--------|-----------------|---------------------------------------|------------------------------------|
//! | 0      | `magic` u32     | `SAMPLE_MAGIC`                        | `COMMAND_MAGIC`                    |
//! | 4      | `flags` u32     | [`flags::END`]                        | [`flags::HELLO`], [`flags::SAFE_STOP`] |
//! | 8      | `seq` u64       | the plant's count of samples          | the host's count of commands       |
//! | 16     | `t_loop_ns` i64 | plant loop time of the measurement    | host loop time of the tick         |
//! | 24     | `t_measured_ns` u64 | CLOCK_MONOTONIC of the measurement | that of the sample it answers     |
//! | 32     | `t_sent_ns` u64 | CLOCK_MONOTONIC when sent             | CLOCK_MONOTONIC when sent          |
//! | 40     | `ref_seq` u64   | seq of the last command applied       | seq of the sample it answers       |
//! | 48     | `payload` [f64; n] | the strategy's measurements        | the strategy's command             |

/// Size of a message of the default payload (bytes).
pub const MESSAGE_SIZE: usize = message_size(PAYLOAD_LEN);
/// f64 values in the default payload (every strategy's but the four-finger hand's).
pub const PAYLOAD_LEN: usize = 24;
/// The longest payload a strategy may declare (the four-finger hand's).
pub const MAX_PAYLOAD_LEN: usize = 26;
/// Size of the longest message (bytes): the link's buffers.
pub const MAX_MESSAGE_SIZE: usize = message_size(MAX_PAYLOAD_LEN);
const HEADER_SIZE: usize = 48;

/// Size of a message of `payload_len` f64 (bytes).
pub const fn message_size(payload_len: usize) -> usize {
    HEADER_SIZE + payload_len * 8
}

/// "RGS1": a plant's sample.
pub const SAMPLE_MAGIC: u32 = u32::from_le_bytes(*b"RGS1");
/// "RGC1": a controller's command.
pub const COMMAND_MAGIC: u32 = u32::from_le_bytes(*b"RGC1");

/// Bits of [`Message::flags`].
pub mod flags {
    /// Sample: the plant's trial is over (the host finishes its loop).
    pub const END: u32 = 1;
    /// Command: the host is ready and waits for the first sample (payload unused).
    pub const HELLO: u32 = 1 << 1;
    /// Command: the host's loop made a safe stop; the drives are to bring the robot to rest.
    pub const SAFE_STOP: u32 = 1 << 2;
}

/// One message, decoded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Message {
    pub magic: u32,
    pub flags: u32,
    pub seq: u64,
    pub t_loop_ns: i64,
    pub t_measured_ns: u64,
    pub t_sent_ns: u64,
    pub ref_seq: u64,
    /// Room for the longest payload; a link sends and reads its own length of it.
    pub payload: [f64; MAX_PAYLOAD_LEN],
}

/// Why bytes are not a message.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum WireError {
    #[error("message size must be {expected} bytes, got {got}")]
    Size { expected: usize, got: usize },
    #[error("payload length must be at most {MAX_PAYLOAD_LEN} f64, got {0}")]
    PayloadLength(usize),
    #[error("message magic must be {expected:#010x}, got {got:#010x}")]
    Magic { expected: u32, got: u32 },
}

impl Message {
    /// An empty message of kind `magic`.
    pub const fn new(magic: u32) -> Self {
        Self {
            magic,
            flags: 0,
            seq: 0,
            t_loop_ns: 0,
            t_measured_ns: 0,
            t_sent_ns: 0,
            ref_seq: 0,
            payload: [0.0; MAX_PAYLOAD_LEN],
        }
    }

    /// Writes the message into `out` (no allocation), with the default payload length.
    pub fn encode(&self, out: &mut [u8; MESSAGE_SIZE]) {
        self.encode_sized(PAYLOAD_LEN, out);
    }

    /// Writes the header and the first `payload_len` payload values into `out`, which is
    /// [`message_size`]`(payload_len)` bytes long (no allocation).
    pub fn encode_sized(&self, payload_len: usize, out: &mut [u8]) {
        out[0..4].copy_from_slice(&self.magic.to_le_bytes());
        out[4..8].copy_from_slice(&self.flags.to_le_bytes());
        out[8..16].copy_from_slice(&self.seq.to_le_bytes());
        out[16..24].copy_from_slice(&self.t_loop_ns.to_le_bytes());
        out[24..32].copy_from_slice(&self.t_measured_ns.to_le_bytes());
        out[32..40].copy_from_slice(&self.t_sent_ns.to_le_bytes());
        out[40..48].copy_from_slice(&self.ref_seq.to_le_bytes());
        for (i, v) in self.payload.iter().take(payload_len).enumerate() {
            let at = HEADER_SIZE + 8 * i;
            out[at..at + 8].copy_from_slice(&v.to_le_bytes());
        }
    }

    /// Reads a message of kind `magic` and the default payload from `bytes`.
    pub fn decode(bytes: &[u8], magic: u32) -> Result<Self, WireError> {
        Self::decode_sized(bytes, magic, PAYLOAD_LEN)
    }

    /// Reads a message of kind `magic` from `bytes`, exactly
    /// [`message_size`]`(payload_len)` of them (the rest of the payload is zero).
    pub fn decode_sized(bytes: &[u8], magic: u32, payload_len: usize) -> Result<Self, WireError> {
        if payload_len > MAX_PAYLOAD_LEN {
            return Err(WireError::PayloadLength(payload_len));
        }
        let expected = message_size(payload_len);
        if bytes.len() != expected {
            return Err(WireError::Size { expected, got: bytes.len() });
        }
        let word = |at: usize| u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap_or([0; 8]));
        let got = u32::from_le_bytes(bytes[0..4].try_into().unwrap_or([0; 4]));
        if got != magic {
            return Err(WireError::Magic { expected: magic, got });
        }
        let mut payload = [0.0; MAX_PAYLOAD_LEN];
        for (i, v) in payload.iter_mut().take(payload_len).enumerate() {
            *v = f64::from_bits(word(HEADER_SIZE + 8 * i));
        }
        Ok(Self {
            magic,
            flags: u32::from_le_bytes(bytes[4..8].try_into().unwrap_or([0; 4])),
            seq: word(8),
            t_loop_ns: word(16) as i64,
            t_measured_ns: word(24),
            t_sent_ns: word(32),
            ref_seq: word(40),
            payload,
        })
    }

    pub fn has(&self, flag: u32) -> bool {
        self.flags & flag != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_every_field() {
        let mut m = Message::new(SAMPLE_MAGIC);
        m.flags = flags::END;
        m.seq = 7;
        m.t_loop_ns = -3;
        m.t_measured_ns = 1 << 40;
        m.t_sent_ns = (1 << 40) + 5;
        m.ref_seq = 6;
        m.payload[0] = 1.5;
        m.payload[PAYLOAD_LEN - 1] = f64::NAN;
        let mut bytes = [0u8; MESSAGE_SIZE];
        m.encode(&mut bytes);
        let back = Message::decode(&bytes, SAMPLE_MAGIC).unwrap();
        assert_eq!(back.seq, 7);
        assert_eq!(back.t_loop_ns, -3);
        assert_eq!(back.t_sent_ns, (1 << 40) + 5);
        assert_eq!(back.payload[0], 1.5);
        assert!(back.payload[PAYLOAD_LEN - 1].is_nan());
        assert!(back.has(flags::END) && !back.has(flags::HELLO));
    }

    #[test]
    fn wrong_size_and_kind_are_refused() {
        let mut bytes = [0u8; MESSAGE_SIZE];
        Message::new(COMMAND_MAGIC).encode(&mut bytes);
        assert_eq!(Message::decode(&bytes[..10], COMMAND_MAGIC), Err(WireError::Size { expected: 240, got: 10 }));
        assert!(matches!(Message::decode(&bytes, SAMPLE_MAGIC), Err(WireError::Magic { .. })));
        assert!(matches!(Message::decode_sized(&bytes, COMMAND_MAGIC, MAX_PAYLOAD_LEN), Err(WireError::Size { .. })));
    }

    #[test]
    fn a_longer_payload_round_trips_and_the_default_size_is_240_bytes() {
        assert_eq!((MESSAGE_SIZE, MAX_MESSAGE_SIZE), (240, 256));
        let mut m = Message::new(COMMAND_MAGIC);
        for (i, v) in m.payload.iter_mut().enumerate() {
            *v = i as f64 + 0.5;
        }
        let mut bytes = [0u8; MAX_MESSAGE_SIZE];
        m.encode_sized(MAX_PAYLOAD_LEN, &mut bytes);
        assert_eq!(Message::decode_sized(&bytes, COMMAND_MAGIC, MAX_PAYLOAD_LEN).unwrap(), m);
        // The default length reads the first 24 values only.
        let short = Message::decode_sized(&bytes[..MESSAGE_SIZE], COMMAND_MAGIC, PAYLOAD_LEN).unwrap();
        assert_eq!(short.payload[23], 23.5);
        assert_eq!(short.payload[24], 0.0);
    }
}
