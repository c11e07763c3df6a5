//! The command line: argument parsing and dispatch to [`crate::commands`].

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use expression::{DEFAULT_SEED, DEFAULT_THRESHOLD};

use crate::commands::animate::{animate, AnimateArgs};
use crate::commands::demo::demo;
use crate::commands::examples::{examples, ExamplesArgs};
use crate::commands::explain::{explain, ExplainArgs};
use crate::commands::export::{export, ExportArgs};
use crate::commands::figures::{figures, FiguresArgs};
use crate::commands::fll::{fll, FllCommand};
use crate::commands::fmcv::{fmcv, FmcvArgs};
use crate::commands::render::{render, RenderArgs};
use crate::commands::rules::{rules, RulesCommand};
use crate::commands::serve::{serve, ServeArgs};
use crate::commands::study::{study, StudyCommand};
use crate::params::flags::SystemArgs;

#[derive(Parser)]
#[command(
    name = "fuzzyface",
    version,
    about = "Emotions -> fuzzy rules (Bui et al., 2001) -> facial muscles -> a 3D face: figures, renders, animations, a live viewer, exports"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand)]
pub enum Command {
    /// Reproduce the paper's Figures 5, 6 and 7 and each muscle alone: a PNG
    /// per face, a contact sheet per figure (muscles.png for the muscles),
    /// fig6.gif and figures.json (the default when no command is given).
    Figures(FiguresArgs),
    /// Render one face to a PNG file, from emotions (through the rules) or
    /// from muscle values.
    Render(RenderArgs),
    /// Animate a timeline of emotions (with display rules and speech) into
    /// an animated GIF, an APNG, or a numbered PNG sequence, and optionally
    /// a JSON line per frame (--fmcv-out).
    Animate(AnimateArgs),
    /// Serve the live viewer page and the HTTP + WebSocket API.
    Serve(ServeArgs),
    /// Export the face: glTF 2.0 (.glb) with a morph target per muscle (or
    /// per ARKit blendshape), a jaw joint and optionally a timeline
    /// animation; a posed OBJ; a VRM 1.0 avatar or a timeline as a VRM
    /// Animation; or a timeline's ARKit weights as an animation of your own
    /// avatar (--avatar).
    Export(ExportArgs),
    /// Compute the FMCV (or FACS action units, or ARKit weights) of one
    /// ESV as a table or JSON, or of a stream of ESV lines with --jsonl.
    Fmcv(FmcvArgs),
    /// Stream ARKit blendshape weights over OSC (VMC protocol or plain OSC)
    /// to an avatar app, from a timeline or from ESV lines on stdin.
    Stream(crate::commands::stream::StreamArgs),
    /// Explain the FMCV of one ESV rule by rule: the mode selection, and per
    /// muscle the collections, fired rules, aggregated set and centroid, as
    /// a table or JSON, and optionally drawn (--plot).
    Explain(ExplainArgs),
    /// Print the FMCVs of the paper's figures as a table.
    Demo(SystemArgs),
    /// Export, check, plot or copy rule tables.
    #[command(subcommand)]
    Rules(RulesCommand),
    /// Write the example timeline, display rules, viseme track and FLL
    /// engine (heater.fll) and a BML block (greeting.xml).
    Examples(ExamplesArgs),
    /// Any fuzzylite engine (FLL): evaluate rows from stdin, or time it.
    #[command(subcommand)]
    Fll(FllCommand),
    /// The declared emotions: the six and the built-in set's (pain,
    /// contempt, embarrassment, pride, amusement) or a file's.
    #[command(subcommand)]
    Emotions(crate::commands::emotions::EmotionsCommand),
    /// Labelled synthetic faces (image, ESV, FMCV, AUs, ARKit, pose) as
    /// WebDataset tar shards, for training and testing recognisers.
    Dataset(crate::commands::dataset::DatasetArgs),
    /// Agent styles: list the built-ins, show one as a file, or learn one
    /// from examples (`style fit`).
    #[command(subcommand)]
    Style(crate::commands::style::StyleCommand),
    /// Behavior Markup Language (BML 1.0) blocks: their schedule.
    #[command(subcommand)]
    Bml(crate::commands::bml::BmlCommand),
    /// Run the paper's recognition study (or your own): a questionnaire
    /// in the browser, answers in SQLite, Table 4 from them.
    #[command(subcommand)]
    Study(StudyCommand),
    /// Print a shell completion script (bash, zsh, fish or powershell) to
    /// standard output.
    Completions(CompletionsArgs),
    /// Write the manual pages (fuzzyface.1 and one per command) into DIR.
    Man(ManArgs),
}

#[derive(clap::Args)]
pub struct CompletionsArgs {
    /// The shell.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

#[derive(clap::Args)]
pub struct ManArgs {
    /// Directory for the pages (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// `fuzzyface completions SHELL`.
fn completions(args: &CompletionsArgs) -> anyhow::Result<ExitCode> {
    use clap::CommandFactory;
    let mut out = Vec::new();
    clap_complete::generate(args.shell, &mut Cli::command(), "fuzzyface", &mut out);
    crate::io::stdout::print(&String::from_utf8_lossy(&out))?;
    Ok(ExitCode::SUCCESS)
}

/// `fuzzyface man --out DIR`: `fuzzyface.1`, and `fuzzyface-CMD.1` (and
/// `fuzzyface-CMD-SUB.1`) for every command.
fn man(args: &ManArgs) -> anyhow::Result<ExitCode> {
    use anyhow::Context;
    use clap::CommandFactory;
    fn pages(
        cmd: &clap::Command,
        name: &str,
        out: &mut Vec<(String, Vec<u8>)>,
    ) -> anyhow::Result<()> {
        let cmd = cmd.clone().name(name.to_string());
        let mut page = Vec::new();
        clap_mangen::Man::new(cmd.clone())
            .render(&mut page)
            .context("cannot render a manual page")?;
        out.push((format!("{name}.1"), page));
        for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help") {
            pages(sub, &format!("{name}-{}", sub.get_name()), out)?;
        }
        Ok(())
    }
    let mut all = Vec::new();
    pages(&Cli::command(), "fuzzyface", &mut all)?;
    let files: Vec<(&str, &[u8])> = all
        .iter()
        .map(|(n, p)| (n.as_str(), p.as_slice()))
        .collect();
    let written = crate::io::write_files(&args.out, &files, true)?;
    crate::io::stdout::print(&written)?;
    Ok(ExitCode::SUCCESS)
}

/// The exit status of a command that stopped on an error: 2, as clap
/// gives for a bad flag, whatever the error. 1 is kept for a command that
/// ran to the end and reports problems in its input (`rules check`, bad
/// lines of `fmcv --jsonl`); 0 is success.
pub const EXIT_ERROR: u8 = 2;

pub fn run() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return parse_error(e),
    };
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
                style: None,
            },
        }),
        Some(Command::Demo(args)) => demo(&args),
        Some(Command::Render(args)) => render(&args),
        Some(Command::Figures(args)) => figures(&args),
        Some(Command::Animate(args)) => animate(&args),
        Some(Command::Serve(args)) => serve(&args),
        Some(Command::Export(args)) => export(&args),
        Some(Command::Fmcv(args)) => fmcv(&args),
        Some(Command::Stream(args)) => crate::commands::stream::run(&args),
        Some(Command::Explain(args)) => explain(&args),
        Some(Command::Rules(cmd)) => rules(cmd),
        Some(Command::Style(cmd)) => crate::commands::style::style(cmd),
        Some(Command::Emotions(cmd)) => crate::commands::emotions::emotions(cmd),
        Some(Command::Dataset(args)) => crate::commands::dataset::dataset(&args),
        Some(Command::Examples(args)) => examples(&args),
        Some(Command::Fll(cmd)) => fll(&cmd),
        Some(Command::Study(cmd)) => study(&cmd),
        Some(Command::Bml(cmd)) => crate::commands::bml::bml(&cmd),
        Some(Command::Completions(args)) => completions(&args),
        Some(Command::Man(args)) => man(&args),
    };
    match result {
        Ok(code) => code,
        // `| head`: the reader has what it wanted.
        Err(e) if e.downcast_ref::<crate::io::stdout::Closed>().is_some() => ExitCode::SUCCESS,
        Err(e) => {
            crate::errln!("error: {e:#}");
            ExitCode::from(EXIT_ERROR)
        }
    }
}

/// clap's error for the command line, with a tip where an emotion was
/// written the way another tool takes it (`--joy 0.5`, `render happiness`).
fn parse_error(e: clap::Error) -> ExitCode {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    let unknown = match (e.kind(), e.get(ContextKind::InvalidArg)) {
        (ErrorKind::UnknownArgument, Some(ContextValue::String(arg))) => arg.clone(),
        _ => e.exit(),
    };
    let sub = std::env::args().nth(1).unwrap_or_default();
    let takes_emotions = <Cli as clap::CommandFactory>::command()
        .find_subcommand(&sub)
        .is_some_and(|c| c.get_arguments().any(|a| a.get_id() == "happiness"));
    let word = unknown.trim_start_matches('-');
    let tip = if !takes_emotions {
        None
    } else if let Ok(emotion) = word.parse::<expression::Emotion>() {
        Some(format!(
            "tip: an emotion is a flag with its intensity: --{} X, X in [0, 1]",
            emotion.id()
        ))
    } else if unknown.starts_with("--") && e.get(ContextKind::SuggestedArg).is_none() {
        Some(
            "tip: the emotions are --sadness, --happiness, --anger, --fear, --disgust and --surprise, each with an intensity in [0, 1]"
                .to_string(),
        )
    } else {
        None
    };
    let Some(tip) = tip else { e.exit() };
    let text = e.render().to_string();
    let mut lines = text.lines();
    if let Some(first) = lines.next() {
        crate::errln!("{first}\n\n  {tip}");
    }
    for line in lines {
        crate::errln!("{line}");
    }
    ExitCode::from(EXIT_ERROR)
}
