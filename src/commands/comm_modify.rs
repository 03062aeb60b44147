//! The `comm_modify` command: communication options.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail, err};

pub fn comm_modify(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let mut i = 0;
    while i < w.len() {
        let need = |k: usize| -> Result<&String> {
            w.get(i + k)
                .ok_or_else(|| err!("Illegal comm_modify {} command: missing argument", w[i]))
        };
        match w[i].as_str() {
            "vel" => {
                lmp.comm.ghost_velocity = args::logical(need(1)?)?;
                i += 2;
            }
            "cutoff" => {
                if lmp.comm.mode_multi {
                    bail!("Use cutoff/multi keyword to set cutoff in multi mode");
                }
                let c = args::numeric(need(1)?)?;
                if c < 0.0 {
                    return Err(
                        err!("Invalid cutoff {} in comm_modify command", need(1)?).at_arg(i + 1)
                    );
                }
                lmp.comm.cutghostuser = c;
                i += 2;
            }
            "mode" => {
                // switching mode drops the user cutoffs of the other mode (LAMMPS)
                match need(1)?.as_str() {
                    "single" => {
                        if lmp.comm.mode_multi {
                            lmp.comm.cutghostuser = 0.0;
                        }
                        lmp.comm.cutusermulti = None;
                        lmp.comm.mode_multi = false;
                    }
                    "multi" => {
                        if lmp.neighbor.style != crate::neighbor::NeighStyle::Multi {
                            bail!(
                                "Cannot use comm mode 'multi' without 'multi' style neighbor lists"
                            );
                        }
                        if !lmp.comm.mode_multi {
                            lmp.comm.cutghostuser = 0.0;
                        }
                        lmp.comm.mode_multi = true;
                    }
                    "multi/old" => {
                        bail!("comm_modify mode multi/old is not supported by lmp-rs")
                    }
                    m => bail!("Unknown comm_modify mode argument: {}", m),
                }
                i += 2;
            }
            "reduce/multi" => {
                if !lmp.comm.mode_multi {
                    bail!("Use reduce/multi in mode multi only");
                }
                lmp.comm.reduce_multi = true;
                i += 1;
            }
            "cutoff/multi" => {
                if !lmp.comm.mode_multi {
                    bail!("Use cutoff keyword to set cutoff in single mode");
                }
                if !lmp.domain.box_exist {
                    bail!("Cannot set cutoff/multi before simulation box is defined");
                }
                let n = &lmp.neighbor;
                let ncoll = match (&n.collection_types, &n.collection_interval) {
                    (Some(t), _) => t.len(),
                    (_, Some(b)) => b.len(),
                    _ => lmp.atom.ntypes,
                };
                let u = lmp.comm.cutusermulti.get_or_insert_with(Vec::new);
                if u.len() != ncoll {
                    *u = vec![-1.0; ncoll];
                }
                let (lo, hi) = args::bounds(need(1)?, 1, ncoll as i64)?;
                let s = w.get(i + 2).map(|s| s.as_str()).unwrap_or("");
                let cut = args::numeric(s)?;
                lmp.comm.cutghostuser = lmp.comm.cutghostuser.max(cut);
                if cut < 0.0 {
                    bail!("Invalid cutoff {} in comm_modify command", s);
                }
                if let Some(u) = lmp.comm.cutusermulti.as_mut() {
                    for k in lo..=hi {
                        u[k as usize - 1] = cut;
                    }
                }
                i += 3;
            }
            "group" => {
                if need(1)? != "all" {
                    bail!("comm_modify group is not supported by lmp-rs");
                }
                i += 2;
            }
            k => return Err(err!("Unknown comm_modify keyword: {}", k).at_arg(i)),
        }
    }
    Ok(())
}
