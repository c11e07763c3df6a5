use super::{
    blink, gaze, Behaviour, Context, Conversation, Emotion, GazeEvent, Gesture, GestureKind,
    HeadEvent, Liveliness, Motion, Script,
};

fn ctx(state: Conversation) -> Context {
    Context {
        state,
        emotions: [0.0; 6],
    }
}

fn with(state: Conversation, e: Emotion, w: f64) -> Context {
    let mut c = ctx(state);
    c.emotions[e.index()] = w;
    c
}

/// The motion at `fps` for `seconds` in one context.
fn series(seed: u64, live: Liveliness, c: Context, seconds: f64, fps: f64) -> Vec<(f64, Motion)> {
    let mut b = Behaviour::new(live, Script::default(), seed);
    (0..(seconds * fps) as usize)
        .map(|k| {
            let t = k as f64 / fps;
            (t, b.at(t, &c))
        })
        .collect()
}

/// Blink starts: where the closure first passes 0.5.
fn blinks(s: &[(f64, Motion)]) -> Vec<f64> {
    s.windows(2)
        .filter(|w| w[0].1.blink < 0.5 && w[1].1.blink >= 0.5)
        .map(|w| w[1].0)
        .collect()
}

#[test]
fn the_same_seed_gives_the_same_motion_and_another_seed_another() {
    let c = ctx(Conversation::Listening);
    let a = series(7, Liveliness::default(), c, 20.0, 25.0);
    assert_eq!(a, series(7, Liveliness::default(), c, 20.0, 25.0));
    assert_ne!(a, series(8, Liveliness::default(), c, 20.0, 25.0));
}

#[test]
fn blink_rates_follow_the_state_fear_and_concentration() {
    let per_minute = |c: Context, live: Liveliness| {
        let minutes = 10.0;
        (0..3)
            .map(|seed| blinks(&series(seed, live, c, 60.0 * minutes, 50.0)).len() as f64 / minutes)
            .sum::<f64>()
            / 3.0
    };
    let live = Liveliness {
        gaze: false,
        ..Liveliness::default()
    };
    let idle = per_minute(ctx(Conversation::Idle), live);
    let listening = per_minute(ctx(Conversation::Listening), live);
    let speaking = per_minute(ctx(Conversation::Speaking), live);
    let afraid = per_minute(with(Conversation::Listening, Emotion::Fear, 1.0), live);
    let focused = per_minute(
        ctx(Conversation::Idle),
        Liveliness {
            concentration: 1.0,
            ..live
        },
    );
    assert!((14.0..20.0).contains(&idle), "idle {idle}/min");
    assert!(
        (13.0..19.0).contains(&listening),
        "listening {listening}/min"
    );
    assert!((22.0..30.0).contains(&speaking), "speaking {speaking}/min");
    assert!(afraid > 1.3 * listening, "fear {afraid} vs {listening}");
    assert!(focused < 0.4 * idle, "concentration {focused} vs {idle}");
}

#[test]
fn a_blink_closes_fast_and_opens_slower() {
    use blink::profile;
    let closing = (0..2000)
        .map(|i| i as f64 / 10_000.0)
        .find(|&s| profile(s) >= 1.0)
        .unwrap();
    assert!((0.09..=0.1).contains(&closing), "{closing}");
    let open = (0..4000)
        .map(|i| i as f64 / 10_000.0)
        .rev()
        .find(|&s| profile(s) > 0.0)
        .unwrap();
    let opening = open - closing - blink::CLOSED;
    assert!(
        opening > 1.5 * closing,
        "opens in {opening} s, closes in {closing} s"
    );
}

#[test]
fn saccades_follow_the_main_sequence_and_small_shifts_are_most_common() {
    assert!((gaze::saccade_seconds(10.0) - 0.043).abs() < 1e-9);
    assert!(gaze::saccade_seconds(30.0) > gaze::saccade_seconds(5.0));
    let live = Liveliness {
        blinks: false,
        ..Liveliness::default()
    };
    let mut b = Behaviour::new(live, Script::default(), 3);
    let c = ctx(Conversation::Speaking);
    let mut amplitudes = Vec::new();
    for k in 0..(300.0 * 100.0) as usize {
        let t = k as f64 / 100.0;
        let g = b.gaze.at(t, &c, &live, &Script::default(), false, false);
        amplitudes.extend(g.shifts.iter().map(|s| s.1));
    }
    amplitudes.sort_by(f64::total_cmp);
    let median = amplitudes[amplitudes.len() / 2];
    assert!(
        amplitudes.len() > 200,
        "{} saccades in 5 minutes",
        amplitudes.len()
    );
    assert!(median < 5.0, "median amplitude {median}");
    assert!(
        amplitudes[amplitudes.len() * 19 / 20] > 8.0,
        "and some large ones"
    );
}

/// Share of the time the eyes are within 4 degrees of the interlocutor.
fn at_partner(s: &[(f64, Motion)]) -> f64 {
    s.iter()
        .filter(|(_, m)| m.gaze_yaw.hypot(m.gaze_pitch) < 4.0)
        .count() as f64
        / s.len() as f64
}

#[test]
fn listeners_look_at_the_speaker_more_than_speakers_at_the_listener() {
    let live = Liveliness::default();
    let mean = |c: Context| {
        (0..4)
            .map(|seed| at_partner(&series(seed, live, c, 300.0, 25.0)))
            .sum::<f64>()
            / 4.0
    };
    let listening = mean(ctx(Conversation::Listening));
    let speaking = mean(ctx(Conversation::Speaking));
    assert!((0.6..0.9).contains(&listening), "listening {listening}");
    assert!((0.25..0.6).contains(&speaking), "speaking {speaking}");
    let angry = mean(with(Conversation::Speaking, Emotion::Anger, 1.0));
    assert!(
        angry > speaking + 0.2,
        "anger stares: {angry} vs {speaking}"
    );
}

#[test]
fn turn_starts_look_away() {
    let live = Liveliness {
        blinks: false,
        ..Liveliness::default()
    };
    let mut away = 0;
    for seed in 0..20 {
        let mut b = Behaviour::new(live, Script::default(), seed);
        for k in 0..50 {
            b.at(k as f64 * 0.04, &ctx(Conversation::Listening));
        }
        let mut m = Motion::REST;
        for k in 50..60 {
            m = b.at(k as f64 * 0.04, &ctx(Conversation::Speaking));
        }
        away += usize::from(m.gaze_yaw.hypot(m.gaze_pitch) > 4.0);
    }
    assert!(away >= 16, "{away} of 20 turns start looking away");
}

#[test]
fn emotions_move_gaze_and_head_as_the_literature_says() {
    let live = Liveliness::default();
    let mean = |c: Context, f: fn(&Motion) -> f64| {
        let s = series(5, live, c, 120.0, 25.0);
        s.iter().map(|(_, m)| f(m)).sum::<f64>() / s.len() as f64
    };
    let neutral = ctx(Conversation::Listening);
    let sad = with(Conversation::Listening, Emotion::Sadness, 1.0);
    assert!(mean(sad, |m| m.gaze_pitch) < mean(neutral, |m| m.gaze_pitch) - 8.0);
    assert!(mean(sad, |m| m.head_pitch) < -8.0);
    assert!(
        mean(with(Conversation::Listening, Emotion::Surprise, 1.0), |m| m
            .head_pitch)
            > 5.0
    );
    assert!(
        mean(with(Conversation::Listening, Emotion::Anger, 1.0), |m| m
            .head_pitch)
            < -3.0
    );
    // Fear scans: more, wider shifts than calm.
    let moved = |c: Context| {
        let s = series(5, live, c, 120.0, 25.0);
        s.windows(2)
            .map(|w| (w[1].1.gaze_yaw - w[0].1.gaze_yaw).abs())
            .sum::<f64>()
    };
    assert!(moved(with(Conversation::Listening, Emotion::Fear, 1.0)) > 1.5 * moved(neutral));
}

#[test]
fn breathing_runs_at_the_resting_rate_and_faster_with_fear() {
    let live = Liveliness::default();
    let cycles = |c: Context| {
        let s = series(1, live, c, 120.0, 25.0);
        s.windows(2)
            .filter(|w| w[0].1.breath < 0.5 && w[1].1.breath >= 0.5)
            .count() as f64
            / 2.0
    };
    let calm = cycles(ctx(Conversation::Idle));
    assert!((12.0..=16.0).contains(&calm), "{calm} a minute");
    assert!(cycles(with(Conversation::Idle, Emotion::Fear, 1.0)) > calm + 4.0);
}

#[test]
fn still_is_still_and_scripts_still_play() {
    let s = series(
        1,
        Liveliness::STILL,
        ctx(Conversation::Speaking),
        10.0,
        25.0,
    );
    assert!(s.iter().all(|(_, m)| *m == Motion::REST));
    let script = Script {
        blinks: vec![1.0],
        gaze: vec![GazeEvent {
            time: 2.0,
            yaw: 20.0,
            pitch: -10.0,
            duration: 1.0,
        }],
        head: vec![HeadEvent::Gesture(Gesture {
            kind: GestureKind::Shake,
            time: 4.0,
            amplitude: 10.0,
            repetitions: 2,
            period: 0.5,
        })],
        ..Script::default()
    };
    let mut b = Behaviour::new(Liveliness::STILL, script, 1);
    let c = ctx(Conversation::Idle);
    let at = |b: &mut Behaviour, t: f64| b.at(t, &c);
    assert_eq!(at(&mut b, 0.5).blink, 0.0);
    assert!(at(&mut b, 1.11).blink > 0.99);
    assert!(at(&mut b, 1.5).blink == 0.0);
    let m = at(&mut b, 2.5);
    assert!((m.gaze_yaw - 20.0).abs() < 1e-9 && (m.gaze_pitch + 10.0).abs() < 1e-9);
    assert!(at(&mut b, 3.5).gaze_yaw.abs() < 1.0, "back after the event");
    assert!((at(&mut b, 4.125).head_yaw - 10.0).abs() < 0.01);
    assert!((at(&mut b, 4.375).head_yaw + 10.0).abs() < 0.01);
    assert_eq!(at(&mut b, 5.5).head_yaw, 0.0);
}

#[test]
fn blink_times_do_not_depend_on_the_frame_rate() {
    let live = Liveliness {
        gaze: false,
        ..Liveliness::default()
    };
    let c = ctx(Conversation::Idle);
    let a = blinks(&series(9, live, c, 60.0, 25.0));
    let b = blinks(&series(9, live, c, 60.0, 100.0));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 0.05, "{x} vs {y}");
    }
}

#[test]
fn a_live_state_change_holds_from_its_time() {
    let mut b = Behaviour::new(Liveliness::default(), Script::default(), 1);
    assert_eq!(b.state_at(1.0, Conversation::Idle), Conversation::Idle);
    b.change_state(2.0, Conversation::Speaking);
    b.change_state(1.0, Conversation::Listening);
    assert_eq!(b.state_at(0.5, Conversation::Idle), Conversation::Idle);
    assert_eq!(b.state_at(1.5, Conversation::Idle), Conversation::Listening);
    assert_eq!(b.state_at(9.0, Conversation::Idle), Conversation::Speaking);
}
