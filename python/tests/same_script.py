"""One Python script for LAMMPS's module and for lmp-rs's: `python same_script.py lammps` or
`python same_script.py lmp_rs`. It sets up a small granular bed, runs, extracts data through
every part of the interface, changes the simulation from Python, triggers errors, and prints
every number with repr() (17 significant digits), so that the two outputs can be compared
line by line (python/tests/test_same_script.py)."""
import ctypes
import os
import sys

which = sys.argv[1]
if which == "lammps":
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
    import lmp_harness

    lmp_harness.preload_mpi()
    import lammps as M
    from lammps import lammps
else:
    import lmp_rs as M
    from lmp_rs import lammps

import numpy as np


def plain(value):
    """numpy arrays as lists (so that every number prints with all its digits)."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (tuple, list)):
        return type(value)(plain(v) for v in value)
    return value


def show(label, value):
    print(label, repr(plain(value)))


def err(label, fn, *args):
    """Call fn and print the first line of the error message without its location."""
    try:
        fn(*args)
        print(label, "no error")
    except Exception as e:
        first = str(e).splitlines()[0]
        print(label, "raised", first.rsplit(" (", 1)[0])


SETUP = """
units           si
atom_style      sphere
atom_modify     map array sort 0 0.0
comm_modify     vel yes
boundary        p p f
region          box block 0 0.008 0 0.008 0 0.012 units box
create_box      2 box
create_atoms    1 single 0.002 0.002 0.002 units box
create_atoms    1 single 0.006 0.002 0.002 units box
create_atoms    1 single 0.002 0.006 0.002 units box
create_atoms    1 single 0.006 0.006 0.002 units box
create_atoms    2 single 0.0021 0.0022 0.0048 units box
create_atoms    2 single 0.0041 0.0039 0.0042 units box
create_atoms    2 single 0.0059 0.0061 0.0052 units box
create_atoms    2 single 0.0062 0.0059 0.00449 units box
set             type 1 diameter 0.004 density 2500
set             type 2 diameter 0.001 density 2500
group           bed type 1
group           fine type 2
velocity        fine set 0.02 -0.01 -0.3 units box
pair_style      granular
pair_coeff      * * hertz/material 1e7 0.5 0.3 tangential mindlin NULL 1.0 0.3 damping coeff_restitution
fix             1 fine nve/sphere
fix             g fine gravity 9.81 vector 0 0 -1
fix             frz bed freeze
timestep        1e-6
compute         rke all erotate/sphere
compute         cn all contact/atom
compute         pxyz all property/atom x y z
variable        zf atom z*1000
variable        ketot equal ke+c_rke
variable        label string before
variable        vv vector c_thermo_press*2
fix             ave all ave/time 100 5 500 c_rke c_thermo_temp
compute         pl all pair/local dist force
thermo_style    custom step atoms ke c_rke v_ketot
thermo          200
"""

with lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"]) as lmp:
    show("version", lmp.version())
    show("natoms before", lmp.get_natoms())
    lmp.commands_string(SETUP)
    lmp.command("run 0 post no")
    # one fine starts in contact with a bed sphere: pair/local has its row
    show("pair/local at 0", lmp.numpy.extract_compute("pl", M.LMP_STYLE_LOCAL, M.LMP_TYPE_ARRAY))
    show("pair/local ptr", lmp.extract_compute("pl", M.LMP_STYLE_LOCAL, M.LMP_TYPE_ARRAY)[0][1])
    lmp.command("run 1000")
    show("natoms", lmp.get_natoms())
    for name in ["ntimestep", "dt", "nlocal", "natoms", "boxlo", "boxhi", "units", "atom_style", "ntypes"]:
        show("global " + name, lmp.extract_global(name))
    show("box", lmp.extract_box()[:2])
    # ctypes pointers
    x = lmp.extract_atom("x")
    show("x[4]", [x[4][0], x[4][1], x[4][2]])
    show("radius[5]", lmp.extract_atom("radius")[5])
    show("id[6]", lmp.extract_atom("id")[6])
    # numpy arrays of every per-atom property
    # LAMMPS's arrays have a row per local and ghost atom (lmp-rs's per local atom only):
    # the local rows are what both give
    nlocal = lmp.extract_global("nlocal")
    for name in ["id", "type", "mask", "x", "v", "f", "omega", "torque", "radius", "rmass", "image"]:
        a = lmp.numpy.extract_atom(name)
        show("atom " + name, (str(a.dtype), a.shape[1:], a[:nlocal]))
    show("thermo ke", lmp.get_thermo("ke"))
    show("last thermo", lmp.last_thermo())
    show("rke", lmp.extract_compute("rke", M.LMP_STYLE_GLOBAL, M.LMP_TYPE_SCALAR))
    show("thermo_temp", lmp.extract_compute("thermo_temp", M.LMP_STYLE_GLOBAL, M.LMP_TYPE_SCALAR))
    show("contacts", lmp.numpy.extract_compute("cn", M.LMP_STYLE_ATOM, M.LMP_TYPE_VECTOR))
    show("contacts ptr", lmp.extract_compute("cn", M.LMP_STYLE_ATOM, M.LMP_TYPE_VECTOR)[4])
    show("pxyz cols", lmp.extract_compute("pxyz", M.LMP_STYLE_ATOM, M.LMP_SIZE_COLS))
    show("pxyz", lmp.numpy.extract_compute("pxyz", M.LMP_STYLE_ATOM, M.LMP_TYPE_ARRAY))
    show("gravity energy", lmp.extract_fix("g", M.LMP_STYLE_GLOBAL, M.LMP_TYPE_SCALAR))
    show("v_ketot", lmp.extract_variable("ketot"))
    show("v_ketot typed", lmp.extract_variable("ketot", None, M.LMP_VAR_EQUAL))
    show("v_zf fine", lmp.numpy.extract_variable("zf", "fine", M.LMP_VAR_ATOM))
    show("v_zf list", list(lmp.extract_variable("zf", "all", M.LMP_VAR_ATOM)))
    show("v_label", lmp.extract_variable("label"))
    show("set string", lmp.set_string_variable("label", "after"))
    show("v_label now", lmp.extract_variable("label"))
    show("set equal", lmp.set_string_variable("ketot", "1"))
    show("ave/time size", lmp.extract_fix("ave", M.LMP_STYLE_GLOBAL, M.LMP_SIZE_VECTOR))
    show("ave/time [1]", lmp.extract_fix("ave", M.LMP_STYLE_GLOBAL, M.LMP_TYPE_VECTOR, 1))
    show("pair/local rows", lmp.extract_compute("pl", M.LMP_STYLE_LOCAL, M.LMP_SIZE_ROWS))
    show("pair/local cols", lmp.extract_compute("pl", M.LMP_STYLE_LOCAL, M.LMP_SIZE_COLS))
    show("pair/local", lmp.numpy.extract_compute("pl", M.LMP_STYLE_LOCAL, M.LMP_TYPE_ARRAY))
    show("v_vv", list(lmp.extract_variable("vv")))
    show("eval", lmp.eval("ke*2+step"))
    show("expand", lmp.expand("step $(step) ke ${ketot}"))
    lmp.cmd.thermo(100)
    show("gather x", list(lmp.gather_atoms("x", 1, 3)))
    show("gather type", list(lmp.gather_atoms("type", 0, 1)))
    # change the simulation from Python: slow the fines through the numpy view, then run on
    v = lmp.numpy.extract_atom("v")
    v[4:nlocal] *= 0.5
    vz = list(lmp.gather_atoms("v", 1, 3))
    vz[-1] = 0.1
    lmp.scatter_atoms("v", 1, 3, (ctypes.c_double * len(vz))(*vz))
    show("v after scatter", lmp.numpy.extract_atom("v")[:nlocal])
    # errors raise, and the instance goes on
    err("unknown command", lmp.command, "fixx 2 all nve")
    err("illegal velocity", lmp.command, "velocity all set 0 0")
    err("string block", lmp.commands_string, "run 100\nbogus_command 1\nrun 100")
    show("step after error", lmp.extract_global("ntimestep"))
    err("missing file", lmp.file, "no_such_input.in")
    err("missing compute", lmp.extract_compute, "nosuch", M.LMP_STYLE_GLOBAL, M.LMP_TYPE_SCALAR)
    lmp.commands_list(["variable steps equal 300", "run ${steps} &", "  post no"])
    show("step end", lmp.extract_global("ntimestep"))
    show("x end", lmp.numpy.extract_atom("x")[:nlocal])
    show("omega end", lmp.numpy.extract_atom("omega")[:nlocal])
    show("last thermo end", lmp.last_thermo())
    show("pair/local rows end", lmp.extract_compute("pl", M.LMP_STYLE_LOCAL, M.LMP_SIZE_ROWS))
    show("pair/local end", lmp.numpy.extract_compute("pl", M.LMP_STYLE_LOCAL, M.LMP_TYPE_ARRAY))
    show("ave/time end", [lmp.extract_fix("ave", M.LMP_STYLE_GLOBAL, M.LMP_TYPE_VECTOR, i) for i in range(2)])

# an error in the middle of a run (lost atoms) ends that run; the instance takes the next one
with lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"]) as lmp:
    lmp.commands_string("""
units si
atom_style sphere
boundary f f f
comm_modify vel yes
region box block 0 1 0 1 0 1
create_box 1 box
create_atoms 1 single 0.5 0.5 0.5
create_atoms 1 single 0.95 0.5 0.5
set type 1 diameter 0.1 density 1
pair_style granular
pair_coeff * * hooke 1000 0.5 tangential linear_nohistory 1.0 0.4
velocity all set 1 0 0
fix 1 all nve/sphere
timestep 1e-3
thermo 10
""")
    err("lost atoms", lmp.command, "run 200")
    show("after lost", (lmp.extract_global("ntimestep"), lmp.get_natoms(), lmp.extract_global("nlocal")))
    lmp.command("thermo_modify lost ignore")
    lmp.command("run 10")
    show("next run", (lmp.extract_global("ntimestep"), lmp.get_natoms(), lmp.numpy.extract_atom("x")[:1]))
print("done")
