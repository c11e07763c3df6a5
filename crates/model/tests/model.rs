//! The vocabulary: names, numbering and checked values.

use model::{Emotion, Esv, Fmcv, Muscle, FACIAL_MUSCLES};

#[test]
fn every_name_parses_back_and_unknown_names_say_what_is_valid() {
    for e in Emotion::ALL {
        assert_eq!(e.id().parse::<Emotion>(), Ok(e));
    }
    for m in Muscle::ALL {
        assert_eq!(m.id().parse::<Muscle>(), Ok(m));
        assert_eq!(m.column().parse::<Muscle>(), Ok(m));
    }
    let e = "joy".parse::<Emotion>().unwrap_err().to_string();
    assert!(e.contains("`joy`") && e.contains("surprise"), "{e}");
    let m = "m18".parse::<Muscle>().unwrap_err().to_string();
    assert!(m.contains("`m18`") && m.contains("m1..m17"), "{m}");
}

#[test]
fn table_one_numbers_the_facial_muscles_and_the_jaw_comes_last() {
    assert_eq!(Muscle::FACIAL.len(), FACIAL_MUSCLES);
    for (i, m) in Muscle::FACIAL.iter().enumerate() {
        assert_eq!(m.paper_number(), Some(i as u8 + 1));
        assert_eq!(m.index(), i);
        assert!(!m.is_jaw());
    }
    assert!(Muscle::ALL[FACIAL_MUSCLES].is_jaw());
    assert!(!Muscle::Jaw.is_paired() && !Muscle::OrbicularisOris.is_paired());
    assert!(Muscle::ZygomaticMajor.is_paired());
}

#[test]
fn vectors_refuse_values_outside_the_unit_interval() {
    assert!(Esv::single(Emotion::Fear, 0.5).is_ok());
    let err = Esv::single(Emotion::Fear, 1.5).unwrap_err();
    assert_eq!(
        err.to_string(),
        "fear = 1.5: must be a finite number in [0, 1]"
    );
    assert!(Fmcv::NEUTRAL.with(Muscle::Jaw, f64::NAN).is_err());
    let c = Fmcv::clamped([2.0; 18]).with(Muscle::Jaw, 0.25).unwrap();
    assert_eq!(c.get(Muscle::ZygomaticMajor), 1.0);
    assert_eq!(Fmcv::clamped([f64::NAN; 18]), Fmcv::NEUTRAL);
}
