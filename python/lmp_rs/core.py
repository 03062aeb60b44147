"""`lmp_rs.lammps`: the interface of LAMMPS's `lammps.lammps` on an lmp-rs instance.

Same method names, arguments and return types as LAMMPS 22 Jul 2025's Python module for the
part of it that a granular (DEM) simulation driven from Python uses. Where LAMMPS returns a
ctypes pointer, so does this class:

- per-atom floating-point properties (x, v, f, omega, torque, radius, rmass) point into
  lmp-rs's own storage, as LAMMPS's point into its own: writes go to the simulation, and the
  pointer (like LAMMPS's) is valid until atoms are added, deleted or sorted, or the instance
  is closed. `lmp.numpy.extract_atom` wraps the same storage as numpy views.
- per-atom arrays have one row per local atom: lmp-rs keeps no ghost atoms there (LAMMPS's
  numpy arrays also have rows for ghost atoms after them; `nghost` is 0 here);
- per-atom integer properties (id, type, mask, image) and compute/fix/variable data are copies
  made at the call (lmp-rs stores them in other layouts); the pointer stays valid until the
  next call for the same data. Use `scatter_atoms` to change per-atom integers.

Errors raise `LammpsError` (an `Exception`) whose text is LAMMPS's: `ERROR: message (where)`
and `Last input line: ...`; the instance stays usable. A `quit` command raises `LammpsQuit`
(with the exit status as `args[1]`) instead of ending the process.

Not offered (AttributeError): create_atoms, create_molecule, reset_box, extract_pair,
neighbor-list access, fix external callbacks, has_style/available_styles/has_id, plugins,
the `ipython` helpers and PyLammps. A command holds the GIL while it runs, and an instance
belongs to the thread that made it.
"""
from ctypes import POINTER, addressof, c_double, c_int, cast

from . import _lmp_rs
from .constants import (
    LAMMPS_AUTODETECT,
    LAMMPS_DOUBLE,
    LAMMPS_DOUBLE_2D,
    LAMMPS_INT,
    LAMMPS_INT64,
    LAMMPS_STRING,
    LMP_SIZE_ROWS,
    LMP_SIZE_VECTOR,
    LMP_STYLE_ATOM,
    LMP_STYLE_LOCAL,
    LMP_TYPE_ARRAY,
    LMP_TYPE_SCALAR,
    LMP_TYPE_VECTOR,
    LMP_VAR_ATOM,
    LMP_VAR_VECTOR,
)

LammpsError = _lmp_rs.LammpsError
LammpsQuit = _lmp_rs.LammpsQuit

_ATOM_DOUBLE_2D = ("x", "v", "f", "omega", "torque")
_ATOM_DOUBLE = ("radius", "rmass", "mass")
_ATOM_INT = ("id", "type", "mask", "image")


class command_wrapper:
    """`lmp.cmd.units("si")` runs `units si` (LAMMPS's `lammps.cmd`): positional arguments
    joined by blanks, keyword arguments as `key value` (booleans as true/false), as LAMMPS's
    wrapper does (Python callbacks, which no lmp-rs command takes, are not wrapped)."""

    def __init__(self, lmp):
        self.lmp = lmp
        self.auto_flush = False

    def __getattr__(self, name):
        def handler(*args, **kwargs):
            words = [name] + [str(a) for a in args]
            for k, v in kwargs.items():
                words.append(k)
                words.append(("true" if v else "false") if isinstance(v, bool) else str(v))
            self.lmp.command(" ".join(words))
            if self.auto_flush:
                self.lmp.flush_buffers()

        return handler


class lammps:
    """One lmp-rs instance with the interface of `lammps.lammps`.

    :param name: accepted for compatibility (LAMMPS picks a shared library by it); ignored
    :param cmdargs: command-line flags, as for LAMMPS (without the program name):
        -log, -screen, -echo, -var, -nocite, -cite, -nonbuf, -skiprun, -suffix, -package,
        -twist-flip; -in is accepted and ignored, as by LAMMPS's library
    :param ptr: must be None (an lmp-rs instance cannot be wrapped from a pointer)
    :param comm: accepted for compatibility; lmp-rs runs on one process, so a communicator
        of more than one rank is an error
    """

    def __init__(self, name="", cmdargs=None, ptr=None, comm=None):
        self.comm = comm
        self.opened = 0
        self._inst = None
        self._numpy = None
        self._cmd = None
        self._keep = {}
        if ptr is not None:
            raise ValueError("lmp_rs.lammps: wrapping an existing instance (ptr) is not supported")
        if comm is not None and hasattr(comm, "Get_size") and comm.Get_size() > 1:
            raise ValueError("lmp_rs.lammps: lmp-rs runs on one process; use a communicator of size 1")
        args = [str(a) for a in (cmdargs or [])]
        self._inst = _lmp_rs.Instance(args)
        self.opened = 1

    # ---- life cycle ------------------------------------------------------------------

    def __del__(self):
        self.close()

    def __enter__(self):
        return self

    def __exit__(self, ex_type, ex_value, ex_traceback):
        self.close()

    def close(self):
        """Close the instance (dumps closed, streams flushed); further calls raise."""
        if getattr(self, "_inst", None) is not None:
            self._inst.close()
        self._keep = {}
        self.opened = 0

    def finalize(self):
        """As LAMMPS's: close the instance (lmp-rs has no MPI or Kokkos to shut down)."""
        self.close()

    def _i(self):
        if self._inst is None or not self._inst.is_open():
            raise LammpsError("ERROR: the lmp-rs instance is closed")
        return self._inst

    @property
    def numpy(self):
        """numpy versions of the extract functions (`lmp.numpy.extract_atom("x")`)."""
        if not self._numpy:
            from .numpy_wrapper import numpy_wrapper

            self._numpy = numpy_wrapper(self)
        return self._numpy

    @property
    def cmd(self):
        """Commands as Python calls: `lmp.cmd.run(100)`."""
        if not self._cmd:
            self._cmd = command_wrapper(self)
        return self._cmd

    # ---- running commands ------------------------------------------------------------

    def version(self):
        """The LAMMPS version lmp-rs follows, as an integer (20250722)."""
        return _lmp_rs.LAMMPS_VERSION

    def file(self, path):
        """Read and execute a script file."""
        if not path:
            return
        self._i().file(str(path))

    def command(self, cmd):
        """Execute one command."""
        if not cmd:
            return
        self._i().command(cmd)

    def commands_list(self, cmdlist):
        """Execute a list of commands (lines ending in `&` continue on the next one)."""
        cmds = [x for x in cmdlist if isinstance(x, str)]
        self._i().commands_string("\n".join(cmds))

    def commands_string(self, multicmd):
        """Execute a block of commands separated by newlines."""
        if isinstance(multicmd, bytes):
            multicmd = multicmd.decode()
        self._i().commands_string(multicmd)

    def expand(self, line):
        """`$` substitution of a line, as the input reader does it."""
        if not line:
            return None
        return self._i().expand(line)

    def flush_buffers(self):
        self._i().flush()

    # ---- global data -----------------------------------------------------------------

    def get_natoms(self):
        return int(self._i().natoms())

    def extract_setting(self, name):
        """Integer settings (LAMMPS `lammps_extract_setting`); -1 when unknown."""
        fixed = {
            "bigint": 8, "tagint": 4, "imageint": 4, "IMGMASK": 1023, "IMGBITS": 10,
            "IMG2BITS": 20, "IMGMAX": 512, "world_rank": 0, "world_size": 1,
            "universe_rank": 0, "universe_size": 1, "nthreads": 1, "nghost": 0,
            "molecule_flag": 0, "q_flag": 0, "mu_flag": 0, "rmass_flag": None,
            "radius_flag": None, "sphere_flag": None,
        }
        if name in fixed and fixed[name] is not None:
            return fixed[name]
        if name in ("rmass_flag", "radius_flag", "sphere_flag"):
            return int(self.extract_global("atom_style") == "sphere")
        if name == "nall":
            name = "nlocal"
        v = self.extract_global(name)
        return int(v) if isinstance(v, (int, float)) else -1

    def extract_global_datatype(self, name):
        r = self._i().extract_global(name) if name else None
        return -1 if r is None else r[0]

    def extract_global(self, name, dtype=LAMMPS_AUTODETECT):
        """A global property: int, float, str or a list of them; None when unknown."""
        if not name:
            return None
        r = self._i().extract_global(name)
        if r is None:
            return None
        t, v = r
        if dtype is not LAMMPS_AUTODETECT and dtype != t:
            conv = {LAMMPS_INT: int, LAMMPS_INT64: int, LAMMPS_DOUBLE: float, LAMMPS_STRING: str}
            if dtype not in conv:
                return None
            v = [conv[dtype](x) for x in v] if isinstance(v, list) else conv[dtype](v)
        return v

    def extract_box(self):
        """(boxlo, boxhi, xy, yz, xz, periodicity, box_change), as LAMMPS's."""
        g = self.extract_global
        return (g("boxlo"), g("boxhi"), g("xy"), g("yz"), g("xz"), g("periodicity"), 0)

    def get_thermo(self, name):
        """Current value of a thermo keyword, as a float (None when unknown)."""
        if not name:
            return None
        return self._i().get_thermo(name)

    @property
    def last_thermo_step(self):
        r = self._i().last_thermo()
        return -1 if r is None else r[0]

    def last_thermo(self):
        """The last thermo row as {column name: value}, None before the first."""
        r = self._i().last_thermo()
        if r is None:
            return None
        return dict(r[1])

    # ---- per-atom data ---------------------------------------------------------------

    def extract_atom_datatype(self, name):
        if name in _ATOM_DOUBLE_2D:
            return LAMMPS_DOUBLE_2D
        if name in _ATOM_DOUBLE:
            return LAMMPS_DOUBLE
        if name in _ATOM_INT:
            return LAMMPS_INT
        return -1

    def extract_atom_size(self, name, dtype):
        """Rows (LMP_SIZE_ROWS: local atoms; types + 1 for `mass`) or columns of a per-atom
        property; -1 when unknown."""
        if self.extract_atom_datatype(name) < 0:
            return -1
        if dtype == LMP_SIZE_ROWS:
            if name == "mass":
                return self.extract_global("ntypes") + 1
            return self.extract_global("nlocal")
        if dtype == LMP_SIZE_COLS:
            return 3 if name in _ATOM_DOUBLE_2D else 1
        return -1

    def _atom_view(self, name):
        """(address, rows, columns) of a per-atom float property, or None."""
        if name not in _ATOM_DOUBLE_2D and name not in _ATOM_DOUBLE:
            return None
        return self._i().atom_double(name)

    def extract_atom(self, name, dtype=LAMMPS_AUTODETECT):
        """A ctypes pointer to a per-atom property (POINTER(c_double) for radius, rmass;
        POINTER(POINTER(c_double)) for x, v, f, omega, torque; POINTER(c_int) for id, type,
        mask, image), None when the atom style has no such property."""
        if not name:
            return None
        view = self._atom_view(name)
        if view is not None:
            addr, n, cols = view
            if n == 0:
                addr = None
            if cols == 1:
                if addr is None:
                    buf = (c_double * 1)()
                    self._keep[("atom", name)] = buf
                    return cast(buf, POINTER(c_double))
                return cast(addr, POINTER(c_double))
            rows = (POINTER(c_double) * max(n, 1))()
            for i in range(n):
                rows[i] = cast(addr + 8 * cols * i, POINTER(c_double))
            self._keep[("atom", name)] = rows
            return cast(rows, POINTER(POINTER(c_double)))
        if name in _ATOM_INT:
            vals = self._i().atom_int(name)
            if vals is None:
                return None
            buf = (c_int * max(len(vals), 1))(*vals)
            self._keep[("atom", name)] = buf
            return cast(buf, POINTER(c_int))
        return None

    def map_atom(self, atomid):
        """Local index of the atom with this ID (-1 when there is none)."""
        ids = self._i().atom_int("id") or []
        try:
            return ids.index(int(atomid))
        except ValueError:
            return -1

    # ---- computes, fixes, variables --------------------------------------------------

    def _buffer(self, key, values):
        """A ctypes pointer to a copy of `values` (a list of floats, or of rows), kept
        alive until the next call for the same key."""
        if values and isinstance(values[0], list):
            ncols = len(values[0])
            flat = (c_double * (len(values) * ncols))(*[x for r in values for x in r])
            rows = (POINTER(c_double) * len(values))()
            base = addressof(flat)
            for i in range(len(values)):
                rows[i] = cast(base + 8 * ncols * i, POINTER(c_double))
            self._keep[key] = (flat, rows)
            return cast(rows, POINTER(POINTER(c_double)))
        buf = (c_double * max(len(values), 1))(*values)
        self._keep[key] = buf
        return cast(buf, POINTER(c_double))

    def extract_compute(self, cid, cstyle, ctype):
        """Data of a compute: a float (global scalar), an int (sizes), a ctypes pointer
        (vectors, arrays); raises when the compute does not exist or has no such data."""
        if not cid:
            return None
        if cstyle == LMP_STYLE_ATOM and ctype in (LMP_TYPE_SCALAR, LMP_SIZE_VECTOR, LMP_SIZE_ROWS):
            return None
        v = self._i().extract_compute(cid, cstyle, ctype)
        if ctype in (LMP_TYPE_VECTOR, LMP_TYPE_ARRAY) and isinstance(v, list):
            return self._buffer(("compute", cid, cstyle, ctype), v)
        return v

    def extract_fix(self, fid, fstyle, ftype, nrow=0, ncol=0):
        """Data of a fix: global data one element at a time (a float; sizes as ints),
        per-atom data as a ctypes pointer."""
        if not fid:
            return None
        if fstyle == LMP_STYLE_LOCAL:
            raise LammpsError(f"ERROR: lammps_extract_fix(): Fix {fid} does not compute local data")
        v = self._i().extract_fix(fid, fstyle, ftype, int(nrow), int(ncol))
        if fstyle == LMP_STYLE_ATOM and ftype in (LMP_TYPE_VECTOR, LMP_TYPE_ARRAY) and isinstance(v, list):
            return self._buffer(("fix", fid, fstyle, ftype), v)
        return v

    def extract_variable(self, name, group=None, vartype=None):
        """Value of a variable: a float (equal-style), a ctypes array of one value per local
        atom (atom-style; 0 for atoms outside `group`), a ctypes array (vector-style) or a
        string (string-like styles); None when there is no such variable."""
        if not name:
            return None
        inst = self._i()
        if vartype is None:
            vartype = inst.variable_datatype(name)
        if inst.variable_datatype(name) < 0:
            return None
        v = inst.extract_variable(name, group, vartype)
        if vartype in (LMP_VAR_ATOM, LMP_VAR_VECTOR):
            return (c_double * len(v))(*v)
        return v

    def set_variable(self, name, value):
        """Deprecated LAMMPS alias of `set_string_variable`."""
        return self.set_string_variable(name, value)

    def set_string_variable(self, name, value):
        """Set a string-style variable: 0 on success, -1 otherwise."""
        if not name or value is None or value == "":
            return -1
        return self._i().set_string_variable(name, str(value))

    def set_internal_variable(self, name, value):
        """Set (or create) an internal-style variable: 0 on success, -1 otherwise."""
        if not name:
            return -1
        return self._i().set_internal_variable(name, float(value))

    def eval(self, expr):
        """Value of an equal-style formula."""
        if not expr:
            return None
        return self._i().eval(expr)

    # ---- gather / scatter ------------------------------------------------------------

    def _by_id(self):
        ids = self._i().atom_int("id") or []
        n = len(ids)
        if sorted(ids) != list(range(1, n + 1)):
            raise LammpsError(
                "ERROR: lammps_gather_atoms(): atom IDs must be consecutive (1..natoms)"
            )
        return ids

    def _local_values(self, name, count):
        """Values of a per-atom property in local order, as a list of rows or numbers."""
        view = self._atom_view(name)
        if view is not None:
            addr, n, cols = view
            if name == "mass":
                raise LammpsError("ERROR: gather/scatter of per-type mass is not supported")
            if cols != count:
                raise LammpsError(f"ERROR: lammps_gather_atoms(): {name} has {cols} values per atom")
            if n == 0:
                return []
            flat = cast(addr, POINTER(c_double * (n * cols))).contents
            return [list(flat[i * cols:(i + 1) * cols]) for i in range(n)]
        vals = self._i().atom_int(name) if name in _ATOM_INT else None
        if vals is None:
            raise LammpsError(f"ERROR: lammps_gather_atoms(): unknown property name {name}")
        if count != 1:
            raise LammpsError(f"ERROR: lammps_gather_atoms(): {name} has 1 value per atom")
        return [[v] for v in vals]

    def _typed(self, dtype, flat):
        if dtype == 0:
            return (c_int * len(flat))(*[int(v) for v in flat])
        return (c_double * len(flat))(*[float(v) for v in flat])

    def gather_atoms(self, name, dtype, count):
        """A property of all atoms ordered by atom ID, as a ctypes array of
        natoms*count values (dtype 0: int, 1: double)."""
        ids = self._by_id()
        vals = self._local_values(name, count)
        ordered = [None] * len(ids)
        for i, t in enumerate(ids):
            ordered[t - 1] = vals[i]
        return self._typed(dtype, [x for r in ordered for x in r])

    def gather_atoms_concat(self, name, dtype, count):
        """As `gather_atoms`, in local order (one process: the order of the atoms)."""
        vals = self._local_values(name, count)
        return self._typed(dtype, [x for r in vals for x in r])

    def gather_atoms_subset(self, name, dtype, count, ndata, ids):
        """The property of the atoms with the given IDs, in that order."""
        all_ids = self._i().atom_int("id") or []
        where = {t: i for i, t in enumerate(all_ids)}
        vals = self._local_values(name, count)
        out = []
        for t in list(ids)[:ndata]:
            if int(t) not in where:
                raise LammpsError(f"ERROR: lammps_gather_atoms_subset(): atom ID {t} does not exist")
            out += vals[where[int(t)]]
        return self._typed(dtype, out)

    def _scatter(self, name, count, data, order):
        """Write `data` (count values per atom, for the local indices `order`)."""
        view = self._atom_view(name)
        data = list(data)
        if view is not None and name != "mass":
            addr, n, cols = view
            if cols != count:
                raise LammpsError(f"ERROR: lammps_scatter_atoms(): {name} has {cols} values per atom")
            flat = cast(addr, POINTER(c_double * max(n * cols, 1))).contents
            for k, i in enumerate(order):
                for j in range(cols):
                    flat[i * cols + j] = float(data[k * cols + j])
            return
        if name in ("type", "mask", "image"):
            if count != 1:
                raise LammpsError(f"ERROR: lammps_scatter_atoms(): {name} has 1 value per atom")
            vals = self._i().atom_int(name)
            for k, i in enumerate(order):
                vals[i] = int(data[k])
            self._i().set_atom_int(name, vals)
            return
        raise LammpsError(f"ERROR: lammps_scatter_atoms(): cannot set property {name}")

    def scatter_atoms(self, name, dtype, count, data):
        """Set a property of all atoms from `data` ordered by atom ID (natoms*count values)."""
        ids = self._by_id()
        where = {t: i for i, t in enumerate(ids)}
        self._scatter(name, count, data, [where[t] for t in range(1, len(ids) + 1)])

    def scatter_atoms_subset(self, name, dtype, count, ndata, ids, data):
        all_ids = self._i().atom_int("id") or []
        where = {t: i for i, t in enumerate(all_ids)}
        self._scatter(name, count, data, [where[int(t)] for t in list(ids)[:ndata]])

    gather = gather_atoms
    gather_concat = gather_atoms_concat
    gather_subset = gather_atoms_subset
    scatter = scatter_atoms
    scatter_subset = scatter_atoms_subset

    def encode_image_flags(self, ix, iy, iz):
        return ((int(iz) + 512) & 1023) << 20 | ((int(iy) + 512) & 1023) << 10 | ((int(ix) + 512) & 1023)

    def decode_image_flags(self, image):
        img = int(image)
        return [(img & 1023) - 512, ((img >> 10) & 1023) - 512, ((img >> 20) & 1023) - 512]

    # ---- capabilities ----------------------------------------------------------------

    has_exceptions = True
    has_mpi_support = False
    has_gzip_support = True
    has_png_support = False
    has_jpeg_support = False
    has_ffmpeg_support = False
    has_curl_support = False
    has_gpu_device = False
    installed_packages = ["GRANULAR"]
    is_running = False

    def has_package(self, name):
        return name in self.installed_packages


__all__ = ["lammps", "LammpsError", "LammpsQuit", "command_wrapper"]
