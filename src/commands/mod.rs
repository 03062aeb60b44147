//! The command registry: LAMMPS command name → function of `&mut Lammps` and its words.
//!
//! Flow-control commands (`variable`, `next`, `jump`, `label`, `include`, `if`, `print`,
//! `quit`, `clear`, `log`, `echo`, `shell`) are the input reader's and live in `input`.
pub mod atom_modify;
pub mod atom_style;
pub mod balance;
pub mod boundary;
pub mod change_box;
pub mod comm_modify;
pub mod comm_style;
pub mod compute;
pub mod compute_modify;
pub mod create_atoms;
pub mod create_box;
pub mod delete_atoms;
pub mod dimension;
pub mod displace_atoms;
pub mod engine;
pub mod fix_modify;
pub mod group;
pub mod info;
pub mod lattice;
pub mod mass;
pub mod neigh_modify;
pub mod neighbor;
pub mod newton;
pub mod processors;
pub mod read_data;
pub mod read_dump;
pub mod region;
pub mod replicate;
pub mod rerun;
pub mod reset_timestep;
pub mod run_style;
pub mod set;
pub mod thermo;
pub mod thermo_modify;
pub mod thermo_style;
pub mod timestep;
pub mod units;
pub mod velocity;
pub mod write_data;
pub mod write_dump;

use crate::error::Result;
use crate::lammps::Lammps;

pub type CommandFn = fn(&mut Lammps, &[String]) -> Result<()>;

pub struct Command {
    pub name: &'static str,
    pub run: CommandFn,
    pub summary: &'static str,
}

macro_rules! cmd {
    ($n:expr, $f:expr, $s:expr) => {
        Command {
            name: $n,
            run: $f,
            summary: $s,
        }
    };
}

pub static COMMANDS: &[Command] = &[
    cmd!("units", units::units, "unit style"),
    cmd!("dimension", dimension::dimension, "2d or 3d"),
    cmd!("newton", newton::newton, "newton pair flag"),
    cmd!(
        "processors",
        processors::processors,
        "processor grid (one rank per world)"
    ),
    cmd!(
        "comm_style",
        comm_style::comm_style,
        "communication layout (brick)"
    ),
    cmd!("run_style", run_style::run_style, "integrator (verlet)"),
    cmd!(
        "balance",
        balance::balance,
        "load balance (one rank: no-op)"
    ),
    cmd!(
        "boundary",
        boundary::boundary,
        "boundary conditions per face"
    ),
    cmd!("atom_style", atom_style::atom_style, "atom style (sphere)"),
    cmd!(
        "atom_modify",
        atom_modify::atom_modify,
        "atom map and sorting"
    ),
    cmd!(
        "lattice",
        lattice::lattice,
        "lattice for units lattice and create_atoms"
    ),
    cmd!("region", region::region, "define a region"),
    cmd!(
        "create_box",
        create_box::create_box,
        "create the simulation box"
    ),
    cmd!(
        "change_box",
        change_box::change_box,
        "change box size and boundaries"
    ),
    cmd!("create_atoms", create_atoms::create_atoms, "create atoms"),
    cmd!("set", set::set, "set per-atom properties"),
    cmd!("group", group::group, "define atom groups"),
    cmd!("mass", mass::mass, "per-type mass (rejected for sphere)"),
    cmd!("velocity", velocity::velocity, "set velocities"),
    cmd!("timestep", timestep::timestep, "timestep size"),
    cmd!(
        "engine",
        engine::engine,
        "lmp-rs: which engine runs (auto, exact, frozen_bed)"
    ),
    cmd!(
        "reset_timestep",
        reset_timestep::reset_timestep,
        "reset the step counter"
    ),
    cmd!("neighbor", neighbor::neighbor, "neighbor skin and style"),
    cmd!(
        "neigh_modify",
        neigh_modify::neigh_modify,
        "neighbor list options"
    ),
    cmd!(
        "comm_modify",
        comm_modify::comm_modify,
        "communication options"
    ),
    cmd!("pair_style", crate::force::pair::pair_style, "pair style"),
    cmd!(
        "write_restart",
        crate::restart::write_restart,
        "write a binary restart file"
    ),
    cmd!(
        "read_restart",
        crate::restart::read_restart,
        "read a binary restart file"
    ),
    cmd!("restart", crate::restart::restart, "periodic restart files"),
    cmd!(
        "pair_coeff",
        crate::force::pair::pair_coeff,
        "pair coefficients"
    ),
    cmd!("fix", crate::modify::fix::fix_command, "define a fix"),
    cmd!("unfix", crate::modify::fix::unfix, "delete a fix"),
    cmd!("compute", compute::compute, "define a compute"),
    cmd!("uncompute", compute::uncompute, "delete a compute"),
    cmd!(
        "compute_modify",
        compute_modify::compute_modify,
        "temperature dof options (extra/dof, dynamic/dof)"
    ),
    cmd!(
        "fix_modify",
        fix_modify::fix_modify,
        "fix options (energy, virial, respa)"
    ),
    cmd!("info", info::info, "print information about the system"),
    cmd!("thermo", thermo::thermo, "thermo output frequency"),
    cmd!("thermo_style", thermo_style::thermo_style, "thermo columns"),
    cmd!(
        "thermo_modify",
        thermo_modify::thermo_modify,
        "thermo options"
    ),
    cmd!("dump", crate::output::dump::dump_command, "define a dump"),
    cmd!(
        "dump_modify",
        crate::output::dump::dump_modify,
        "dump options"
    ),
    cmd!("undump", crate::output::dump::undump, "close a dump"),
    cmd!("delete_atoms", delete_atoms::delete_atoms, "delete atoms"),
    cmd!(
        "displace_atoms",
        displace_atoms::displace_atoms,
        "move atoms"
    ),
    cmd!(
        "read_data",
        read_data::read_data,
        "read a data file (atom_style sphere)"
    ),
    cmd!("write_data", write_data::write_data, "write a data file"),
    cmd!(
        "read_dump",
        read_dump::read_dump,
        "read one snapshot of a dump file"
    ),
    cmd!(
        "replicate",
        replicate::replicate,
        "copy the system nx ny nz times"
    ),
    cmd!("rerun", rerun::rerun, "re-evaluate dump file snapshots"),
    cmd!("minimize", crate::min::minimize, "energy minimization (cg)"),
    cmd!("min_style", crate::min::min_style, "minimizer style"),
    cmd!("min_modify", crate::min::min_modify, "minimizer settings"),
    cmd!(
        "write_dump",
        write_dump::write_dump,
        "write one dump snapshot now"
    ),
];

pub fn find(name: &str) -> Option<&'static Command> {
    COMMANDS.iter().find(|c| c.name == name)
}
