//! What `study serve` shows: each item's face rendered with the study's
//! rules, view and size (or read from its image file), and the address a
//! participant's phone can reach.

use std::collections::HashMap;

use anyhow::{Context, Result};
use axum::body::Bytes;
use expression::{Config, Selection, DEFAULT_SEED, DEFAULT_THRESHOLD};

use super::{Stimulus, Study};
use crate::params::flags::{system_from, EXACT};

/// Every item's PNG: faces given as an ESV rendered with the study's
/// rules, view and size; images read from their files.
pub fn stimuli(study: &Study) -> Result<HashMap<String, Bytes>> {
    let opts = crate::scene::draw::options(study.size, crate::params::RENDER_SUPERSAMPLE, false)
        .map_err(|e| anyhow::anyhow!("the study's size: {e}"))?;
    // The rules and the renderer, made at the first face to render.
    let mut drawing: Option<(expression::System, crate::scene::draw::FaceRenderer)> = None;
    let mut out = HashMap::new();
    for item in &study.items {
        let png = match &item.stimulus {
            Stimulus::Esv(esv) => {
                let (system, renderer) = match &mut drawing {
                    Some(d) => d,
                    None => drawing.insert((study_system(study)?, Default::default())),
                };
                let p = expression::Performer::new(system).show(esv);
                let pose = face::Pose::from_fmcv(&p.fmcv);
                renderer
                    .render(&pose, study.view, &opts)
                    .encode_png()
                    .with_context(|| format!("item `{}`: cannot encode its face", item.id))?
            }
            Stimulus::Image(path) => {
                crate::io::read::read_capped(path, MAX_IMAGE_BYTES, "a study image")
                    .with_context(|| format!("item `{}`", item.id))?
            }
        };
        out.insert(item.id.clone(), Bytes::from(png));
    }
    Ok(out)
}

/// Largest image file a study item shows (a phone photo is a few MiB).
const MAX_IMAGE_BYTES: u64 = 64 << 20;

/// The rule system of a study's `rules` and `strict_paper`.
pub fn study_system(study: &Study) -> Result<expression::System> {
    let config = Config {
        defuzzifier: EXACT,
        threshold: DEFAULT_THRESHOLD,
        seed: DEFAULT_SEED,
        selection: if study.strict_paper {
            Selection::StrictPaper
        } else {
            Selection::SMOOTH
        },
    };
    system_from(study.rules.as_deref(), None, config).context("the study's `rules`")
}

/// This machine's address on the local network, if it has one (the UDP
/// socket sends nothing: connecting only picks the outgoing interface).
pub fn lan_address() -> Option<std::net::IpAddr> {
    let s = std::net::UdpSocket::bind("0.0.0.0:0").ok()?;
    s.connect("192.0.2.1:9").ok()?;
    s.local_addr()
        .ok()
        .map(|a| a.ip())
        .filter(|ip| !ip.is_loopback() && !ip.is_unspecified())
}
