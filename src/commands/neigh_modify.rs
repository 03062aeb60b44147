//! The `neigh_modify` command: neighbor list options.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail, err};

pub fn neigh_modify(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let n = &mut lmp.neighbor;
    let ntypes = lmp.atom.ntypes as i64;
    let mut i = 0;
    if w.is_empty() {
        bail!("Illegal neigh_modify command");
    }
    while i < w.len() {
        let need = |k: usize| -> Result<&String> {
            w.get(i + k)
                .ok_or_else(|| err!("Illegal neigh_modify {} command: missing argument", w[i]))
        };
        match w[i].as_str() {
            "every" => {
                n.every = args::inumeric32(need(1)?)?;
                if n.every <= 0 {
                    return Err(
                        err!("Invalid neigh_modify every argument: {}", n.every).at_arg(i + 1)
                    );
                }
                i += 2;
            }
            "delay" => {
                n.delay = args::inumeric32(need(1)?)?;
                if n.delay < 0 {
                    return Err(
                        err!("Invalid neigh_modify delay argument: {}", n.delay).at_arg(i + 1)
                    );
                }
                i += 2;
            }
            "check" => {
                n.check = args::logical(need(1)?)?;
                i += 2;
            }
            "once" => {
                n.once = args::logical(need(1)?)?;
                i += 2;
            }
            "cluster" => {
                args::logical(need(1)?)?;
                i += 2;
            }
            "one" => {
                n.one = args::inumeric32(need(1)?)?;
                i += 2;
            }
            "page" => {
                n.page = args::inumeric32(need(1)?)?;
                i += 2;
            }
            "binsize" => {
                n.binsize_user = args::numeric(need(1)?)?;
                i += 2;
            }
            "include" => {
                if need(1)? != "all" {
                    bail!("neigh_modify include is not yet implemented in lmp-rs");
                }
                i += 2;
            }
            "exclude" => {
                let what = need(1)?.clone();
                match what.as_str() {
                    "type" => {
                        let a = args::inumeric(need(2)?)?;
                        let b = args::inumeric(need(3)?)?;
                        if a < 1 || a > ntypes || b < 1 || b > ntypes {
                            bail!("Illegal neigh_modify exclude type");
                        }
                        n.ex_types.push((a as usize, b as usize));
                        i += 4;
                    }
                    "group" => {
                        let g1 = lmp.groups.bit(need(2)?)?;
                        let g2 = lmp.groups.bit(need(3)?)?;
                        n.ex_groups.push((g1, g2));
                        i += 4;
                    }
                    "none" => {
                        n.ex_types.clear();
                        n.ex_groups.clear();
                        i += 2;
                    }
                    "molecule/intra" | "molecule/inter" => bail!(
                        "neigh_modify exclude {} is not supported by lmp-rs (no molecules)",
                        what
                    ),
                    _ => bail!("Illegal neigh_modify exclude command: {}", what),
                }
            }
            "collection/type" => {
                let nc = args::inumeric(need(1)?)? as usize;
                let mut cols = vec![];
                let mut seen = vec![false; ntypes as usize + 1];
                for k in 0..nc {
                    let spec = w
                        .get(i + 2 + k)
                        .ok_or_else(|| err!("Illegal neigh_modify collection/type command"))?;
                    let mut types = vec![];
                    for part in spec.split(',') {
                        let (lo, hi) = args::bounds(part, 1, ntypes)?;
                        for t in lo..=hi {
                            seen[t as usize] = true;
                            types.push(t as usize);
                        }
                    }
                    cols.push(types);
                }
                if seen.iter().skip(1).any(|s| !s) {
                    bail!("Type missing in neigh_modify collection/type");
                }
                n.collection_types = Some(cols);
                n.collection_interval = None;
                i += 2 + nc;
            }
            "collection/interval" => {
                let nc = args::inumeric(need(1)?)? as usize;
                let mut b = vec![];
                for k in 0..nc {
                    b.push(args::numeric(w.get(i + 2 + k).ok_or_else(|| {
                        err!("Illegal neigh_modify collection/interval command")
                    })?)?);
                }
                n.collection_interval = Some(b);
                n.collection_types = None;
                i += 2 + nc;
            }
            k => return Err(err!("Unknown neigh_modify keyword: {}", k).at_arg(i)),
        }
    }
    Ok(())
}
