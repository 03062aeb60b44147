"""The repository's harness and analysis tools (tools/*.py), installed with the package.

Each module is the script of the same name in tools/ (these files are links to them), so
it runs as a module with the same arguments:

    python -m lmp_rs.tools.validate inputs/validation/CASE.in
    python -m lmp_rs.tools.percolation ...

or is imported for its functions (`from lmp_rs.tools import lmpio, percolation`). The
tools import each other by plain name (`import lmpio`), as scripts in one folder do; importing
any of them puts this folder on `sys.path` for that. Installed, the harness finds lmp-rs as
`$LMP_RS`, else the repository's target/release/lmp-rs, else `lmp-rs` on PATH
(`cargo install --path .`).
"""
import os as _os
import sys as _sys

_here = _os.path.dirname(_os.path.abspath(__file__))
if _here not in _sys.path:
    _sys.path.append(_here)
