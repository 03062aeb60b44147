//! Fix styles and their registry (name → constructor).
pub mod freeze;
pub mod gravity;
pub mod nve_sphere;

use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase};

type Ctor = fn(&mut Lammps, FixBase, &[String]) -> Result<Box<dyn FixCreate>>;

/// What a constructor returns; boxed so the registry can hold different fix types.
pub trait FixCreate: Fix {}
impl<T: Fix> FixCreate for T {}

pub struct FixStyle {
    pub name: &'static str,
    pub summary: &'static str,
    pub create:
        fn(&mut Lammps, FixBase, &[String]) -> Result<std::rc::Rc<std::cell::RefCell<dyn Fix>>>,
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
];

/// `fix ID group style args`.
pub fn fix_command(lmp: &mut Lammps, words: &[String]) -> Result<()> {
    if words.len() < 3 {
        bail!("Illegal fix command: missing argument(s)");
    }
    let id = words[0].clone();
    if !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        bail!("Fix ID must be alphanumeric or underscore characters");
    }
    let group = words[1].clone();
    let groupbit = lmp.groups.bit(&group)?;
    let style = words[2].as_str();
    let Some(fs) = FIX_STYLES.iter().find(|f| f.name == style) else {
        bail!("Unrecognized fix style '{}'", style);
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

#[allow(dead_code)]
fn _unused(_: Ctor) {}

/// The wall dimension of a `fix wall/gran` plane (for `change_box` checks).
pub fn wall_dim(_f: &dyn Fix) -> Option<usize> {
    None
}
