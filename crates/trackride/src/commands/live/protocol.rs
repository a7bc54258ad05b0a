//! The packets `trackride live` sends to the motion platform, byte by byte (docs/live.md).
//!
//! Wire formats:
//! - `trackride`: a fixed 76-byte little-endian binary packet ending in a CRC-32 (IEEE) of all the
//!   bytes before it;
//! - `text`: one ASCII line `seq,t,surge,sway,heave,roll,pitch,yaw\n`;
//! - `moog`: the 32-byte big-endian motion command of the Moog 6DOF2000E-class Ethernet interface
//!   ([`moog`]), with DOF mode and engage before the first pose and park after the last;
//! - `flypt`: a text line laid out by the user (`--axis-format`), each axis an integer of a given
//!   bit range, as FlyPT Mover and SimTools send to their motion controllers ([`AxisLayout`]).
//!
//! `trackride` and `text` carry the sequence number first (after the header), so a receiver can
//! tell a lost or a reordered packet: in normal operation consecutive packets differ by exactly
//! one.

use std::fmt::Write as _;

/// First four bytes of every platform packet.
pub const MAGIC: [u8; 4] = *b"TRKR";
/// Version of the binary layout below; bumped on any change a receiver would notice.
pub const VERSION: u16 = 1;
/// Total size of a binary packet, bytes.
pub const PACKET_LEN: usize = 76;

/// Bits of the `status` word.
pub mod status {
    /// The safety limiter changed the cueing's pose this step (workspace, velocity or acceleration).
    pub const LIMITED: u32 = 1 << 0;
    /// No valid control packet within the watchdog time: vehicle braking, platform easing to neutral.
    pub const WATCHDOG: u32 = 1 << 1;
    /// Shutting down (signal or end of `--duration`): platform easing to neutral.
    pub const PARKING: u32 = 1 << 2;
    /// The final packet: the platform is at neutral and no more packets follow.
    pub const PARKED: u32 = 1 << 3;
    /// Start-up ramp from neutral in progress.
    pub const RAMP: u32 = 1 << 4;
    /// The step before this packet overran its period.
    pub const OVERRUN: u32 = 1 << 5;
}

/// One platform command, as it goes on the wire.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformPacket {
    pub sequence: u32,
    /// Simulation time, s.
    pub time: f64,
    /// surge, sway, heave (m); roll, pitch, yaw (rad, Z-Y-X).
    pub pose: [f32; 6],
    /// Leg lengths, joint to joint, m.
    pub legs: [f32; 6],
    /// [`status`] bits.
    pub status: u32,
}

/// Why a received platform packet was rejected (receivers and tests).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DecodeError {
    Length(usize),
    Magic,
    Version(u16),
    Crc,
}

impl PlatformPacket {
    /// Writes the binary packet into `out`.
    pub fn encode(&self, out: &mut [u8; PACKET_LEN]) {
        out[0..4].copy_from_slice(&MAGIC);
        out[4..6].copy_from_slice(&VERSION.to_le_bytes());
        out[6..8].copy_from_slice(&(PACKET_LEN as u16).to_le_bytes());
        out[8..12].copy_from_slice(&self.sequence.to_le_bytes());
        out[12..20].copy_from_slice(&self.time.to_le_bytes());
        for (i, v) in self.pose.iter().chain(self.legs.iter()).enumerate() {
            let at = 20 + 4 * i;
            out[at..at + 4].copy_from_slice(&v.to_le_bytes());
        }
        out[68..72].copy_from_slice(&self.status.to_le_bytes());
        let crc = crc32fast::hash(&out[..72]);
        out[72..76].copy_from_slice(&crc.to_le_bytes());
    }

    /// Parses and checks a binary packet (length, magic, version, CRC).
    pub fn decode(bytes: &[u8]) -> Result<Self, DecodeError> {
        if bytes.len() != PACKET_LEN {
            return Err(DecodeError::Length(bytes.len()));
        }
        if bytes[0..4] != MAGIC {
            return Err(DecodeError::Magic);
        }
        let version = u16::from_le_bytes([bytes[4], bytes[5]]);
        if version != VERSION || u16::from_le_bytes([bytes[6], bytes[7]]) as usize != PACKET_LEN {
            return Err(DecodeError::Version(version));
        }
        let crc = u32::from_le_bytes(bytes[72..76].try_into().unwrap());
        if crc32fast::hash(&bytes[..72]) != crc {
            return Err(DecodeError::Crc);
        }
        let f32_at = |at: usize| f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
        Ok(Self {
            sequence: u32::from_le_bytes(bytes[8..12].try_into().unwrap()),
            time: f64::from_le_bytes(bytes[12..20].try_into().unwrap()),
            pose: std::array::from_fn(|i| f32_at(20 + 4 * i)),
            legs: std::array::from_fn(|i| f32_at(44 + 4 * i)),
            status: u32::from_le_bytes(bytes[68..72].try_into().unwrap()),
        })
    }

    /// Writes the text line (`seq,t,surge,sway,heave,roll,pitch,yaw\n`) into `out`, reusing its buffer.
    pub fn encode_text(&self, out: &mut String) {
        out.clear();
        // Writing into a String cannot fail.
        let _ = write!(out, "{},{:.6}", self.sequence, self.time);
        for v in self.pose {
            let _ = write!(out, ",{v:.6}");
        }
        out.push('\n');
    }
}

/// The wire format chosen with `--format`.
#[derive(Debug, Clone, PartialEq)]
pub enum Format {
    Binary,
    Text,
    Moog,
    Flypt(AxisLayout),
}

/// The Moog 6DOF2000E-class motion command (docs/live.md, "Moog"): 32 bytes, big-endian, a u32
/// motion command word, six f32 in the interface's DOF order, a u32 of zero.
pub mod moog {
    /// Bytes of one command.
    pub const LEN: usize = 32;
    /// Motion command words.
    pub const NEW_POSITION: u32 = 130;
    pub const DOF_MODE: u32 = 170;
    pub const ENGAGE: u32 = 180;
    pub const PARK: u32 = 210;

    /// The interface's DOF values (roll, pitch, heave, surge, yaw, lateral; rad and m, in the
    /// motion base's x forward, y right, z down frame) of a trackride pose (surge, sway, heave,
    /// roll, pitch, yaw in x forward, y left, z up).
    pub fn dofs(pose: &[f32; 6]) -> [f32; 6] {
        let [surge, sway, heave, roll, pitch, yaw] = *pose;
        [roll, -pitch, -heave, surge, -yaw, -sway]
    }

    /// The trackride pose of the interface's DOF values (the inverse of [`dofs`]).
    pub fn pose(dofs: &[f32; 6]) -> [f32; 6] {
        let [roll, pitch, heave, surge, yaw, lateral] = *dofs;
        [surge, -lateral, -heave, roll, -pitch, -yaw]
    }

    /// One command: `word` with the DOF values of `pose`.
    pub fn encode(word: u32, pose: &[f32; 6], out: &mut [u8; LEN]) {
        out[0..4].copy_from_slice(&word.to_be_bytes());
        for (i, v) in dofs(pose).iter().enumerate() {
            out[4 + 4 * i..8 + 4 * i].copy_from_slice(&v.to_be_bytes());
        }
        out[28..32].copy_from_slice(&0u32.to_be_bytes());
    }

    /// The command word and the trackride pose of a command (receivers and tests).
    pub fn decode(bytes: &[u8]) -> Option<(u32, [f32; 6])> {
        if bytes.len() != LEN {
            return None;
        }
        let word = u32::from_be_bytes(bytes[0..4].try_into().ok()?);
        let dofs: [f32; 6] =
            std::array::from_fn(|i| f32::from_be_bytes(bytes[4 + 4 * i..8 + 4 * i].try_into().unwrap()));
        Some((word, pose(&dofs)))
    }
}

/// Names of the pose axes in `--axis-format` placeholders, in pose order.
pub const AXIS_NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

#[derive(Debug, Clone, PartialEq)]
enum Piece {
    Text(String),
    Axis(usize),
    Sequence,
}

/// A FlyPT Mover / SimTools style text layout: literal text with `{surge}` .. `{yaw}` (and
/// `{seq}`) placeholders, `\n`, `\r`, `\t`, `\\` escapes and `{{`, `}}` for braces. Each axis goes
/// out as the integer `round((x / limit + 1) / 2 · (2^bits − 1))`, clamped to 0 ..= 2^bits − 1:
/// neutral at mid-range, ±limit at the ends, with `limit` the larger excursion magnitude of the
/// axis.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisLayout {
    pieces: Vec<Piece>,
    bits: u32,
    /// m or rad, per axis.
    limit: [f64; 6],
}

impl AxisLayout {
    /// Parses `text`; the error says what is wrong (the CLI names the flag).
    pub fn parse(text: &str, bits: u32, limit: [f64; 6]) -> Result<Self, String> {
        if !(1..=32).contains(&bits) {
            return Err(format!("{bits} bits is outside 1..32"));
        }
        if let Some(l) = limit.iter().find(|l| !(l.is_finite() && **l > 0.0)) {
            return Err(format!("axis limit {l} is not positive"));
        }
        let mut pieces = Vec::new();
        let mut literal = String::new();
        let mut chars = text.chars().peekable();
        while let Some(c) = chars.next() {
            match c {
                '\\' => match chars.next() {
                    Some('n') => literal.push('\n'),
                    Some('r') => literal.push('\r'),
                    Some('t') => literal.push('\t'),
                    Some('\\') => literal.push('\\'),
                    other => {
                        return Err(format!(
                            "unknown escape '\\{}'",
                            other.map(String::from).unwrap_or_default()
                        ))
                    }
                },
                '{' if chars.peek() == Some(&'{') => {
                    chars.next();
                    literal.push('{');
                }
                '}' if chars.peek() == Some(&'}') => {
                    chars.next();
                    literal.push('}');
                }
                '{' => {
                    let name: String = chars.by_ref().take_while(|c| *c != '}').collect();
                    let piece = if name == "seq" {
                        Piece::Sequence
                    } else if let Some(i) = AXIS_NAMES.iter().position(|n| *n == name) {
                        Piece::Axis(i)
                    } else {
                        return Err(format!(
                            "unknown placeholder '{{{name}}}' (use {{surge}}, {{sway}}, {{heave}}, {{roll}}, {{pitch}}, {{yaw}}, {{seq}})"
                        ));
                    };
                    if !literal.is_empty() {
                        pieces.push(Piece::Text(std::mem::take(&mut literal)));
                    }
                    pieces.push(piece);
                }
                '}' => return Err("a lone '}' (write '}}' for a brace)".to_string()),
                c => literal.push(c),
            }
        }
        if !literal.is_empty() {
            pieces.push(Piece::Text(literal));
        }
        if !pieces.iter().any(|p| matches!(p, Piece::Axis(_))) {
            return Err("no axis placeholder such as {surge}".to_string());
        }
        Ok(Self { pieces, bits, limit })
    }

    /// Largest integer of the range.
    pub fn max_value(&self) -> u64 {
        (1u64 << self.bits) - 1
    }

    /// The integer of axis `i` at `x` (m or rad).
    pub fn to_integer(&self, i: usize, x: f64) -> u64 {
        let max = self.max_value() as f64;
        ((x / self.limit[i] + 1.0) / 2.0 * max).round().clamp(0.0, max) as u64
    }

    /// The axis value (m or rad) an integer stands for.
    pub fn to_value(&self, i: usize, n: u64) -> f64 {
        (n as f64 / self.max_value() as f64 * 2.0 - 1.0) * self.limit[i]
    }

    /// m or rad: the step between neighbouring integers of axis `i`.
    pub fn resolution(&self, i: usize) -> f64 {
        2.0 * self.limit[i] / self.max_value() as f64
    }

    /// Writes the line of `packet` into `out`.
    pub fn encode(&self, packet: &PlatformPacket, out: &mut String) {
        out.clear();
        for piece in &self.pieces {
            match piece {
                Piece::Text(t) => out.push_str(t),
                Piece::Axis(i) => {
                    let _ = write!(out, "{}", self.to_integer(*i, f64::from(packet.pose[*i])));
                }
                Piece::Sequence => {
                    let _ = write!(out, "{}", packet.sequence);
                }
            }
        }
    }
}

/// Turns packets into the bytes of the chosen format, with the commands some platforms need
/// before the first pose and after the last.
#[derive(Debug, Clone)]
pub struct Encoder {
    format: Format,
    text: String,
    bytes: Vec<u8>,
}

impl Encoder {
    pub fn new(format: Format) -> Self {
        Self { format, text: String::with_capacity(128), bytes: Vec::with_capacity(PACKET_LEN) }
    }

    /// Datagrams to send before packet 0: for Moog, DOF mode then engage (at neutral).
    pub fn start(&self) -> Vec<Vec<u8>> {
        match self.format {
            Format::Moog => [moog::DOF_MODE, moog::ENGAGE]
                .iter()
                .map(|&word| {
                    let mut b = [0u8; moog::LEN];
                    moog::encode(word, &[0.0; 6], &mut b);
                    b.to_vec()
                })
                .collect(),
            _ => Vec::new(),
        }
    }

    /// Datagrams to send after the last (parked) packet: for Moog, park.
    pub fn stop(&self) -> Vec<Vec<u8>> {
        match self.format {
            Format::Moog => {
                let mut b = [0u8; moog::LEN];
                moog::encode(moog::PARK, &[0.0; 6], &mut b);
                vec![b.to_vec()]
            }
            _ => Vec::new(),
        }
    }

    /// The datagram of one packet.
    pub fn packet(&mut self, packet: &PlatformPacket) -> &[u8] {
        match &self.format {
            Format::Binary => {
                let mut b = [0u8; PACKET_LEN];
                packet.encode(&mut b);
                self.bytes.clear();
                self.bytes.extend_from_slice(&b);
                &self.bytes
            }
            Format::Text => {
                packet.encode_text(&mut self.text);
                self.text.as_bytes()
            }
            Format::Moog => {
                let mut b = [0u8; moog::LEN];
                moog::encode(moog::NEW_POSITION, &packet.pose, &mut b);
                self.bytes.clear();
                self.bytes.extend_from_slice(&b);
                &self.bytes
            }
            Format::Flypt(layout) => {
                layout.encode(packet, &mut self.text);
                self.text.as_bytes()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> PlatformPacket {
        PlatformPacket {
            sequence: 0xDEAD_BEEF,
            time: 12.345,
            pose: [0.1, -0.2, 0.03, 0.04, -0.05, 0.06],
            legs: [1.1, 1.2, 1.3, 1.4, 1.5, 1.6],
            status: status::LIMITED | status::PARKED,
        }
    }

    #[test]
    fn binary_round_trips_and_lays_out_as_documented() {
        let mut buf = [0u8; PACKET_LEN];
        sample().encode(&mut buf);
        assert_eq!(&buf[0..4], b"TRKR");
        assert_eq!(buf[4..6], [1, 0]);
        assert_eq!(buf[6..8], [76, 0]);
        assert_eq!(buf[8..12], [0xEF, 0xBE, 0xAD, 0xDE]);
        assert_eq!(buf[12..20], 12.345f64.to_le_bytes());
        assert_eq!(buf[20..24], 0.1f32.to_le_bytes());
        assert_eq!(buf[64..68], 1.6f32.to_le_bytes());
        assert_eq!(buf[68..72], [0b1001, 0, 0, 0]);
        // CRC-32/IEEE check value of the standard test vector, to pin the polynomial independently.
        assert_eq!(crc32fast::hash(b"123456789"), 0xCBF4_3926);
        assert_eq!(PlatformPacket::decode(&buf), Ok(sample()));
    }

    #[test]
    fn corruption_is_detected() {
        let mut buf = [0u8; PACKET_LEN];
        sample().encode(&mut buf);
        for at in [0, 5, 9, 30, 70, 74] {
            let mut bad = buf;
            bad[at] ^= 0x10;
            assert!(PlatformPacket::decode(&bad).is_err(), "flip at byte {at} undetected");
        }
        assert_eq!(PlatformPacket::decode(&buf[..75]), Err(DecodeError::Length(75)));
    }

    #[test]
    fn moog_command_lays_out_as_documented() {
        let mut b = [0u8; moog::LEN];
        moog::encode(moog::NEW_POSITION, &sample().pose, &mut b);
        // Written out by hand from docs/live.md: word 130, then roll, -pitch, -heave, surge, -yaw,
        // -sway as big-endian f32, then a zero word.
        let mut expected = vec![0, 0, 0, 130];
        for v in [0.04f32, 0.05, -0.03, 0.1, -0.06, 0.2] {
            expected.extend_from_slice(&v.to_be_bytes());
        }
        expected.extend_from_slice(&[0, 0, 0, 0]);
        assert_eq!(b.to_vec(), expected);
        assert_eq!(moog::decode(&b), Some((130, sample().pose)));
        assert_eq!(moog::decode(&b[..31]), None);
    }

    #[test]
    fn axis_layout_scales_to_the_integer_range() {
        let limit = [0.25, 0.25, 0.2, 0.4, 0.4, 0.4];
        let layout = AxisLayout::parse("A{surge}B{sway}C{heave}{{x}}{seq}\\n", 8, limit).unwrap();
        let mut p = sample();
        p.sequence = 7;
        p.pose = [0.25, -0.25, 0.0, 0.0, 0.0, 0.0];
        let mut line = String::new();
        layout.encode(&p, &mut line);
        // +limit → 255, -limit → 0, neutral → round(127.5) = 128.
        assert_eq!(line, "A255B0C128{x}7\n");
        assert!(AxisLayout::parse("{surf}", 8, limit).unwrap_err().contains("unknown placeholder"));
        assert!(AxisLayout::parse("plain", 8, limit).is_err());
        assert!(AxisLayout::parse("{surge}", 0, limit).is_err());
    }

    #[test]
    fn text_line_has_sequence_first_and_eight_fields() {
        let mut line = String::new();
        sample().encode_text(&mut line);
        assert!(line.ends_with('\n'));
        let fields: Vec<&str> = line.trim_end().split(',').collect();
        assert_eq!(fields.len(), 8);
        assert_eq!(fields[0], "3735928559");
        assert_eq!(fields[1], "12.345000");
        assert!((fields[4].parse::<f64>().unwrap() - 0.03).abs() < 1e-6);
    }
}
