"""The reference implementation's Python API on croc: change the import.

- `croc.compat.bezier_com_traj` stands for `hpp_bezier_com_traj`
  (ProblemData, ContactData, Constraints, ConstraintFlag, computeCOMTraj,
  zeroStepCapturability, the SOLVER_* and flag constants, the results);
- `croc.compat.centroidal_dynamics` stands for `hpp_centroidal_dynamics`
  (Equilibrium, EquilibriumAlgorithm, SolverLP, LP_status).

Each call is solved by croc as the problem the reference solves (its
curves, cones, sampling and cost); the differences that remain are listed
in croc-py/README.md. The results' curves are ndcurves objects when
ndcurves is installed."""

from . import bezier_com_traj, centroidal_dynamics

__all__ = ["bezier_com_traj", "centroidal_dynamics"]
