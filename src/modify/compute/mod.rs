//! Compute styles, one file each, and their registry (name → constructor), like the fixes';
//! the group temperature, kinetic-energy tensor, pressure and centre of mass that thermo
//! shares are re-exported here.
pub mod chunk_atom;
pub mod com;
pub mod contact_atom;
pub mod coord_atom;
pub mod count_type;
pub mod erotate_sphere;
pub mod ke;
pub mod msd;
pub mod pair_local;
pub mod pe;
pub mod pressure;
pub mod property_atom;
pub mod reduce;
pub mod stress_atom;
pub mod temp;

pub use com::xcm;
pub use pressure::{pressure_scalar, pressure_tensor};
pub use property_atom::{atom_attr, sphere_attr_ok};
pub use reduce::{atom_input_values, parse_atom_input, AtomInput};
pub use temp::{ke_tensor, temperature, temperature_fresh};

use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::Compute;
use crate::{bail, err};
use std::rc::Rc;

pub struct Base {
    pub id: String,
    pub style: String,
    pub groupbit: u32,
}

/// A registry constructor: the compute's arguments after `compute ID group style`.
pub type Create = fn(&Lammps, Base, &[String]) -> Result<Rc<dyn Compute>>;

pub struct ComputeStyle {
    pub name: &'static str,
    pub summary: &'static str,
    pub create: Create,
}

/// A constructor `Type::new(lmp, base, args)` as a registry entry.
macro_rules! ctor {
    ($t:ty) => {
        |lmp, base, args| Ok(Rc::new(<$t>::new(lmp, base, args)?) as Rc<dyn Compute>)
    };
}

/// The compute styles [`create`] knows (also for `-help` and "Did you mean"), by name.
pub static COMPUTE_STYLES: &[ComputeStyle] = &[
    ComputeStyle {
        name: "chunk/atom",
        summary: "assign atoms to chunks (bins, types, molecules)",
        create: ctor!(chunk_atom::ChunkAtom),
    },
    ComputeStyle {
        name: "com",
        summary: "centre of mass of the group",
        create: |_, base, _| Ok(Rc::new(com::Com(base))),
    },
    ComputeStyle {
        name: "contact/atom",
        summary: "number of contacts per atom",
        create: ctor!(contact_atom::ContactAtom),
    },
    ComputeStyle {
        name: "coord/atom",
        summary: "coordination number within a cutoff, per type range",
        create: ctor!(coord_atom::CoordAtom),
    },
    ComputeStyle {
        name: "count/type",
        summary: "number of atoms of each type",
        create: ctor!(count_type::CountType),
    },
    ComputeStyle {
        name: "erotate/sphere",
        summary: "rotational kinetic energy of spheres",
        create: ctor!(erotate_sphere::ERotateSphere),
    },
    ComputeStyle {
        name: "ke",
        summary: "translational kinetic energy",
        create: |_, base, _| Ok(Rc::new(ke::Ke(base))),
    },
    ComputeStyle {
        name: "msd",
        summary: "mean-squared displacement",
        create: ctor!(msd::Msd),
    },
    ComputeStyle {
        name: "pair/local",
        summary: "per-contact distance, force and history values",
        create: ctor!(pair_local::PairLocal),
    },
    ComputeStyle {
        name: "pe",
        summary: "potential energy",
        create: ctor!(pe::Pe),
    },
    ComputeStyle {
        name: "pressure",
        summary: "pressure scalar and tensor",
        create: ctor!(pressure::Pressure),
    },
    ComputeStyle {
        name: "property/atom",
        summary: "per-atom attributes",
        create: ctor!(property_atom::PropertyAtom),
    },
    ComputeStyle {
        name: "reduce",
        summary: "sum, min, max, average of per-atom or local values",
        create: ctor!(reduce::Reduce),
    },
    ComputeStyle {
        name: "stress/atom",
        summary: "per-atom stress times volume (pair virial and kinetic terms)",
        create: ctor!(stress_atom::StressAtom),
    },
    ComputeStyle {
        name: "temp",
        summary: "temperature of the group",
        create: |_, base, _| Ok(Rc::new(temp::Temp(base))),
    },
];

/// The compute style names (for `-help` and "Did you mean").
pub fn style_names() -> Vec<&'static str> {
    COMPUTE_STYLES.iter().map(|s| s.name).collect()
}

/// `compute ID group style args` → a compute object.
pub fn create(lmp: &Lammps, words: &[String]) -> Result<std::rc::Rc<dyn Compute>> {
    if words.len() < 3 {
        bail!("Illegal compute command: missing argument(s)");
    }
    let id = words[0].clone();
    if !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        bail!("Compute ID must be alphanumeric or underscore characters");
    }
    if lmp.modify.find_compute(&id).is_some() {
        bail!("Reuse of compute ID '{}'", id);
    }
    let groupbit = lmp.groups.bit(&words[1])?;
    let style = words[2].clone();
    let base = Base {
        id,
        style: style.clone(),
        groupbit,
    };
    let rest = &words[3..];
    match COMPUTE_STYLES.iter().find(|s| s.name == style) {
        Some(s) => (s.create)(lmp, base, rest),
        None => Err(err!("Unrecognized compute style '{}'", style).suggest(&style, style_names())),
    }
}
