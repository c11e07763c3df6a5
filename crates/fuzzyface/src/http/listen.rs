//! The accept loop: HTTP/1.1 connections served by hyper with the
//! [`Limits`] of [`super::guard`].
//!
//! - At most [`Limits::connections`] connections are open; more wait in the
//!   kernel's listen backlog until one closes.
//! - A client has [`Limits::header_timeout`] to send a request's headers,
//!   counted from the connection's start and again from each response, so
//!   a half-open or idle keep-alive connection is closed (hyper's header
//!   read timeout).
//! - On Ctrl-C the server stops accepting, lets the open requests finish
//!   for up to [`Limits::shutdown_grace`], and returns; what is still
//!   running then (a WebSocket) is dropped with the runtime.

use std::sync::Arc;

use anyhow::{Context, Result};
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::service::TowerToHyperService;
use tokio::sync::{watch, Semaphore};

use super::guard::Limits;

/// Serves `app` on `listener` until `stop` resolves.
pub async fn run(
    listener: tokio::net::TcpListener,
    app: axum::Router,
    limits: &Limits,
    stop: impl std::future::Future<Output = ()>,
) -> Result<()> {
    let slots = Arc::new(Semaphore::new(limits.connections));
    let (shutdown_tx, shutdown_rx) = watch::channel(false);
    let mut http = hyper::server::conn::http1::Builder::new();
    http.timer(TokioTimer::new())
        .header_read_timeout(limits.header_timeout)
        .max_buf_size(64 * 1024);
    let mut stop = std::pin::pin!(stop);
    loop {
        let slot = tokio::select! {
            slot = slots.clone().acquire_owned() => slot.context("the connection slots closed")?,
            () = &mut stop => break,
        };
        let (stream, peer) = tokio::select! {
            accepted = listener.accept() => match accepted {
                Ok(accepted) => accepted,
                // Out of file descriptors and the like: wait, do not spin.
                Err(_) => {
                    tokio::time::sleep(std::time::Duration::from_millis(50)).await;
                    continue;
                }
            },
            () = &mut stop => break,
        };
        stream.set_nodelay(true).ok();
        // Handlers that care who is calling (the study's results) read it.
        let service =
            TowerToHyperService::new(app.clone().layer(axum::Extension(super::Peer(peer))));
        let conn = http.serve_connection(TokioIo::new(stream), service);
        let mut shutdown = shutdown_rx.clone();
        tokio::spawn(async move {
            let _slot = slot;
            let mut conn = std::pin::pin!(conn.with_upgrades());
            tokio::select! {
                _ = conn.as_mut() => return,
                _ = shutdown.changed() => {}
            }
            conn.as_mut().graceful_shutdown();
            let _ = conn.await;
        });
    }
    drop(listener);
    shutdown_tx.send(true).ok();
    // Every connection task holds a slot: all slots back means all closed.
    let all = u32::try_from(limits.connections).unwrap_or(u32::MAX);
    let _ = tokio::time::timeout(limits.shutdown_grace, slots.acquire_many(all)).await;
    Ok(())
}
