//! `regrasp-host`: a strategy's controller on the wall clock against a plant server (or
//! a robot driver) over loopback UDP. Prints (or writes to `--report`) one JSON report
//! of the loop's timing, the link's counters and the controller's diagnostics.

use std::error::Error;

use regrasp_host::UdpLink;
use regrasp_host::session::{self, SessionConfig};
use regrasp_host::strategy::{inhand, scoop};
use regrasp_host::wire::SAMPLE_MAGIC;

mod args;

fn run(args: &args::Args) -> Result<serde_json::Value, Box<dyn Error>> {
    let config = match &args.config {
        Some(path) => std::fs::read_to_string(path).map_err(|e| format!("--config {path:?}: {e}"))?,
        None => "{}".to_owned(),
    };
    let late_ns = args.session.period_ns;
    let link = UdpLink::connect(args.bind.as_str(), args.plant.as_str(), SAMPLE_MAGIC, late_ns)
        .map_err(|e| format!("--plant udp://{}: {e}", args.plant))?;
    let s: &SessionConfig = &args.session;
    match args.strategy.as_str() {
        "inhand" => session::run(inhand::controller(&config)?, inhand::InHandCodec, link, s, inhand::diagnostics),
        "scoop" => session::run(scoop::controller(&config)?, scoop::ScoopCodec, link, s, scoop::diagnostics),
        other => {
            Err(format!("--strategy {other:?}: the host runs inhand and scoop (the others are not wired yet)").into())
        }
    }
}

fn main() {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let outcome = args::parse(&argv).and_then(|a| run(&a).map(|r| (a, r)));
    match outcome {
        Ok((a, report)) => {
            let text = report.to_string();
            match a.report {
                Some(path) => {
                    if let Err(e) = std::fs::write(&path, text) {
                        eprintln!("regrasp-host: --report {path:?}: {e}");
                        std::process::exit(1);
                    }
                }
                None => println!("{text}"),
            }
        }
        Err(e) => {
            eprintln!("regrasp-host: {e}");
            std::process::exit(2);
        }
    }
}
