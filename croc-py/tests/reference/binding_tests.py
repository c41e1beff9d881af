# Vendored from the reference implementation, hpp-bezier-com-traj:
#   https://github.com/humanoid-path-planner/hpp-bezier-com-traj,
#   python/test/binding_tests.py, as last changed by commit
#   2dc1904c4d8a197079201a60ef6f8a77f6f2ee36 (2023-10-30; the same at the
#   repository's v6.0.0 release commit 02786ee).
# Changed: only its two imports, `hpp_bezier_com_traj` ->
#   `croc.compat.bezier_com_traj` and `hpp_centroidal_dynamics` ->
#   `croc.compat.centroidal_dynamics`. Everything else after this header is
#   the original, byte for byte.
# Run by croc-py/tests/test_compat.py (not collected by pytest by itself).
#
# Its license, the reference's (BSD-2-Clause), reproduced as it requires:
#
# BSD 2-Clause License
#
# Copyright (c) 2018, t steve
# All rights reserved.
#
# Redistribution and use in source and binary forms, with or without
# modification, are permitted provided that the following conditions are met:
#
# * Redistributions of source code must retain the above copyright notice, this
#   list of conditions and the following disclaimer.
#
# * Redistributions in binary form must reproduce the above copyright notice,
#   this list of conditions and the following disclaimer in the documentation
#   and/or other materials provided with the distribution.
#
# THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS AND CONTRIBUTORS "AS IS"
# AND ANY EXPRESS OR IMPLIED WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE
# IMPLIED WARRANTIES OF MERCHANTABILITY AND FITNESS FOR A PARTICULAR PURPOSE ARE
# DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT HOLDER OR CONTRIBUTORS BE LIABLE
# FOR ANY DIRECT, INDIRECT, INCIDENTAL, SPECIAL, EXEMPLARY, OR CONSEQUENTIAL
# DAMAGES (INCLUDING, BUT NOT LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR
# SERVICES; LOSS OF USE, DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER
# CAUSED AND ON ANY THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY,
# OR TORT (INCLUDING NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE
# OF THIS SOFTWARE, EVEN IF ADVISED OF THE POSSIBILITY OF SUCH DAMAGE.

import ndcurves  # noqa - necessary to register ndcurves::bezier_curve
import numpy as np
from croc.compat.bezier_com_traj import (
    SOLVER_QUADPROG,
    ConstraintFlag,
    Constraints,
    ContactData,
    ProblemData,
    computeCOMTraj,
    zeroStepCapturability,
)
from croc.compat.centroidal_dynamics import Equilibrium, EquilibriumAlgorithm, SolverLP
from numpy import array

# testing constructors
eq = Equilibrium("test", 54.0, 4)
eq = Equilibrium("test", 54.0, 4, SolverLP.SOLVER_LP_QPOASES)
eq = Equilibrium("test", 54.0, 4, SolverLP.SOLVER_LP_QPOASES)
eq = Equilibrium("test", 54.0, 4, SolverLP.SOLVER_LP_QPOASES, False)
eq = Equilibrium("test", 54.0, 4, SolverLP.SOLVER_LP_QPOASES, False, 1)
eq = Equilibrium("test", 54.0, 4, SolverLP.SOLVER_LP_QPOASES, True, 1, True)

# whether useWarmStart is enable (True by default)
previous = eq.useWarmStart()
# enable warm start in solver (only for QPOases)
eq.setUseWarmStart(False)
assert previous != eq.useWarmStart()

# access solver name
assert eq.getName() == "test"

z = array([0.0, 0.0, 1.0])
P = array([array([x, y, 0]) for x in [-0.05, 0.05] for y in [-0.1, 0.1]])
N = array([z for _ in range(4)])

# setting contact positions and normals, as well as friction coefficients
eq.setNewContacts(P, N, 0.3, EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP)
# eq.setNewContacts(P,N,0.3,EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_LP)

# setting up optimization problem
c0 = array([0.0, 0.0, 1.0])
# dc0 = array(np.random.uniform(-1, 1, size=3));
dc0 = array([0.1, 0.0, 0.0])
l0 = array([0.0, 0.0, 0.0])
T = 1.2
tstep = -1.0

a = zeroStepCapturability(eq, c0, dc0, l0, False, T, tstep)

assert a.success
a.c_of_t(0)
a.dL_of_t(T)

Kin = np.identity(3)
kin = 10 * np.ones(3)
# TODO: Invalid sizes when resizing a matrix or array.
# a = zeroStepCapturability(eq, c0, dc0, l0, False, T, tstep, Kin, matrix(kin))
# assert (a.success)
#
# kin[2] = 0.5
# a = zeroStepCapturability(eq, c0, dc0, l0, False, T, tstep, Kin, matrix(kin))
# assert (np.asarray(a.x[2])[0][0] <= 0.5)
#
# a = zeroStepCapturability(eq, c0, dc0, l0, True, T, tstep, Kin, matrix(kin))

# testing contactData
cData = ContactData(Equilibrium("test", 54.0, 4))
ceq = cData.contactPhase_
ceq.setNewContacts(P, N, 0.3, EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP)
assert (
    cData.contactPhase_.getAlgorithm() == EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP
), "modifying ceq should modify cData.contactPhase_"

Id = array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])

excep = False
try:
    cData.Kin_
except RuntimeError:
    excep = True
assert excep, "[ERROR] No kin assigned should have raised exception"
cData.setKinematicConstraints(Id, array([0.0, 0.0, 1.0]))
cData.Kin_

excep = False
try:
    cData.setKinematicConstraints(Id, array([0.0, 0.0, 0.0, 1.0]))
except RuntimeError:
    excep = True
assert excep, "[ERROR] Miss matching matrix and vector should raise an error"

excep = False
try:
    cData.Ang_
except RuntimeError:
    excep = True
assert excep, "[ERROR] No Ang_ assigned should have raised exception"
cData.setAngularConstraints(Id, array([0.0, 0.0, 1.0]))
cData.Ang_

excep = False
try:
    cData.setAngularConstraints(Id, array([0.0, 0.0, 0.0, 1.0]))
except RuntimeError:
    excep = True
assert excep, "[ERROR] Missmatching matrix and vector should raise an error"

# testing constraints
c = Constraints()
old = c.constrainAcceleration_
c.constrainAcceleration_ = not old
assert c.constrainAcceleration_ != old
old = c.flag_
assert (
    c.flag_
    == ConstraintFlag.INIT_POS
    | ConstraintFlag.INIT_VEL
    | ConstraintFlag.END_VEL
    | ConstraintFlag.END_POS
)
c.flag_ = ConstraintFlag.INIT_POS | ConstraintFlag.INIT_VEL
assert c.flag_ != old
old = c.maxAcceleration_
c.maxAcceleration_ = 0.235
assert c.maxAcceleration_ != old
old = c.reduce_h_
c.reduce_h_ = 0.235
assert c.reduce_h_ != old

# testing problem data
c = ProblemData()

nv = array([0.0, 0.0, 10.0])
old = c.c0_
c.c0_ = nv
assert (c.c0_ != old).any()
old = c.dc0_
c.dc0_ = nv
assert (c.dc0_ != old).any()
old = c.ddc0_
c.ddc0_ = nv
assert (c.ddc0_ != old).any()
old = c.c1_
c.c1_ = nv
assert (c.c0_ != old).any()
old = c.dc1_
c.dc1_ = nv
assert (c.dc1_ != old).any()
old = c.ddc1_
c.ddc1_ = nv
assert (c.ddc1_ != old).any()
old = c.useAngularMomentum_
c.useAngularMomentum_ = not old
assert c.useAngularMomentum_ != old
pD = c
c = pD.constraints_
old = c.flag_
c.flag_ = ConstraintFlag.INIT_POS | ConstraintFlag.INIT_VEL
assert pD.constraints_.flag_ != old

pD = ProblemData()
pD.constraints_.flag_ = (
    ConstraintFlag.INIT_POS | ConstraintFlag.INIT_VEL | ConstraintFlag.END_VEL
)


def initContactData(pD):
    cData = ContactData(Equilibrium("test", 54.0, 4))
    cData.contactPhase_.setNewContacts(
        P, N, 0.3, EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP
    )
    pD.addContact(cData)


[initContactData(pD) for i in range(3)]

pD.c0_ = c0
pD.dc0_ = dc0
res = computeCOMTraj(pD, array([0.4, 0.4, 0.4]), 0.05)
# test glpk only if defined
try:
    test = SOLVER_GLPK
    res = computeCOMTraj(pD, array([0.4, 0.4, 0.4]), 0.05, SOLVER_GLPK)
except NameError:
    print("[WARNING] SOLVER_GLPK is not defined.")
    print("Consider installing GLPK if you are using CROC with a force formulation")

res = computeCOMTraj(pD, array([0.4, 0.4, 0.4]), 0.05, SOLVER_QUADPROG)
#  res = computeCOMTraj(pD,array([0.4,0.4,0.4]),0.05,SOLVER_QUADPROG_SPARSE)
assert np.linalg.norm(res.c_of_t.derivate(1.2, 1)) < 0.00000001

# non matching time step and contact phases
excep = False
try:
    res = computeCOMTraj(pD, array([0.4, 0.4]), 0.05)
except RuntimeError:
    excep = True
assert excep, "[ERROR] computeCOMTraj should have raised exception"

print("all tests passed")
