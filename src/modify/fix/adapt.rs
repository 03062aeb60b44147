//! `fix adapt N atom diameter|diameter/disc v_name [scale yes|no] [reset yes|no]
//! [mass yes|no]`: set the diameter of the group's atoms from an equal-style variable
//! every N steps (pre_force) and at setup (setup_pre_force), LAMMPS 22Jul2025 `FixAdapt`.
//!
//! Arithmetic as LAMMPS: with `scale yes` the radius is multiplied by value/previous value
//! (previous = 1 at each run's init); with `mass yes` the mass is multiplied by the cube
//! (disc: square) of the same factor. `reset yes` restores the diameters stored at
//! definition after every run; with `scale yes` it multiplies the mass by the last scale
//! factor cubed instead of dividing — LAMMPS's documented defect, reproduced
//! (spec commands.md `fix adapt`).
use crate::atom::AtomStyle;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::fix::{var_kind, VarKind};
use crate::modify::{Fix, FixBase, PRE_FORCE};
use crate::{args, bail};
use std::collections::HashMap;

pub struct Adapt {
    base: FixBase,
    nevery: i64,
    var: String,
    discflag: bool,
    scaleflag: bool,
    resetflag: bool,
    massflag: bool,
    previous_diam_scale: f64,
    /// Radii at definition by atom tag (0 for atoms outside the group), for `reset yes`.
    orig_radius: HashMap<i64, f64>,
}

impl Adapt {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.len() < 2 {
            bail!("Illegal fix adapt command: missing argument(s)");
        }
        let nevery = args::inumeric32(&a[0])?;
        if nevery < 0 {
            bail!("Illegal fix adapt every value {}", nevery);
        }
        let mut i = 1;
        let mut target: Option<(bool, String)> = None;
        while i < a.len() {
            match a[i].as_str() {
                "atom" => {
                    if i + 3 > a.len() {
                        bail!("Illegal fix adapt atom command: missing argument(s)");
                    }
                    let disc = match a[i + 1].as_str() {
                        "diameter" => false,
                        "diameter/disc" => true,
                        "charge" => bail!("Fix adapt requires atom attribute charge"),
                        w => bail!("Unsupported per-atom property {} for fix adapt", w),
                    };
                    let Some(name) = a[i + 2].strip_prefix("v_") else {
                        bail!("Argument must be variable not {}", a[i + 2]);
                    };
                    if target.is_some() {
                        bail!("fix adapt with several atom diameter adaptations is not supported by lmp-rs");
                    }
                    target = Some((disc, name.to_string()));
                    i += 3;
                }
                w @ ("pair" | "kspace" | "bond" | "angle") => {
                    bail!("fix adapt {} is not yet implemented in lmp-rs", w)
                }
                _ => break,
            }
        }
        let Some((discflag, var)) = target else {
            bail!("Nothing to adapt in fix adapt command");
        };
        let (mut scaleflag, mut resetflag, mut massflag) = (false, false, true);
        while i < a.len() {
            if !matches!(a[i].as_str(), "reset" | "scale" | "mass") {
                bail!("Unknown fix adapt keyword {}", a[i]);
            }
            let Some(v) = a.get(i + 1) else {
                bail!("Illegal fix adapt {} command: missing argument(s)", a[i]);
            };
            match a[i].as_str() {
                "reset" => resetflag = args::logical(v)?,
                "scale" => scaleflag = args::logical(v)?,
                "mass" => massflag = args::logical(v)?,
                w => bail!("Unknown fix adapt keyword {}", w),
            }
            i += 2;
        }
        let mut orig_radius = HashMap::new();
        if resetflag {
            let at = &lmp.atom;
            for k in 0..at.nlocal() {
                let r = if at.mask[k] & base.groupbit != 0 {
                    at.radius[k]
                } else {
                    0.0
                };
                orig_radius.insert(at.tag[k], r);
            }
        }
        Ok(Adapt {
            base,
            nevery,
            var,
            discflag,
            scaleflag,
            resetflag,
            massflag,
            previous_diam_scale: 1.0,
            orig_radius,
        })
    }

    fn change_settings(&mut self, lmp: &mut Lammps) -> Result<()> {
        let value = crate::env::equal_variable(lmp, &self.var)?;
        let a = &mut lmp.atom;
        let g = self.base.groupbit;
        let mut scale = 0.0;
        if self.scaleflag {
            scale = value / self.previous_diam_scale;
        }
        for i in 0..a.nlocal() {
            if a.mask[i] & g == 0 {
                continue;
            }
            if self.massflag {
                if !self.scaleflag {
                    scale = 0.5 * value / a.radius[i];
                }
                if self.discflag {
                    a.rmass[i] *= scale * scale;
                } else {
                    a.rmass[i] *= scale * scale * scale;
                }
            }
            if self.scaleflag {
                a.radius[i] *= scale;
            } else {
                a.radius[i] = 0.5 * value;
            }
        }
        if self.scaleflag {
            self.previous_diam_scale = value;
        }
        Ok(())
    }

    fn restore_settings(&mut self, lmp: &mut Lammps) {
        let a = &mut lmp.atom;
        let g = self.base.groupbit;
        let mut scale = 0.0;
        if self.scaleflag {
            scale = self.previous_diam_scale;
        }
        for i in 0..a.nlocal() {
            if a.mask[i] & g == 0 {
                continue;
            }
            // atoms created after the fix was defined have no stored diameter: left as is
            let Some(&orig) = self.orig_radius.get(&a.tag[i]) else {
                continue;
            };
            if self.massflag {
                if !self.scaleflag {
                    scale = orig / a.radius[i];
                }
                if self.discflag {
                    a.rmass[i] *= scale * scale;
                } else {
                    a.rmass[i] *= scale * scale * scale;
                }
            }
            a.radius[i] = orig;
        }
    }
}

impl Fix for Adapt {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        PRE_FORCE
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        // LAMMPS checks this in the atom style's init, before any fix init
        if let Some(AtomStyle::Sphere { dynamic: false }) = lmp.atom.style {
            bail!("Fix adapt changes atom radii but atom_style sphere is not dynamic");
        }
        if !lmp.atom.has_attr("radius") {
            // LAMMPS reports this one without the input line
            return Err(crate::err!("Fix adapt requires atom attribute diameter").no_last_line());
        }
        match var_kind(lmp, &self.var) {
            None => bail!("Variable name {} for fix adapt does not exist", self.var),
            Some(VarKind::Equal) => {}
            Some(_) => bail!("Variable {} for fix adapt is invalid style", self.var),
        }
        if self.discflag && lmp.domain.dimension != 2 {
            bail!("Fix adapt requires 2d simulation");
        }
        self.previous_diam_scale = 1.0;
        Ok(())
    }

    fn setup_pre_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.change_settings(lmp)
    }

    fn pre_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        if self.nevery == 0 || lmp.update.ntimestep % self.nevery != 0 {
            return Ok(());
        }
        self.change_settings(lmp)
    }

    fn post_run(&mut self, lmp: &mut Lammps) -> Result<()> {
        if self.resetflag {
            self.restore_settings(lmp);
        }
        Ok(())
    }
}
