//! Runs a [`NetworkSpec`] given as JSON (its serde form) and writes the spikes, for the
//! cross-simulator check (`benches/peers/crosscheck.py`).
//!
//! ```text
//! peer_spec SPEC.json --duration SECONDS --out SPIKES.csv
//! ```
//!
//! SPIKES.csv has the header `time_s,neuron`; a spike fired during step s (t = s·dt → (s+1)·dt)
//! is written at the end of that step, `(s + 1)·dt`: the first time at which the potential is
//! at or above threshold.

use std::io::Write;
use std::process::ExitCode;

use spinal_kernel::{Kernel, NetworkSpec};

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("peer_spec: {e}");
            ExitCode::FAILURE
        }
    }
}

const USAGE: &str = "usage: peer_spec SPEC.json --duration SECONDS --out SPIKES.csv";

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().ok_or(USAGE)?;
    let value = |name: &str| -> Result<&String, String> {
        let i = args
            .iter()
            .position(|a| a == name)
            .ok_or_else(|| format!("missing {name}; {USAGE}"))?;
        args.get(i + 1)
            .ok_or_else(|| format!("{name} needs a value"))
    };
    let duration: f64 = value("--duration")?
        .parse()
        .map_err(|_| "--duration: not a number".to_string())?;
    let out = value("--out")?;
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let spec: NetworkSpec = serde_json::from_str(&text).map_err(|e| format!("{path}: {e}"))?;
    let mut kernel = Kernel::new(&spec).map_err(|e| format!("{path}: invalid spec: {e}"))?;
    if !(duration.is_finite() && duration >= 0.0) {
        return Err("--duration must be a finite number ≥ 0".into());
    }
    let steps = (duration / spec.dt).round() as u64;
    let mut csv = String::from("time_s,neuron\n");
    for _ in 0..steps {
        kernel.step().map_err(|e| format!("diverged: {e:?}"))?;
        let t = kernel.time();
        for id in kernel.spikes() {
            csv.push_str(&format!("{t:.6},{}\n", id.0));
        }
    }
    std::fs::File::create(out)
        .and_then(|mut f| f.write_all(csv.as_bytes()))
        .map_err(|e| format!("{out}: {e}"))
}
