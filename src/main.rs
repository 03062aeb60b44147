//! `lmp-rs`: run a LAMMPS input script (`lmp-rs -in in.script -var NAME VALUE ...`), or
//! `lmp-rs dump ...` for the dump-file tool.
use lmp_rs::input::cmdline::{self, Dest};
use lmp_rs::input::Stop;
use lmp_rs::lammps::Lammps;
use std::time::Instant;

const BANNER: &str = "LAMMPS (22 Jul 2025 - Update 4) [lmp-rs 0.1.0]";

fn print_help() {
    println!("{}", BANNER);
    println!();
    println!("Usage: lmp-rs -in FILE [-var NAME VALUE ...] [-log FILE|none] [-screen FILE|none]");
    println!("              [-echo none|screen|log|both] [-nocite] [-skiprun] [-nonbuf] [-help]");
    println!("       lmp-rs dump summary|select|convert|compare ...   (dump-file tool)");
    println!();
    println!("* Commands:");
    let mut names: Vec<&str> = lmp_rs::commands::COMMANDS.iter().map(|c| c.name).collect();
    names.extend(lmp_rs::input::INPUT_COMMANDS.iter());
    names.sort();
    println!("{}", names.join(" "));
    println!();
    println!("* Fix styles:");
    let f: Vec<&str> = lmp_rs::modify::fix::FIX_STYLES
        .iter()
        .map(|f| f.name)
        .collect();
    println!("{}", f.join(" "));
    println!();
    println!("* Pair styles:\ngranular gran/hooke gran/hooke/history gran/hertz/history zero");
}

fn wall_time(secs: u64) -> String {
    format!("{}:{:02}:{:02}", secs / 3600, (secs / 60) % 60, secs % 60)
}

fn main() {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    if argv.first().map(|s| s.as_str()) == Some("dump") {
        std::process::exit(lmp_rs::dump::cli::run(&argv[1..]));
    }
    let start = Instant::now();
    let cl = match cmdline::parse(&argv) {
        Ok(c) => c,
        Err(e) => {
            println!("{}", e);
            std::process::exit(1);
        }
    };
    if cl.help {
        print_help();
        std::process::exit(0);
    }
    let mut lmp = Lammps::new();
    match &cl.screen {
        Dest::None => lmp.console.screen = None,
        Dest::File(f) => match std::fs::File::create(f) {
            Ok(h) => lmp.console.screen = Some(Box::new(std::io::BufWriter::new(h))),
            Err(e) => {
                println!("ERROR: Cannot open screen file {}: {}", f, e);
                std::process::exit(1);
            }
        },
        Dest::Default => {}
    }
    let log = match &cl.log {
        Dest::None => None,
        Dest::File(f) => Some(f.clone()),
        Dest::Default => Some("log.lammps".to_string()),
    };
    if let Some(l) = log {
        if let Err(e) = lmp.console.open_log(&l, false) {
            println!("ERROR: Cannot open logfile {}: {}", l, e);
            std::process::exit(1);
        }
    }
    let (es, el) = match cl.echo.as_str() {
        "none" => (false, false),
        "screen" => (true, false),
        "both" => (true, true),
        _ => (false, true),
    };
    lmp.console.echo_screen = es;
    lmp.console.echo_log = el;
    lmp.console.nonbuf = cl.nonbuf;
    lmp.update.skiprun = cl.skiprun;
    lmp.console.println(BANNER);
    for (name, values) in &cl.vars {
        if let Err(e) = lmp.vars.define_index(name, values) {
            lmp.console.println(&e.to_string());
            lmp.console.flush();
            std::process::exit(1);
        }
    }
    let opened = match cl.input.as_deref() {
        Some("none") => Ok(()),
        Some(f) => lmp.reader.push_file(f),
        None => {
            lmp.reader.push_stdin();
            Ok(())
        }
    };
    let result = match opened {
        Ok(()) => lmp.file(),
        Err(e) => Err(Stop::Error(e)),
    };
    lmp_rs::output::dump::close_all(&mut lmp);
    let code = match result {
        Ok(()) => {
            lmp.console.println(&format!(
                "Total wall time: {}",
                wall_time(start.elapsed().as_secs())
            ));
            0
        }
        Err(Stop::Quit(n)) => n,
        Err(Stop::Error(e)) => {
            lmp.console.println(&e.to_string());
            if !lmp.last_line.is_empty() && e.kind == lmp_rs::error::ErrorKind::All {
                let l = format!("Last input line: {}", lmp.last_line);
                lmp.console.println(&l);
            }
            1
        }
    };
    lmp.console.flush();
    std::process::exit(code);
}
