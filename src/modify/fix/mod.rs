//! Fix styles and their registry (name → constructor).
pub mod adapt;
pub mod addforce;
pub mod ave_chunk;
pub mod ave_common;
pub mod ave_time;
pub mod aveforce;
pub mod balance;
pub mod deform;
pub mod deposit;
pub mod enforce2d;
pub mod freeze;
pub mod gravity;
pub mod group;
pub mod halt;
pub mod langevin;
pub mod momentum;
#[path = "move.rs"]
pub mod move_;
pub mod nve;
pub mod nve_sphere;
pub mod pour;
pub mod print;
pub mod setforce;
pub mod spring_self;
pub mod viscous;
pub mod wall_gran;
pub mod wall_gran_region;

use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase};

/// A registry constructor: parses the fix arguments into a shared, borrowable fix.
pub type Create = fn(&mut Lammps, FixBase, &[String]) -> Result<crate::modify::FixRef>;

pub struct FixStyle {
    pub name: &'static str,
    pub summary: &'static str,
    pub create: Create,
}

macro_rules! ctor {
    ($t:ty) => {
        |lmp, base, args| {
            let f = <$t>::new(lmp, base, args)?;
            Ok(std::rc::Rc::new(std::cell::RefCell::new(f))
                as std::rc::Rc<std::cell::RefCell<dyn Fix>>)
        }
    };
}

pub static FIX_STYLES: &[FixStyle] = &[
    FixStyle {
        name: "nve",
        summary: "velocity-Verlet for point particles (v and x)",
        create: ctor!(nve::Nve),
    },
    FixStyle {
        name: "nve/sphere",
        summary: "velocity-Verlet for finite-size spheres",
        create: ctor!(nve_sphere::NveSphere),
    },
    FixStyle {
        name: "freeze",
        summary: "zero force and torque; frozen for pair granular",
        create: ctor!(freeze::Freeze),
    },
    FixStyle {
        name: "gravity",
        summary: "gravitational acceleration",
        create: ctor!(gravity::Gravity),
    },
    FixStyle {
        name: "langevin",
        summary: "Langevin thermostat (drag + random force, optional torque)",
        create: ctor!(langevin::Langevin),
    },
    FixStyle {
        name: "wall/gran",
        summary: "granular planar or cylindrical wall",
        create: ctor!(wall_gran::WallGran),
    },
    FixStyle {
        name: "wall/gran/region",
        summary: "granular wall on a region's surface",
        create: ctor!(wall_gran_region::WallGranRegion),
    },
    FixStyle {
        name: "deposit",
        summary: "insert single atoms one at a time",
        create: ctor!(deposit::Deposit),
    },
    FixStyle {
        name: "spring/self",
        summary: "tether atoms to their initial positions",
        create: ctor!(spring_self::SpringSelf),
    },
    FixStyle {
        name: "viscous",
        summary: "viscous drag F = -gamma v",
        create: ctor!(viscous::Viscous),
    },
    FixStyle {
        name: "adapt",
        summary: "change atom diameters from a variable",
        create: ctor!(adapt::Adapt),
    },
    FixStyle {
        name: "print",
        summary: "print substituted text every N steps",
        create: ctor!(print::Print),
    },
    FixStyle {
        name: "ave/time",
        summary: "time averages of global scalars",
        create: ctor!(ave_time::AveTime),
    },
    FixStyle {
        name: "ave/chunk",
        summary: "per-chunk time averages over a compute chunk/atom",
        create: ctor!(ave_chunk::AveChunk),
    },
    FixStyle {
        name: "deform",
        summary: "change the box size every N steps",
        create: ctor!(deform::Deform),
    },
    FixStyle {
        name: "balance",
        summary: "load balancing (one rank: forced rebuilds every N steps, imbalance 1)",
        create: ctor!(balance::Balance),
    },
    FixStyle {
        name: "setforce",
        summary: "set force components of a group",
        create: ctor!(setforce::SetForce),
    },
    FixStyle {
        name: "addforce",
        summary: "add a force to each atom of a group",
        create: ctor!(addforce::AddForce),
    },
    FixStyle {
        name: "aveforce",
        summary: "the group's average force (plus a force) on each of its atoms",
        create: ctor!(aveforce::AveForce),
    },
    FixStyle {
        name: "momentum",
        summary: "zero the group's linear and/or angular momentum every N steps",
        create: ctor!(momentum::Momentum),
    },
    FixStyle {
        name: "enforce2d",
        summary: "zero z motion (and x, y rotation) in 2d",
        create: ctor!(enforce2d::Enforce2d),
    },
    FixStyle {
        name: "move",
        summary: "prescribed motion: linear, wiggle, rotate, variable",
        create: ctor!(move_::Move),
    },
    FixStyle {
        name: "pour",
        summary: "pour spheres into a region under gravity",
        create: ctor!(pour::Pour),
    },
    FixStyle {
        name: "GROUP",
        summary: "a dynamic group's membership (created by group dynamic)",
        create: ctor!(group::FixGroup),
    },
    FixStyle {
        name: "halt",
        summary: "end the run when a condition holds",
        create: ctor!(halt::Halt),
    },
];

/// `fix ID group style args`.
pub fn fix_command(lmp: &mut Lammps, words: &[String]) -> Result<()> {
    if words.len() < 3 {
        bail!("Illegal fix command: missing argument(s)");
    }
    // LAMMPS Modify::add_fix: only a few styles (property/atom here) precede the box
    if !lmp.domain.box_exist && words[2] != "property/atom" {
        bail!("Fix {} command before simulation box is defined", words[2]);
    }
    let id = words[0].clone();
    if !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        bail!("Fix ID must be alphanumeric or underscore characters");
    }
    let group = words[1].clone();
    let groupbit = lmp.groups.bit(&group)?;
    let style = words[2].as_str();
    let Some(fs) = FIX_STYLES.iter().find(|f| f.name == style) else {
        let names = FIX_STYLES.iter().map(|f| f.name);
        return Err(crate::err!("Unrecognized fix style '{}'", style).suggest(style, names));
    };
    let base = FixBase {
        id: id.clone(),
        style: style.to_string(),
        group,
        groupbit,
    };
    let existing = lmp.modify.find_fix(&id);
    if let Some(k) = existing {
        if lmp.modify.fixes[k].borrow().base().style != style {
            bail!("Replacing a fix, but new style != old style");
        }
    }
    let f = (fs.create)(lmp, base, &words[3..])?;
    match existing {
        Some(k) => lmp.modify.fixes[k] = f,
        None => lmp.modify.fixes.push(f),
    }
    crate::restart::fix_created(lmp, &id);
    Ok(())
}

pub fn unfix(lmp: &mut Lammps, words: &[String]) -> Result<()> {
    if words.len() != 1 {
        bail!("Illegal unfix command");
    }
    match lmp.modify.find_fix(&words[0]) {
        Some(k) => {
            lmp.modify.fixes.remove(k);
            Ok(())
        }
        None => bail!("Could not find fix ID {} to delete", words[0]),
    }
}

/// The wall dimension of a `fix wall/gran` plane (for `change_box` checks); for a
/// `zcylinder` wall the first of its two dimensions (see [`wall_dims`]).
pub fn wall_dim(f: &dyn Fix) -> Option<usize> {
    wall_dims(f).first().copied()
}

/// Every dimension a `fix wall/gran` needs non-periodic (x and y for `zcylinder`).
pub fn wall_dims(f: &dyn Fix) -> Vec<usize> {
    match f.as_any().downcast_ref::<wall_gran::WallGran>() {
        Some(w) => w.dims(),
        None => vec![],
    }
}

/// How a variable can be used by a fix (LAMMPS `equalstyle`/`atomstyle`/`vectorstyle`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarKind {
    Equal,
    Atom,
    Vector,
    Other,
}

/// The kind of variable `name`, or None when it does not exist.
pub fn var_kind(lmp: &Lammps, name: &str) -> Option<VarKind> {
    use crate::input::variable::Style;
    Some(match lmp.vars.style_of(name)? {
        Style::Equal | Style::Internal | Style::Timer => VarKind::Equal,
        Style::Atom | Style::AtomFile => VarKind::Atom,
        Style::Vector => VarKind::Vector,
        _ => VarKind::Other,
    })
}

/// Opens a fix output file (`file` truncates, `append` appends), with LAMMPS's message.
pub fn open_output(path: &str, append: bool, what: &str) -> Result<std::fs::File> {
    let r = if !crate::lineio::writes_files() {
        crate::lineio::discard_file()
    } else if append {
        std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
    } else {
        std::fs::File::create(path)
    };
    r.map_err(|e| {
        let msg = e.to_string();
        let msg = match msg.find(" (os error") {
            Some(k) => msg[..k].to_string(),
            None => msg,
        };
        crate::err_one!("Cannot open {} file {}: {}", what, path, msg)
    })
}
