//! The frames of the PIL link (examples/embedded/c/pil_protocol.h): magic, type, payload
//! length (u16), sequence number (u32), payload, CRC-32 of all that (u32), little-endian.

use crf::snapshot::crc32;

pub const MAGIC: u8 = 0xC5;
pub const HEADER: usize = 8;
pub const MAX_PAYLOAD: usize = 2048;
pub const VERSION: u32 = 1;

pub const START: u8 = 0x01;
pub const SAMPLE: u8 = 0x02;
pub const END: u8 = 0x03;
pub const HELLO: u8 = 0x81;
pub const READY: u8 = 0x82;
pub const OUTPUT: u8 = 0x83;
pub const DONE: u8 = 0x84;
pub const ERROR: u8 = 0xEE;
pub const FAULT: u8 = 0xEF;

/// The firmware's error codes (`PIL_ERR_*`).
pub fn error_name(code: u32) -> &'static str {
    match code {
        1 => "bad magic",
        2 => "bad length",
        3 => "CRC mismatch (corrupted frame)",
        4 => "sequence gap (missing frame)",
        5 => "unexpected frame type",
        6 => "parameter struct size mismatch",
        7 => "controller error",
        _ => "unknown error",
    }
}

pub fn encode(kind: u8, seq: u32, payload: &[u8]) -> Vec<u8> {
    assert!(
        payload.len() <= MAX_PAYLOAD,
        "payload longer than the firmware's buffer"
    );
    let mut f = Vec::with_capacity(HEADER + payload.len() + 4);
    f.push(MAGIC);
    f.push(kind);
    f.extend_from_slice(&(payload.len() as u16).to_le_bytes());
    f.extend_from_slice(&seq.to_le_bytes());
    f.extend_from_slice(payload);
    let crc = crc32(&f);
    f.extend_from_slice(&crc.to_le_bytes());
    f
}

#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub kind: u8,
    pub seq: u32,
    pub payload: Vec<u8>,
}

/// Why a received frame was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum Damage {
    Magic(u8),
    Length(usize),
    Crc { computed: u32, received: u32 },
}

impl std::fmt::Display for Damage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Damage::Magic(b) => write!(f, "reply starts with 0x{b:02x}, not the magic byte"),
            Damage::Length(n) => write!(f, "reply payload of {n} bytes exceeds {MAX_PAYLOAD}"),
            Damage::Crc { computed, received } => write!(
                f,
                "reply CRC-32 mismatch (computed 0x{computed:08x}, received 0x{received:08x}): corrupted reply"
            ),
        }
    }
}

/// Payload length from a complete header, or why the header is refused.
pub fn payload_len(header: &[u8; HEADER]) -> Result<usize, Damage> {
    if header[0] != MAGIC {
        return Err(Damage::Magic(header[0]));
    }
    let len = u16::from_le_bytes([header[2], header[3]]) as usize;
    if len > MAX_PAYLOAD {
        return Err(Damage::Length(len));
    }
    Ok(len)
}

/// Checks and splits a whole frame (header, payload, CRC).
pub fn decode(bytes: &[u8]) -> Result<Frame, Damage> {
    let header: &[u8; HEADER] = bytes[..HEADER].try_into().expect("header length");
    let len = payload_len(header)?;
    let body = &bytes[..HEADER + len];
    let received = u32::from_le_bytes(bytes[HEADER + len..HEADER + len + 4].try_into().unwrap());
    let computed = crc32(body);
    if computed != received {
        return Err(Damage::Crc { computed, received });
    }
    Ok(Frame {
        kind: bytes[1],
        seq: u32::from_le_bytes(bytes[4..8].try_into().unwrap()),
        payload: bytes[HEADER..HEADER + len].to_vec(),
    })
}

pub fn u32_at(p: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(p[at..at + 4].try_into().unwrap())
}

pub fn f64_at(p: &[u8], at: usize) -> f64 {
    f64::from_le_bytes(p[at..at + 8].try_into().unwrap())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_round_trips_and_any_flipped_byte_is_refused() {
        let f = encode(SAMPLE, 7, &[1, 2, 3, 4, 5]);
        assert_eq!(
            decode(&f),
            Ok(Frame {
                kind: SAMPLE,
                seq: 7,
                payload: vec![1, 2, 3, 4, 5]
            })
        );
        for i in 0..f.len() {
            if i == 2 || i == 3 {
                continue; // the length: a reader waits for more bytes, covered by the timeout
            }
            let mut g = f.clone();
            g[i] ^= 0x10;
            assert!(decode(&g).is_err(), "flipped byte {i} accepted");
        }
    }
}
