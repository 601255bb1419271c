//! The one error type of the RTDE layer: codec, recipe, negotiation and link failures, each naming what was wrong.

/// Everything that can go wrong between binpick and a UR controller's RTDE interface.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RtdeError {
    /// Fewer bytes than the 3-byte packet header arrived.
    #[error("RTDE header too short: {got} bytes, a header is 3 (u16 size, u8 type)")]
    HeaderTooShort {
        /// Bytes available.
        got: usize,
    },
    /// A header's size field is smaller than the header itself.
    #[error("RTDE packet declares size {size}, below the 3-byte header")]
    BadSize {
        /// The declared packet size, bytes.
        size: u16,
    },
    /// A header's size field disagrees with the frame it came in.
    #[error("RTDE packet declares {declared} bytes but the frame holds {actual}")]
    LengthMismatch {
        /// Bytes the header declares.
        declared: usize,
        /// Bytes the frame holds.
        actual: usize,
    },
    /// The packet type byte is none of the RTDE packet types.
    #[error("unknown RTDE packet type {code} (0x{code:02x})")]
    UnknownPacketType {
        /// The type byte.
        code: u8,
    },
    /// A packet's payload ends before its fields do.
    #[error("RTDE '{kind}' packet truncated: needs {need} payload bytes, has {got}")]
    Truncated {
        /// The packet type, as its ASCII letter.
        kind: char,
        /// Payload bytes the fields need.
        need: usize,
        /// Payload bytes present.
        got: usize,
    },
    /// A packet's payload goes on after its last field.
    #[error("RTDE '{kind}' packet has {extra} unexpected trailing payload bytes")]
    TrailingBytes {
        /// The packet type, as its ASCII letter.
        kind: char,
        /// Bytes left over.
        extra: usize,
    },
    /// A text field of a packet is not UTF-8.
    #[error("RTDE '{kind}' packet: {field} is not valid UTF-8")]
    BadUtf8 {
        /// The packet type, as its ASCII letter.
        kind: char,
        /// Which field.
        field: &'static str,
    },
    /// A recipe setup reply names a data type this client does not know.
    #[error("RTDE setup reply names unknown data type {name:?}")]
    UnknownTypeName {
        /// The type name as received.
        name: String,
    },
    /// A comma-separated variable list is empty or has an empty entry.
    #[error("RTDE '{kind}' packet: empty variable list or empty name in {names:?}")]
    EmptyName {
        /// The packet type, as its ASCII letter.
        kind: char,
        /// The list as given.
        names: String,
    },
    /// A payload does not fit the header's u16 size field.
    #[error("RTDE packet payload of {len} bytes exceeds the u16 size field (max 65532)")]
    TooLarge {
        /// Payload length, bytes.
        len: usize,
    },
    /// A length-prefixed text field is longer than its u8 length allows.
    #[error("RTDE text field {field} is {len} bytes, a u8 length allows 255")]
    TextTooLong {
        /// Which field.
        field: &'static str,
        /// Its length, bytes.
        len: usize,
    },
    /// A data package carries another recipe id than the one expected.
    #[error("RTDE data package for recipe {got}, expected recipe {expected}")]
    RecipeMismatch {
        /// The recipe id expected.
        expected: u8,
        /// The recipe id received.
        got: u8,
    },
    /// A data package's payload does not match the size of its recipe's types.
    #[error("RTDE data package for recipe {recipe}: {got} payload bytes, the recipe's types need {expected}")]
    PayloadLength {
        /// The recipe id.
        recipe: u8,
        /// Bytes the recipe's types need.
        expected: usize,
        /// Bytes received.
        got: usize,
    },
    /// A setup reply lists another number of types than variables were asked for.
    #[error("RTDE setup reply lists {got} types for {expected} requested variables")]
    TypeCount {
        /// Variables requested.
        expected: usize,
        /// Types in the reply.
        got: usize,
    },
    /// The controller answered `NOT_FOUND` for some requested variables.
    #[error("RTDE controller does not know variable(s): {}", names.join(", "))]
    NotFound {
        /// The unknown variable names.
        names: Vec<String>,
    },
    /// The controller answered `IN_USE`: another client already writes these inputs.
    #[error("RTDE input variable(s) already owned by another client: {}", names.join(", "))]
    InUse {
        /// The taken variable names.
        names: Vec<String>,
    },
    /// A value given for an input variable has another type than its recipe declares.
    #[error("RTDE variable {name}: value of type {got} given, the recipe needs {expected}")]
    TypeMismatch {
        /// The variable name.
        name: String,
        /// The recipe's type name.
        expected: &'static str,
        /// The given value's type name.
        got: &'static str,
    },
    /// An input data package was given another number of values than its recipe has variables.
    #[error("RTDE input recipe {recipe} takes {expected} values, {got} given")]
    ValueCount {
        /// The recipe id.
        recipe: u8,
        /// Variables in the recipe.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// The requested output frequency is outside what the controller allows.
    #[error("RTDE output frequency {frequency} Hz is outside (0, 500]")]
    BadFrequency {
        /// The requested frequency, Hz.
        frequency: f64,
    },
    /// The controller accepts neither protocol version 2 nor 1.
    #[error("RTDE controller rejected protocol versions 2 and 1")]
    ProtocolRejected,
    /// The controller refused a start or pause request.
    #[error("RTDE controller rejected {what}")]
    Rejected {
        /// The request refused.
        what: &'static str,
    },
    /// The controller answered a request with the wrong kind of packet.
    #[error("RTDE: expected a {expected} reply, got a '{got}' packet")]
    UnexpectedReply {
        /// The reply expected.
        expected: &'static str,
        /// The packet type received, as its ASCII letter.
        got: char,
    },
    /// No reply came within the client's reply timeout.
    #[error("RTDE: no {expected} reply within {ms} ms")]
    ReplyTimeout {
        /// The reply waited for.
        expected: &'static str,
        /// The timeout, milliseconds.
        ms: u64,
    },
    /// A request was made out of order (e.g. start before an output recipe is set up).
    #[error("RTDE: {what} needs {needs} first")]
    NotReady {
        /// The request made.
        what: &'static str,
        /// What has to happen before it.
        needs: &'static str,
    },
    /// The TCP link did not open within the connect timeout, or closed, or its reader task ended.
    #[error("RTDE connection lost: {detail}")]
    ConnectionLost {
        /// What ended the link.
        detail: String,
    },
    /// A socket read or write failed.
    #[error("RTDE i/o: {0}")]
    Io(#[from] std::io::Error),
}
