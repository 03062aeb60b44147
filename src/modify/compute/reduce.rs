//! `compute reduce`: sum/min/max/ave of per-atom (or local) inputs, and the `c_`/`v_`/`f_`/attribute
//! input references other styles share.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::property_atom::atom_attr;
use crate::modify::compute::Base;
use crate::modify::Compute;
use crate::{bail, err};

/// One input of compute reduce / property/atom: an atom attribute or a reference.
#[derive(Debug, Clone)]
pub enum AtomInput {
    Attr(String),
    Compute(String, Option<usize>),
    Fix(String, Option<usize>),
    Var(String),
}

pub fn parse_atom_input(w: &str) -> AtomInput {
    use crate::arginfo::Kind;
    match crate::arginfo::parse(w) {
        Some((Kind::Compute, id, i)) => AtomInput::Compute(id, i),
        Some((Kind::Fix, id, i)) => AtomInput::Fix(id, i),
        Some((_, id, _)) => AtomInput::Var(id),
        None => AtomInput::Attr(w.to_string()),
    }
}

pub fn atom_input_values(lmp: &Lammps, inp: &AtomInput) -> Result<Vec<f64>> {
    match inp {
        AtomInput::Attr(a) => atom_attr(lmp, a),
        AtomInput::Compute(id, col) => {
            let k = lmp
                .modify
                .find_compute(id)
                .ok_or_else(|| err!("Compute ID {} does not exist", id))?;
            let c = lmp.modify.computes[k].clone();
            c.peratom(lmp, *col)
                .ok_or_else(|| err!("Compute {} does not calculate per-atom values", id))?
        }
        AtomInput::Fix(id, col) => {
            let k = lmp
                .modify
                .find_fix(id)
                .ok_or_else(|| err!("Fix ID {} does not exist", id))?;
            let f = lmp.modify.fixes[k].clone();
            let b = f.try_borrow().map_err(|_| err!("Fix {} is busy", id))?;
            b.peratom(lmp, *col)
                .ok_or_else(|| err!("Fix {} does not calculate per-atom values", id))?
        }
        AtomInput::Var(name) => crate::env::atom_variable(lmp, name),
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ReduceMode {
    Sum,
    Min,
    Max,
    Ave,
    SumSq,
    AveSq,
    SumAbs,
    AveAbs,
}

pub struct Reduce {
    base: Base,
    mode: ReduceMode,
    inputs: Vec<AtomInput>,
    /// `inputs local`: reduce the rows of a local compute (e.g. pair/local) instead of atoms.
    local: bool,
}

impl Compute for Reduce {
    fn base(&self) -> &Base {
        &self.base
    }
    fn extscalar(&self) -> bool {
        matches!(
            self.mode,
            ReduceMode::Sum | ReduceMode::SumSq | ReduceMode::SumAbs
        )
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        if self.inputs.len() != 1 {
            return None;
        }
        Some(self.reduce_one(lmp, &self.inputs[0]))
    }
    fn vector(&self, lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        if self.inputs.len() < 2 {
            return None;
        }
        Some(
            self.inputs
                .iter()
                .map(|i| self.reduce_one(lmp, i))
                .collect(),
        )
    }
}

impl Reduce {
    /// The values of one input: every group atom's, or every row of a local compute.
    fn values(&self, lmp: &Lammps, inp: &AtomInput) -> Result<Vec<f64>> {
        if self.local {
            let AtomInput::Compute(id, col) = inp else {
                bail!("compute reduce inputs local needs a compute");
            };
            let k = lmp
                .modify
                .find_compute(id)
                .ok_or_else(|| err!("Compute ID {} for compute reduce does not exist", id))?;
            let rows = lmp.modify.computes[k].local(lmp).ok_or_else(|| {
                err!(
                    "Compute reduce compute {} does not calculate local values",
                    id
                )
            })??;
            let c = col.unwrap_or(1) - 1;
            return rows
                .iter()
                .map(|r| {
                    r.get(c).copied().ok_or_else(|| {
                        err!("Compute reduce compute array is accessed out-of-range")
                    })
                })
                .collect();
        }
        let vals = atom_input_values(lmp, inp)?;
        let a = &lmp.atom;
        Ok((0..a.nlocal())
            .filter(|&i| a.mask[i] & self.base.groupbit != 0)
            .map(|i| vals[i])
            .collect())
    }

    fn reduce_one(&self, lmp: &Lammps, inp: &AtomInput) -> Result<f64> {
        let vals = self.values(lmp, inp)?;
        // LAMMPS starts min/max from BIG = 1e20 (what an empty selection returns)
        let mut acc = match self.mode {
            ReduceMode::Min => 1.0e20,
            ReduceMode::Max => -1.0e20,
            _ => 0.0,
        };
        let mut count = 0u64;
        for &v in &vals {
            count += 1;
            match self.mode {
                ReduceMode::Sum | ReduceMode::Ave => acc += v,
                ReduceMode::SumSq | ReduceMode::AveSq => acc += v * v,
                ReduceMode::SumAbs | ReduceMode::AveAbs => acc += v.abs(),
                ReduceMode::Min => acc = acc.min(v),
                ReduceMode::Max => acc = acc.max(v),
            }
        }
        if matches!(
            self.mode,
            ReduceMode::Ave | ReduceMode::AveSq | ReduceMode::AveAbs
        ) {
            if count > 0 {
                acc /= count as f64;
            } else {
                acc = 0.0;
            }
        }
        Ok(acc)
    }
}

impl Reduce {
    /// The `compute ID group reduce ...` arguments after the style.
    pub fn new(lmp: &Lammps, base: Base, rest: &[String]) -> Result<Reduce> {
        if rest.len() < 2 {
            bail!("Illegal compute reduce command: missing argument(s)");
        }
        let mode = match rest[0].as_str() {
            "sum" => ReduceMode::Sum,
            "min" => ReduceMode::Min,
            "max" => ReduceMode::Max,
            "ave" => ReduceMode::Ave,
            "sumsq" => ReduceMode::SumSq,
            "avesq" => ReduceMode::AveSq,
            "sumabs" => ReduceMode::SumAbs,
            "aveabs" => ReduceMode::AveAbs,
            m => bail!("Unknown compute reduce mode {}", m),
        };
        let mut inputs = vec![];
        let mut local = false;
        let mut k = 1;
        while k < rest.len() {
            let w = &rest[k];
            if w == "inputs" {
                local = match rest.get(k + 1).map(|s| s.as_str()) {
                    Some("peratom") => false,
                    Some("local") => true,
                    _ => bail!("Illegal compute reduce inputs keyword"),
                };
                k += 2;
                continue;
            }
            if w == "replace" {
                bail!("compute reduce keyword replace is not yet implemented in lmp-rs");
            }
            let inp = parse_atom_input(w);
            if local && !matches!(inp, AtomInput::Compute(..)) {
                bail!("compute reduce inputs local takes compute local values (c_ID[N]) in lmp-rs");
            }
            if let AtomInput::Var(name) = &inp {
                use crate::input::variable::Style as VS;
                if let Some(s) = lmp.vars.style_of(name) {
                    if !matches!(s, VS::Atom | VS::AtomFile) {
                        bail!(
                            "Compute reduce variable {} is not atom-style variable",
                            name
                        );
                    }
                }
            }
            inputs.push(inp);
            k += 1;
        }
        Ok(Reduce {
            base,
            mode,
            inputs,
            local,
        })
    }
}
