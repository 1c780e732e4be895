//! A self-contained byte format for saved states: little-endian numbers in a sealed frame
//! (magic, format version, kind, payload length, CRC-32), so a state written by one process can
//! be read by another and a damaged or foreign blob is rejected, never trusted.

use core::fmt;

const MAGIC: [u8; 4] = *b"CRFS";

/// The kinds of saved state, one per producer, all in one place so they stay distinct.
pub mod kind {
    /// FMU states of ContinuumRobot and AftcController (instance values + model state).
    pub const FMU_ROBOT: u16 = 1;
    pub const FMU_CONTROLLER: u16 = 2;
    /// C API handle states.
    pub const CAPI_CONTROLLER: u16 = u16::from_le_bytes(*b"C1");
    pub const CAPI_PLANT: u16 = u16::from_le_bytes(*b"C2");
}
/// Bumped whenever any saved layout changes.
pub const FORMAT_VERSION: u16 = 2;
const HEADER: usize = 4 + 2 + 2 + 8;
const TRAILER: usize = 4;

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SnapshotError {
    TooShort { len: usize },
    BadMagic,
    Version { found: u16, expected: u16 },
    Kind { found: u16, expected: u16 },
    Length { declared: u64, actual: usize },
    Checksum { stored: u32, computed: u32 },
    Truncated { at: usize },
    Trailing { unread: usize },
    Invalid(&'static str),
}

impl fmt::Display for SnapshotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TooShort { len } => write!(f, "state blob too short ({len} bytes)"),
            Self::BadMagic => write!(f, "not a crf state blob (bad magic)"),
            Self::Version { found, expected } => {
                write!(
                    f,
                    "state format version {found}, this library reads {expected}"
                )
            }
            Self::Kind { found, expected } => {
                write!(f, "state is of kind {found}, expected kind {expected}")
            }
            Self::Length { declared, actual } => {
                write!(
                    f,
                    "state declares {declared} payload bytes but holds {actual}"
                )
            }
            Self::Checksum { stored, computed } => {
                write!(
                    f,
                    "state checksum mismatch (stored {stored:08x}, computed {computed:08x})"
                )
            }
            Self::Truncated { at } => write!(f, "state payload ends early at byte {at}"),
            Self::Trailing { unread } => write!(f, "state payload has {unread} unexpected bytes"),
            Self::Invalid(what) => write!(f, "state holds an invalid value: {what}"),
        }
    }
}

impl core::error::Error for SnapshotError {}

/// CRC-32 (IEEE 802.3, reflected 0xEDB88320).
pub fn crc32(data: &[u8]) -> u32 {
    const TABLE: [u32; 256] = {
        let mut t = [0u32; 256];
        let mut i = 0;
        while i < 256 {
            let mut c = i as u32;
            let mut k = 0;
            while k < 8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
                k += 1;
            }
            t[i] = c;
            i += 1;
        }
        t
    };
    let mut c = !0u32;
    for b in data {
        c = TABLE[((c ^ *b as u32) & 0xFF) as usize] ^ (c >> 8);
    }
    !c
}

/// Appends primitive values to a byte buffer.
pub struct Writer {
    buf: Vec<u8>,
}

impl Writer {
    /// Starts a frame of the given kind; `finish` seals it.
    pub fn new(kind: u16) -> Self {
        let mut buf = Vec::with_capacity(1024);
        buf.extend_from_slice(&MAGIC);
        buf.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        buf.extend_from_slice(&kind.to_le_bytes());
        buf.extend_from_slice(&0u64.to_le_bytes());
        Self { buf }
    }

    pub fn f64(&mut self, v: f64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn bool(&mut self, v: bool) {
        self.buf.push(v as u8);
    }
    pub fn f64s(&mut self, v: &[f64]) {
        for x in v {
            self.f64(*x);
        }
    }

    pub fn finish(mut self) -> Vec<u8> {
        let len = (self.buf.len() - HEADER) as u64;
        self.buf[8..16].copy_from_slice(&len.to_le_bytes());
        let crc = crc32(&self.buf);
        self.buf.extend_from_slice(&crc.to_le_bytes());
        self.buf
    }
}

/// Reads primitive values back, bounds-checked.
pub struct Reader<'a> {
    payload: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    /// Checks the frame (magic, version, kind, length, checksum) before anything is read.
    pub fn open(blob: &'a [u8], kind: u16) -> Result<Self, SnapshotError> {
        if blob.len() < HEADER + TRAILER {
            return Err(SnapshotError::TooShort { len: blob.len() });
        }
        if blob[0..4] != MAGIC {
            return Err(SnapshotError::BadMagic);
        }
        let version = u16::from_le_bytes([blob[4], blob[5]]);
        if version != FORMAT_VERSION {
            return Err(SnapshotError::Version {
                found: version,
                expected: FORMAT_VERSION,
            });
        }
        let found = u16::from_le_bytes([blob[6], blob[7]]);
        if found != kind {
            return Err(SnapshotError::Kind {
                found,
                expected: kind,
            });
        }
        let declared = u64::from_le_bytes(blob[8..16].try_into().expect("8 bytes"));
        let actual = blob.len() - HEADER - TRAILER;
        if declared != actual as u64 {
            return Err(SnapshotError::Length { declared, actual });
        }
        let body = blob.len() - TRAILER;
        let stored = u32::from_le_bytes(blob[body..].try_into().expect("4 bytes"));
        let computed = crc32(&blob[..body]);
        if stored != computed {
            return Err(SnapshotError::Checksum { stored, computed });
        }
        Ok(Self {
            payload: &blob[HEADER..body],
            pos: 0,
        })
    }

    fn take<const N: usize>(&mut self) -> Result<[u8; N], SnapshotError> {
        let end = self.pos + N;
        let bytes = self
            .payload
            .get(self.pos..end)
            .ok_or(SnapshotError::Truncated { at: self.pos })?;
        self.pos = end;
        Ok(bytes.try_into().expect("N bytes"))
    }

    pub fn f64(&mut self) -> Result<f64, SnapshotError> {
        Ok(f64::from_le_bytes(self.take::<8>()?))
    }
    pub fn u64(&mut self) -> Result<u64, SnapshotError> {
        Ok(u64::from_le_bytes(self.take::<8>()?))
    }
    pub fn bool(&mut self) -> Result<bool, SnapshotError> {
        match self.take::<1>()?[0] {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(SnapshotError::Invalid("boolean byte other than 0 or 1")),
        }
    }
    pub fn f64s(&mut self, out: &mut [f64]) -> Result<(), SnapshotError> {
        for x in out.iter_mut() {
            *x = self.f64()?;
        }
        Ok(())
    }

    /// Every byte must have been read: a longer payload is a different layout.
    pub fn finish(self) -> Result<(), SnapshotError> {
        match self.payload.len() - self.pos {
            0 => Ok(()),
            unread => Err(SnapshotError::Trailing { unread }),
        }
    }
}

/// Something whose dynamic state can be written and read back in the format above.
pub trait Snapshot {
    fn save(&self, w: &mut Writer);
    fn load(&mut self, r: &mut Reader<'_>) -> Result<(), SnapshotError>;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_are_distinct() {
        use kind::*;
        let all = [FMU_ROBOT, FMU_CONTROLLER, CAPI_CONTROLLER, CAPI_PLANT];
        for (i, a) in all.iter().enumerate() {
            assert!(all[i + 1..].iter().all(|b| a != b));
        }
    }

    #[test]
    fn crc32_check_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn round_trip_and_every_kind_of_damage_is_rejected() {
        let mut w = Writer::new(7);
        w.f64(1.5);
        w.u64(42);
        w.bool(true);
        let blob = w.finish();
        let mut r = Reader::open(&blob, 7).unwrap();
        assert_eq!(r.f64().unwrap(), 1.5);
        assert_eq!(r.u64().unwrap(), 42);
        assert!(r.bool().unwrap());
        r.finish().unwrap();

        assert!(matches!(
            Reader::open(&blob, 8),
            Err(SnapshotError::Kind { .. })
        ));
        assert!(matches!(
            Reader::open(&blob[..10], 7),
            Err(SnapshotError::TooShort { .. })
        ));
        let mut bad = blob.clone();
        bad[20] ^= 1;
        assert!(matches!(
            Reader::open(&bad, 7),
            Err(SnapshotError::Checksum { .. })
        ));
        let mut bad = blob.clone();
        bad[0] = b'X';
        assert_eq!(Reader::open(&bad, 7).err(), Some(SnapshotError::BadMagic));
        let mut longer = blob[..blob.len() - 4].to_vec();
        longer.push(0);
        let crc = crc32(&longer);
        longer.extend_from_slice(&crc.to_le_bytes());
        assert!(matches!(
            Reader::open(&longer, 7),
            Err(SnapshotError::Length { .. })
        ));
        let mut r = Reader::open(&blob, 7).unwrap();
        r.f64().unwrap();
        assert!(matches!(
            r.finish(),
            Err(SnapshotError::Trailing { unread: 9 })
        ));
    }
}
