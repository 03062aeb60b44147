"""`lmp.numpy`: the extract functions returning numpy arrays (LAMMPS's `numpy_wrapper`).

Per-atom floating-point properties are views of lmp-rs's storage (writes go to the
simulation; valid until atoms are added, deleted or sorted); per-atom integers and
compute/fix/variable data are copies.
"""
from ctypes import POINTER, c_double, cast

import numpy as np

from .constants import (
    LAMMPS_AUTODETECT,
    LMP_STYLE_ATOM,
    LMP_STYLE_GLOBAL,
    LMP_STYLE_LOCAL,
    LMP_SIZE_COLS,
    LMP_TYPE_ARRAY,
    LMP_TYPE_VECTOR,
    LMP_VAR_ATOM,
    LMP_VAR_EQUAL,
    LMP_VAR_VECTOR,
)


class numpy_wrapper:
    def __init__(self, lmp):
        self.lmp = lmp

    def extract_atom(self, name, dtype=LAMMPS_AUTODETECT, nelem=LAMMPS_AUTODETECT, dim=LAMMPS_AUTODETECT):
        """A per-atom property as a numpy array: (nlocal, 3) float64 views for x, v, f, omega,
        torque; (nlocal,) float64 views for radius, rmass; (nlocal,) int32 for id, type,
        mask, image; None when the atom style has no such property."""
        lmp = self.lmp
        view = lmp._atom_view(name)
        if view is not None:
            addr, n, cols = view
            if nelem is not LAMMPS_AUTODETECT:
                n = min(int(nelem), n)
            if dim is not LAMMPS_AUTODETECT:
                cols = int(dim)
            shape = (n, cols) if cols > 1 else (n,)
            if n == 0:
                return np.empty(shape, dtype=np.float64)
            return np.ctypeslib.as_array(cast(addr, POINTER(c_double)), shape=shape)
        vals = lmp._i().atom_int(name) if name in ("id", "type", "mask", "image") else None
        if vals is None:
            return None
        a = np.array(vals, dtype=np.int32)
        if nelem is not LAMMPS_AUTODETECT:
            a = a[: int(nelem)]
        return a

    def _data(self, values):
        if isinstance(values, list):
            return np.array(values, dtype=np.float64)
        return values

    def extract_compute(self, cid, cstyle, ctype):
        """Compute data as numpy arrays (vectors 1-d, arrays 2-d); scalars and sizes as
        `lmp.extract_compute` gives them."""
        if cstyle in (LMP_STYLE_GLOBAL, LMP_STYLE_ATOM, LMP_STYLE_LOCAL) and ctype in (LMP_TYPE_VECTOR, LMP_TYPE_ARRAY):
            a = self._data(self.lmp._i().extract_compute(cid, cstyle, ctype))
            if ctype == LMP_TYPE_ARRAY and a is not None and a.size == 0:
                # no rows: still (0, columns), as LAMMPS's
                a = a.reshape(0, self.lmp._i().extract_compute(cid, cstyle, LMP_SIZE_COLS))
            return a
        return self.lmp.extract_compute(cid, cstyle, ctype)

    def extract_fix(self, fid, fstyle, ftype, nrow=0, ncol=0):
        if fstyle == LMP_STYLE_ATOM and ftype in (LMP_TYPE_VECTOR, LMP_TYPE_ARRAY):
            return self._data(self.lmp._i().extract_fix(fid, fstyle, ftype, int(nrow), int(ncol)))
        return self.lmp.extract_fix(fid, fstyle, ftype, nrow, ncol)

    def extract_variable(self, name, group=None, vartype=LMP_VAR_EQUAL):
        """An atom-style variable as a numpy array (one value per local atom); other styles
        as `lmp.extract_variable` gives them."""
        value = self.lmp.extract_variable(name, group, vartype)
        if vartype in (LMP_VAR_ATOM, LMP_VAR_VECTOR) and value is not None:
            return np.ctypeslib.as_array(value)
        return value
