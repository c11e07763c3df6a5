//! The accept loop: HTTP/1.1 connections served by hyper with the
//! [`Limits`] of [`super::guard`].
//!
//! - At most [`Limits::connections`] connections are open; more wait in the
//!   kernel's listen backlog until one closes.
//! - At most [`Limits::per_peer`] of them come from one address: a
//!   connection past that is closed at once, so one client cannot take
//!   the slots of the others.
//! - A client has [`Limits::header_timeout`] to send a request's headers,
//!   counted from the connection's start and again from each response, so
//!   a half-open or idle keep-alive connection is closed (hyper's header
//!   read timeout).
//! - On Ctrl-C the server stops accepting, lets the open requests finish
//!   for up to [`Limits::shutdown_grace`], and returns; what is still
//!   running then (a WebSocket) is dropped with the runtime.

use std::collections::HashMap;
use std::net::IpAddr;
use std::sync::{Arc, Mutex};

use anyhow::{Context, Result};
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::service::TowerToHyperService;
use tokio::sync::{watch, Semaphore};

use super::guard::Limits;

/// Open connections per peer address.
#[derive(Default)]
struct Peers(Mutex<HashMap<IpAddr, usize>>);

impl Peers {
    /// Counts a connection from `ip`; `false` (and not counted) when that
    /// address already has `cap` open.
    fn enter(&self, ip: IpAddr, cap: usize) -> bool {
        let mut open = self.0.lock().unwrap_or_else(|p| p.into_inner());
        let n = open.entry(ip).or_insert(0);
        if *n >= cap {
            return false;
        }
        *n += 1;
        true
    }

    fn leave(&self, ip: IpAddr) {
        let mut open = self.0.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(n) = open.get_mut(&ip) {
            *n -= 1;
            if *n == 0 {
                open.remove(&ip);
            }
        }
    }
}

/// A peer's count, given back when the connection ends.
struct PeerSlot(Arc<Peers>, IpAddr);

impl Drop for PeerSlot {
    fn drop(&mut self) {
        self.0.leave(self.1);
    }
}

/// Serves `app` on `listener` until `stop` resolves.
pub async fn run(
    listener: tokio::net::TcpListener,
    app: axum::Router,
    limits: &Limits,
    stop: impl std::future::Future<Output = ()>,
) -> Result<()> {
    let slots = Arc::new(Semaphore::new(limits.connections));
    let peers = Arc::new(Peers::default());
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
        if !peers.enter(peer.ip(), limits.per_peer) {
            // Closed unanswered: this address has its share open already.
            drop(stream);
            continue;
        }
        let peer_slot = PeerSlot(peers.clone(), peer.ip());
        stream.set_nodelay(true).ok();
        // Handlers that care who is calling (the study's results) read it.
        let service =
            TowerToHyperService::new(app.clone().layer(axum::Extension(super::Peer(peer))));
        let conn = http.serve_connection(TokioIo::new(stream), service);
        let mut shutdown = shutdown_rx.clone();
        tokio::spawn(async move {
            let _slot = (slot, peer_slot);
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
