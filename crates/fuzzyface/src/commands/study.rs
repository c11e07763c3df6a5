//! `fuzzyface study`: the paper's recognition study as a tool. `init`
//! writes a study file, `serve` runs the questionnaire (answers into
//! SQLite), `report` prints Table 4 from the answers, `export` writes them.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand, ValueEnum};

use crate::study::store::Store;
use crate::study::{Study, PAPER_STUDY};

#[derive(Subcommand)]
pub enum StudyCommand {
    /// Write a study file into DIR: the paper's study (the seven faces of
    /// Figure 5 and the anger + disgust blend of Figure 7).
    Init(StudyInitArgs),
    /// Serve the questionnaire to browsers on this network; every answer
    /// is committed to the SQLite file before it is acknowledged.
    Serve(StudyServeArgs),
    /// Print the answers as the paper's Table 4 (percentages, intended
    /// across, recognised down) beside the paper's values, with agreement,
    /// Cohen's kappa and 95% intervals.
    Report(StudyReportArgs),
    /// Write every answer as CSV or JSON (works while a server runs).
    Export(StudyExportArgs),
    /// Print the paper's own results: Table 4 (percent, recognised down,
    /// intended across) and the Figure 7 blend's answers, as text or JSON.
    Table4(StudyTable4Args),
}

#[derive(Args)]
pub struct StudyTable4Args {
    /// One JSON object `{"labels", "table4", "figure7"}` instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args)]
pub struct StudyInitArgs {
    /// Directory for study.toml (created if missing).
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Overwrite an existing study.toml.
    #[arg(long)]
    pub force: bool,
}

#[derive(Args)]
pub struct StudyServeArgs {
    /// The study file (`study init` writes one).
    #[arg(value_name = "STUDY.toml")]
    pub study: PathBuf,
    /// The answers' SQLite file (created if missing; one server at a time).
    #[arg(long, value_name = "FILE")]
    pub db: PathBuf,
    /// Address to bind; the default lets phones and computers on the
    /// local network take part.
    #[arg(long, default_value = "0.0.0.0")]
    pub host: String,
    /// Port (0 picks a free one; the address is printed on start).
    #[arg(long, default_value_t = 8090)]
    pub port: u16,
    /// Let the holder of this token read the results from any machine
    /// (`Authorization: Bearer TOKEN`); without it, only this machine can.
    #[arg(long, value_name = "TOKEN", value_parser = crate::params::token)]
    pub admin_token: Option<String>,
    /// Also accept requests from pages at this origin and its host name
    /// (e.g. http://study.lab.local:8090); repeatable. Addresses (such as
    /// the LAN address printed on start) and localhost are always
    /// accepted.
    #[arg(long, value_name = "ORIGIN", value_parser = crate::params::origin)]
    pub allow_origin: Vec<String>,
    /// New sessions one address may start per minute (and at once); more
    /// are answered 429. Raise it when participants share one address (a
    /// proxy); 0 removes the limit.
    #[arg(long, value_name = "N", default_value_t = 30)]
    pub session_rate: u32,
}

#[derive(Args)]
pub struct StudyReportArgs {
    /// The answers' SQLite file.
    #[arg(long, value_name = "FILE")]
    pub db: PathBuf,
    /// Also draw the matrices as a heat map (FILE.png or FILE.svg).
    #[arg(long, value_name = "FILE", value_parser = crate::params::plot_file)]
    pub plot: Option<crate::params::PlotFile>,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum AnswersFormat {
    Csv,
    Json,
}

#[derive(Args)]
pub struct StudyExportArgs {
    /// The answers' SQLite file.
    #[arg(long, value_name = "FILE")]
    pub db: PathBuf,
    #[arg(long, value_enum, default_value = "csv")]
    pub format: AnswersFormat,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "out", value_name = "FILE")]
    pub out: Option<PathBuf>,
}

pub fn study(cmd: &StudyCommand) -> Result<ExitCode> {
    match cmd {
        StudyCommand::Init(a) => init(a),
        StudyCommand::Serve(a) => serve(a),
        StudyCommand::Report(a) => report(a),
        StudyCommand::Export(a) => export(a),
        StudyCommand::Table4(a) => table4(a),
    }
}

fn init(args: &StudyInitArgs) -> Result<ExitCode> {
    std::fs::create_dir_all(&args.dir)
        .with_context(|| format!("cannot create {}", args.dir.display()))?;
    let path = args.dir.join("study.toml");
    if path.exists() && !args.force {
        bail!(
            "{} exists; give --force to overwrite it, or another directory",
            path.display()
        );
    }
    crate::io::write_bytes(&path, PAPER_STUDY.as_bytes())?;
    crate::outln!("{}", path.display())?;
    crate::outln!(
        "next: fuzzyface study serve {} --db {}",
        path.display(),
        args.dir.join("study.sqlite").display()
    )?;
    Ok(ExitCode::SUCCESS)
}

fn serve(args: &StudyServeArgs) -> Result<ExitCode> {
    let study = Study::load(&args.study)?;
    let store = Store::open_exclusive(&args.db, &study)?;
    crate::errln!(
        "rendering {} face(s) at {} px...",
        study.items.len(),
        study.size
    );
    let images = crate::study::stimuli::stimuli(&study)?;
    let state = crate::study::server::StudyState {
        study,
        images,
        store: std::sync::Mutex::new(store),
        admin_token: args.admin_token.clone(),
        allow_origins: args.allow_origin.clone(),
        budget: crate::study::server::SessionBudget::new(args.session_rate),
    };
    let db = args.db.display().to_string();
    let token = args.admin_token.is_some();
    crate::study::server::serve(&args.host, args.port, state, move |addr| {
        let port = addr.port();
        let local = if addr.ip().is_unspecified() {
            format!("http://127.0.0.1:{port}/")
        } else {
            format!("http://{addr}/")
        };
        crate::outln!("study at {local} (answers into {db}; Ctrl-C stops)")?;
        if addr.ip().is_unspecified() {
            match crate::study::stimuli::lan_address() {
                Some(ip) => crate::outln!("participants on this network: http://{ip}:{port}/")?,
                None => crate::outln!("participants on this network: http://THIS-MACHINE:{port}/")?,
            }
        } else if addr.ip().is_loopback() {
            crate::outln!("bound to {}: only this machine can take part", addr.ip())?;
        }
        crate::outln!(
            "results: {local}results{}",
            if token {
                " (with the admin token)"
            } else {
                " (from this machine only)"
            }
        )?;
        Ok(())
    })?;
    Ok(ExitCode::SUCCESS)
}

fn report(args: &StudyReportArgs) -> Result<ExitCode> {
    let store = Store::open_read(&args.db)?;
    let report = crate::study::report::build(
        store.title()?,
        &store.items()?,
        &store.sessions()?,
        &store.answers()?,
    );
    crate::io::stdout::print(&report.text())?;
    if let Some(plot) = &args.plot {
        let bytes = match plot.format {
            crate::params::PlotFormat::Svg => report.svg().into_bytes(),
            crate::params::PlotFormat::Png => report.png()?,
        };
        crate::io::write_bytes(&plot.path, &bytes)?;
        crate::errln!("wrote {}", plot.path.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn export(args: &StudyExportArgs) -> Result<ExitCode> {
    let store = Store::open_read(&args.db)?;
    let answers = store.answers()?;
    let text = match args.format {
        AnswersFormat::Csv => crate::study::csv(&answers),
        AnswersFormat::Json => {
            let v = crate::wire::study::ExportJson {
                title: store.title()?,
                schema_version: crate::study::store::SCHEMA_VERSION,
                items: store.items()?,
                sessions: store.sessions()?,
                answers,
            };
            format!("{}\n", serde_json::to_string_pretty(&v)?)
        }
    };
    match &args.out {
        Some(path) => {
            crate::io::write_bytes(path, text.as_bytes())?;
            crate::errln!("wrote {}", path.display());
        }
        None => crate::io::stdout::print(&text)?,
    }
    Ok(ExitCode::SUCCESS)
}

fn table4(args: &StudyTable4Args) -> Result<ExitCode> {
    let t = crate::wire::study::PaperResults::new();
    if args.json {
        crate::outln!("{}", crate::wire::text(&t))?;
        return Ok(ExitCode::SUCCESS);
    }
    let mut s = format!("{:<12}", "recognised");
    for l in t.labels {
        s.push_str(&format!("{l:>10}"));
    }
    s.push('\n');
    for (label, row) in t.labels.iter().zip(t.table4) {
        s.push_str(&format!("{label:<12}"));
        for v in row {
            s.push_str(&format!("{:>9}%", v));
        }
        s.push('\n');
    }
    s.push_str("\nanger+disgust (Figure 7), of 20 people:\n");
    for (answer, n) in t.figure7 {
        s.push_str(&format!("  {n:>2}  {answer}\n"));
    }
    crate::io::stdout::print(&s)?;
    Ok(ExitCode::SUCCESS)
}
