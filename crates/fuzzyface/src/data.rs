//! The example files built into the binary (`crates/fuzzyface/data/`,
//! which `examples/` links to): the viewer's example timeline and what
//! `fuzzyface examples` writes.

/// Name and text of each example file.
pub const EXAMPLES: [(&str, &str); 7] = [
    ("timeline.toml", TIMELINE),
    ("living.toml", include_str!("../data/living.toml")),
    (
        "display-rules.toml",
        include_str!("../data/display-rules.toml"),
    ),
    ("visemes.txt", include_str!("../data/visemes.txt")),
    ("heater.fll", include_str!("../data/heater.fll")),
    ("greeting.xml", include_str!("../data/greeting.xml")),
    (
        "agent-examples.jsonl",
        include_str!("../data/agent-examples.jsonl"),
    ),
];

/// The example timeline (10 s).
pub const TIMELINE: &str = include_str!("../data/timeline.toml");
