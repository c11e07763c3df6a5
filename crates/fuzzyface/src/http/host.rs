//! Names of hosts, as the guards read them from `Host` and `Origin`
//! headers and from `--host`: the one place that says what "this machine"
//! is.

/// `host:port` -> `host`; `[v6]:port` -> `[v6]`; a name without a port
/// as it is.
pub fn strip_port(host: &str) -> &str {
    if host.starts_with('[') {
        return host.split_inclusive(']').next().unwrap_or(host);
    }
    host.rsplit_once(':')
        .filter(|(_, port)| port.bytes().all(|b| b.is_ascii_digit()))
        .map_or(host, |(h, _)| h)
}

/// `http://host:port/...` -> `host:port`.
pub fn origin_host(origin: &str) -> &str {
    let rest = origin.split_once("://").map_or(origin, |(_, r)| r);
    rest.split('/').next().unwrap_or(rest)
}

/// Whether `name` (no port) is `localhost` or a loopback address, with or
/// without the brackets of an IPv6 literal.
pub fn is_loopback(name: &str) -> bool {
    name.eq_ignore_ascii_case("localhost")
        || name
            .trim_start_matches('[')
            .trim_end_matches(']')
            .parse::<std::net::IpAddr>()
            .is_ok_and(|ip| ip.is_loopback())
}

/// Whether `name` (no port) is an IP address, with or without the
/// brackets of an IPv6 literal.
pub fn is_address(name: &str) -> bool {
    name.parse::<std::net::IpAddr>().is_ok()
        || name
            .strip_prefix('[')
            .and_then(|n| n.strip_suffix(']'))
            .is_some_and(|n| n.parse::<std::net::Ipv6Addr>().is_ok())
}

#[cfg(test)]
mod tests {
    use super::{is_address, is_loopback, origin_host, strip_port};

    #[test]
    fn names() {
        assert_eq!(strip_port("localhost:8080"), "localhost");
        assert_eq!(strip_port("[::1]:80"), "[::1]");
        assert_eq!(strip_port("example.org"), "example.org");
        assert_eq!(origin_host("http://a.b:9/x"), "a.b:9");
        for yes in [
            "localhost",
            "LOCALHOST",
            "127.0.0.1",
            "127.3.2.1",
            "[::1]",
            "::1",
        ] {
            assert!(is_loopback(yes), "{yes}");
        }
        for no in ["0.0.0.0", "192.168.1.5", "localhost.evil.example", "", "::"] {
            assert!(!is_loopback(no), "{no}");
        }
        assert!(is_address("[fe80::1]") && is_address("10.0.0.1") && !is_address("a.b"));
    }
}
