//! The RTDE session server (TCP 30004): protocol negotiation, recipes, input packages, the output stream.

use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use tokio::net::{TcpListener, TcpStream};
use tokio::sync::mpsc;
use tokio::task::JoinHandle;
use tokio::time::MissedTickBehavior;

use super::{ReceivedInputs, Shared, lock};
use crate::hw::rtde::error::RtdeError;
use crate::hw::rtde::frame::{read_packet, write_packet};
use crate::hw::rtde::packet::{ClientPacket, Protocol, ServerPacket, SetupType, TextMessage};
use crate::hw::rtde::recipe::{InputRecipe, OutputRecipe, accept_types};
use crate::hw::rtde::types::{RtdeType, Value, input_type, output_type};

pub(super) async fn accept_loop(listener: TcpListener, shared: Arc<Shared>) {
    let mut conns = Vec::new();
    while let Ok((stream, _)) = listener.accept().await {
        let id = shared.next_conn.fetch_add(1, Ordering::SeqCst);
        conns.retain(|h: &JoinHandle<()>| !h.is_finished());
        conns.push(tokio::spawn(serve(stream, id, shared.clone())));
    }
}

/// Per-connection protocol state.
struct Session {
    id: u64,
    proto: Protocol,
    output: Option<OutputRecipe>,
    output_valid: bool,
    next_output_id: u8,
    inputs: HashMap<u8, (InputRecipe, bool)>,
    next_input_id: u8,
    stream: Option<JoinHandle<()>>,
}

async fn serve(stream: TcpStream, id: u64, shared: Arc<Shared>) {
    let _ = stream.set_nodelay(true);
    shared.connections.fetch_add(1, Ordering::SeqCst);
    let (mut rd, mut wr) = stream.into_split();
    let (tx, mut rx) = mpsc::channel::<Vec<u8>>(1024);
    let writer = tokio::spawn(async move {
        while let Some(p) = rx.recv().await {
            if write_packet(&mut wr, &p).await.is_err() {
                break;
            }
        }
    });
    let mut session = Session {
        id,
        proto: Protocol::V1,
        output: None,
        output_valid: false,
        next_output_id: 1,
        inputs: HashMap::new(),
        next_input_id: 1,
        stream: None,
    };
    let mut disconnect = shared.disconnect.subscribe();
    loop {
        tokio::select! {
            _ = disconnect.changed() => break,
            packet = read_packet(&mut rd) => match packet {
                Ok(p) => {
                    if handle(&p, &mut session, &shared, &tx).await.is_err() {
                        break;
                    }
                }
                Err(RtdeError::ConnectionLost { .. } | RtdeError::Io(_)) => break,
                // A bad size field: the stream cannot be re-framed, as on the real controller.
                Err(e) => {
                    let _ = send_text(&tx, session.proto, TextMessage::ERROR, &e.to_string()).await;
                    break;
                }
            },
        }
    }
    if let Some(s) = session.stream.take() {
        s.abort();
    }
    writer.abort();
    shared.lock().owners.retain(|_, owner| *owner != id);
    shared.connections.fetch_sub(1, Ordering::SeqCst);
}

type Tx = mpsc::Sender<Vec<u8>>;

async fn send(tx: &Tx, proto: Protocol, packet: ServerPacket) -> Result<(), ()> {
    let bytes = packet.encode(proto).map_err(|_| ())?;
    tx.send(bytes).await.map_err(|_| ())
}

async fn send_text(tx: &Tx, proto: Protocol, level: u8, message: &str) -> Result<(), ()> {
    // Keep within the u8 length of protocol 2, cut at a character boundary.
    let mut end = message.len().min(255);
    while !message.is_char_boundary(end) {
        end -= 1;
    }
    let message = message[..end].to_owned();
    let m = TextMessage { message, source: "RTDE".into(), level };
    send(tx, proto, ServerPacket::TextMessage(m)).await
}

/// Answers one client packet. `Err` only when the connection's writer is gone.
async fn handle(bytes: &[u8], s: &mut Session, shared: &Arc<Shared>, tx: &Tx) -> Result<(), ()> {
    let packet = match ClientPacket::decode(bytes, s.proto) {
        Ok(p) => p,
        Err(e) => return send_text(tx, s.proto, TextMessage::ERROR, &format!("rejected packet: {e}")).await,
    };
    let config = &shared.config;
    match packet {
        ClientPacket::RequestProtocolVersion(v) => {
            let accepted = (1..=config.max_protocol).contains(&v) && v <= 2;
            if accepted {
                s.proto = if v == 2 { Protocol::V2 } else { Protocol::V1 };
            }
            send(tx, s.proto, ServerPacket::ProtocolVersionAccepted(accepted)).await
        }
        ClientPacket::GetUrControlVersion => {
            send(tx, s.proto, ServerPacket::UrControlVersion(config.controller_version)).await
        }
        ClientPacket::SetupOutputs { frequency, names } => {
            let max = config.controller_frequency;
            let frequency = match frequency {
                Some(f) if f > 0.0 && f <= max => f,
                Some(f) => {
                    let msg = format!("output frequency {f} Hz outside (0, {max}], using {max} Hz");
                    send_text(tx, s.proto, TextMessage::WARNING, &msg).await?;
                    max
                }
                None => max,
            };
            let types: Vec<SetupType> =
                names.iter().map(|n| output_type(n).map_or(SetupType::NotFound, SetupType::Type)).collect();
            s.output_valid = accept_types(&names, &types).is_ok();
            let id = s.next_output_id;
            s.next_output_id = s.next_output_id.wrapping_add(1).max(1);
            let rtde_types =
                types.iter().map(|t| if let SetupType::Type(t) = t { *t } else { RtdeType::Uint8 }).collect();
            s.output = Some(OutputRecipe { id: Some(id), names, types: rtde_types, frequency });
            let recipe_id = (s.proto == Protocol::V2).then_some(id);
            send(tx, s.proto, ServerPacket::SetupOutputsReply { recipe_id, types }).await
        }
        ClientPacket::SetupInputs { names } => {
            let types: Vec<SetupType> = {
                let c = shared.lock();
                names
                    .iter()
                    .map(|n| match input_type(n) {
                        None => SetupType::NotFound,
                        Some(_) if c.owners.get(n).is_some_and(|o| *o != s.id) => SetupType::InUse,
                        Some(t) => SetupType::Type(t),
                    })
                    .collect()
            };
            let valid = accept_types(&names, &types).is_ok();
            if valid {
                let mut c = shared.lock();
                for n in &names {
                    c.owners.insert(n.clone(), s.id);
                }
            }
            let id = s.next_input_id;
            s.next_input_id = s.next_input_id.wrapping_add(1).max(1);
            let rtde_types =
                types.iter().map(|t| if let SetupType::Type(t) = t { *t } else { RtdeType::Uint8 }).collect();
            s.inputs.insert(id, (InputRecipe { id, names, types: rtde_types }, valid));
            send(tx, s.proto, ServerPacket::SetupInputsReply { recipe_id: id, types }).await
        }
        ClientPacket::Start => {
            let accepted = s.output.is_some() && s.output_valid;
            // The reply goes out before the first data package: both use the same ordered channel.
            send(tx, s.proto, ServerPacket::StartAccepted(accepted)).await?;
            if let (true, None, Some(recipe)) = (accepted, &s.stream, &s.output) {
                s.stream = Some(tokio::spawn(stream_outputs(recipe.clone(), s.proto, shared.clone(), tx.clone())));
            }
            Ok(())
        }
        ClientPacket::Pause => {
            if let Some(h) = s.stream.take() {
                h.abort();
            }
            send(tx, s.proto, ServerPacket::PauseAccepted(true)).await
        }
        ClientPacket::Data { recipe_id, payload } => {
            let Some((recipe, valid)) = s.inputs.get(&recipe_id) else {
                return send_text(tx, s.proto, TextMessage::ERROR, &format!("unknown input recipe {recipe_id}")).await;
            };
            if !valid {
                return send_text(tx, s.proto, TextMessage::ERROR, &format!("input recipe {recipe_id} is invalid"))
                    .await;
            }
            match recipe.decode(recipe_id, &payload) {
                Ok(values) => {
                    lock(&shared.received).push(ReceivedInputs::of(&recipe.names, &values));
                    if shared.inputs_lost.load(Ordering::SeqCst) {
                        return Ok(());
                    }
                    let mut c = shared.lock();
                    for (name, v) in recipe.names.iter().zip(values) {
                        c.apply_input(name, v, config.joint_target_register);
                    }
                    if c.speed_slider_mask & 1 != 0 {
                        c.speed_scaling = c.speed_slider_fraction.clamp(0.0, 1.0);
                    }
                    Ok(())
                }
                Err(e) => send_text(tx, s.proto, TextMessage::ERROR, &e.to_string()).await,
            }
        }
        ClientPacket::TextMessage(m) => {
            tracing::info!(source = %m.source, level = m.level, "RTDE emulator got a client message: {}", m.message);
            Ok(())
        }
    }
}

async fn stream_outputs(recipe: OutputRecipe, proto: Protocol, shared: Arc<Shared>, tx: Tx) {
    let mut tick = tokio::time::interval(Duration::from_secs_f64(1.0 / recipe.frequency));
    // After a stall of the test machine, resume at the rate rather than bursting stale packages.
    tick.set_missed_tick_behavior(MissedTickBehavior::Delay);
    let recipe_id = if proto == Protocol::V2 { recipe.id } else { None };
    let mut last_cycle = f64::NEG_INFINITY;
    loop {
        tick.tick().await;
        if shared.stalled.load(Ordering::SeqCst) {
            continue;
        }
        let values: Vec<Value> = {
            let c = shared.lock();
            // A controller sends a package after a control cycle: when the model's task has
            // not run a cycle since the last package (a loaded test machine), wait for one.
            if c.time <= last_cycle {
                continue;
            }
            last_cycle = c.time;
            recipe.names.iter().zip(&recipe.types).map(|(n, t)| c.value(n, *t)).collect()
        };
        let Ok(payload) = recipe.encode(&values) else { return };
        if send(&tx, proto, ServerPacket::Data { recipe_id, payload }).await.is_err() {
            return;
        }
        lock(&shared.sent).push(Instant::now());
    }
}
