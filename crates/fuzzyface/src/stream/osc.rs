//! `fuzzyface stream`: ARKit blendshape weights over OSC (UDP) at a fixed
//! rate, for avatar apps: the VMC protocol (VSeeFace, Warudo, VNyan and
//! other VMC receivers) or plain per-shape OSC addresses. The source is a
//! timeline's frames played in real time, or ESV JSON lines from stdin (the
//! newest line is sent at each tick), so an agent can pipe its emotions
//! live.

use std::net::{SocketAddr, UdpSocket};
use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use clap::ValueEnum;
use expression::{Conversation, DisplayRules, Esv, System};
use rosc::{OscBundle, OscMessage, OscPacket, OscTime, OscType};

use super::lines::{read_line_capped, stream_line, MAX_LINE};
use crate::scene::frames::FrameState;

/// The OSC message layouts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Protocol {
    /// Virtual Motion Capture: `/VMC/Ext/Blend/Val` (name, value) per shape,
    /// then `/VMC/Ext/Blend/Apply`, in one bundle a frame.
    Vmc,
    /// `/arkit/<shape>` (value) per shape, in one bundle a frame.
    ArkitOsc,
}

/// Where the weights come from.
pub enum Source {
    /// A timeline's frames, at the rate.
    Frames(Vec<FrameState>),
    /// ESV JSON lines on stdin.
    Lines,
    /// BML blocks on stdin, played as they come ([`super::blocks`]).
    Blocks,
}

/// A stream's settings.
pub struct Stream<'a> {
    /// The declared emotions beyond the six that ESV lines may name.
    pub emotions: expression::EmotionSet,
    pub to: SocketAddr,
    pub protocol: Protocol,
    /// Frames per second.
    pub rate: u32,
    pub system: &'a System,
    pub display: Option<&'a DisplayRules>,
    /// The living face's behaviour for ESV lines (a timeline's frames carry
    /// their own).
    pub live: expression::Liveliness,
}

/// The VMC bones of the living face, with the share of the head's
/// rotation each carries (the neck takes part, the head the rest).
const BONES: [&str; 4] = ["Neck", "Head", "LeftEye", "RightEye"];
const NECK_SHARE: f32 = 0.4;

/// A rotation of fuzzyface's frame (right-handed: `+x` the subject's left,
/// `+y` up, `+z` out of the face) in Unity's (left-handed: `+x` the
/// subject's right, `+y` up, `+z` forward): the mirror image in `x`.
fn unity(q: glam::Quat) -> [f32; 4] {
    [q.x, -q.y, -q.z, q.w]
}

/// The local rotations of `BONES` for `m`, as Unity quaternions
/// `[x, y, z, w]`.
pub fn bone_rotations(m: &expression::Motion) -> [[f32; 4]; 4] {
    let head = face::head_rotation(m.head_yaw as f32, m.head_pitch as f32, m.head_roll as f32);
    let neck = glam::Quat::IDENTITY.slerp(head, NECK_SHARE);
    let eyes = glam::Quat::from_rotation_y((m.gaze_yaw as f32).to_radians())
        * glam::Quat::from_rotation_x(-(m.gaze_pitch as f32).to_radians());
    [
        unity(neck),
        unity(neck.inverse() * head),
        unity(eyes),
        unity(eyes),
    ]
}

/// The OSC packet of one frame: a bundle of the 52 ARKit weights, and the
/// head and eyes. VMC gets `/VMC/Ext/Bone/Pos` (name, position, rotation)
/// for Neck, Head, LeftEye and RightEye after the blendshapes, then
/// `/VMC/Ext/Blend/Apply`; ARKit OSC gets `/arkit/headYaw`,
/// `/arkit/headPitch` and `/arkit/headRoll` in degrees (the eyes are in
/// the `eyeLook*` shapes).
pub fn packet(
    protocol: Protocol,
    weights: &[(&'static str, f64); 52],
    m: &expression::Motion,
) -> OscPacket {
    let mut content: Vec<OscPacket> = weights
        .iter()
        .map(|&(name, v)| {
            OscPacket::Message(match protocol {
                Protocol::Vmc => OscMessage {
                    addr: "/VMC/Ext/Blend/Val".into(),
                    args: vec![OscType::String(name.into()), OscType::Float(v as f32)],
                },
                Protocol::ArkitOsc => OscMessage {
                    addr: format!("/arkit/{name}"),
                    args: vec![OscType::Float(v as f32)],
                },
            })
        })
        .collect();
    match protocol {
        Protocol::Vmc => {
            // Rest offsets from the parent bone, metres (receivers of a
            // humanoid take the rotations); the neck's carries the head's
            // move forward (Unity's +z is forward, as fuzzyface's).
            let offsets = [
                [0.0, 0.1, (m.head_forward / 100.0) as f32],
                [0.0, 0.08, 0.0],
                [-0.031, 0.06, 0.08],
                [0.031, 0.06, 0.08],
            ];
            for ((name, q), p) in BONES.iter().zip(bone_rotations(m)).zip(offsets) {
                let mut args = vec![OscType::String((*name).into())];
                args.extend(p.iter().chain(&q).map(|&x| OscType::Float(x)));
                content.push(OscPacket::Message(OscMessage {
                    addr: "/VMC/Ext/Bone/Pos".into(),
                    args,
                }));
            }
            content.push(OscPacket::Message(OscMessage {
                addr: "/VMC/Ext/Blend/Apply".into(),
                args: vec![],
            }));
        }
        Protocol::ArkitOsc => {
            for (name, v) in [
                ("headYaw", m.head_yaw),
                ("headPitch", m.head_pitch),
                ("headRoll", m.head_roll),
            ] {
                content.push(OscPacket::Message(OscMessage {
                    addr: format!("/arkit/{name}"),
                    args: vec![OscType::Float(v as f32)],
                }));
            }
        }
    }
    OscPacket::Bundle(OscBundle {
        // "Immediately".
        timetag: OscTime {
            seconds: 0,
            fractional: 1,
        },
        content,
    })
}

/// The closing report.
fn sent(frames: usize, s: &Stream) -> String {
    let protocol = match s.protocol {
        Protocol::Vmc => "VMC",
        Protocol::ArkitOsc => "ARKit OSC",
    };
    let plural = if frames == 1 { "" } else { "s" };
    format!(
        "sent {frames} frame{plural} of 52 ARKit weights and the head and eyes to {} ({protocol}, {} frames/s)",
        s.to, s.rate
    )
}

/// The report of the sends `to` refused (the system says so after an
/// ICMP "port unreachable"): a failure when nothing got through.
fn refusals(refused: usize, frames: usize, to: SocketAddr) -> ExitCode {
    if refused == 0 {
        return ExitCode::SUCCESS;
    }
    let what = format!(
        "{to} refused the frames {refused} time(s) in {frames}: nothing listens there (start the receiver, or check --osc)"
    );
    // UDP hears of a refusal on the send after the one refused, and that
    // send reports it instead: at a closed port every other send fails,
    // and then no frame arrived.
    if 2 * refused + 1 >= frames {
        crate::errln!("error: {what}");
        ExitCode::FAILURE
    } else {
        crate::errln!("warning: {what}");
        ExitCode::SUCCESS
    }
}

/// What the stdin reader leaves for the sender: the newest ESV, whether the
/// input ended, how many lines were taken, and the conversation's state
/// the lines last gave.
type Latest = (
    Esv,
    bool,
    usize,
    Option<Conversation>,
    Option<expression::Felt>,
);

/// Sends the `source`'s frames to `s.to` until its end; the exit status is
/// a failure when stdin lines were bad (each is reported on stderr).
pub fn run(s: &Stream, source: Source) -> Result<ExitCode> {
    let to = s.to;
    let bind: SocketAddr = if to.is_ipv4() {
        "0.0.0.0:0".parse().expect("an address")
    } else {
        "[::]:0".parse().expect("an address")
    };
    let socket = UdpSocket::bind(bind).context("cannot open a UDP socket")?;
    socket
        .connect(to)
        .with_context(|| format!("--osc {to}: cannot send there"))?;
    let system = s.system;
    let period = Duration::from_secs_f64(1.0 / s.rate as f64);
    // Sends the system reported refused (nothing listening there).
    let refused = std::cell::Cell::new(0usize);
    let send = |weights: &[(&'static str, f64); 52], m: &expression::Motion| -> Result<()> {
        let bytes = rosc::encoder::encode(&packet(s.protocol, weights, m))
            .context("cannot encode the OSC packet")?;
        // A receiver that is not (yet) listening is no error for UDP,
        // except where the system reports it back: keep sending.
        match socket.send(&bytes) {
            Ok(_) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => {
                refused.set(refused.get() + 1);
                Ok(())
            }
            Err(e) => Err(e).with_context(|| format!("cannot send to {to}")),
        }
    };
    // The refusal of the last send comes back after it: look once more.
    let last_refusal = || {
        std::thread::sleep(Duration::from_millis(50));
        if socket
            .take_error()
            .ok()
            .flatten()
            .is_some_and(|e| e.kind() == std::io::ErrorKind::ConnectionRefused)
        {
            refused.set(refused.get() + 1);
        }
    };
    if let Source::Frames(states) = source {
        let start = Instant::now();
        for (k, f) in states.iter().enumerate() {
            let due = start + period * k as u32;
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
            send(&f.arkit(), &f.motion)?;
        }
        last_refusal();
        crate::outln!("{}", sent(states.len(), s))?;
        return Ok(refusals(refused.get(), states.len(), to));
    }
    if let Source::Blocks = source {
        let performer = expression::Performer::new(system)
            .with_display(s.display)
            .with_liveliness(s.live, system.config().seed)
            .with_emotions(Some(&s.emotions));
        let (frames, failed) = super::blocks::play(&performer, s.rate, &mut |w, m| send(w, m))?;
        last_refusal();
        // Stdout carries the blocks' feedback: the report goes to stderr.
        crate::errln!("{}", sent(frames, s));
        let code = refusals(refused.get(), frames, to);
        if failed > 0 {
            crate::errln!("error: {failed} block(s) or line(s) of stdin were refused (reported above) and skipped");
            return Ok(ExitCode::FAILURE);
        }
        return Ok(code);
    }
    // ESV lines: a reader thread keeps the newest; the sender ticks.
    let latest: Arc<Mutex<Latest>> = Arc::new(Mutex::new((Esv::NEUTRAL, false, 0, None, None)));
    let reader = {
        let latest = latest.clone();
        let set = s.emotions.clone();
        std::thread::spawn(move || -> Result<usize> {
            let stdin = std::io::stdin();
            let mut input = stdin.lock();
            let (mut line, mut n, mut failed) = (Vec::new(), 0usize, 0usize);
            while let Some(read) =
                read_line_capped(&mut input, &mut line, MAX_LINE).context("reading stdin")?
            {
                n += 1;
                let Some(parsed) = stream_line(read, &line, n) else {
                    continue;
                };
                // A line that names a declared emotion beyond the six.
                let parsed = match parsed {
                    Err(e) => match declared_stream_line(&set, &line) {
                        Some(Ok((felt, state))) => {
                            let mut l = latest
                                .lock()
                                .expect("the reader holds no lock while panicking");
                            (l.0, l.4) = (felt.esv, Some(felt));
                            l.2 += 1;
                            if state.is_some() {
                                l.3 = state;
                            }
                            continue;
                        }
                        Some(Err(d)) => Err(d),
                        None => Err(e),
                    },
                    ok => ok,
                };
                match parsed {
                    Ok((esv, state)) => {
                        let mut l = latest
                            .lock()
                            .expect("the reader holds no lock while panicking");
                        (l.0, l.4) = (esv, None);
                        l.2 += 1;
                        if state.is_some() {
                            l.3 = state;
                        }
                    }
                    Err(e) => {
                        failed += 1;
                        crate::errln!("stdin line {n}: {e}");
                    }
                }
            }
            latest.lock().expect("no panic holds the lock").1 = true;
            Ok(failed)
        })
    };
    let performer = expression::Performer::new(system)
        .with_display(s.display)
        .with_liveliness(s.live, system.config().seed);
    let mut behaviour = performer.behaviour(&Default::default());
    // The lines' `state` goes into the behaviour as a script of changes.
    let mut stated: Option<Conversation> = None;
    let mut scratch = system.scratch();
    let (start, mut k, mut frames) = (Instant::now(), 0u32, 0usize);
    loop {
        let (esv, done, seen, state, felt) =
            latest.lock().expect("no panic holds the lock").clone();
        // Send only once an ESV has arrived (and the last one once more at
        // the end, so a short input is still heard).
        if seen > 0 {
            let t = k as f64 / s.rate as f64;
            if state.is_some() && state != stated {
                stated = state;
                behaviour.change_state(t, state.unwrap_or_default());
            }
            let p = performer.perform_live(&esv, t, &mut behaviour, &mut scratch);
            match &felt {
                None => send(&p.arkit(), &p.motion)?,
                Some(felt) => {
                    // The declared emotions' face, their lids, head and
                    // gaze on the living face's.
                    let shown = s.emotions.show(system, felt);
                    let m = shown.on(p.motion);
                    let weights = expression::arkit_with_motion(shown.arkit(), &m);
                    send(&weights, &m)?;
                }
            }
            frames += 1;
        }
        if done {
            break;
        }
        k += 1;
        let due = start + period * k;
        if let Some(wait) = due.checked_duration_since(Instant::now()) {
            std::thread::sleep(wait);
        }
    }
    let failed = reader
        .join()
        .map_err(|_| anyhow::anyhow!("the stdin reader panicked"))??;
    last_refusal();
    crate::outln!("{}", sent(frames, s))?;
    let code = refusals(refused.get(), frames, to);
    if failed > 0 {
        crate::errln!("error: {failed} stdin line(s) failed (reported above) and were skipped");
        return Ok(ExitCode::FAILURE);
    }
    Ok(code)
}

/// A `stream --jsonl` line that names a declared emotion beyond the six
/// (with an optional `state`): `None` when it names none.
fn declared_stream_line(
    set: &expression::EmotionSet,
    line: &[u8],
) -> Option<Result<(expression::Felt, Option<Conversation>), String>> {
    let mut v: serde_json::Value = serde_json::from_slice(line).ok()?;
    let state = v.as_object_mut().and_then(|m| m.remove("state"));
    let felt = crate::params::examples::declared(set, &v)?;
    let state = match state {
        None => None,
        Some(s) => match s.as_str().and_then(|s| Conversation::parse(s.trim())) {
            Some(c) => Some(c),
            None => {
                return Some(Err(
                    "field `state`: expected \"idle\", \"listening\" or \"speaking\"".into(),
                ))
            }
        },
    };
    Some(felt.map(|f| (f, state)))
}
