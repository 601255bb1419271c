//! The one error type of the RTDE layer: codec, recipe, negotiation and link failures, each naming what was wrong.

/// Everything that can go wrong between binpick and a UR controller's RTDE interface.
#[derive(Debug, thiserror::Error)]
pub enum RtdeError {
    #[error("RTDE header too short: {got} bytes, a header is 3 (u16 size, u8 type)")]
    HeaderTooShort { got: usize },
    #[error("RTDE packet declares size {size}, below the 3-byte header")]
    BadSize { size: u16 },
    #[error("RTDE packet declares {declared} bytes but the frame holds {actual}")]
    LengthMismatch { declared: usize, actual: usize },
    #[error("unknown RTDE packet type {code} (0x{code:02x})")]
    UnknownPacketType { code: u8 },
    #[error("RTDE '{kind}' packet truncated: needs {need} payload bytes, has {got}")]
    Truncated { kind: char, need: usize, got: usize },
    #[error("RTDE '{kind}' packet has {extra} unexpected trailing payload bytes")]
    TrailingBytes { kind: char, extra: usize },
    #[error("RTDE '{kind}' packet: {field} is not valid UTF-8")]
    BadUtf8 { kind: char, field: &'static str },
    #[error("RTDE setup reply names unknown data type {name:?}")]
    UnknownTypeName { name: String },
    #[error("RTDE '{kind}' packet: empty variable list or empty name in {names:?}")]
    EmptyName { kind: char, names: String },
    #[error("RTDE packet payload of {len} bytes exceeds the u16 size field (max 65532)")]
    TooLarge { len: usize },
    #[error("RTDE text field {field} is {len} bytes, a u8 length allows 255")]
    TextTooLong { field: &'static str, len: usize },
    #[error("RTDE data package for recipe {got}, expected recipe {expected}")]
    RecipeMismatch { expected: u8, got: u8 },
    #[error("RTDE data package for recipe {recipe}: {got} payload bytes, the recipe's types need {expected}")]
    PayloadLength { recipe: u8, expected: usize, got: usize },
    #[error("RTDE setup reply lists {got} types for {expected} requested variables")]
    TypeCount { expected: usize, got: usize },
    #[error("RTDE controller does not know variable(s): {}", names.join(", "))]
    NotFound { names: Vec<String> },
    #[error("RTDE input variable(s) already owned by another client: {}", names.join(", "))]
    InUse { names: Vec<String> },
    #[error("RTDE variable {name}: value of type {got} given, the recipe needs {expected}")]
    TypeMismatch { name: String, expected: &'static str, got: &'static str },
    #[error("RTDE input recipe {recipe} takes {expected} values, {got} given")]
    ValueCount { recipe: u8, expected: usize, got: usize },
    #[error("RTDE output frequency {frequency} Hz is outside (0, 500]")]
    BadFrequency { frequency: f64 },
    #[error("RTDE controller rejected protocol versions 2 and 1")]
    ProtocolRejected,
    #[error("RTDE controller rejected {what}")]
    Rejected { what: &'static str },
    #[error("RTDE: expected a {expected} reply, got a '{got}' packet")]
    UnexpectedReply { expected: &'static str, got: char },
    #[error("RTDE: no {expected} reply within {ms} ms")]
    ReplyTimeout { expected: &'static str, ms: u64 },
    #[error("RTDE: {what} needs {needs} first")]
    NotReady { what: &'static str, needs: &'static str },
    #[error("RTDE connection lost: {detail}")]
    ConnectionLost { detail: String },
    #[error("RTDE i/o: {0}")]
    Io(#[from] std::io::Error),
}
