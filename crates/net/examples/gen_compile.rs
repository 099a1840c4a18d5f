//! Generates a network of N neurons with K synapses each, runs parse → lower → check →
//! compile, and prints what each stage took. Used to measure peak memory:
//!
//! ```text
//! cargo build --release -p spinal-net --example gen_compile
//! /usr/bin/time -v target/release/examples/gen_compile 100000 100 modular
//! ```
//!
//! `modular` (the default) writes a module of K neurons and K×K connections instantiated
//! N/K times; `explicit` writes every connection out (the parser caps a file at 16 MiB,
//! about 800 000 connection lines). A fourth argument `canon` also builds the canonical
//! compiled form (`spinal compile`'s output) and renders it as text, and reports that too.

#[path = "../benches/gen/mod.rs"]
mod gen;

use spinal_syntax::source::SourceMap;
use std::path::Path;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let k: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(100);
    let style = args.get(3).map_or("modular", String::as_str);
    let canon = args.get(4).is_some_and(|a| a == "canon");
    let t0 = Instant::now();
    let text = match style {
        "explicit" => gen::explicit(n, k),
        _ => gen::modular(n, k),
    };
    let t_gen = t0.elapsed();
    let t = Instant::now();
    let mut sources = SourceMap::new();
    let (program, diags) = spinal_syntax::load_source(
        "generated.snn",
        text,
        Path::new("generated.snn"),
        &mut sources,
    );
    let Some(program) = program else {
        eprintln!("{}", spinal_syntax::diag::render_all(&diags, &sources));
        std::process::exit(1);
    };
    let t_parse = t.elapsed();
    let t = Instant::now();
    let (net, d) = spinal_net::lower(&program, &sources);
    let t_lower = t.elapsed();
    let Some(net) = net.filter(|_| !d.has_errors()) else {
        eprintln!("{}", spinal_syntax::diag::render_all(d.items(), &sources));
        std::process::exit(1);
    };
    drop(program);
    let (neurons, synapses) = (net.neuron_count(), net.synapse_count());
    let t = Instant::now();
    let checked = match spinal_net::check(net) {
        Ok(c) => c,
        Err(d) => {
            eprintln!("{}", spinal_syntax::diag::render_all(d.items(), &sources));
            std::process::exit(1);
        }
    };
    let t_check = t.elapsed();
    let t = Instant::now();
    let compiled = spinal_net::compile(&checked);
    let t_compile = t.elapsed();
    println!(
        "{style} N={n} K={k}: {neurons} neurons, {synapses} synapses ({} spiking in the spec)",
        compiled.spec.spiking.len()
    );
    println!(
        "generate {:.3} s  parse {:.3} s  lower {:.3} s  check {:.3} s  compile {:.3} s  total (without generate) {:.3} s",
        t_gen.as_secs_f64(),
        t_parse.as_secs_f64(),
        t_lower.as_secs_f64(),
        t_check.as_secs_f64(),
        t_compile.as_secs_f64(),
        (t_parse + t_lower + t_check + t_compile).as_secs_f64()
    );
    drop(compiled);
    if canon {
        let t = Instant::now();
        let c = spinal_net::Compiled::new(&checked);
        let t_canon = t.elapsed();
        let t = Instant::now();
        let text = c.to_text();
        println!(
            "canonical form {:.3} s  text {:.3} s ({} bytes, {})",
            t_canon.as_secs_f64(),
            t.elapsed().as_secs_f64(),
            text.len(),
            c.hash
        );
    }
}
