//! The fix `GROUP_<name>` behind `group name dynamic parent [region R] [var V] [every N]`
//! (LAMMPS `FixGroup`): at each run's setup and on steps that are multiples of N, before
//! every other fix's post_force, an atom is in the group when it is in the parent group,
//! inside the region and the atom-style variable is non-zero for it.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::fix::{var_kind, VarKind};
use crate::modify::{Fix, FixBase, POST_FORCE};
use crate::{args, bail};

pub struct FixGroup {
    base: FixBase,
    /// The dynamic group's name and bit.
    name: String,
    gbit: u32,
    region: Option<String>,
    var: Option<String>,
    nevery: i64,
}

impl FixGroup {
    /// `GROUP_<name> <parent> GROUP [region R] [var V] [every N]`: the arguments after the
    /// style, as the `group` command passes them on.
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        let Some(name) = base.id.strip_prefix("GROUP_").map(String::from) else {
            bail!("Illegal group command");
        };
        let gbit = lmp.groups.bit(&name)?;
        let (mut region, mut var, mut nevery) = (None, None, 1);
        let mut i = 0;
        while i < a.len() {
            let Some(v) = a.get(i + 1) else {
                bail!("Illegal group command");
            };
            match a[i].as_str() {
                "region" => {
                    if lmp.find_region(v).is_none() {
                        bail!("Region {} for dynamic group {} does not exist", v, name);
                    }
                    region = Some(v.clone());
                }
                "var" => {
                    if var_kind(lmp, v).is_none() {
                        bail!("Variable '{}' for dynamic group {} does not exist", v, name);
                    }
                    var = Some(v.clone());
                }
                "every" => {
                    nevery = args::inumeric(v)?;
                    if nevery <= 0 {
                        bail!("Illegal every value {} for dynamic group {}", v, name);
                    }
                }
                "property" => {
                    bail!(
                        "Custom per-atom vector {} for dynamic group {} does not exist",
                        v,
                        name
                    )
                }
                k => bail!("Unknown keyword {} in dynamic group command", k),
            }
            i += 2;
        }
        Ok(FixGroup {
            base,
            name,
            gbit,
            region,
            var,
            nevery,
        })
    }

    fn set_group(&self, lmp: &mut Lammps) -> Result<()> {
        let parent = self.base.groupbit;
        let values = match &self.var {
            Some(v) => {
                let inside: Vec<bool> = lmp.atom.mask.iter().map(|m| m & parent != 0).collect();
                Some(lmp.vars.compute_atom(v, &*lmp, Some(&inside))?)
            }
            None => None,
        };
        let region = match &self.region {
            Some(r) => Some(lmp.find_region(r).cloned().ok_or_else(|| {
                crate::err!(
                    "Region {} for dynamic group {} does not exist",
                    r,
                    self.name
                )
            })?),
            None => None,
        };
        let a = &mut lmp.atom;
        for i in 0..a.nlocal() {
            let mut inflag = a.mask[i] & parent != 0;
            if inflag {
                if let Some(r) = &region {
                    inflag = r.contains(&a.x[i]);
                }
                if let Some(v) = &values {
                    if v[i] == 0.0 {
                        inflag = false;
                    }
                }
            }
            if inflag {
                a.mask[i] |= self.gbit;
            } else {
                a.mask[i] &= !self.gbit;
            }
        }
        a.masks_changed();
        Ok(())
    }
}

impl Fix for FixGroup {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        POST_FORCE
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn post_force_group(&self) -> bool {
        true
    }
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        let pg = self.base.groupbit.trailing_zeros() as usize;
        if lmp.groups.dynamic[pg] {
            bail!(
                "Dynamic group parent group {} cannot be dynamic",
                self.base.group
            );
        }
        if let Some(v) = &self.var {
            if var_kind(lmp, v) != Some(VarKind::Atom) {
                // LAMMPS 22 Jul 2025 prints the placeholder literally
                bail!("Variable '{{}}' for dynamic group is of incompatible style");
            }
        }
        Ok(())
    }
    fn setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.set_group(lmp)
    }
    fn post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        if lmp.update.ntimestep % self.nevery == 0 {
            self.set_group(lmp)?;
        }
        Ok(())
    }
}
