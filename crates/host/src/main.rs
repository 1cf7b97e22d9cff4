//! `regrasp-host`: a strategy's controller on the wall clock against a plant server (or
//! a robot driver) over loopback UDP. Prints (or writes to `--report`) one JSON report
//! of the loop's timing, the link's counters and the controller's diagnostics.

use std::error::Error;

use regrasp_control::Controller;
use regrasp_host::session;
use regrasp_host::strategy::{fourfinger, inhand, scoop, spin, throwcatch};
use regrasp_host::wire::SAMPLE_MAGIC;
use regrasp_host::{Codec, UdpLink};
use serde_json::Value;

mod args;

/// `controller` against the plant of `args` over a link of its codec's message size.
fn serve<C, K>(
    controller: C,
    codec: K,
    args: &args::Args,
    diagnostics: fn(&C) -> Value,
) -> Result<Value, Box<dyn Error>>
where
    C: Controller,
    K: Codec<Measurements = C::Measurements, Command = C::Command>,
{
    let late_ns = args.session.period_ns;
    let link = UdpLink::connect_sized(args.bind.as_str(), args.plant.as_str(), SAMPLE_MAGIC, late_ns, K::PAYLOAD_LEN)
        .map_err(|e| format!("--plant udp://{}: {e}", args.plant))?;
    session::run(controller, codec, link, &args.session, diagnostics)
}

fn run(args: &args::Args) -> Result<Value, Box<dyn Error>> {
    let config = match &args.config {
        Some(path) => std::fs::read_to_string(path).map_err(|e| format!("--config {path:?}: {e}"))?,
        None => "{}".to_owned(),
    };
    match args.strategy.as_str() {
        "inhand" => serve(inhand::controller(&config)?, inhand::InHandCodec, args, inhand::diagnostics),
        "scoop" => serve(scoop::controller(&config)?, scoop::ScoopCodec, args, scoop::diagnostics),
        "throwcatch" => {
            serve(throwcatch::controller(&config)?, throwcatch::ThrowCatchCodec, args, throwcatch::diagnostics)
        }
        "fourfinger" => {
            serve(fourfinger::controller(&config)?, fourfinger::FourFingerCodec, args, fourfinger::diagnostics)
        }
        "spin" => match spin::controller(&config)? {
            spin::Method::Spin(c) => serve(*c, spin::SpinCodec, args, spin::spin_diagnostics),
            spin::Method::Gaiting(c) => serve(*c, spin::GaitingCodec, args, spin::gaiting_diagnostics),
        },
        other => {
            Err(format!("--strategy {other:?}: the host runs inhand, scoop, throwcatch, fourfinger and spin").into())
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
