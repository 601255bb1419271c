//! The RTDE packet codec: `u16` size (whole packet, header included), `u8` type, big-endian payload. Both directions
//! are encoded and decoded (the client uses one half, the emulator the other). Decoding never panics: every
//! malformed frame is an [`RtdeError`] naming what was wrong.

use super::error::RtdeError;
use super::types::RtdeType;

/// Packet type 'V': request a protocol version / its acceptance.
pub const REQUEST_PROTOCOL_VERSION: u8 = b'V';
/// Packet type 'v': ask for / report the URControl version.
pub const GET_URCONTROL_VERSION: u8 = b'v';
/// Packet type 'M': a text message (either direction).
pub const TEXT_MESSAGE: u8 = b'M';
/// Packet type 'U': a data package of a recipe (outputs from the controller, inputs to it).
pub const DATA_PACKAGE: u8 = b'U';
/// Packet type 'O': set up an output recipe / its reply.
pub const SETUP_OUTPUTS: u8 = b'O';
/// Packet type 'I': set up an input recipe / its reply.
pub const SETUP_INPUTS: u8 = b'I';
/// Packet type 'S': start sending output data packages / its acceptance.
pub const START: u8 = b'S';
/// Packet type 'P': pause output data packages / its acceptance.
pub const PAUSE: u8 = b'P';

/// Header bytes: u16 size + u8 type.
pub const HEADER_LEN: usize = 3;
/// Largest payload a u16 size field can describe.
pub const MAX_PAYLOAD: usize = u16::MAX as usize - HEADER_LEN;

/// The negotiated RTDE protocol version; it changes the layout of setup-output requests and replies, output data
/// packages and text messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Protocol {
    /// Protocol 1: no output frequency, no recipe ids on outputs, text messages without a source.
    V1 = 1,
    /// Protocol 2: output frequency and recipe ids, text messages with a source.
    V2 = 2,
}

/// URControl version from the 'v' reply.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ControllerVersion {
    /// Major version (3 for CB3, 5 for e-Series).
    pub major: u32,
    /// Minor version.
    pub minor: u32,
    /// Bugfix version.
    pub bugfix: u32,
    /// Build number.
    pub build: u32,
}

impl std::fmt::Display for ControllerVersion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}.{}.{}", self.major, self.minor, self.bugfix, self.build)
    }
}

/// A text message ('M'). Protocol 1 carries only level and message; protocol 2 adds the source.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TextMessage {
    /// The message text.
    pub message: String,
    /// Who sent it (protocol 2 only; empty on protocol 1).
    pub source: String,
    /// 0 exception, 1 error, 2 warning, 3 info.
    pub level: u8,
}

impl TextMessage {
    /// Level of an exception message.
    pub const EXCEPTION: u8 = 0;
    /// Level of an error message.
    pub const ERROR: u8 = 1;
    /// Level of a warning message.
    pub const WARNING: u8 = 2;
    /// Level of an informational message.
    pub const INFO: u8 = 3;

    fn encode(&self, proto: Protocol, out: &mut Vec<u8>) -> Result<(), RtdeError> {
        match proto {
            Protocol::V1 => {
                out.push(self.level);
                out.extend_from_slice(self.message.as_bytes());
            }
            Protocol::V2 => {
                push_short_text(out, "message", &self.message)?;
                push_short_text(out, "source", &self.source)?;
                out.push(self.level);
            }
        }
        Ok(())
    }

    fn decode(proto: Protocol, p: &mut Reader<'_>) -> Result<TextMessage, RtdeError> {
        match proto {
            Protocol::V1 => {
                let level = p.u8()?;
                let message = p.text_rest("message")?;
                Ok(TextMessage { message, source: String::new(), level })
            }
            Protocol::V2 => {
                let n = p.u8()? as usize;
                let message = p.text(n, "message")?;
                let n = p.u8()? as usize;
                let source = p.text(n, "source")?;
                let level = p.u8()?;
                Ok(TextMessage { message, source, level })
            }
        }
    }
}

fn push_short_text(out: &mut Vec<u8>, field: &'static str, s: &str) -> Result<(), RtdeError> {
    let len = u8::try_from(s.len()).map_err(|_| RtdeError::TextTooLong { field, len: s.len() })?;
    out.push(len);
    out.extend_from_slice(s.as_bytes());
    Ok(())
}

/// One entry of a setup reply: a real type, or the controller's refusal for that name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SetupType {
    /// The variable exists and has this type.
    Type(RtdeType),
    /// The controller has no such variable.
    NotFound,
    /// An input register already owned by another client.
    InUse,
}

impl SetupType {
    /// The name on the wire: the type's name, `NOT_FOUND` or `IN_USE`.
    pub fn name(self) -> &'static str {
        match self {
            SetupType::Type(t) => t.name(),
            SetupType::NotFound => "NOT_FOUND",
            SetupType::InUse => "IN_USE",
        }
    }

    /// Parses a name on the wire; `None` for a name that is neither a type nor a refusal.
    pub fn from_name(name: &str) -> Option<SetupType> {
        match name {
            "NOT_FOUND" => Some(SetupType::NotFound),
            "IN_USE" => Some(SetupType::InUse),
            _ => RtdeType::from_name(name).map(SetupType::Type),
        }
    }
}

/// Packets a client sends to the controller.
#[derive(Debug, Clone, PartialEq)]
pub enum ClientPacket {
    /// 'V': u16 protocol version.
    RequestProtocolVersion(u16),
    /// 'v': empty.
    GetUrControlVersion,
    /// 'O': protocol 2 prefixes an f64 frequency; then comma-separated variable names.
    SetupOutputs {
        /// Output frequency, Hz (protocol 2 only).
        frequency: Option<f64>,
        /// Output variable names, in recipe order.
        names: Vec<String>,
    },
    /// 'I': comma-separated variable names.
    SetupInputs {
        /// Input variable names, in recipe order.
        names: Vec<String>,
    },
    /// 'S': empty.
    Start,
    /// 'P': empty.
    Pause,
    /// 'U': u8 input recipe id + the fields in recipe order (see [`super::recipe::InputRecipe`]).
    Data {
        /// The input recipe id the controller assigned.
        recipe_id: u8,
        /// The encoded values, in recipe order.
        payload: Vec<u8>,
    },
    /// 'M'.
    TextMessage(TextMessage),
}

/// Packets the controller sends to a client.
#[derive(Debug, Clone, PartialEq)]
pub enum ServerPacket {
    /// 'V': u8 accepted.
    ProtocolVersionAccepted(bool),
    /// 'v': 4 x u32.
    UrControlVersion(ControllerVersion),
    /// 'O': protocol 2 prefixes a u8 recipe id; then comma-separated types in request order.
    SetupOutputsReply {
        /// The assigned output recipe id (protocol 2 only).
        recipe_id: Option<u8>,
        /// One type or refusal per requested name.
        types: Vec<SetupType>,
    },
    /// 'I': u8 recipe id + comma-separated types.
    SetupInputsReply {
        /// The assigned input recipe id.
        recipe_id: u8,
        /// One type or refusal per requested name.
        types: Vec<SetupType>,
    },
    /// 'S': u8 accepted.
    StartAccepted(bool),
    /// 'P': u8 accepted.
    PauseAccepted(bool),
    /// 'U': protocol 2 prefixes a u8 recipe id; then the fields (see [`super::recipe::OutputRecipe`]).
    Data {
        /// The output recipe id (protocol 2 only).
        recipe_id: Option<u8>,
        /// The encoded values, in recipe order.
        payload: Vec<u8>,
    },
    /// 'M'.
    TextMessage(TextMessage),
}

impl ClientPacket {
    /// The packet type byte ([`REQUEST_PROTOCOL_VERSION`] ... [`PAUSE`]).
    pub fn kind(&self) -> u8 {
        match self {
            ClientPacket::RequestProtocolVersion(_) => REQUEST_PROTOCOL_VERSION,
            ClientPacket::GetUrControlVersion => GET_URCONTROL_VERSION,
            ClientPacket::SetupOutputs { .. } => SETUP_OUTPUTS,
            ClientPacket::SetupInputs { .. } => SETUP_INPUTS,
            ClientPacket::Start => START,
            ClientPacket::Pause => PAUSE,
            ClientPacket::Data { .. } => DATA_PACKAGE,
            ClientPacket::TextMessage(_) => TEXT_MESSAGE,
        }
    }

    /// The whole packet, header included. `proto` matters only for text messages; a setup-outputs request carries
    /// its frequency exactly when `frequency` is set (protocol 2).
    pub fn encode(&self, proto: Protocol) -> Result<Vec<u8>, RtdeError> {
        let mut p = Vec::new();
        match self {
            ClientPacket::RequestProtocolVersion(v) => p.extend_from_slice(&v.to_be_bytes()),
            ClientPacket::GetUrControlVersion | ClientPacket::Start | ClientPacket::Pause => {}
            ClientPacket::SetupOutputs { frequency, names } => {
                if let Some(f) = frequency {
                    p.extend_from_slice(&f.to_be_bytes());
                }
                push_list(&mut p, SETUP_OUTPUTS, names)?;
            }
            ClientPacket::SetupInputs { names } => push_list(&mut p, SETUP_INPUTS, names)?,
            ClientPacket::Data { recipe_id, payload } => {
                p.push(*recipe_id);
                p.extend_from_slice(payload);
            }
            ClientPacket::TextMessage(m) => m.encode(proto, &mut p)?,
        }
        frame(self.kind(), &p)
    }

    /// Decodes one whole packet (header included) as the controller reads it.
    pub fn decode(packet: &[u8], proto: Protocol) -> Result<ClientPacket, RtdeError> {
        let (kind, payload) = split(packet)?;
        let mut r = Reader { kind: kind as char, buf: payload };
        let packet = match kind {
            REQUEST_PROTOCOL_VERSION => ClientPacket::RequestProtocolVersion(r.u16()?),
            GET_URCONTROL_VERSION => ClientPacket::GetUrControlVersion,
            SETUP_OUTPUTS => {
                let frequency = if proto == Protocol::V2 { Some(r.f64()?) } else { None };
                ClientPacket::SetupOutputs { frequency, names: r.names()? }
            }
            SETUP_INPUTS => ClientPacket::SetupInputs { names: r.names()? },
            START => ClientPacket::Start,
            PAUSE => ClientPacket::Pause,
            DATA_PACKAGE => ClientPacket::Data { recipe_id: r.u8()?, payload: r.rest().to_vec() },
            TEXT_MESSAGE => ClientPacket::TextMessage(TextMessage::decode(proto, &mut r)?),
            code => return Err(RtdeError::UnknownPacketType { code }),
        };
        r.finish()?;
        Ok(packet)
    }
}

impl ServerPacket {
    /// The packet type byte ([`REQUEST_PROTOCOL_VERSION`] ... [`PAUSE`]).
    pub fn kind(&self) -> u8 {
        match self {
            ServerPacket::ProtocolVersionAccepted(_) => REQUEST_PROTOCOL_VERSION,
            ServerPacket::UrControlVersion(_) => GET_URCONTROL_VERSION,
            ServerPacket::SetupOutputsReply { .. } => SETUP_OUTPUTS,
            ServerPacket::SetupInputsReply { .. } => SETUP_INPUTS,
            ServerPacket::StartAccepted(_) => START,
            ServerPacket::PauseAccepted(_) => PAUSE,
            ServerPacket::Data { .. } => DATA_PACKAGE,
            ServerPacket::TextMessage(_) => TEXT_MESSAGE,
        }
    }

    /// The whole packet, header included. `proto` matters only for text messages; recipe ids are written exactly
    /// when present (protocol 2 for outputs).
    pub fn encode(&self, proto: Protocol) -> Result<Vec<u8>, RtdeError> {
        let mut p = Vec::new();
        match self {
            ServerPacket::ProtocolVersionAccepted(a)
            | ServerPacket::StartAccepted(a)
            | ServerPacket::PauseAccepted(a) => p.push(u8::from(*a)),
            ServerPacket::UrControlVersion(v) => {
                for x in [v.major, v.minor, v.bugfix, v.build] {
                    p.extend_from_slice(&x.to_be_bytes());
                }
            }
            ServerPacket::SetupOutputsReply { recipe_id, types } => {
                p.extend(recipe_id);
                p.extend_from_slice(join_types(types).as_bytes());
            }
            ServerPacket::SetupInputsReply { recipe_id, types } => {
                p.push(*recipe_id);
                p.extend_from_slice(join_types(types).as_bytes());
            }
            ServerPacket::Data { recipe_id, payload } => {
                p.extend(recipe_id);
                p.extend_from_slice(payload);
            }
            ServerPacket::TextMessage(m) => m.encode(proto, &mut p)?,
        }
        frame(self.kind(), &p)
    }

    /// Decodes one whole packet (header included) as the client reads it.
    pub fn decode(packet: &[u8], proto: Protocol) -> Result<ServerPacket, RtdeError> {
        let (kind, payload) = split(packet)?;
        let mut r = Reader { kind: kind as char, buf: payload };
        let v2 = proto == Protocol::V2;
        let packet = match kind {
            REQUEST_PROTOCOL_VERSION => ServerPacket::ProtocolVersionAccepted(r.u8()? != 0),
            GET_URCONTROL_VERSION => ServerPacket::UrControlVersion(ControllerVersion {
                major: r.u32()?,
                minor: r.u32()?,
                bugfix: r.u32()?,
                build: r.u32()?,
            }),
            SETUP_OUTPUTS => {
                let recipe_id = if v2 { Some(r.u8()?) } else { None };
                ServerPacket::SetupOutputsReply { recipe_id, types: r.types()? }
            }
            SETUP_INPUTS => ServerPacket::SetupInputsReply { recipe_id: r.u8()?, types: r.types()? },
            START => ServerPacket::StartAccepted(r.u8()? != 0),
            PAUSE => ServerPacket::PauseAccepted(r.u8()? != 0),
            DATA_PACKAGE => {
                let recipe_id = if v2 { Some(r.u8()?) } else { None };
                ServerPacket::Data { recipe_id, payload: r.rest().to_vec() }
            }
            TEXT_MESSAGE => ServerPacket::TextMessage(TextMessage::decode(proto, &mut r)?),
            code => return Err(RtdeError::UnknownPacketType { code }),
        };
        r.finish()?;
        Ok(packet)
    }
}

/// The total packet size a header declares, checked to be at least the header itself.
pub fn declared_size(header: [u8; HEADER_LEN]) -> Result<usize, RtdeError> {
    let size = u16::from_be_bytes([header[0], header[1]]);
    if (size as usize) < HEADER_LEN {
        return Err(RtdeError::BadSize { size });
    }
    Ok(size as usize)
}

fn frame(kind: u8, payload: &[u8]) -> Result<Vec<u8>, RtdeError> {
    if payload.len() > MAX_PAYLOAD {
        return Err(RtdeError::TooLarge { len: payload.len() });
    }
    let size = (payload.len() + HEADER_LEN) as u16;
    let mut out = Vec::with_capacity(size as usize);
    out.extend_from_slice(&size.to_be_bytes());
    out.push(kind);
    out.extend_from_slice(payload);
    Ok(out)
}

/// Checks the header against the frame and returns (type, payload).
fn split(packet: &[u8]) -> Result<(u8, &[u8]), RtdeError> {
    if packet.len() < HEADER_LEN {
        return Err(RtdeError::HeaderTooShort { got: packet.len() });
    }
    let declared = declared_size([packet[0], packet[1], packet[2]])?;
    if declared != packet.len() {
        return Err(RtdeError::LengthMismatch { declared, actual: packet.len() });
    }
    Ok((packet[2], &packet[HEADER_LEN..]))
}

fn push_list(out: &mut Vec<u8>, kind: u8, names: &[String]) -> Result<(), RtdeError> {
    // A comma inside a name would silently split it on the other side.
    if names.is_empty() || names.iter().any(|n| n.is_empty() || n.contains(',')) {
        return Err(RtdeError::EmptyName { kind: kind as char, names: names.join(",") });
    }
    out.extend_from_slice(names.join(",").as_bytes());
    Ok(())
}

fn join_types(types: &[SetupType]) -> String {
    types.iter().map(|t| t.name()).collect::<Vec<_>>().join(",")
}

/// A bounds-checked cursor over a payload.
struct Reader<'a> {
    kind: char,
    buf: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], RtdeError> {
        if self.buf.len() < n {
            return Err(RtdeError::Truncated { kind: self.kind, need: n, got: self.buf.len() });
        }
        let (head, tail) = self.buf.split_at(n);
        self.buf = tail;
        Ok(head)
    }

    fn u8(&mut self) -> Result<u8, RtdeError> {
        Ok(self.take(1)?[0])
    }

    fn u16(&mut self) -> Result<u16, RtdeError> {
        let b = self.take(2)?;
        Ok(u16::from_be_bytes([b[0], b[1]]))
    }

    fn u32(&mut self) -> Result<u32, RtdeError> {
        let b = self.take(4)?;
        Ok(u32::from_be_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn f64(&mut self) -> Result<f64, RtdeError> {
        let b = self.take(8)?;
        Ok(f64::from_be_bytes(std::array::from_fn(|i| b[i])))
    }

    fn rest(&mut self) -> &'a [u8] {
        std::mem::take(&mut self.buf)
    }

    fn text(&mut self, n: usize, field: &'static str) -> Result<String, RtdeError> {
        let kind = self.kind;
        let b = self.take(n)?;
        String::from_utf8(b.to_vec()).map_err(|_| RtdeError::BadUtf8 { kind, field })
    }

    fn text_rest(&mut self, field: &'static str) -> Result<String, RtdeError> {
        let n = self.buf.len();
        self.text(n, field)
    }

    fn names(&mut self) -> Result<Vec<String>, RtdeError> {
        let s = self.text_rest("variable names")?;
        // One trailing comma is accepted, as by the controller: SDU's ur_rtde ends every name list with one.
        let names: Vec<String> = s.strip_suffix(',').unwrap_or(&s).split(',').map(str::to_owned).collect();
        if names.iter().any(String::is_empty) {
            return Err(RtdeError::EmptyName { kind: self.kind, names: s });
        }
        Ok(names)
    }

    fn types(&mut self) -> Result<Vec<SetupType>, RtdeError> {
        let s = self.text_rest("types")?;
        s.split(',')
            .map(|name| SetupType::from_name(name).ok_or_else(|| RtdeError::UnknownTypeName { name: name.to_owned() }))
            .collect()
    }

    fn finish(&self) -> Result<(), RtdeError> {
        if self.buf.is_empty() {
            Ok(())
        } else {
            Err(RtdeError::TrailingBytes { kind: self.kind, extra: self.buf.len() })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Protocol::{V1, V2};

    fn names(s: &[&str]) -> Vec<String> {
        s.iter().map(|s| s.to_string()).collect()
    }

    /// Encodes, compares with the literal bytes, and decodes back to the same packet.
    fn client_exact(p: ClientPacket, proto: Protocol, expected: &[u8]) {
        assert_eq!(p.encode(proto).unwrap(), expected, "{p:?}");
        assert_eq!(ClientPacket::decode(expected, proto).unwrap(), p);
    }

    fn server_exact(p: ServerPacket, proto: Protocol, expected: &[u8]) {
        assert_eq!(p.encode(proto).unwrap(), expected, "{p:?}");
        assert_eq!(ServerPacket::decode(expected, proto).unwrap(), p);
    }

    #[test]
    fn client_packets_are_byte_exact() {
        // docs/cell.md, 'Protocol facts': protocol v2 request.
        client_exact(ClientPacket::RequestProtocolVersion(2), V2, &[0x00, 0x05, 0x56, 0x00, 0x02]);
        client_exact(ClientPacket::GetUrControlVersion, V2, &[0x00, 0x03, 0x76]);
        // docs/cell.md: setup outputs at 500 Hz for actual_q,actual_qd.
        let expected = [
            &[0x00, 0x1d][..],                                 // size 29
            &[0x4f],                                           // 'O'
            &[0x40, 0x7f, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00], // f64 500.0
            b"actual_q,actual_qd",                             // names
        ]
        .concat();
        let p = ClientPacket::SetupOutputs { frequency: Some(500.0), names: names(&["actual_q", "actual_qd"]) };
        client_exact(p, V2, &expected);
        let expected = [
            &[0x00, 0x0b][..], // size 11
            &[0x4f],           // 'O'
            b"actual_q",       // protocol 1: names only, no frequency
        ]
        .concat();
        client_exact(ClientPacket::SetupOutputs { frequency: None, names: names(&["actual_q"]) }, V1, &expected);
        let expected = [
            &[0x00, 0x1b][..],           // size 27
            &[0x49],                     // 'I'
            b"input_double_register_24", // names
        ]
        .concat();
        client_exact(ClientPacket::SetupInputs { names: names(&["input_double_register_24"]) }, V2, &expected);
        client_exact(ClientPacket::Start, V2, &[0x00, 0x03, 0x53]);
        client_exact(ClientPacket::Pause, V2, &[0x00, 0x03, 0x50]);
        let expected = [
            0x00, 0x0c, // size 12
            0x55, // 'U'
            0x01, // input recipe id
            0x3f, 0xf0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, // f64 1.0
        ];
        let p = ClientPacket::Data { recipe_id: 1, payload: 1.0f64.to_be_bytes().to_vec() };
        client_exact(p, V2, &expected);
        let expected = [
            0x00, 0x0a, // size 10
            0x4d, // 'M'
            0x02, b'h', b'i', // u8 len + message
            0x02, b'p', b'y', // u8 len + source
            0x03, // level info
        ];
        let m = TextMessage { message: "hi".into(), source: "py".into(), level: TextMessage::INFO };
        client_exact(ClientPacket::TextMessage(m), V2, &expected);
    }

    #[test]
    fn server_packets_are_byte_exact() {
        server_exact(ServerPacket::ProtocolVersionAccepted(true), V2, &[0x00, 0x04, 0x56, 0x01]);
        server_exact(ServerPacket::ProtocolVersionAccepted(false), V1, &[0x00, 0x04, 0x56, 0x00]);
        let expected = [
            0x00, 0x13, // size 19
            0x76, // 'v'
            0x00, 0x00, 0x00, 0x03, // major 3
            0x00, 0x00, 0x00, 0x0f, // minor 15
            0x00, 0x00, 0x00, 0x08, // bugfix 8
            0x00, 0x01, 0x9f, 0x63, // build 106339
        ];
        let v = ControllerVersion { major: 3, minor: 15, bugfix: 8, build: 106339 };
        server_exact(ServerPacket::UrControlVersion(v), V2, &expected);
        // docs/cell.md: the reply to the 500 Hz actual_q,actual_qd request.
        let expected = [
            &[0x00, 0x15][..],    // size 21
            &[0x4f],              // 'O'
            &[0x01],              // recipe id 1
            b"VECTOR6D,VECTOR6D", // types in request order
        ]
        .concat();
        let t6 = SetupType::Type(RtdeType::Vector6d);
        server_exact(ServerPacket::SetupOutputsReply { recipe_id: Some(1), types: vec![t6, t6] }, V2, &expected);
        let expected = [
            &[0x00, 0x15][..],     // size 21
            &[0x4f],               // 'O'
            b"VECTOR6D,NOT_FOUND", // protocol 1: no recipe id
        ]
        .concat();
        let p = ServerPacket::SetupOutputsReply { recipe_id: None, types: vec![t6, SetupType::NotFound] };
        server_exact(p, V1, &expected);
        let expected = [
            &[0x00, 0x0a][..], // size 10
            &[0x49],           // 'I'
            &[0x02],           // recipe id 2
            b"IN_USE",         // types
        ]
        .concat();
        server_exact(ServerPacket::SetupInputsReply { recipe_id: 2, types: vec![SetupType::InUse] }, V2, &expected);
        server_exact(ServerPacket::StartAccepted(true), V2, &[0x00, 0x04, 0x53, 0x01]);
        server_exact(ServerPacket::StartAccepted(false), V2, &[0x00, 0x04, 0x53, 0x00]);
        server_exact(ServerPacket::PauseAccepted(true), V2, &[0x00, 0x04, 0x50, 0x01]);
        let expected = [
            0x00, 0x08, // size 8
            0x55, // 'U'
            0x01, // recipe id
            0x00, 0x00, 0x00, 0x07, // INT32 7 (robot_mode running)
        ];
        server_exact(ServerPacket::Data { recipe_id: Some(1), payload: vec![0, 0, 0, 7] }, V2, &expected);
        let expected = [
            0x00, 0x07, // size 7
            0x55, // 'U', protocol 1: no recipe id
            0x00, 0x00, 0x00, 0x07, // INT32 7
        ];
        server_exact(ServerPacket::Data { recipe_id: None, payload: vec![0, 0, 0, 7] }, V1, &expected);
        let expected = [
            0x00, 0x0e, // size 14
            0x4d, // 'M'
            0x04, b's', b't', b'o', b'p', // u8 len + message
            0x04, b'R', b'T', b'D', b'E', // u8 len + source
            0x01, // level error
        ];
        let m = TextMessage { message: "stop".into(), source: "RTDE".into(), level: TextMessage::ERROR };
        server_exact(ServerPacket::TextMessage(m), V2, &expected);
        let expected = [
            0x00, 0x08, // size 8
            0x4d, // 'M'
            0x02, // protocol 1: level first (warning)
            b'w', b'a', b'r', b'n', // message, the rest of the packet
        ];
        let m = TextMessage { message: "warn".into(), source: String::new(), level: TextMessage::WARNING };
        server_exact(ServerPacket::TextMessage(m), V1, &expected);
    }

    #[test]
    fn malformed_frames_are_specific_errors() {
        let c = |b: &[u8]| ClientPacket::decode(b, V2).unwrap_err();
        let s = |b: &[u8]| ServerPacket::decode(b, V2).unwrap_err();
        assert!(matches!(c(&[0x00]), RtdeError::HeaderTooShort { got: 1 }));
        assert!(matches!(c(&[0x00, 0x02, 0x56]), RtdeError::BadSize { size: 2 }));
        assert!(matches!(c(&[0x00, 0x06, 0x56, 0x00, 0x02]), RtdeError::LengthMismatch { declared: 6, actual: 5 }));
        assert!(matches!(s(&[0x00, 0x03, 0x58]), RtdeError::UnknownPacketType { code: 0x58 }));
        assert!(matches!(c(&[0x00, 0x04, 0x56, 0x00]), RtdeError::Truncated { kind: 'V', need: 2, got: 1 }));
        assert!(matches!(s(&[0x00, 0x05, 0x53, 0x01, 0x00]), RtdeError::TrailingBytes { kind: 'S', extra: 1 }));
        assert!(matches!(s(&[0x00, 0x0b, 0x76, 0, 0, 0, 3, 0, 0, 0, 15]), RtdeError::Truncated { kind: 'v', .. }));
        assert!(matches!(c(&[0x00, 0x05, 0x49, 0xff, 0xfe]), RtdeError::BadUtf8 { kind: 'I', .. }));
        assert!(matches!(c(&[0x00, 0x04, 0x49, b',']), RtdeError::EmptyName { kind: 'I', .. }));
        assert!(matches!(c(&[&[0x00, 0x08, 0x49][..], b"a,b,,"].concat()), RtdeError::EmptyName { kind: 'I', .. }));
        let trailing = ClientPacket::decode(&[&[0x00, 0x07, 0x49][..], b"a,b,"].concat(), V2).unwrap();
        assert_eq!(trailing, ClientPacket::SetupInputs { names: names(&["a", "b"]) }, "one trailing comma (ur_rtde)");
        let e = s(&[&[0x00, 0x09, 0x4f, 0x01][..], b"FLOAT"].concat());
        assert!(matches!(&e, RtdeError::UnknownTypeName { name } if name == "FLOAT"), "{e}");
        // A v2 text message whose length byte runs past the end.
        assert!(matches!(s(&[0x00, 0x05, 0x4d, 0x09, b'x']), RtdeError::Truncated { kind: 'M', need: 9, got: 1 }));
        let long = TextMessage { message: "x".repeat(256), source: String::new(), level: 3 };
        assert!(matches!(ClientPacket::TextMessage(long).encode(V2), Err(RtdeError::TextTooLong { len: 256, .. })));
        let comma = ClientPacket::SetupInputs { names: names(&["a,b"]) };
        assert!(matches!(comma.encode(V2), Err(RtdeError::EmptyName { .. })));
        let huge = ClientPacket::Data { recipe_id: 1, payload: vec![0; 70_000] };
        assert!(matches!(huge.encode(V2), Err(RtdeError::TooLarge { .. })));
    }

    proptest::proptest! {
        // No regression files: this tree is shared, and a failure prints its minimal input anyway.
        #![proptest_config(proptest::test_runner::Config {
            cases: 1024,
            failure_persistence: None,
            ..proptest::test_runner::Config::default()
        })]

        #[test]
        fn random_bytes_never_panic_the_decoders(bytes in proptest::collection::vec(proptest::num::u8::ANY, 0..64)) {
            for proto in [V1, V2] {
                let _ = ClientPacket::decode(&bytes, proto);
                let _ = ServerPacket::decode(&bytes, proto);
            }
        }

        /// Random payloads behind a valid header reach the payload decoders instead of failing on the size.
        #[test]
        fn random_payloads_never_panic(kind in proptest::sample::select(b"VvMOISPUXa\0".to_vec()),
                                       payload in proptest::collection::vec(proptest::num::u8::ANY, 0..48)) {
            let mut bytes = ((payload.len() + HEADER_LEN) as u16).to_be_bytes().to_vec();
            bytes.push(kind);
            bytes.extend_from_slice(&payload);
            for proto in [V1, V2] {
                // Whatever decodes re-encodes to bytes that decode to the same packet (accept bytes other than 0 and 1
                // normalise to 1, so the first encoding need not equal the input).
                if let Ok(p) = ClientPacket::decode(&bytes, proto) {
                    let once = p.encode(proto).unwrap();
                    let again = ClientPacket::decode(&once, proto).unwrap().encode(proto).unwrap();
                    proptest::prop_assert_eq!(once, again);
                }
                if let Ok(p) = ServerPacket::decode(&bytes, proto) {
                    let once = p.encode(proto).unwrap();
                    let again = ServerPacket::decode(&once, proto).unwrap().encode(proto).unwrap();
                    proptest::prop_assert_eq!(once, again);
                }
            }
        }
    }
}
