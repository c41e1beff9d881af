"""CROC from Python: is there a dynamically feasible centre-of-mass motion
between two contact states? Scenarios follow the `croc` command's schema
(see the repository's README); every answer carries its certificate.

The package is the compiled module `croc.croc` (Rust, abi3), re-exported
here, plus `croc.compat`: the reference implementation's Python API
(`hpp_bezier_com_traj`, `hpp_centroidal_dynamics`) answered by croc, for
planners that would rather change an import than rewrite their calls.
`croc.compat` is imported only when asked for."""

from . import croc as _native
from .croc import Scenario, ScenarioError, Solution, Status, cone, solve, solve_all

# Not through `import *`: the compiled module's __all__ does not list it.
__version__: str = _native.__version__

__all__ = ["Scenario", "ScenarioError", "Solution", "Status", "cone", "solve", "solve_all"]
