"""Write inputs/in.excited from inputs/in.percolate (the two share the release protocol).

    python tools/make_excited_input.py [--check]

in.excited = in.percolate with its own header, mu = 0 by default, the excitation parameters,
bed-bed contacts kept, and after the switch to periodic z: the bed unfrozen, integrated and
driven by fix langevin, plus a uniform support force balancing the fines' weight.
`--check` exits 1 when inputs/in.excited is not what this script writes (a test runs it).
"""
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent

HEADER = """# in.excited -- fines percolating under gravity through a Langevin-excited (mobile) bed.
#
#   lmp    -in inputs/in.excited                          # default job (shipped small bed)
#   lmp-rs -in inputs/in.excited -var vexc 4 -var en 0.9
#
# Generated from inputs/in.percolate by tools/make_excited_input.py (edit that, not this file).
# Same release protocol as in.percolate (bed and its periodic halo frozen while the fines enter
# through the open top, wall/gran floor, stragglers parked, then change_box ... boundary p p p
# with the bed's own period). Once every fine is inside, the bed is released: fix freeze is removed, the bed gets
# fix nve/sphere and fix langevin (T = m_bed vexc^2 / k_B, i.e. vexc = the RMS velocity per
# component of a bed sphere at the target temperature; damping time `damp`; zero yes), and its
# velocities are drawn from that Gaussian (velocity create ... mom yes) so the bed starts hot
# (collisions then cool it to a lower steady agitation: the measured bed RMS velocity is in the
# thermo, v_vrmsb). Bed spheres do not feel gravity; the weight of the fines, which they pass on
# to the bed, is balanced by a uniform upward support force on the bed (fix gravity on the bed
# with g*mass(fine)/mass(bed), vector 0 0 1), so the total momentum stays ~0 (the bed's
# centre-of-mass velocity is in the thermo, v_vbz; the analysis subtracts it).
# Bed-bed contacts are on (not excluded); fines still do not see each other; the halo copies
# (type 3) stay frozen and are excluded from everything after the switch.
#
# Every parameter is a -var override. Defaults / paper:
#   home     the lmp-rs folder (data and tools)       . (run from it, or -var home DIR from anywhere)
#   bed      bed data file (from in.bed)              ${home}/inputs/data/bed_small.data / 20D box, 9167 spheres
#   D        bed diameter [m] (must match the bed)    0.004   / 0.004
#   R        size ratio D/d of the fines              10      / 7..50
#   nfine    number of fines                          200     / 10000
#   en       normal restitution coefficient           0.5     / 0.5, 0.9
#   mu       friction coefficient (mindlin)           0       / 0
#   vexc     bed excitation velocity [m/s]            1.0     / 0.5 .. 9
#   damp     Langevin damping time [s]                1.0     / 1.0
#   seedv    seed of the bed velocities / langevin    8675309
#   E nu     Young modulus [Pa], Poisson ratio        7e7 0.3 / 7e7 0.3 (hertz/material)
#   rho      density of the fines [kg/m^3]            2500    / 2500
#   g        gravity on the fines [m/s^2]             9.81    / 9.81
#   dt       time step [s]; 0 = auto = 1e-5/R         0       / 2e-7
#   tend     simulated time after release [s]         0.5     / 5
#   tdump    dump interval [s]                        0.004   / 0.01
#   tthermo  thermo interval [s]                      0.01    / 0.01
#   tcheck   entry-check interval [s]                 0.002   / 0.002
#   tentry   give up waiting for entry after [s]      1.0     / 1.0 (a WARNING is printed)
#   gap      release height above the bed top [m]     0.001   / 0.001
#   hrel     thickness of the release slab [m]        0.001   / 0.001
#   hbotL    depth of the halo below z = 0 [periods]  1.0     / 1.0
#   skinR    neighbor skin in fine diameters          0.5     / 0.5
#   seed     create_atoms seed of the fines           4242
#   dump     dump file of the fines                   dump.fines (id type x y z xu yu zu vx vy vz)
#   dumpfmt  float format of the dump                 %g (LAMMPS's default; %.17g for exact comparisons)
#   analyze  run tools/percolation.py at the end      yes / no (its observables end the screen)
#   python   the Python that runs it                  ${home}/.venv/bin/python if present, else python3
#
# Thermo columns as in.percolate plus v_vbz = vcm(bed,z), v_vrmsb = sqrt(2 ke(bed)/mass(bed))
# (3D RMS velocity of the bed spheres) and c_keb = KE(bed).
# Contact model: hertz/material E en nu, damping coeff_restitution, tangential mindlin NULL 1.0 mu,
# twisting marshall, synchronized_verlet (the floor: the same without synchronized_verlet).
# Neighbor lists: neighbor multi, neigh_modify collection/type 2 1,3 2,4, comm_modify mode multi.

"""

EXCITE = """
# ---- release and excite the bed
variable        mb       equal mass(bed)/count(bed)
variable        Tb       equal $(v_mb*v_vexc^2/1.380649e-23)
variable        gsup     equal $(v_g*mass(fine)/mass(bed))
unfix           frz
fix             frzh halo freeze
velocity        bed create ${Tb} ${seedv} dist gaussian mom yes rot no loop geom
fix             integb bed nve/sphere
fix             lang bed langevin ${Tb} ${Tb} ${damp} ${seedv} zero yes
fix             sup bed gravity ${gsup} vector 0 0 1
"""


def sub(s, old, new):
    if old not in s:
        raise SystemExit(f"make_excited_input: in.percolate no longer contains {old!r}")
    return s.replace(old, new)


def excited_text():
    s = (REPO / "inputs" / "in.percolate").read_text()
    body = s[s.index("variable        home "):]
    body = sub(body, "variable        mu       index 0.3\n",
               "variable        mu       index 0\nvariable        vexc     index 1.0\n"
               "variable        damp     index 1.0\nvariable        seedv    index 8675309\n")
    body = sub(body, "variable        nfine    index 1000\n", "variable        nfine    index 200\n")
    body = sub(body, "variable        tend     index 1.0\n", "variable        tend     index 0.5\n")
    body = sub(body, "variable        tdump    index 0.01\n", "variable        tdump    index 0.004\n")
    body = sub(body, "neigh_modify    exclude type 1 1\n", "")
    body = sub(body, "compute         kef fine ke\n",
               "compute         kef fine ke\ncompute         keb bed ke\n"
               "variable        vbz      equal vcm(bed,z)\nvariable        vrmsb    equal sqrt(2*c_keb/mass(bed))\n")
    body = sub(body, "c_vzf c_vz2f c_kef cpuremain\n", "c_vzf c_vz2f c_kef v_vbz v_vrmsb c_keb cpuremain\n")
    anchor = "neigh_modify    exclude type 2 3\n"
    body = sub(body, anchor, anchor + EXCITE)
    body = sub(body, '${npark} parked"\n',
               '${npark} parked, bed vcm z = $(v_vbz) m/s, bed vrms = $(v_vrmsb) m/s"\n')
    body = sub(body, " dump ${dump} bed ${bed}\"", " vexc ${vexc} damp ${damp} dump ${dump} bed ${bed}\"")
    return HEADER + body


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    target = REPO / "inputs" / "in.excited"
    text = excited_text()
    if "--check" in argv:
        ok = target.exists() and target.read_text() == text
        print("in.excited is up to date" if ok else "in.excited is stale: run python tools/make_excited_input.py")
        return 0 if ok else 1
    target.write_text(text)
    print(f"wrote {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
