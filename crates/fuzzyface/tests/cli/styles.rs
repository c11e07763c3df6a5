//! Agent styles on the command line: `--style` on the commands, `style
//! list|show|fit`, and their errors.

use super::{no_panic, run, run_ok, run_stdin, stderr, stdout, Value};

/// ESV lines of one or two emotions, seeded.
fn esv_lines(n: usize, seed: u64) -> Vec<String> {
    let names = [
        "sadness",
        "happiness",
        "anger",
        "fear",
        "disgust",
        "surprise",
    ];
    let mut s = seed;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|k| {
            let a = (next() * 6.0) as usize % 6;
            let mut line = format!("{{\"{}\": {:.3}", names[a], 0.15 + 0.85 * next());
            if k % 2 == 1 {
                let b = (a + 1 + (next() * 5.0) as usize % 5) % 6;
                line += &format!(", \"{}\": {:.3}", names[b], 0.15 + 0.8 * next());
            }
            line + "}"
        })
        .collect()
}

/// The FMCV objects `fmcv --jsonl` gives for `lines` with `extra` flags.
fn fmcvs(lines: &[String], extra: &[&str]) -> Vec<Value> {
    let mut args = vec!["fmcv", "--jsonl"];
    args.extend_from_slice(extra);
    let o = run_stdin(&args, &(lines.join("\n") + "\n"));
    no_panic(&o);
    assert!(o.status.success(), "{}", stderr(&o));
    stdout(&o)
        .lines()
        .map(|l| serde_json::from_str::<Value>(l).unwrap()["fmcv"].clone())
        .collect()
}

/// `--style paper` is today's output byte for byte; a built-in and the
/// file `style show` prints of it give the same FMCVs; `explain` says what
/// the style changed.
#[test]
pub(crate) fn styles_on_the_commands() {
    let lines = esv_lines(40, 7);
    let input = lines.join("\n") + "\n";
    let plain = run_stdin(&["fmcv", "--jsonl"], &input);
    let paper = run_stdin(&["fmcv", "--jsonl", "--style", "paper"], &input);
    assert_eq!(plain.stdout, paper.stdout);
    let list = stdout(&run_ok(&["style", "list"]));
    assert_eq!(list, "paper\nexpressive\nreserved\nwry\n");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("mine.toml");
    std::fs::write(&file, run_ok(&["style", "show", "reserved"]).stdout).unwrap();
    let named = run_stdin(&["fmcv", "--jsonl", "--style", "reserved"], &input);
    let filed = run_stdin(
        &["fmcv", "--jsonl", "--style", file.to_str().unwrap()],
        &input,
    );
    assert!(named.status.success() && named.stdout == filed.stdout);
    assert_ne!(named.stdout, plain.stdout);
    let e = stdout(&run_ok(&[
        "explain",
        "--happiness",
        "0.6",
        "--style",
        "reserved",
    ]));
    assert!(
        e.contains("style     reserved")
            && e.contains("before the rules: happiness 0.600 -> 0.400")
            && e.contains("zygomatic_major 0.416 -> 0.312"),
        "{e}"
    );
    let j: Value = serde_json::from_str(&stdout(&run_ok(&[
        "explain",
        "--happiness",
        "0.6",
        "--style",
        "reserved",
        "--json",
    ])))
    .unwrap();
    assert_eq!(j["style"]["name"], "reserved");
    assert_eq!(j["selection"], "single");
    // Errors: an unknown name lists the built-ins; a bad file is located.
    let o = run(&["fmcv", "--happiness", "0.5", "--style", "shy"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--style: shy: no such style")
            && stderr(&o).contains("paper, expressive, reserved, wry"),
        "{}",
        stderr(&o)
    );
    std::fs::write(&file, "[muscle.jaw]\nasymmetry = 0.3\n").unwrap();
    let o = run(&[
        "render",
        "--happiness",
        "0.5",
        "--style",
        file.to_str().unwrap(),
        "-o",
        dir.path().join("x.png").to_str().unwrap(),
    ]);
    assert!(
        stderr(&o).contains("mine.toml:2:13: muscle.jaw.asymmetry: jaw has no left and right"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("x.png").exists());
}

/// The asymmetric built-in draws each side of a paired muscle as its
/// asymmetry says: the render is byte for byte the one of the same muscles
/// set per side by hand (left `c (1 + a)`, right `c (1 - a)` of the
/// paper's `c`), and not the paper's.
#[test]
pub(crate) fn the_wry_style_is_lopsided() {
    let dir = tempfile::tempdir().unwrap();
    let png = |args: &[&str], name: &str| {
        let out = dir.path().join(name);
        let mut a = vec!["render", "--size", "96", "-o", out.to_str().unwrap()];
        a.extend_from_slice(args);
        run_ok(&a);
        std::fs::read(out).unwrap()
    };
    let f = &fmcvs(&["{\"happiness\": 0.7}".to_string()], &[])[0];
    // wry's asymmetries (crates/expression/src/style/wry.toml).
    let asym = [
        ("zygomatic_major", 0.45),
        ("zygomatic_minor", 0.4),
        ("risorius", 0.35),
        ("triangularis", 0.3),
        ("frontalis_lateralis", -0.35),
    ];
    let mut list = Vec::new();
    for (m, v) in f.as_object().unwrap() {
        let c = v.as_f64().unwrap();
        match asym.iter().find(|a| a.0 == m) {
            Some(&(_, a)) => {
                list.push(format!("{m}:left={:?}", (c * (1.0 + a)).clamp(0.0, 1.0)));
                list.push(format!("{m}:right={:?}", (c * (1.0 - a)).clamp(0.0, 1.0)));
            }
            None => list.push(format!("{m}={c:?}")),
        }
    }
    let wry = png(&["--happiness", "0.7", "--style", "wry"], "wry.png");
    let by_hand = png(&["--fmcv", &list.join(",")], "hand.png");
    let paper = png(&["--happiness", "0.7"], "paper.png");
    assert!(wry == by_hand, "wry's render is not its sides set by hand");
    assert!(wry != paper);
}

/// `style fit` learns a hidden style back from 200 of its examples (a
/// fifth held out) to a hold-out MAE of at most 0.01, and the fitted file
/// gives the hidden style's faces on new ESVs; examples of `paper` fit to
/// no change; a bad example line is located.
#[test]
pub(crate) fn style_fit_learns_a_style_back() {
    let dir = tempfile::tempdir().unwrap();
    let hidden = dir.path().join("hidden.toml");
    std::fs::write(
        &hidden,
        "[emotion.happiness]\ngain = 1.3\ngamma = 0.8\n[emotion.anger]\ngain = 0.8\ngamma = 1.3\n\
         [emotion.sadness]\ngain = 1.2\n[emotion.surprise]\ngamma = 0.7\n\
         [muscle.zygomatic_major]\ngain = 0.8\nceiling = 0.7\n[muscle.jaw]\ngain = 1.4\n\
         [muscle.frontalis_medialis]\ngain = 1.2\n[muscle.corrugator_supercilii]\ngain = 0.6\n",
    )
    .unwrap();
    let lines = esv_lines(200, 11);
    let shown = fmcvs(&lines, &["--style", hidden.to_str().unwrap()]);
    let examples: String = lines
        .iter()
        .zip(&shown)
        .map(|(e, f)| format!("{{\"esv\": {e}, \"fmcv\": {f}}}\n"))
        .collect();
    let ex = dir.path().join("ex.jsonl");
    std::fs::write(&ex, examples).unwrap();
    let fitted = dir.path().join("agent.toml");
    let o = run_ok(&[
        "style",
        "fit",
        ex.to_str().unwrap(),
        "-o",
        fitted.to_str().unwrap(),
        "--seed",
        "3",
    ]);
    assert!(std::fs::read_to_string(&fitted)
        .unwrap()
        .starts_with("# fuzzyface agent style `agent`"));
    let out = stdout(&o);
    assert!(
        out.starts_with("200 examples from") && out.contains("160 fitted, 40 held out (seed 3)"),
        "{out}"
    );
    let held: f64 = out
        .lines()
        .find_map(|l| l.trim().strip_prefix("held out"))
        .and_then(|l| l.split("->").nth(1))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("{out}"));
    assert!(held <= 0.01, "{out}");
    // On new ESVs the fitted style shows what the hidden one does.
    let fresh = esv_lines(60, 99);
    let a = fmcvs(&fresh, &["--style", hidden.to_str().unwrap()]);
    let b = fmcvs(&fresh, &["--style", fitted.to_str().unwrap()]);
    let (mut sum, mut n) = (0.0, 0);
    for (x, y) in a.iter().zip(&b) {
        for (k, v) in x.as_object().unwrap() {
            sum += (v.as_f64().unwrap() - y[k].as_f64().unwrap()).abs();
            n += 1;
        }
    }
    assert!(
        sum / (n as f64) < 0.01,
        "MAE on new ESVs {}",
        sum / n as f64
    );
    // Examples of the paper's own faces change nothing.
    let paper: String = lines
        .iter()
        .zip(fmcvs(&lines, &[]))
        .map(|(e, f)| format!("{{\"esv\": {e}, \"fmcv\": {f}}}\n"))
        .collect();
    std::fs::write(&ex, paper).unwrap();
    let o = run_ok(&[
        "style",
        "fit",
        ex.to_str().unwrap(),
        "-o",
        fitted.to_str().unwrap(),
    ]);
    assert!(
        stdout(&o).contains("no parameter changed"),
        "{}",
        stdout(&o)
    );
    // A bad line: its number, field and what is valid; nothing written.
    std::fs::write(&ex, "{\"esv\": {\"anger\": 0.5}, \"au\": {\"AU4\": 0.5}}\n\n{\"esv\": {\"anger\": 0.5}, \"fmcv\": {\"nose\": 0.5}}\n").unwrap();
    let bad = dir.path().join("bad.toml");
    let o = run(&[
        "style",
        "fit",
        ex.to_str().unwrap(),
        "-o",
        bad.to_str().unwrap(),
    ]);
    no_panic(&o);
    assert!(
        stderr(&o).contains("ex.jsonl:3: field `fmcv.nose`: unknown name; expected a muscle"),
        "{}",
        stderr(&o)
    );
    assert!(!bad.exists());
}

/// The API bodies take a built-in style by name (`style`): `/api/fmcv`
/// answers what `fmcv --style` prints, `/api/explain` says what it
/// changed, `/api/render` draws it; a name that is no built-in, or no
/// string, is a 400 naming the field.
#[test]
pub(crate) fn the_api_takes_a_style_in_the_body() {
    let s = super::Server::start(&[]);
    let (status, _, body) = s.post("/api/fmcv", r#"{"happiness": 0.6, "style": "reserved"}"#);
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
    let cli = run_ok(&[
        "fmcv",
        "--happiness",
        "0.6",
        "--style",
        "reserved",
        "--json",
    ]);
    let a: Value = serde_json::from_slice(&body).unwrap();
    let b: Value = serde_json::from_str(&stdout(&cli)).unwrap();
    assert_eq!(a["fmcv"], b["fmcv"]);
    let (_, _, plain) = s.post("/api/fmcv", r#"{"happiness": 0.6}"#);
    assert_ne!(
        serde_json::from_slice::<Value>(&plain).unwrap()["fmcv"],
        a["fmcv"]
    );
    let (status, _, body) = s.post("/api/explain", r#"{"happiness": 0.6, "style": "reserved"}"#);
    assert_eq!(status, 200);
    let e: Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(e["style"]["name"], "reserved");
    let (_, _, wry) = s.post(
        "/api/render?size=64",
        r#"{"happiness": 0.7, "style": "wry"}"#,
    );
    let (_, _, paper) = s.post("/api/render?size=64", r#"{"happiness": 0.7}"#);
    assert!(wry.starts_with(b"\x89PNG") && wry != paper);
    for (body, says) in [
        (r#"{"happiness": 0.6, "style": "shy"}"#, "field `style`: `shy` is no built-in style; expected one of paper, expressive, reserved, wry"),
        (r#"{"happiness": 0.6, "style": 3}"#, "field `style`: expected a style's name"),
        (r#"{"happiness": 0.6, "style": "/etc/passwd"}"#, "is no built-in style"),
    ] {
        let (status, _, answer) = s.post("/api/fmcv", body);
        let text = String::from_utf8_lossy(&answer);
        assert!(status == 400 && text.contains(says), "{body}: {status} {text}");
    }
}

/// A style file's breakpoints move an emotion's intensity sets on the
/// command line: anger at 0.4 under "medium at 0.4" is anger at 0.5 in
/// the paper; `style show` writes them back; bad ones are located errors.
#[test]
pub(crate) fn style_breakpoints_on_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("early.toml");
    std::fs::write(
        &file,
        "name = \"early\"\n[emotion.anger]\nbreakpoints = [0.0, 0.2, 0.4, 0.7, 1.0]\n",
    )
    .unwrap();
    let f = file.to_str().unwrap();
    let json = |args: &[&str]| -> Value { serde_json::from_str(&stdout(&run_ok(args))).unwrap() };
    let styled = json(&["fmcv", "--json", "--anger", "0.4", "--style", f]);
    let paper = json(&["fmcv", "--json", "--anger", "0.5"]);
    assert_eq!(styled["fmcv"], paper["fmcv"]);
    let shown = stdout(&run_ok(&["style", "show", f]));
    assert!(
        shown.contains("[emotion.anger]\ngain = 1.0\ngamma = 1.0\nmood = 0.0\nbreakpoints = [0.0, 0.2, 0.4, 0.7, 1.0]"),
        "{shown}"
    );
    std::fs::write(
        &file,
        "[emotion.anger]\nbreakpoints = [0.0, 0.2, 0.2, 0.7, 1.0]\n",
    )
    .unwrap();
    let o = run(&["fmcv", "--anger", "0.4", "--style", f]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("early.toml:2:15: emotion.anger.breakpoints: [0.0, 0.2, 0.2, 0.7, 1.0] are no breakpoints"),
        "{}",
        stderr(&o)
    );
}
