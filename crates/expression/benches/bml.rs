//! Reading and scheduling a BML block of 100 behaviours (the BML issue
//! asks for under 1 ms): a speech with 20 markers, and gaze, head, face
//! and emotion behaviours chained to its markers and to each other.

fn main() {
    divan::main();
}

fn block() -> String {
    let mut text = String::from("Well, ");
    for k in 0..20 {
        text.push_str(&format!("<sync id=\"m{k}\"/>word number {k} here, "));
    }
    let mut body = format!("<speech id=\"s\" start=\"0.2\"><text>{text}done.</text></speech>\n");
    for k in 1..100 {
        let at = if k % 3 == 0 {
            format!("s:m{}", k % 20)
        } else {
            format!("b{}:end-0.1", k - 1)
        };
        let element = match k % 4 {
            0 => format!("<gaze id=\"b{k}\" target=\"left\" start=\"{at}\"/>"),
            1 => format!("<head id=\"b{k}\" lexeme=\"NOD\" start=\"{at}\"/>"),
            2 => format!("<faceLexeme id=\"b{k}\" lexeme=\"RAISE_BROWS\" start=\"{at}\"/>"),
            _ => format!(
                "<ff:emotion id=\"b{k}\" name=\"happiness\" intensity=\"0.6\" start=\"{at}\"/>"
            ),
        };
        body.push_str(&element);
        body.push('\n');
    }
    // b0 is the speech's stand-in for the first chain link.
    let body = body.replace("b0:end", "s:end");
    format!(
        "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" xmlns:ff=\"urn:fuzzyface:bml\" id=\"bench\">\n{body}</bml>\n"
    )
}

#[divan::bench]
fn parse_and_schedule_100(bencher: divan::Bencher) {
    let text = block();
    let b = expression::bml::Block::parse(&text, "bench.xml").expect("the bench block parses");
    assert_eq!(b.behaviours.len(), 100);
    b.schedule().expect("the bench block schedules");
    bencher.bench(|| {
        let b = expression::bml::Block::parse(divan::black_box(&text), "bench.xml").unwrap();
        divan::black_box(b.schedule().unwrap())
    });
}
