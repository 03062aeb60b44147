//! `info [out screen|log|append F|overwrite F] [system] [groups] [regions] [computes]
//! [fixes] [variables]` (LAMMPS `Info`): the categories asked for, in LAMMPS's
//! fixed order, between `Info-Info-...` lines, on the screen unless `out` says otherwise.
//! Categories that describe LAMMPS's build or the machine (`config`, `memory`, `time`,
//! `communication`, `accelerator`, `coeffs`, `styles`) and `dumps` are not implemented
//! (an error).
//! Known differences: the `Printed on` time is lmp-rs's clock (UTC); regions are listed
//! latest first, all with index 0, as LAMMPS 22 Jul 2025 printed them in the cases
//! compared (its order comes from a set of region pointers, so it may differ); the fix list has no LAMMPS-internal fixes (pair
//! granular's `NEIGH_HISTORY_GRANULAR[_DUMMY]`); an equal-style variable shows its formula
//! without the last value LAMMPS keeps after it (or `(undefined)`).
use crate::error::Result;
use crate::fmt::fmt_g;
use crate::lammps::Lammps;
use crate::{bail, err};
use std::fmt::Write;

const SYSTEM: u32 = 1;
const GROUPS: u32 = 2;
const REGIONS: u32 = 4;
const COMPUTES: u32 = 8;
const FIXES: u32 = 32;
const VARIABLES: u32 = 64;

enum Out {
    Screen,
    Log,
    File(String, bool),
}

pub fn info(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let mut out = Out::Screen;
    let mut flags = 0u32;
    let mut i = 0;
    // LAMMPS matches the first three letters of each category
    while i < w.len() {
        let a = w[i].as_str();
        if a == "out" {
            // LAMMPS: an `out` without a valid destination is an unknown flag
            match (w.get(i + 1).map(|s| s.as_str()), w.get(i + 2)) {
                (Some("screen"), _) => {
                    out = Out::Screen;
                    i += 2;
                    continue;
                }
                (Some("log"), _) => {
                    out = Out::Log;
                    i += 2;
                    continue;
                }
                (Some(m @ ("append" | "overwrite")), Some(f)) => {
                    out = Out::File(f.clone(), m == "append");
                    i += 3;
                    continue;
                }
                _ => {}
            }
        }
        let cat = [
            ("system", SYSTEM),
            ("groups", GROUPS),
            ("regions", REGIONS),
            ("computes", COMPUTES),
            ("fixes", FIXES),
            ("variables", VARIABLES),
        ]
        .iter()
        .find(|(name, _)| a.len() >= 3 && a.as_bytes()[..3] == name.as_bytes()[..3]);
        match cat {
            Some((_, f)) => flags |= f,
            None => {
                let known = [
                    "communication",
                    "config",
                    "time",
                    "memory",
                    "coeffs",
                    "accelerator",
                    "styles",
                    "dumps",
                ];
                if let Some(k) = known
                    .iter()
                    .find(|k| a.len() >= 3 && a.as_bytes()[..3] == k.as_bytes()[..3])
                {
                    bail!("info {} is not yet implemented in lmp-rs", k);
                }
                crate::warning!(
                    lmp.console,
                    "Ignoring unknown or incorrect info command flag: {}",
                    a
                );
            }
        }
        i += 1;
    }
    let text = render(lmp, flags);
    match out {
        Out::Screen => lmp.console.screen(&text),
        Out::Log => lmp.console.log(&text),
        Out::File(f, append) => {
            use std::io::Write as _;
            let mut opts = std::fs::OpenOptions::new();
            opts.create(true);
            if append {
                opts.append(true);
            } else {
                opts.write(true).truncate(true);
            }
            let mut fh = opts
                .open(&f)
                .map_err(|e| err!("Cannot open info output file {}: {}", f, e))?;
            fh.write_all(text.as_bytes())
                .map_err(|e| err!("Cannot write info output file {}: {}", f, e))?;
        }
    }
    Ok(())
}

fn group_name(lmp: &Lammps, bit: u32) -> String {
    lmp.groups
        .names
        .get(bit.trailing_zeros() as usize)
        .cloned()
        .flatten()
        .unwrap_or_default()
}

fn render(lmp: &Lammps, flags: u32) -> String {
    let mut s = String::new();
    s.push_str("\nInfo-Info-Info-Info-Info-Info-Info-Info-Info-Info-Info\n");
    let _ = writeln!(s, "Printed on {}", now_text());
    let d = &lmp.domain;
    if flags & SYSTEM != 0 {
        s.push_str("\nSystem information:\n");
        let _ = writeln!(s, "Units         = {}", lmp.units.style);
        let _ = writeln!(s, "Atom style    = {}", lmp.atom.style_name());
        let _ = writeln!(s, "Atom map      = {}", lmp.atom.map_style);
        let pair = lmp
            .pair
            .as_ref()
            .map_or("none".to_string(), |p| p.style_name.clone());
        let _ = writeln!(
            s,
            "Atoms     = {:>12},  types = {:>8},  style = {}",
            lmp.atom.natoms(),
            lmp.atom.ntypes,
            pair
        );
        s.push_str("Atoms with atom IDs\n");
        if lmp.atom.has_attr("rmass") {
            s.push_str("Atoms with per-atom masses\n");
        } else {
            s.push_str("Atoms with per-type masses\n");
        }
        s.push_str("Kspace style = none\n");
        if d.box_exist {
            let _ = writeln!(s, "\nDimensions = {}", d.dimension);
            let _ = writeln!(
                s,
                "{} box = {} x {} x {}",
                if d.triclinic {
                    "Triclinic"
                } else {
                    "Orthogonal"
                },
                fmt_g(d.prd[0], 8),
                fmt_g(d.prd[1], 8),
                fmt_g(d.prd[2], 8)
            );
            let b = |k: usize, e: usize| d.boundary[k][e].letter();
            let _ = writeln!(
                s,
                "Boundaries = {},{} {},{} {},{}",
                b(0, 0),
                b(0, 1),
                b(1, 0),
                b(1, 1),
                b(2, 0),
                b(2, 1)
            );
            for (k, n) in ["x", "y", "z"].iter().enumerate() {
                let _ = writeln!(
                    s,
                    "{n}lo, {n}hi = {}, {}",
                    fmt_g(d.boxlo[k], 8),
                    fmt_g(d.boxhi[k], 8)
                );
            }
            if d.triclinic {
                let _ = writeln!(
                    s,
                    "Xy, xz, yz = {}, {}, {}",
                    fmt_g(d.xy, 8),
                    fmt_g(d.xz, 8),
                    fmt_g(d.yz, 8)
                );
            }
        } else {
            s.push_str("\nBox has not yet been created\n");
        }
        let _ = writeln!(
            s,
            "\nCurrent timestep number = {}\nCurrent timestep size = {}",
            lmp.update.ntimestep,
            crate::fmt::shortest(lmp.update.dt)
        );
    }
    if flags & GROUPS != 0 {
        s.push_str("\nGroup information:\n");
        for (i, n) in lmp.groups.names.iter().enumerate() {
            if let Some(n) = n {
                let kind = if lmp.groups.dynamic[i] {
                    "dynamic"
                } else {
                    "static"
                };
                let _ = writeln!(s, "Group[{:2}]:     {:16} ({})", i, n, kind);
            }
        }
    }
    if flags & REGIONS != 0 {
        s.push_str("\nRegion information:\n");
        for r in lmp.regions.iter().rev() {
            let _ = writeln!(
                s,
                "Region[{:3}]:  {:16}  style = {:16}  side = {}",
                0,
                format!("{},", r.id),
                format!("{},", r.style),
                if r.inside { "in" } else { "out" }
            );
            match r.extent() {
                Some((lo, hi)) => {
                    let _ = writeln!(
                        s,
                        "   Boundary:  lo {} {} {}  hi {} {} {}",
                        fmt_g(lo[0], 8),
                        fmt_g(lo[1], 8),
                        fmt_g(lo[2], 8),
                        fmt_g(hi[0], 8),
                        fmt_g(hi[1], 8),
                        fmt_g(hi[2], 8)
                    );
                }
                None => s.push_str("   No Boundary\n"),
            }
        }
    }
    if flags & COMPUTES != 0 {
        s.push_str("\nCompute information:\n");
        for (i, c) in lmp.modify.computes.iter().enumerate() {
            let _ = writeln!(
                s,
                "Compute[{:3}]:  {:16}  style = {:16}  group = {}",
                i,
                format!("{},", c.id()),
                format!("{},", c.style()),
                group_name(lmp, c.base().groupbit)
            );
        }
    }
    if flags & FIXES != 0 {
        s.push_str("\nFix information:\n");
        for (i, f) in lmp.modify.fixes.iter().enumerate() {
            let (id, style, bit) = match f.try_borrow() {
                Ok(b) => (
                    b.base().id.clone(),
                    b.base().style.clone(),
                    b.base().groupbit,
                ),
                Err(_) => continue,
            };
            let _ = writeln!(
                s,
                "Fix[{:3}]:      {:16}  style = {:16}  group = {}",
                i,
                format!("{},", id),
                format!("{},", style),
                group_name(lmp, bit)
            );
        }
    }
    if flags & VARIABLES != 0 {
        s.push_str("\nVariable information:\n");
        for (i, (name, style, def)) in lmp.vars.info_rows().iter().enumerate() {
            let _ = writeln!(
                s,
                "Variable[{:3}]: {:16}  style = {:16}  def ={}",
                i,
                format!("{},", name),
                format!("{},", style),
                def
            );
        }
    }
    s.push_str("\nInfo-Info-Info-Info-Info-Info-Info-Info-Info-Info-Info\n\n");
    s
}

/// `%a %b %d %H:%M:%S %Y` of the current time (UTC).
fn now_text() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let days = secs.div_euclid(86400);
    let rem = secs.rem_euclid(86400);
    let (h, m, sec) = (rem / 3600, (rem / 60) % 60, rem % 60);
    // civil date from days since 1970-01-01
    let z = days + 719468;
    let era = z.div_euclid(146097);
    let doe = z - era * 146097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let dd = doy - (153 * mp + 2) / 5 + 1;
    let mm = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = if mm <= 2 { y + 1 } else { y };
    let wd = ["Thu", "Fri", "Sat", "Sun", "Mon", "Tue", "Wed"][days.rem_euclid(7) as usize];
    let mon = [
        "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
    ][(mm - 1) as usize];
    format!(
        "{} {} {:02} {:02}:{:02}:{:02} {}",
        wd, mon, dd, h, m, sec, y
    )
}
