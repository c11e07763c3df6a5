//! The WebSocket: each text message (an ESV or muscle object) is answered
//! by a binary frame of the posed, shaded face.

use std::sync::Arc;

use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::State;
use axum::response::Response;
use face::Pose;
use glam::Vec3;

use super::*;
use crate::params::Input;

use super::api::*;
use crate::wire::Line;

pub(super) async fn ws(State(state): State<Arc<AppState>>, upgrade: WebSocketUpgrade) -> Response {
    upgrade
        .max_message_size(JSON_LIMIT)
        .on_upgrade(move |socket| session(state, socket))
}

/// One WebSocket client: each text message (an ESV or `{"fmcv": ...}`) is
/// answered by a binary frame; a bad message by a text error message.
///
/// Binary frame: `u32` little-endian length `L` of a JSON header, the
/// header (`mode`, `emotions`, `fmcv`, and with display rules `felt` and
/// `displayed`; plus `vertices`), zero padding to a multiple of 4 bytes,
/// then `vertices x 3` `f32` positions, as many `f32` normals and as many
/// `f32` sRGB colours (the rest colours shaded with the pose's wrinkles),
/// little endian.
pub(super) async fn session(state: Arc<AppState>, mut socket: WebSocket) {
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut colors = Vec::new();
    while let Some(Ok(msg)) = socket.recv().await {
        let text = match msg {
            Message::Text(t) => t,
            Message::Binary(_) => {
                let e = ApiError::bad("send ESVs as JSON text messages, not binary", None);
                if socket.send(Message::Text(e.json().into())).await.is_err() {
                    return;
                }
                continue;
            }
            Message::Close(_) => return,
            _ => continue,
        };
        let reply = match parse_input(text.as_bytes()) {
            Err(e) => Message::Text(e.json().into()),
            Ok(input) => {
                let vertices = Some(state.face.mesh().positions.len());
                let (header, a) = match &input {
                    Input::Esv(felt) => {
                        let (shown, x) = evaluate(&state, felt);
                        let line = Line {
                            vertices,
                            ..expression_line(&state, felt, &shown, &x)
                        };
                        (line.text(), Pose::from_fmcv(&x.fmcv))
                    }
                    Input::Muscles(settings) => {
                        let (fmcv, sides) = (settings.fmcv(), settings.sides());
                        let line = Line {
                            vertices,
                            ..Line::muscles(&fmcv, Some(&sides))
                        };
                        (line.text(), settings.pose())
                    }
                };
                state.face.deform_into(&a, &mut positions);
                state.face.normals_into(&a, &positions, &mut normals);
                state.face.shade_into(&a, &mut colors);
                Message::Binary(frame(&header, &positions, &normals, &colors).into())
            }
        };
        if socket.send(reply).await.is_err() {
            return;
        }
    }
}

pub(super) fn frame(
    header: &str,
    positions: &[Vec3],
    normals: &[Vec3],
    colors: &[Vec3],
) -> Vec<u8> {
    let h = header;
    let mut out = Vec::with_capacity(8 + h.len() + positions.len() * 36);
    out.extend_from_slice(&(h.len() as u32).to_le_bytes());
    out.extend_from_slice(h.as_bytes());
    while out.len() % 4 != 0 {
        out.push(0);
    }
    for v in positions.iter().chain(normals).chain(colors) {
        for c in v.to_array() {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    out
}
