//! The values of the network flags: where to send (`--osc`), who may
//! call (`--allow-origin`) and the secrets (`--token`, `--admin-token`).

use super::{bad, ParamError};

/// `--osc HOST:PORT`: the first address the host resolves to.
pub fn osc_target(osc: &str) -> anyhow::Result<std::net::SocketAddr> {
    use anyhow::Context;
    use std::net::{SocketAddr, ToSocketAddrs};
    // The form first, so that no name is looked up for a malformed value.
    let expected = "expected HOST:PORT, such as 127.0.0.1:39539 or [::1]:39539";
    let Some((host, port)) = osc.rsplit_once(':') else {
        anyhow::bail!("--osc `{osc}`: {expected}");
    };
    let bracketed = host.starts_with('[') && host.ends_with(']') && host.len() > 2;
    if host.is_empty() || (host.contains(':') && !bracketed) || host.contains(['/', ' ']) {
        anyhow::bail!("--osc `{osc}`: {expected}");
    }
    match port.parse::<u16>() {
        Ok(0) => anyhow::bail!("--osc `{osc}`: port 0 is no place to send to; {expected}"),
        Ok(_) if port.bytes().all(|b| b.is_ascii_digit()) => {}
        _ => anyhow::bail!("--osc `{osc}`: `{port}` is not a port (1 to 65535); {expected}"),
    }
    let addrs: Vec<SocketAddr> = osc
        .to_socket_addrs()
        .with_context(|| format!("--osc `{osc}`: expected HOST:PORT, such as 127.0.0.1:39539"))?
        .collect();
    addrs
        .into_iter()
        .next()
        .with_context(|| format!("--osc `{osc}`: the host has no address"))
}

/// `--allow-origin`: `http(s)://host[:port]`, no path; a trailing `/` is
/// dropped.
pub fn origin(s: &str) -> Result<String, ParamError> {
    let rest = s
        .strip_prefix("http://")
        .or_else(|| s.strip_prefix("https://"))
        .ok_or_else(|| {
            bad(format!(
                "expected an origin such as http://studio.local:8080, found `{s}`"
            ))
        })?;
    let rest = rest.strip_suffix('/').unwrap_or(rest);
    if rest.is_empty() || rest.contains('/') {
        return Err(bad(format!(
            "expected an origin (scheme, host and port, no path) such as http://studio.local:8080, found `{s}`"
        )));
    }
    Ok(s.trim_end_matches('/').to_string())
}

/// `serve --token`, `study serve --admin-token`: at least 8 printable
/// ASCII characters (an empty or one-letter token would open the server).
pub fn token(s: &str) -> Result<String, ParamError> {
    if s.len() < 8 || !s.chars().all(|c| c.is_ascii_graphic()) {
        return Err(bad(format!(
            "expected at least 8 printable ASCII characters without spaces, found `{s}`"
        )));
    }
    Ok(s.to_string())
}
