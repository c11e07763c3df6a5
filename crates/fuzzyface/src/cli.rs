use std::fmt::Write as _;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use expression::{
    Config, DisplayRules, Emotion, Esv, Expression, Muscle, RuleBase, Selection, System, Timeline,
    VisemeTrack, DEFAULT_SEED, DEFAULT_THRESHOLD,
};
use fuzzy::{Defuzzifier, Integration};

#[derive(Parser)]
#[command(
    name = "fuzzyface",
    version,
    about = "Emotions -> fuzzy rules (Bui et al., 2001) -> facial muscles -> a 3D face: figures, renders, animations, a live viewer, exports"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Reproduce the paper's Figures 5, 6 and 7 as PNG files, contact
    /// sheets and figures.json (the default when no command is given).
    Figures(FiguresArgs),
    /// Render one face to a PNG file, from emotions (through the rules) or
    /// from muscle values.
    Render(RenderArgs),
    /// Animate a timeline of emotions (with display rules and speech) into
    /// an animated GIF, an APNG, or a numbered PNG sequence.
    Animate(AnimateArgs),
    /// Serve the live viewer page and the HTTP + WebSocket API.
    Serve(ServeArgs),
    /// Export the face: glTF 2.0 (.glb) with a morph target per muscle, a
    /// jaw joint and optionally a timeline animation; or a posed OBJ.
    Export(ExportArgs),
    /// Compute the FMCV of one ESV, or of a stream of ESVs with --jsonl.
    Fmcv(FmcvArgs),
    /// Print the FMCVs of the paper's figures as a table.
    Demo(SystemArgs),
    /// Export, check or copy rule tables.
    #[command(subcommand)]
    Rules(RulesCommand),
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ExportKind {
    /// Binary glTF 2.0.
    Glb,
    /// Wavefront OBJ with vertex colours.
    Obj,
}

#[derive(Args)]
struct ExportArgs {
    #[arg(long, value_enum)]
    format: ExportKind,
    #[command(flatten)]
    emotions: EmotionFlags,
    /// Set muscles directly: NAME[:left|:right]=VALUE,...
    #[arg(long, value_name = "LIST", value_parser = crate::figures::parse_fmcv, conflicts_with_all = ["sadness", "happiness", "anger", "fear", "disgust", "surprise", "timeline"])]
    fmcv: Option<crate::figures::MuscleSettings>,
    /// Add the timeline as a glTF animation (glb only).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["sadness", "happiness", "anger", "fear", "disgust", "surprise"])]
    timeline: Option<PathBuf>,
    /// Animation frames per second (with --timeline).
    #[arg(long, default_value_t = 25, value_parser = clap::value_parser!(u32).range(1..=100))]
    fps: u32,
    /// Viseme track for the animation (with --timeline).
    #[arg(long, value_name = "TRACK", requires = "timeline")]
    visemes: Option<PathBuf>,
    #[command(flatten)]
    display: DisplayArgs,
    #[command(flatten)]
    system: SystemArgs,
    /// Output file (.glb or .obj).
    #[arg(short = 'o', long = "out", value_name = "FILE")]
    out: PathBuf,
}

#[derive(Args)]
struct ServeArgs {
    /// Address to bind; the default lets only this machine connect.
    #[arg(long, default_value = "127.0.0.1")]
    host: String,
    /// Port (0 picks a free one; the address is printed on start).
    #[arg(long, default_value_t = 8080)]
    port: u16,
    #[command(flatten)]
    system: SystemArgs,
    #[command(flatten)]
    display: DisplayArgs,
}

#[derive(Args, Clone, Default)]
struct DisplayArgs {
    /// Display rules (TOML) turning the felt ESV into the displayed one;
    /// see examples/display-rules.toml.
    #[arg(long, value_name = "FILE")]
    display_rules: Option<PathBuf>,
}

impl DisplayArgs {
    fn load(&self) -> Result<Option<DisplayRules>> {
        match &self.display_rules {
            None => Ok(None),
            Some(p) => Ok(Some(
                DisplayRules::load(p).map_err(|e| anyhow::anyhow!("--display-rules: {e}"))?,
            )),
        }
    }
}

#[derive(Args)]
struct AnimateArgs {
    /// Timeline file (TOML); see examples/timeline.toml.
    #[arg(value_name = "TIMELINE")]
    timeline: PathBuf,
    /// Frames per second.
    #[arg(long, default_value_t = 25, value_parser = clap::value_parser!(u32).range(1..=100))]
    fps: u32,
    /// Frame width and height in pixels.
    #[arg(long, default_value_t = 256, value_parser = crate::figures::parse_size)]
    size: u32,
    #[arg(long, value_enum, default_value = "front")]
    view: crate::draw::View,
    /// Anti-aliasing: samples per pixel along each axis (1-4).
    #[arg(long, default_value_t = 2, value_parser = crate::figures::parse_supersample)]
    supersample: u32,
    #[command(flatten)]
    display: DisplayArgs,
    /// Viseme track (`TIME VISEME` lines); see examples/visemes.txt.
    #[arg(long, value_name = "TRACK")]
    visemes: Option<PathBuf>,
    /// Also write one JSON line per frame: time, felt and displayed ESV,
    /// mode, speech weight and FMCV.
    #[arg(long, value_name = "FILE")]
    fmcv_out: Option<PathBuf>,
    /// What --fmcv-out reports: the FMCV, FACS action units, ARKit
    /// blendshapes, or all.
    #[arg(long, value_enum, default_value = "fmcv")]
    output: Outputs,
    #[command(flatten)]
    system: SystemArgs,
    /// Output: out.gif, out.png (APNG), or DIR/ for frame-00000.png, ...
    #[arg(short = 'o', long = "out", value_name = "PATH")]
    out: PathBuf,
}

#[derive(Args)]
struct RenderArgs {
    #[command(flatten)]
    emotions: EmotionFlags,
    /// Set muscles directly instead: NAME[:left|:right]=VALUE,... with NAME
    /// an id (zygomatic_major), a table column (m1) or jaw.
    #[arg(long, value_name = "LIST", value_parser = crate::figures::parse_fmcv, conflicts_with_all = ["sadness", "happiness", "anger", "fear", "disgust", "surprise"])]
    fmcv: Option<crate::figures::MuscleSettings>,
    /// Image width and height in pixels.
    #[arg(long, default_value_t = 512, value_parser = crate::figures::parse_size)]
    size: u32,
    #[arg(long, value_enum, default_value = "front")]
    view: crate::draw::View,
    /// Anti-aliasing: samples per pixel along each axis (1-4).
    #[arg(long, default_value_t = 3, value_parser = crate::figures::parse_supersample)]
    supersample: u32,
    /// Transparent background instead of light grey.
    #[arg(long)]
    transparent: bool,
    #[command(flatten)]
    system: SystemArgs,
    #[command(flatten)]
    display: DisplayArgs,
    /// Output PNG file.
    #[arg(short = 'o', long = "out", value_name = "FILE")]
    out: PathBuf,
}

#[derive(Args)]
struct FiguresArgs {
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR", default_value = "fuzzyface-out")]
    out: PathBuf,
    /// Size of each face in pixels.
    #[arg(long, default_value_t = 320, value_parser = crate::figures::parse_size)]
    size: u32,
    /// Anti-aliasing: samples per pixel along each axis (1-4).
    #[arg(long, default_value_t = 3, value_parser = crate::figures::parse_supersample)]
    supersample: u32,
    #[command(flatten)]
    system: SystemArgs,
}

#[derive(Args, Clone)]
struct SystemArgs {
    /// Rule directory replacing the embedded tables: `.table` files (see
    /// `rules init`) or the `.fll` files `rules export --format fll` writes.
    #[arg(long, value_name = "DIR")]
    rules: Option<PathBuf>,
    /// Defuzzifier: `exact` centroid or `sampled:N` (fuzzylite's Centroid N).
    /// Default: exact, or what the FLL files say.
    #[arg(long, value_parser = parse_defuzz)]
    defuzz: Option<Defuzzifier>,
    /// Mode-selection threshold: an emotion counts when strictly above it.
    #[arg(long, default_value_t = DEFAULT_THRESHOLD, value_parser = parse_threshold)]
    threshold: f64,
    /// Seed of the tie-breaking choice between equally strong emotions
    /// (with --strict-paper; the smooth default shares ties).
    #[arg(long, default_value_t = DEFAULT_SEED)]
    seed: u64,
    /// The paper's hard mode switch instead of the smooth cross-fade
    /// between modes near the threshold and near ties.
    #[arg(long)]
    strict_paper: bool,
}

#[derive(Args)]
struct FmcvArgs {
    #[command(flatten)]
    emotions: EmotionFlags,
    #[command(flatten)]
    system: SystemArgs,
    #[command(flatten)]
    display: DisplayArgs,
    /// What to report: the FMCV, FACS action units, ARKit blendshapes, or all.
    #[arg(long, value_enum, default_value = "fmcv")]
    output: Outputs,
    /// Print one JSON object instead of a table.
    #[arg(long, conflicts_with = "jsonl")]
    json: bool,
    /// Read one ESV JSON object per line from stdin, write one JSON result per line.
    #[arg(long)]
    jsonl: bool,
}

#[derive(Args, Default, Clone)]
struct EmotionFlags {
    /// Intensity of sadness, in [0, 1] (default 0).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    sadness: Option<f64>,
    /// Intensity of happiness, in [0, 1] (default 0).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    happiness: Option<f64>,
    /// Intensity of anger, in [0, 1] (default 0).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    anger: Option<f64>,
    /// Intensity of fear, in [0, 1] (default 0).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    fear: Option<f64>,
    /// Intensity of disgust, in [0, 1] (default 0).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    disgust: Option<f64>,
    /// Intensity of surprise, in [0, 1] (default 0).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    surprise: Option<f64>,
}

impl EmotionFlags {
    fn any(&self) -> bool {
        self.values().iter().any(|v| v.is_some())
    }
    fn values(&self) -> [Option<f64>; 6] {
        [
            self.sadness,
            self.happiness,
            self.anger,
            self.fear,
            self.disgust,
            self.surprise,
        ]
    }
    fn esv(&self) -> Result<Esv> {
        let mut esv = Esv::NEUTRAL;
        for (e, v) in Emotion::ALL.into_iter().zip(self.values()) {
            if let Some(v) = v {
                esv = esv.with(e, v).map_err(|_| {
                    anyhow::anyhow!(
                        "invalid value {v} for --{e}: an intensity is a finite number in [0, 1]"
                    )
                })?;
            }
        }
        Ok(esv)
    }
}

#[derive(Subcommand)]
enum RulesCommand {
    /// Write every rule collection as fuzzylite FLL or IEC 61131-7 FCL.
    Export {
        #[arg(long, value_enum)]
        format: ExportFormat,
        /// Output directory (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Rule directory (`.table` or `.fll` files) instead of the embedded one.
        #[arg(long, value_name = "DIR")]
        rules: Option<PathBuf>,
        /// Default: exact, or what the FLL files say.
        #[arg(long, value_parser = parse_defuzz)]
        defuzz: Option<Defuzzifier>,
    },
    /// Validate a rule directory; report every problem as file:line:column.
    Check {
        #[arg(value_name = "DIR")]
        dir: PathBuf,
    },
    /// Copy the embedded rule tables into DIR, to edit and use with --rules.
    Init {
        #[arg(value_name = "DIR")]
        dir: PathBuf,
        /// Overwrite files that exist.
        #[arg(long)]
        force: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum ExportFormat {
    Fll,
    Fcl,
}

fn parse_defuzz(s: &str) -> Result<Defuzzifier, String> {
    if s == "exact" {
        return Ok(Defuzzifier::Centroid(Integration::Exact));
    }
    if let Some(n) = s.strip_prefix("sampled:") {
        return match n.parse::<u32>() {
            Ok(n) if n > 0 => Ok(Defuzzifier::Centroid(Integration::Sampled(n))),
            _ => Err(format!(
                "`{n}` is not a positive sample count; expected e.g. sampled:1000"
            )),
        };
    }
    Err(format!(
        "expected `exact` or `sampled:N` (e.g. sampled:1000), found `{s}`"
    ))
}

fn parse_threshold(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() && (0.0..1.0).contains(&t) => Ok(t),
        _ => Err(format!("expected a number in [0, 1), found `{s}`")),
    }
}

pub fn run() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => figures(&FiguresArgs {
            out: PathBuf::from("fuzzyface-out"),
            size: 320,
            supersample: 3,
            system: SystemArgs {
                rules: None,
                defuzz: None,
                threshold: DEFAULT_THRESHOLD,
                seed: DEFAULT_SEED,
                strict_paper: false,
            },
        }),
        Some(Command::Demo(args)) => demo(&args),
        Some(Command::Render(args)) => render(&args),
        Some(Command::Figures(args)) => figures(&args),
        Some(Command::Animate(args)) => animate(&args),
        Some(Command::Serve(args)) => serve(&args),
        Some(Command::Export(args)) => export(&args),
        Some(Command::Fmcv(args)) => fmcv(&args),
        Some(Command::Rules(cmd)) => rules(cmd),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn load_rules(dir: Option<&Path>) -> Result<RuleBase> {
    match dir {
        None => Ok(RuleBase::embedded()),
        Some(d) => RuleBase::from_dir(d)
            .map_err(|e| anyhow::anyhow!("the rule directory has problems:\n{e}")),
    }
}

fn system(args: &SystemArgs) -> Result<System> {
    let config = Config {
        defuzzifier: args.defuzz.unwrap_or(EXACT),
        threshold: args.threshold,
        seed: args.seed,
        selection: if args.strict_paper {
            Selection::StrictPaper
        } else {
            Selection::SMOOTH
        },
    };
    system_from(args.rules.as_deref(), args.defuzz, config)
}

const EXACT: Defuzzifier = Defuzzifier::Centroid(Integration::Exact);

/// The system over the embedded tables, a table directory, or an FLL
/// directory (whose defuzzifiers stand unless `defuzz` is given).
fn system_from(dir: Option<&Path>, defuzz: Option<Defuzzifier>, config: Config) -> Result<System> {
    match dir {
        Some(d) if expression::is_fll_dir(d) => {
            let engines = expression::load_fll_dir(d)
                .map_err(|e| anyhow::anyhow!("the FLL rule directory has problems:\n{e}"))?;
            let engines = match defuzz {
                Some(x) => engines.iter().map(|e| e.with_defuzzifier(x)).collect(),
                None => engines,
            };
            Ok(System::from_engines(engines, config))
        }
        _ => Ok(System::new(&load_rules(dir)?, config)),
    }
}

/// `{"sadness":...,"surprise":...}`: all six emotions in the paper's order.
pub fn esv_object(out: &mut String, esv: &Esv) {
    out.push('{');
    for (i, e) in Emotion::ALL.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let _ = write!(out, "\"{e}\":{:?}", esv.get(*e));
    }
    out.push('}');
}

/// `{"mode":...,"emotions":[...],"fmcv":{...}}` on one line.
/// Which values `--output` asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Outputs {
    /// The 17 muscles and the jaw.
    #[default]
    Fmcv,
    /// FACS action units.
    Au,
    /// ARKit's 52 blendshapes.
    Arkit,
    /// All three.
    All,
}

impl Outputs {
    fn fmcv(self) -> bool {
        matches!(self, Outputs::Fmcv | Outputs::All)
    }
    fn au(self) -> bool {
        matches!(self, Outputs::Au | Outputs::All)
    }
    fn arkit(self) -> bool {
        matches!(self, Outputs::Arkit | Outputs::All)
    }
}

/// `,"fmcv":{...}`, `,"au":{...}`, `,"arkit":{...}` as `sel` asks.
pub fn rig_objects(out: &mut String, fmcv: &expression::Fmcv, sel: Outputs) {
    let object = |out: &mut String, name: &str, pairs: &mut dyn Iterator<Item = (&str, f64)>| {
        let _ = write!(out, ",\"{name}\":{{");
        for (i, (k, v)) in pairs.enumerate() {
            if i > 0 {
                out.push(',');
            }
            let _ = write!(out, "\"{k}\":{v:?}");
        }
        out.push('}');
    };
    if sel.fmcv() {
        object(out, "fmcv", &mut fmcv.iter().map(|(m, v)| (m.id(), v)));
    }
    if sel.au() {
        object(out, "au", &mut expression::action_units(fmcv).into_iter());
    }
    if sel.arkit() {
        object(out, "arkit", &mut expression::arkit(fmcv).into_iter());
    }
}

pub fn json_line(out: &mut String, x: &Expression, shown: Option<(&Esv, &Esv)>, sel: Outputs) {
    let _ = write!(out, "{{\"mode\":\"{}\",\"emotions\":[", x.mode.name());
    for (i, e) in x.mode.emotions().iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let _ = write!(out, "\"{e}\"");
    }
    out.push(']');
    if let Some((felt, displayed)) = shown {
        for (name, esv) in [("felt", felt), ("displayed", displayed)] {
            let _ = write!(out, ",\"{name}\":");
            esv_object(out, esv);
        }
    }
    rig_objects(out, &x.fmcv, sel);
    out.push('}');
}

fn table(esv: &Esv, x: &Expression, sel: Outputs) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "mode      {}", x.mode.name());
    let emotions: Vec<String> = x
        .mode
        .emotions()
        .iter()
        .map(|e| format!("{e} {:.3}", esv.get(*e)))
        .collect();
    let _ = writeln!(
        s,
        "emotions  {}",
        if emotions.is_empty() {
            "(none above the threshold)".into()
        } else {
            emotions.join(", ")
        }
    );
    let bar = |v: f64| "#".repeat((v * 20.0).round() as usize);
    if sel.fmcv() {
        let _ = writeln!(s, "\n{:<4} {:<30} {:<8} value", "no.", "muscle", "FACS");
        for (m, v) in x.fmcv.iter() {
            let _ = writeln!(
                s,
                "{:<4} {:<30} {:<8} {v:.4}  {}",
                m.column(),
                m.id(),
                m.action_units(),
                bar(v)
            );
        }
    }
    if sel.au() {
        let _ = writeln!(s, "\n{:<6} value", "AU");
        for (a, v) in expression::action_units(&x.fmcv) {
            let _ = writeln!(s, "{a:<6} {v:.4}  {}", bar(v));
        }
    }
    if sel.arkit() {
        let _ = writeln!(
            s,
            "\n{:<20} value   (the other ARKit shapes are 0)",
            "ARKit"
        );
        for (a, v) in expression::arkit(&x.fmcv) {
            if v > 0.0 {
                let _ = writeln!(s, "{a:<20} {v:.4}  {}", bar(v));
            }
        }
    }
    s
}

fn fmcv(args: &FmcvArgs) -> Result<ExitCode> {
    let system = system(&args.system)?;
    let rules = args.display.load()?;
    if args.jsonl {
        if args.emotions.any() {
            bail!("--jsonl reads the ESVs from stdin; drop the emotion flags");
        }
        return stream(&system, rules.as_ref(), args.output);
    }
    let felt = args.emotions.esv()?;
    let esv = rules.as_ref().map_or(felt, |r| r.apply(&felt));
    let x = system.evaluate(&esv);
    let shown = rules.as_ref().map(|_| (&felt, &esv));
    if args.json {
        let mut s = String::new();
        json_line(&mut s, &x, shown, args.output);
        println!("{s}");
    } else {
        if rules.is_some() {
            let fmt = |e: &Esv| {
                Emotion::ALL
                    .iter()
                    .filter(|m| e.get(**m) > 0.0)
                    .map(|m| format!("{m} {:.3}", e.get(*m)))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            println!("felt      {}", fmt(&felt));
            println!("displayed {}", fmt(&esv));
        }
        print!("{}", table(&esv, &x, args.output));
    }
    Ok(ExitCode::SUCCESS)
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct EsvLine {
    sadness: Option<f64>,
    happiness: Option<f64>,
    anger: Option<f64>,
    fear: Option<f64>,
    disgust: Option<f64>,
    surprise: Option<f64>,
}

fn parse_line(line: &str) -> Result<Esv, String> {
    let v: EsvLine = serde_json::from_str(line).map_err(|e| {
        // serde_json ends its message with "at line 1 column C"; within a
        // one-line object the column is what locates the problem.
        let msg = e.to_string();
        let msg = msg
            .rsplit_once(" at line ")
            .map_or(msg.as_str(), |(m, _)| m)
            .to_string();
        format!("column {}: {msg}", e.column())
    })?;
    let values = [
        v.sadness,
        v.happiness,
        v.anger,
        v.fear,
        v.disgust,
        v.surprise,
    ]
    .map(|x| x.unwrap_or(0.0));
    Esv::new(values).map_err(|e| {
        format!(
            "field `{}`: {} is not a finite number in [0, 1]",
            e.name, e.value
        )
    })
}

fn stream(system: &System, rules: Option<&DisplayRules>, output: Outputs) -> Result<ExitCode> {
    let stdin = std::io::stdin();
    let mut input = stdin.lock();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let mut scratch = system.scratch();
    let mut line = String::new();
    let mut buf = String::new();
    let mut failed = 0usize;
    let mut n = 0usize;
    loop {
        line.clear();
        if input.read_line(&mut line).context("reading stdin")? == 0 {
            break;
        }
        n += 1;
        let text = line.trim();
        if text.is_empty() {
            continue;
        }
        buf.clear();
        match parse_line(text) {
            Ok(felt) => {
                let esv = rules.map_or(felt, |r| r.apply(&felt));
                let x = system.evaluate_with(&esv, &mut scratch);
                json_line(&mut buf, &x, rules.map(|_| (&felt, &esv)), output);
            }
            Err(e) => {
                failed += 1;
                let _ = write!(
                    buf,
                    "{{\"line\":{n},\"error\":{}}}",
                    serde_json::to_string(&e).expect("a string")
                );
            }
        }
        buf.push('\n');
        if let Err(e) = out.write_all(buf.as_bytes()) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                return Ok(ExitCode::SUCCESS);
            }
            return Err(e).context("writing stdout");
        }
    }
    out.flush().ok();
    if failed > 0 {
        eprintln!(
            "error: {failed} of {n} line(s) failed; see the {{\"line\":N,\"error\":...}} objects"
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

fn rules(cmd: RulesCommand) -> Result<ExitCode> {
    match cmd {
        RulesCommand::Export {
            format,
            out,
            rules,
            defuzz,
        } => {
            let system = system_from(
                rules.as_deref(),
                defuzz,
                Config {
                    defuzzifier: defuzz.unwrap_or(EXACT),
                    ..Config::default()
                },
            )?;
            std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
            for kind in expression::TableKind::all() {
                let engine = system.engine(kind);
                let (ext, text) = match format {
                    ExportFormat::Fll => ("fll", fuzzy::to_fll(engine)),
                    ExportFormat::Fcl => ("fcl", fuzzy::to_fcl(engine)),
                };
                let path = out.join(format!("{}.{ext}", kind.stem()));
                std::fs::write(&path, text)
                    .with_context(|| format!("writing {}", path.display()))?;
                println!("{}", path.display());
            }
            Ok(ExitCode::SUCCESS)
        }
        RulesCommand::Check { dir } => {
            let checked = if expression::is_fll_dir(&dir) {
                expression::load_fll_dir(&dir).map(|e| format!("{} FLL collections", e.len()))
            } else {
                RuleBase::from_dir(&dir)
                    .map(|rb| format!("sets.txt and {} tables", rb.tables.len()))
            };
            match checked {
                Ok(what) => {
                    println!("{}: ok ({what})", dir.display());
                    Ok(ExitCode::SUCCESS)
                }
                Err(errors) => {
                    for e in &errors.0 {
                        println!("{e}");
                    }
                    eprintln!("error: {} problem(s) in {}", errors.0.len(), dir.display());
                    Ok(ExitCode::FAILURE)
                }
            }
        }
        RulesCommand::Init { dir, force } => {
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
            for (name, text) in expression::EMBEDDED {
                let path = dir.join(name);
                if path.exists() && !force {
                    bail!("{} exists; pass --force to overwrite", path.display());
                }
                std::fs::write(&path, text)
                    .with_context(|| format!("writing {}", path.display()))?;
            }
            println!(
                "wrote sets.txt and {} tables to {}",
                expression::EMBEDDED.len() - 1,
                dir.display()
            );
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// The ESVs of the paper's Figures 5-7.
pub fn paper_examples() -> Vec<(String, Esv)> {
    let one = |e: Emotion, v: f64| Esv::single(e, v).expect("valid");
    let mut v = vec![("fig5 neutral".to_string(), Esv::NEUTRAL)];
    for e in Emotion::ALL {
        v.push((format!("fig5 {e}"), one(e, 0.9)));
    }
    for x in [0.2, 0.4, 0.6, 0.8, 1.0] {
        v.push((format!("fig6 surprise {x:.1}"), one(Emotion::Surprise, x)));
    }
    let two = |a: Emotion, b: Emotion| {
        Esv::NEUTRAL
            .with(a, 0.8)
            .and_then(|e| e.with(b, 0.8))
            .expect("valid")
    };
    v.push((
        "fig7 anger+disgust".into(),
        two(Emotion::Anger, Emotion::Disgust),
    ));
    v.push((
        "fig7 happiness+surprise".into(),
        two(Emotion::Happiness, Emotion::Surprise),
    ));
    v
}

fn demo(args: &SystemArgs) -> Result<ExitCode> {
    let system = system(args)?;
    let muscles: Vec<Muscle> = Muscle::ALL.to_vec();
    let mut s = String::new();
    let _ = write!(s, "{:<24} {:<7}", "ESV (paper figure)", "mode");
    for m in &muscles {
        let _ = write!(s, " {:>4}", m.column());
    }
    s.push('\n');
    for (label, esv) in paper_examples() {
        let x = system.evaluate(&esv);
        let _ = write!(s, "{label:<24} {:<7}", x.mode.name());
        for m in &muscles {
            let v = x.fmcv.get(*m);
            if v == 0.0 {
                let _ = write!(s, " {:>4}", ".");
            } else {
                let _ = write!(s, " {:>4.2}", v);
            }
        }
        s.push('\n');
    }
    print!("{s}");
    println!("\nColumns are the paper's Table 1 muscles (m1 zygomatic major .. m17 orbicularis oculi orbitalis) and the jaw; `.` is 0.");
    println!("Try: fuzzyface fmcv --sadness 0.7 --fear 0.3    (fuzzyface --help for all commands)");
    Ok(ExitCode::SUCCESS)
}

fn render(args: &RenderArgs) -> Result<ExitCode> {
    crate::figures::ensure_png_path(&args.out)?;
    let activation = match &args.fmcv {
        Some(settings) => crate::figures::activation_of(settings),
        None => {
            let system = system(&args.system)?;
            let felt = args.emotions.esv()?;
            let esv = match args.display.load()? {
                Some(r) => r.apply(&felt),
                None => felt,
            };
            let x = system.evaluate(&esv);
            face::Activation::from_fmcv(&x.fmcv)
        }
    };
    let mut r = crate::draw::FaceRenderer::default();
    let opts = crate::figures::options(args.size, args.supersample, args.transparent)
        .map_err(|e| anyhow::anyhow!("--size/--supersample: {e}"))?;
    let img = r.render(&activation, args.view, &opts);
    img.save_png(&args.out)?;
    println!("{}", args.out.display());
    Ok(ExitCode::SUCCESS)
}

fn figures(args: &FiguresArgs) -> Result<ExitCode> {
    let system = system(&args.system)?;
    let paths = crate::figures::write_figures(&system, &args.out, args.size, args.supersample)?;
    for p in paths {
        println!("{}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn animate(args: &AnimateArgs) -> Result<ExitCode> {
    use crate::animate::*;
    let output = Output::from_path(&args.out)?;
    let timeline = Timeline::load(&args.timeline).map_err(|e| anyhow::anyhow!("{e}"))?;
    crate::animate::check_length(&timeline, args.fps)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.timeline.display()))?;
    let display = args.display.load()?;
    let visemes = match &args.visemes {
        Some(p) => Some(VisemeTrack::load(p).map_err(|e| anyhow::anyhow!("--visemes: {e}"))?),
        None => None,
    };
    let system = system(&args.system)?;
    let script = Script {
        system: &system,
        timeline: &timeline,
        display: display.as_ref(),
        visemes: visemes.as_ref(),
    };
    let states = script.states(args.fps);
    if let Some(p) = &args.fmcv_out {
        write_track(p, &states, args.output)?;
    }
    let opts = crate::figures::options(args.size, args.supersample, false)
        .map_err(|e| anyhow::anyhow!("--size/--supersample: {e}"))?;
    let bar = progress(states.len(), "rendering");
    let mut frames = Frames::new(&states, args.view, &opts);
    let written = write(&output, &mut frames, args.fps, &bar)?;
    bar.finish_and_clear();
    println!("{written}");
    if let Some(p) = &args.fmcv_out {
        println!("{}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn serve(args: &ServeArgs) -> Result<ExitCode> {
    let system = system(&args.system)?;
    let display = args.display.load()?;
    crate::serve::serve(
        &args.host,
        args.port,
        crate::serve::AppState::new(system, display),
    )?;
    Ok(ExitCode::SUCCESS)
}

fn export(args: &ExportArgs) -> Result<ExitCode> {
    let want = match args.format {
        ExportKind::Glb => "glb",
        ExportKind::Obj => "obj",
    };
    match args.out.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case(want) => {}
        _ => bail!(
            "-o {}: --format {want} writes a .{want} file, e.g. -o face.{want}",
            args.out.display()
        ),
    }
    if args.format == ExportKind::Obj && args.timeline.is_some() {
        bail!("--timeline: OBJ holds one posed face; use --format glb for an animation");
    }
    let system = system(&args.system)?;
    let display = args.display.load()?;
    let face = face::Face::new();
    let mut clip_data = None;
    let pose = if let Some(settings) = &args.fmcv {
        crate::figures::activation_of(settings)
    } else if let Some(tl) = &args.timeline {
        let timeline = Timeline::load(tl).map_err(|e| anyhow::anyhow!("{e}"))?;
        crate::animate::check_length(&timeline, args.fps)
            .map_err(|e| anyhow::anyhow!("{}: {e}", tl.display()))?;
        let visemes = match &args.visemes {
            Some(p) => Some(VisemeTrack::load(p).map_err(|e| anyhow::anyhow!("--visemes: {e}"))?),
            None => None,
        };
        let script = crate::animate::Script {
            system: &system,
            timeline: &timeline,
            display: display.as_ref(),
            visemes: visemes.as_ref(),
        };
        let states = script.states(args.fps);
        let times: Vec<f32> = states.iter().map(|s| s.time as f32).collect();
        let poses: Vec<face::Activation> = states
            .iter()
            .map(|s| face::Activation::from_fmcv(&s.fmcv))
            .collect();
        let first = poses[0];
        clip_data = Some((times, poses));
        first
    } else {
        let felt = args.emotions.esv()?;
        let esv = display.as_ref().map_or(felt, |r| r.apply(&felt));
        face::Activation::from_fmcv(&system.evaluate(&esv).fmcv)
    };
    let bytes = match args.format {
        ExportKind::Glb => crate::export::glb(
            &face,
            &pose,
            clip_data
                .as_ref()
                .map(|(t, p)| crate::export::Clip { times: t, poses: p }),
        ),
        ExportKind::Obj => crate::export::obj(&face, &pose).into_bytes(),
    };
    std::fs::write(&args.out, bytes)
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    println!("{}", args.out.display());
    Ok(ExitCode::SUCCESS)
}
