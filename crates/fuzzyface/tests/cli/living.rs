//! The living face from the command line: posed stills (`render --gaze
//! --head --blink`), liveliness in `animate` (on by default, `--still`,
//! `--seed`), the timeline's `[[gaze]]`, `[[head]]`, `[[blink]]` and
//! `[[state]]` sections, and the new members of `--fmcv-out`.

use super::{no_panic, read_jsonl, run, run_ok, stderr};
use serde_json::Value;
use std::path::Path;

fn frames(dir: &Path, timeline: &str, extra: &[&str]) -> Vec<Value> {
    let tl = dir.join("live.toml");
    std::fs::write(&tl, timeline).unwrap();
    let track = dir.join("live.jsonl");
    let mut args = vec![
        "animate",
        tl.to_str().unwrap(),
        "--size",
        "16",
        "--supersample",
        "1",
        "--fmcv-out",
        track.to_str().unwrap(),
        "-o",
    ];
    let out = dir.join("frames.gif");
    args.push(out.to_str().unwrap());
    args.extend_from_slice(extra);
    run_ok(&args);
    read_jsonl(&track)
}

const LISTENING: &str = "duration = 20.0\n[[state]]\ntime = 0.0\nstate = \"listening\"\n";

fn motion(l: &Value) -> [f64; 7] {
    [
        l["gaze"]["yaw"].as_f64().unwrap(),
        l["gaze"]["pitch"].as_f64().unwrap(),
        l["blink"].as_f64().unwrap(),
        l["head"]["yaw"].as_f64().unwrap(),
        l["head"]["pitch"].as_f64().unwrap(),
        l["head"]["roll"].as_f64().unwrap(),
        l["breath"].as_f64().unwrap(),
    ]
}

#[test]
fn animate_is_alive_by_default_still_with_still_and_seeded_by_seed() {
    let dir = tempfile::tempdir().unwrap();
    let lines = frames(dir.path(), LISTENING, &[]);
    assert_eq!(lines.len(), 501);
    assert!(lines.iter().all(|l| l["state"] == "listening"));
    let m: Vec<[f64; 7]> = lines.iter().map(motion).collect();
    let blinks = m
        .windows(2)
        .filter(|w| w[0][2] < 0.5 && w[1][2] >= 0.5)
        .count();
    assert!(
        (2..=10).contains(&blinks),
        "{blinks} blinks in 20 s of listening"
    );
    assert!(m.iter().any(|x| x[0].abs() > 2.0), "the eyes move");
    assert!(m.iter().any(|x| x[3].abs() > 0.3), "the head moves");
    let breath: Vec<f64> = m.iter().map(|x| x[6]).collect();
    assert!(
        breath.iter().cloned().fold(0.0, f64::max) > 0.95
            && breath.iter().cloned().fold(1.0, f64::min) < 0.05
    );
    // --still: nothing of the agent's own.
    let still = frames(dir.path(), LISTENING, &["--still"]);
    assert!(
        still.iter().all(|l| motion(l) == [0.0; 7]),
        "--still moves nothing"
    );
    // --seed draws another behaviour; the same seed the same one.
    let other = frames(dir.path(), LISTENING, &["--seed", "7"]);
    assert_ne!(other.iter().map(motion).collect::<Vec<_>>(), m);
    let again = frames(dir.path(), LISTENING, &[]);
    assert_eq!(again.iter().map(motion).collect::<Vec<_>>(), m);
}

#[test]
fn scripted_events_play_even_when_still() {
    let dir = tempfile::tempdir().unwrap();
    let tl = "duration = 6.0\n\
        [[blink]]\ntime = 1.0\n\
        [[gaze]]\ntime = 2.0\ntarget = \"left\"\nduration = 1.0\n\
        [[head]]\ntime = 4.0\ngesture = \"NOD\"\namplitude = 10.0\nrepetitions = 1\nperiod = 1.0\n\
        [[state]]\ntime = 3.0\nstate = \"speaking\"\n";
    let lines = frames(dir.path(), tl, &["--still", "--output", "arkit"]);
    let at = |t: f64| {
        lines
            .iter()
            .find(|l| (l["time"].as_f64().unwrap() - t).abs() < 1e-6)
            .unwrap()
    };
    assert!(at(1.12)["blink"].as_f64().unwrap() > 0.99);
    assert_eq!(at(0.8)["blink"].as_f64().unwrap(), 0.0);
    assert!((at(2.6)["gaze"]["yaw"].as_f64().unwrap() - 25.0).abs() < 1e-9);
    // The ARKit weights carry the gaze and the blink.
    assert!((at(2.6)["arkit"]["eyeLookOutLeft"].as_f64().unwrap() - 25.0 / 35.0).abs() < 1e-9);
    assert_eq!(at(2.6)["arkit"]["eyeLookInLeft"].as_f64().unwrap(), 0.0);
    assert!(at(1.12)["arkit"]["eyeBlinkRight"].as_f64().unwrap() > 0.99);
    assert!(
        (at(4.48)["head"]["pitch"].as_f64().unwrap() + 10.0).abs() < 0.1,
        "the nod's bottom"
    );
    assert_eq!(at(2.0)["state"], "idle");
    assert_eq!(at(3.2)["state"], "speaking");
}

#[test]
fn speech_makes_the_state_speaking_while_it_sounds() {
    let dir = tempfile::tempdir().unwrap();
    let lines = frames(
        dir.path(),
        LISTENING,
        &["--say", "hello there", "--say-at", "5"],
    );
    let state = |t: f64| {
        lines
            .iter()
            .find(|l| (l["time"].as_f64().unwrap() - t).abs() < 1e-6)
            .unwrap()["state"]
            .clone()
    };
    assert_eq!(state(2.0), "listening");
    assert_eq!(state(5.4), "speaking");
    assert_eq!(state(15.0), "listening");
}

#[test]
fn bad_living_sections_are_located_errors() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "[[gaze]]\ntime = 1.0\ntarget = \"sideways\"\n",
            "live.toml:3:10",
            "unknown gaze target `sideways`",
        ),
        (
            "[[gaze]]\ntime = 1.0\nyaw = 50.0\n",
            "live.toml:3:7",
            "gaze[0].yaw",
        ),
        ("[[gaze]]\ntime = 1.0\n", "live.toml:1:1", "needs a target"),
        (
            "[[head]]\ntime = 1.0\ngesture = \"WAVE\"\n",
            "live.toml:3:11",
            "expected one of NOD, SHAKE, TILT_LEFT, TILT_RIGHT",
        ),
        (
            "[[head]]\ntime = 1.0\nroll = 30.0\n",
            "live.toml:3:8",
            "outside [-20, 20] degrees",
        ),
        (
            "[[head]]\ntime = 1.0\ngesture = \"NOD\"\nrepetitions = 0\n",
            "live.toml:4:15",
            "expected 1 to 20",
        ),
        (
            "[[state]]\ntime = 1.0\nstate = \"sleeping\"\n",
            "live.toml:3:9",
            "expected idle, listening or speaking",
        ),
        ("[[blink]]\ntime = -1.0\n", "live.toml:2:8", "blink[0].time"),
    ];
    for (text, place, what) in cases {
        let tl = dir.path().join("live.toml");
        std::fs::write(&tl, text).unwrap();
        let o = run(&[
            "animate",
            tl.to_str().unwrap(),
            "-o",
            dir.path().join("x.gif").to_str().unwrap(),
        ]);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{text}");
        let e = stderr(&o);
        assert!(e.contains(place) && e.contains(what), "{text}: {e}");
    }
}

#[test]
fn render_poses_a_still_and_refuses_bad_angles() {
    let dir = tempfile::tempdir().unwrap();
    let png = |name: &str, extra: &[&str]| {
        let p = dir.path().join(name);
        let mut args = vec!["render", "--size", "64", "-o", p.to_str().unwrap()];
        args.extend_from_slice(extra);
        run_ok(&args);
        std::fs::read(&p).unwrap()
    };
    let rest = png("rest.png", &[]);
    let left = png("left.png", &["--gaze", "30,0"]);
    let right = png("right.png", &["--gaze=-30,0"]);
    let head = png("head.png", &["--head", "20,-10,5", "--happiness", "0.5"]);
    let blink = png("blink.png", &["--blink", "1"]);
    for (name, img) in [
        ("gaze left", &left),
        ("gaze right", &right),
        ("head", &head),
        ("blink", &blink),
    ] {
        assert_ne!(img, &rest, "{name} looks like the rest face");
    }
    assert_ne!(left, right);
    for (flag, value, want) in [
        ("--gaze", "50,0", "yaw 50 is outside [-35, 35] degrees"),
        ("--gaze", "10", "expected 2 angles in degrees, YAW,PITCH"),
        (
            "--gaze",
            "x,0",
            "yaw: expected a number of degrees, found `x`",
        ),
        ("--head", "0,0,30", "roll 30 is outside [-20, 20] degrees"),
        (
            "--head",
            "0,0",
            "expected 3 angles in degrees, YAW,PITCH,ROLL",
        ),
        ("--blink", "2", "expected a closure in [0, 1]"),
    ] {
        let o = run(&[
            "render",
            flag,
            value,
            "-o",
            dir.path().join("x.png").to_str().unwrap(),
        ]);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}");
        let e = stderr(&o);
        assert!(e.contains(flag) && e.contains(want), "{flag} {value}: {e}");
    }
}
