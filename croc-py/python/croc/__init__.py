# The package's docstring is the compiled module's (one text, kept in
# croc-py/src/lib.rs), followed by what the package adds around it.
from . import croc as _native
from .croc import (
    STEP_DURATIONS,
    DurationCover,
    Scenario,
    ScenarioError,
    ScenarioFileNotFoundError,
    Solution,
    Solutions,
    SolveIter,
    Status,
    Sweep,
    cone,
    cover_durations,
    solve,
    solve_all,
    solve_iter,
)

__doc__ = (_native.__doc__ or "") + (
    "\n\nThe package is that compiled module (`croc.croc`), re-exported here,"
    " and `croc.compat`: the reference implementation's Python API"
    " (`hpp_bezier_com_traj`, `hpp_centroidal_dynamics`) answered by croc,"
    " for planners that would rather change an import than rewrite their"
    " calls (imported only when asked for)."
)

# Not through `import *`: the compiled module's __all__ does not list it.
__version__: str = _native.__version__

# What the compiled module exports (one list, kept in croc-py/src/lib.rs).
__all__ = list(_native.__all__)
