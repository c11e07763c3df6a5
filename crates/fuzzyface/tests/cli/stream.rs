//! `fuzzyface stream`, heard by an independent OSC receiver (python-osc,
//! `scripts/oracle/osc_receiver.py`) on loopback.

use super::{
    exports, json, no_panic, python, run, run_bytes, run_ok, run_stdin, stderr, stdout, workspace,
    Command, Stdio, Value,
};

/// One datagram: its receive time (s) and its messages `(address, args)`.
type Datagram = (f64, Vec<(String, Vec<Value>)>);

/// A receiver listening on a free port; `frames()` waits for its report.
struct Receiver {
    child: std::process::Child,
    port: u16,
}

impl Receiver {
    fn start() -> Receiver {
        use std::io::BufRead;
        let mut child = Command::new(python())
            .arg(workspace().join("scripts/oracle/osc_receiver.py"))
            .args(["1.5", "60"])
            .stdout(Stdio::piped())
            .spawn()
            .expect("start the OSC receiver");
        let mut line = String::new();
        std::io::BufReader::new(child.stdout.as_mut().unwrap())
            .read_line(&mut line)
            .unwrap();
        let port = line.trim().parse().expect("the receiver's port");
        Receiver { child, port }
    }

    /// Each datagram: its receive time and messages `[address, args]`.
    fn frames(self) -> Vec<Datagram> {
        let out = self.child.wait_with_output().unwrap();
        let v: Value = serde_json::from_slice(&out.stdout).expect("the receiver's JSON");
        v.as_array()
            .unwrap()
            .iter()
            .map(|f| {
                let msgs = f["messages"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|m| {
                        (
                            m[0].as_str().unwrap().to_string(),
                            m[1].as_array().unwrap().clone(),
                        )
                    })
                    .collect();
                (f["t"].as_f64().unwrap(), msgs)
            })
            .collect()
    }
}

const TIMELINE: &str = "duration = 1.5\n[[key]]\ntime = 0.0\nhappiness = 0.0\n[[key]]\ntime = 1.5\nhappiness = 0.9\n[[episode]]\nemotion = \"surprise\"\nonset = 0.2\napex = 0.6\noffset = 0.9\npeak = 0.8\n";

/// A timeline over VMC: one bundle a frame of the 52 ARKit names in
/// Apple's order then Apply, the values `animate --fmcv-out --output arkit`
/// gives for the same frames, at the asked rate; and as `/arkit/<name>`.
#[test]
pub(crate) fn stream_sends_arkit_weights_over_vmc_and_osc() {
    let dir = tempfile::tempdir().unwrap();
    let timeline = dir.path().join("t.toml");
    std::fs::write(&timeline, TIMELINE).unwrap();
    let tl = timeline.to_str().unwrap();
    // What the frames should carry.
    let want = exports::arkit_track(tl, "20", dir.path(), &[]);
    assert_eq!(want.len(), 31);
    let names: Vec<String> = want[0].as_object().unwrap().keys().cloned().collect();
    assert_eq!(names.len(), 52);

    let rx = Receiver::start();
    let osc = format!("127.0.0.1:{}", rx.port);
    let o = run_ok(&["stream", "--osc", &osc, "--timeline", tl, "--rate", "20"]);
    assert!(
        stdout(&o)
            .starts_with("sent 31 frames of 52 ARKit weights and the head and eyes to 127.0.0.1:"),
        "{}",
        stdout(&o)
    );
    let frames = rx.frames();
    assert_eq!(frames.len(), 31, "datagrams received");
    let motion = exports::motion_track(tl, "20", dir.path(), &[]);
    for (k, (_, msgs)) in frames.iter().enumerate() {
        assert_eq!(msgs.len(), 57, "frame {k}");
        assert_eq!(msgs[56], ("/VMC/Ext/Blend/Apply".to_string(), vec![]));
        // The head and eyes: four Unity humanoid bones, each a position
        // and a unit quaternion; the head's yaw is the model's.
        for (b, name) in ["Neck", "Head", "LeftEye", "RightEye"].iter().enumerate() {
            let (addr, args) = &msgs[52 + b];
            assert_eq!(addr, "/VMC/Ext/Bone/Pos");
            assert_eq!(args.len(), 8);
            assert_eq!(args[0].as_str().unwrap(), *name);
            let q: Vec<f64> = args[4..8].iter().map(|x| x.as_f64().unwrap()).collect();
            let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((norm - 1.0).abs() < 1e-5, "frame {k} {name}: |q| = {norm}");
        }
        // Neck and head together turn by the model's head yaw (Unity's y
        // is mirrored: a turn toward the subject's left is negative).
        let quat = |b: usize| {
            let a = &msgs[52 + b].1;
            glam::DQuat::from_xyzw(
                a[4].as_f64().unwrap(),
                a[5].as_f64().unwrap(),
                a[6].as_f64().unwrap(),
                a[7].as_f64().unwrap(),
            )
        };
        let head = quat(0) * quat(1);
        let forward = head * glam::DVec3::Z;
        let yaw = -forward.x.atan2(forward.z).to_degrees();
        let want_yaw = motion[k]["head"]["yaw"].as_f64().unwrap();
        assert!(
            (yaw - want_yaw).abs() < 0.05,
            "frame {k}: head yaw {yaw} vs {want_yaw}"
        );
        for (i, (addr, args)) in msgs[..52].iter().enumerate() {
            assert_eq!(addr, "/VMC/Ext/Blend/Val");
            // The receiver's names come in Apple's order.
            let name = args[0].as_str().unwrap();
            assert_eq!(name, expression_arkit_name(i));
            let got = args[1].as_f64().unwrap();
            let expected = want[k][name].as_f64().unwrap() as f32 as f64;
            assert!(
                (got - expected).abs() < 1e-6,
                "frame {k} {name}: {got} vs {expected}"
            );
        }
    }
    // Something moves: the smile grows, surprise comes and goes.
    let smile = |k: usize| frames[k].1[23].1[1].as_f64().unwrap();
    assert!(
        smile(30) > smile(0) + 0.3,
        "mouthSmileLeft {} -> {}",
        smile(0),
        smile(30)
    );
    // The rate: 30 intervals of 50 ms (loose: a loaded machine delays some).
    let span = frames[30].0 - frames[0].0;
    assert!(
        (1.2..2.2).contains(&span),
        "31 frames at 20/s took {span} s"
    );

    let rx = Receiver::start();
    let osc = format!("127.0.0.1:{}", rx.port);
    run_ok(&[
        "stream",
        "--osc",
        &osc,
        "--timeline",
        tl,
        "--rate",
        "10",
        "--protocol",
        "arkit-osc",
    ]);
    let frames = rx.frames();
    assert_eq!(frames.len(), 16);
    let (addr, args) = &frames[15].1[23];
    assert_eq!(addr, "/arkit/mouthSmileLeft");
    assert_eq!(args.len(), 1);
    assert!(
        (args[0].as_f64().unwrap() - want[30]["mouthSmileLeft"].as_f64().unwrap()).abs() < 1e-6
    );
}

fn expression_arkit_name(i: usize) -> &'static str {
    expression::ARKIT[i]
}

/// ESV lines from stdin: the newest is sent at each tick; a bad line is
/// reported with its number and skipped (exit status 1); bad flags name
/// themselves.
#[test]
pub(crate) fn stream_reads_esv_lines_and_reports_bad_ones() {
    let rx = Receiver::start();
    let osc = format!("127.0.0.1:{}", rx.port);
    let o = run_stdin(
        &["stream", "--osc", &osc, "--jsonl", "--rate", "50"],
        "{\"anger\": 0.8}\n{\"anger\": 7}\n{\"happiness\": 0.9}\n",
    );
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("stdin line 2: "), "{}", stderr(&o));
    assert!(stderr(&o).contains("anger"), "{}", stderr(&o));
    let frames = rx.frames();
    assert!(!frames.is_empty());
    // The last frame is the happy face.
    let last = &frames.last().unwrap().1;
    let smile = last[23].1[1].as_f64().unwrap();
    let want = json(&["fmcv", "--json", "--happiness", "0.9", "--output", "arkit"]);
    assert!((smile - want["arkit"]["mouthSmileLeft"].as_f64().unwrap()).abs() < 1e-6);
    // Lines are checked as `fmcv --jsonl` checks them: bytes that are not
    // UTF-8 are reported, not read past.
    let o = run_bytes(
        &["stream", "--osc", "127.0.0.1:9", "--jsonl", "--rate", "50"],
        b"\xef\xbb\xbf{\"anger\": 0.5}\n{\"anger\": \xff}\n".to_vec(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("stdin line 2: not UTF-8"),
        "{}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("stdin line 1"), "{}", stderr(&o));
    for (args, message) in [
        (
            &["stream", "--osc", "nowhere", "--jsonl"][..],
            "--osc `nowhere`: expected HOST:PORT",
        ),
        (
            &["stream", "--osc", "127.0.0.1:9"][..],
            "give --timeline FILE or --jsonl",
        ),
        (
            &["stream", "--osc", "127.0.0.1:9", "--jsonl", "--rate", "0"][..],
            "--rate",
        ),
        (
            &["stream", "--osc", "127.0.0.1:9", "--jsonl", "--say", "hi"][..],
            "--timeline",
        ),
    ] {
        let o = run(args);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(message), "{args:?}: {}", stderr(&o));
    }
}

/// A malformed `--osc` is refused before any name is looked up, and port
/// 0 is no destination (it "sent" to nowhere and reported success).
#[test]
pub(crate) fn malformed_osc_targets_are_refused_before_any_lookup() {
    for (bad, says) in [
        (":9", "expected HOST:PORT"),
        ("127.0.0.1:29539:1", "expected HOST:PORT"),
        ("127.0.0.1:0", "port 0 is no place to send to"),
        ("127.0.0.1:x", "`x` is not a port"),
        ("127.0.0.1:+9", "`+9` is not a port"),
        ("no-port", "expected HOST:PORT"),
        ("a b:9", "expected HOST:PORT"),
    ] {
        let o = super::run(&["stream", "--osc", bad, "--jsonl"]);
        super::no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "--osc {bad}");
        let e = super::stderr(&o);
        assert!(
            e.contains(&format!("--osc `{bad}`")) && e.contains(says),
            "--osc {bad}: {e}"
        );
        assert!(
            !e.contains("failed to lookup"),
            "--osc {bad} was looked up: {e}"
        );
    }
}

/// Item 16: streaming to a port where nothing listens reported "sent 93
/// frames" with status 0; the refusals are reported and the status is 1.
#[test]
pub(crate) fn a_closed_port_is_reported_not_called_sent() {
    // A port that was free a moment ago: nothing listens there.
    let port = std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let osc = format!("127.0.0.1:{port}");
    let o = super::run_stdin(
        &["stream", "--osc", &osc, "--jsonl", "--rate", "60"],
        &"{\"happiness\": 0.5}\n".repeat(20),
    );
    super::no_panic(&o);
    let e = super::stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains(&format!("{osc} refused the frames")), "{e}");
    assert!(e.contains("nothing listens there"), "{e}");
}

/// ESV lines may say the conversation's state, which the living face
/// follows; a bad state is reported with its line and skipped.
#[test]
pub(crate) fn stream_lines_carry_the_conversations_state() {
    let rx = Receiver::start();
    let osc = format!("127.0.0.1:{}", rx.port);
    let o = run_stdin(
        &["stream", "--osc", &osc, "--jsonl", "--rate", "50"],
        "{\"happiness\": 0.5, \"state\": \"speaking\"}\n{\"anger\": 0.2, \"state\": \"asleep\"}\n{\"happiness\": 0.4, \"state\": 3}\n{\"happiness\": 0.6, \"state\": \"listening\"}\n",
    );
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("stdin line 2: field `state`: unknown state `asleep`; expected idle, listening or speaking"), "{e}");
    assert!(e.contains("stdin line 3: field `state`: expected \"idle\", \"listening\" or \"speaking\", found 3"), "{e}");
    assert!(
        !e.contains("stdin line 1") && !e.contains("stdin line 4"),
        "{e}"
    );
    assert!(!rx.frames().is_empty());
}

/// `stream --bml BLOCK.xml` plays a BML block as a timeline: the receiver
/// hears one bundle a frame with the ARKit weights `animate BLOCK.xml`
/// gives for the same frames.
#[test]
pub(crate) fn stream_plays_a_bml_block() {
    let dir = tempfile::tempdir().unwrap();
    let block = super::example("greeting.xml");
    let want = exports::arkit_track(&block, "10", dir.path(), &[]);
    let rx = Receiver::start();
    let osc = format!("127.0.0.1:{}", rx.port);
    let o = run_ok(&["stream", "--osc", &osc, "--bml", &block, "--rate", "10"]);
    assert!(
        stdout(&o).starts_with(&format!("sent {} frames", want.len())),
        "{}",
        stdout(&o)
    );
    let frames = rx.frames();
    assert_eq!(frames.len(), want.len());
    let smile = |k: usize| {
        frames[k]
            .1
            .iter()
            .find(|m| m.1[0].as_str() == Some("mouthSmileLeft"))
            .unwrap()
            .1[1]
            .as_f64()
            .unwrap()
    };
    let k = want.len() / 2;
    let expected = want[k]["mouthSmileLeft"].as_f64().unwrap() as f32 as f64;
    assert!(
        expected > 0.2 && (smile(k) - expected).abs() < 1e-6,
        "{} vs {expected}",
        smile(k)
    );
}

/// `stream --bml -` plays blocks from stdin as they come: APPEND waits for
/// what plays, each block's feedback comes on stdout in time order, a bad
/// block is reported with its place in the input (and its PARSING_FAILED
/// feedback) and the stream goes on; the receiver hears the nod and then
/// the raised brows; the exit status says a block was refused.
#[test]
pub(crate) fn stream_plays_bml_blocks_from_stdin() {
    let rx = Receiver::start();
    let osc = format!("127.0.0.1:{}", rx.port);
    let ns = r#"xmlns="http://www.bml-initiative.org/bml/bml-1.0""#;
    let input = format!(
        "<bml {ns} id=\"a\">\n  <head id=\"h\" lexeme=\"NOD\" repetition=\"2\" start=\"0\" end=\"1\"/>\n</bml>\n\
         <bml {ns} id=\"bad\">\n  <gaze id=\"g\" target=\"the moon\"/>\n</bml>\n\
         <bml {ns} id=\"b\" composition=\"APPEND\">\n  <faceLexeme id=\"f\" lexeme=\"RAISE_BROWS\" amount=\"0.9\" start=\"0\" end=\"0.8\"/>\n</bml>\n"
    );
    let o = run_stdin(
        &[
            "stream", "--osc", &osc, "--bml", "-", "--rate", "20", "--still",
        ],
        &input,
    );
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("stdin block 2 (from stdin line 4): stdin block 2:2:3:")
            && err.contains("no gaze target"),
        "{err}"
    );
    assert!(
        err.contains("sent ") && err.contains("1 block(s) or line(s)"),
        "{err}"
    );
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    let global = |id: &str| -> f64 {
        let l = lines
            .iter()
            .find(|l| l.contains(&format!("id=\"{id}\"")))
            .unwrap_or_else(|| panic!("no {id}: {out}"));
        let v = l.split("globalTime=\"").nth(1).unwrap();
        v[..v.find('"').unwrap()].parse().unwrap()
    };
    assert!(lines.iter().all(|l| l.starts_with('<')), "{out}");
    assert!(out.contains("PARSING_FAILED"), "{out}");
    // (a starts on the tick after its lines arrive.)
    let a = global("a:start");
    assert!(a < 0.5, "{out}");
    assert!((global("a:end") - a - 1.0).abs() < 1e-6, "{out}");
    assert!((global("b:start") - global("a:end")).abs() < 1e-6, "{out}");
    assert!(
        (global("b:end") - global("b:start") - 0.8).abs() < 1e-6,
        "{out}"
    );
    let frames = rx.frames();
    // 20 a second until b's end (on a busy machine the tick that falls on
    // the end can come a hair before it, and one more frame follows).
    let want = ((global("b:end") * 20.0).round()) as usize + 1;
    assert!(
        (want..=want + 1).contains(&frames.len()),
        "{} frames, {want} wanted: {out}",
        frames.len()
    );
    let k = |t: f64| (t * 20.0).round() as usize;
    let weight = |k: usize, name: &str| {
        frames[k]
            .1
            .iter()
            .find(|m| m.1[0].as_str() == Some(name))
            .map_or(0.0, |m| m.1[1].as_f64().unwrap())
    };
    let head = |k: usize| {
        frames[k]
            .1
            .iter()
            .find(|m| m.0 == "/VMC/Ext/Bone/Pos" && m.1[0].as_str() == Some("Head"))
            // The rotation's angle, degrees, from the quaternion's w.
            .map(|m| 2.0 * m.1[7].as_f64().unwrap().abs().min(1.0).acos().to_degrees())
            .unwrap()
    };
    let nodding = (k(a)..k(a + 1.0)).map(head).fold(0.0, f64::max);
    assert!(nodding > 2.0, "the head turned {nodding} degrees");
    assert!(head(k(a + 1.4)) < 0.01, "{}", head(k(a + 1.4)));
    assert!(weight(k(a + 0.5), "browInnerUp") < 0.05);
    let raised = weight(k(a + 1.4), "browInnerUp");
    assert!(raised > 0.3, "{raised}");
}

/// `stream --jsonl` lines may name declared emotions: the receiver hears
/// contempt's one-sided smile as `fmcv --emotion contempt=0.9` gives it,
/// and a bad declared line is reported with its number.
#[test]
pub(crate) fn stream_lines_take_declared_emotions() {
    let rx = Receiver::start();
    let osc = format!("127.0.0.1:{}", rx.port);
    let o = run_stdin(
        &[
            "stream", "--osc", &osc, "--jsonl", "--rate", "50", "--still",
        ],
        "{\"contempt\": 7}\n{\"contempt\": 0.9, \"state\": \"listening\"}\n",
    );
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("stdin line 1: contempt: 7 is out of range"),
        "{}",
        stderr(&o)
    );
    let frames = rx.frames();
    let last = &frames.last().unwrap().1;
    let weight = |name: &str| {
        last.iter()
            .find(|m| m.1[0].as_str() == Some(name))
            .map(|m| m.1[1].as_f64().unwrap())
            .unwrap()
    };
    let want = json(&[
        "fmcv",
        "--json",
        "--emotion",
        "contempt=0.9",
        "--output",
        "arkit",
    ]);
    let left = want["arkit"]["mouthSmileLeft"].as_f64().unwrap();
    // Contempt is one-sided: the left smile, not the right.
    assert!(
        left > 0.1 && left > want["arkit"]["mouthSmileRight"].as_f64().unwrap() + 0.1,
        "{want}"
    );
    assert!(
        (weight("mouthSmileLeft") - left).abs() < 1e-6,
        "{} vs {left}",
        weight("mouthSmileLeft")
    );
    assert!(weight("mouthSmileRight") < left - 0.1);
}
