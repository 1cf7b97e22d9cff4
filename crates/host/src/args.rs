//! The host's command line (a handful of flags: parsed by hand, no dependency).

use std::error::Error;

use regrasp_rtloop::RealtimeRequest;

use crate::session::SessionConfig;

pub const USAGE: &str = "usage: regrasp-host --strategy NAME --plant udp://HOST:PORT [--config FILE.json] \
[--bind ADDR] [--report FILE] [--period-us US] [--fifo PRIO|0] [--cpu N] [--no-mlock] [--budget-us US] [--stale-ms MS] \
[--spin-us US] [--max-s S]";

#[derive(Debug, Clone)]
pub struct Args {
    pub strategy: String,
    pub plant: String,
    pub config: Option<String>,
    pub bind: String,
    pub report: Option<String>,
    pub session: SessionConfig,
}

fn value<'a>(flag: &str, it: &mut impl Iterator<Item = &'a String>) -> Result<&'a String, Box<dyn Error>> {
    it.next().ok_or_else(|| format!("{flag} needs a value\n{USAGE}").into())
}

fn number<T: std::str::FromStr>(flag: &str, text: &str) -> Result<T, Box<dyn Error>> {
    text.parse().map_err(|_| format!("{flag} must be a number, got {text:?}").into())
}

/// `udp://HOST:PORT` -> `HOST:PORT`.
fn plant_address(url: &str) -> Result<String, Box<dyn Error>> {
    url.strip_prefix("udp://")
        .map(str::to_owned)
        .ok_or_else(|| format!("--plant must be udp://HOST:PORT, got {url:?}").into())
}

pub fn parse(argv: &[String]) -> Result<Args, Box<dyn Error>> {
    let (mut strategy, mut plant, mut config, mut report) = (None, None, None, None);
    let mut bind = "127.0.0.1:0".to_owned();
    let mut session = SessionConfig {
        realtime: RealtimeRequest { fifo_priority: Some(80), cpu: None, lock_memory: true },
        ..SessionConfig::default()
    };
    let mut it = argv.iter();
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "--strategy" => strategy = Some(value(flag, &mut it)?.clone()),
            "--plant" => plant = Some(plant_address(value(flag, &mut it)?)?),
            "--config" => config = Some(value(flag, &mut it)?.clone()),
            "--bind" => bind = value(flag, &mut it)?.clone(),
            "--report" => report = Some(value(flag, &mut it)?.clone()),
            "--fifo" => {
                let p: i32 = number(flag, value(flag, &mut it)?)?;
                session.realtime.fifo_priority = (p > 0).then_some(p);
            }
            "--cpu" => session.realtime.cpu = Some(number(flag, value(flag, &mut it)?)?),
            "--no-mlock" => session.realtime.lock_memory = false,
            "--period-us" => {
                session.period_ns = number::<u64>(flag, value(flag, &mut it)?)? * 1000;
                session.budget_ns = session.period_ns;
            }
            "--budget-us" => session.budget_ns = number::<u64>(flag, value(flag, &mut it)?)? * 1000,
            "--stale-ms" => session.stale_limit_ns = number::<u64>(flag, value(flag, &mut it)?)? * 1_000_000,
            "--spin-us" => session.spin_ns = number::<u64>(flag, value(flag, &mut it)?)? * 1000,
            "--max-s" => session.max_duration_ns = number::<u64>(flag, value(flag, &mut it)?)? * 1_000_000_000,
            "--help" | "-h" => return Err(USAGE.into()),
            other => return Err(format!("unknown option {other:?}\n{USAGE}").into()),
        }
    }
    let strategy = strategy.ok_or_else(|| format!("--strategy is required\n{USAGE}"))?;
    let plant = plant.ok_or_else(|| format!("--plant is required\n{USAGE}"))?;
    Ok(Args { strategy, plant, config, bind, report, session })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn argv(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_owned).collect()
    }

    #[test]
    fn flags_are_read() {
        let a = parse(&argv("--strategy inhand --plant udp://127.0.0.1:5000 --fifo 0 --cpu 1 --stale-ms 7")).unwrap();
        assert_eq!(a.plant, "127.0.0.1:5000");
        assert_eq!(a.session.realtime.fifo_priority, None);
        assert_eq!(a.session.realtime.cpu, Some(1));
        assert_eq!(a.session.stale_limit_ns, 7_000_000);
    }

    #[test]
    fn bad_input_names_the_flag() {
        let e = parse(&argv("--strategy inhand --plant tcp://x")).unwrap_err().to_string();
        assert!(e.contains("--plant"), "{e}");
        let e = parse(&argv("--strategy inhand --plant udp://x:1 --cpu one")).unwrap_err().to_string();
        assert!(e.contains("--cpu"), "{e}");
    }
}
