"""lmp-rs from Python, with the interface of LAMMPS's Python module.

    from lmp_rs import lammps          # in place of: from lammps import lammps
    lmp = lammps(cmdargs=["-log", "none"])
    lmp.commands_string(open("in.granular").read())
    x = lmp.numpy.extract_atom("x")    # a numpy view of the positions

`lmp_rs.lammps` offers the core of `lammps.lammps` with the same names, arguments and return
types (see `lmp_rs.core`); the constants (`LMP_STYLE_GLOBAL`, `LAMMPS_INT`, ...) are those of
`lammps`. Errors raise `lmp_rs.LammpsError` (an `Exception`) carrying LAMMPS's message; the
process never exits from inside the module. The harness and study tools of the repository
are `lmp_rs.tools` (e.g. `python -m lmp_rs.tools.validate`).
"""
from ._lmp_rs import BANNER, LAMMPS_VERSION, VERSION, LammpsError, LammpsQuit
from .constants import *  # noqa: F401,F403
from .core import lammps

__version__ = VERSION

__all__ = ["lammps", "LammpsError", "LammpsQuit", "BANNER", "LAMMPS_VERSION", "__version__"]
from .constants import __all__ as _constants  # noqa: E402

__all__ += _constants
