"""An established continuation code as the oracle: AUTO-07p (Doedel et al.; Debian's
``auto-07p`` with ``gfortran``) continues the forced Duffing oscillator's resonance curve,
and :mod:`ujoint.continuation` must find its folds where AUTO does.

The problem has the structure of the machine's resonance curves (a lightly damped mode
with a cubic stiffness, forced at the continued frequency: eqs 19-20 about the axis are a
softening pair of such modes): x'' + 2 zeta x' + x + beta x^3 = F cos(w t), zeta = beta =
0.05, F = 0.25, w = 0.95..1.25. AUTO solves it as a boundary-value problem (orthogonal
collocation, 60 intervals of 4 points) on the autonomous system with the forcing generated
by an oscillator whose limit cycle is (sin w t, cos w t); the project shoots on the period
map. Two methods that share nothing but the equation.

Skipped, with the reason, where AUTO-07p or a Fortran compiler is missing; ``.ci/run``
installs both where it can.
"""

import math
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ujoint import continuation as cont

AUTO_DIR = Path(os.environ.get("AUTO_DIR", "/usr/lib/auto-07p"))
ZETA, BETA, F = 0.05, 0.05, 0.25
W0, W1 = 0.95, 1.25

EQUATIONS = textwrap.dedent("""\
    SUBROUTINE FUNC(NDIM,U,ICP,PAR,IJAC,F,DFDU,DFDP)
      IMPLICIT NONE
      INTEGER, INTENT(IN) :: NDIM, ICP(*), IJAC
      DOUBLE PRECISION, INTENT(IN) :: U(NDIM), PAR(*)
      DOUBLE PRECISION, INTENT(OUT) :: F(NDIM)
      DOUBLE PRECISION, INTENT(INOUT) :: DFDU(NDIM,NDIM), DFDP(NDIM,*)
      DOUBLE PRECISION R
      R = U(3)**2 + U(4)**2
      F(1) = U(2)
      F(2) = -2*PAR(3)*U(2) - U(1) - PAR(4)*U(1)**3 + PAR(2)*U(4)
      F(3) = U(3) + PAR(1)*U(4) - U(3)*R
      F(4) = -PAR(1)*U(3) + U(4) - U(4)*R
    END SUBROUTINE FUNC

    SUBROUTINE STPNT(NDIM,U,PAR,T)
      IMPLICIT NONE
      INTEGER, INTENT(IN) :: NDIM
      DOUBLE PRECISION, INTENT(INOUT) :: U(NDIM), PAR(*)
      DOUBLE PRECISION, INTENT(IN) :: T
      DOUBLE PRECISION TPI
      TPI = 8*ATAN(1.0D0)
      PAR(1) = {w0}D0
      PAR(2) = 0.0D0
      PAR(3) = {zeta}D0
      PAR(4) = {beta}D0
      PAR(11) = TPI/PAR(1)
      U(1) = 0.0D0
      U(2) = 0.0D0
      U(3) = SIN(TPI*T)
      U(4) = COS(TPI*T)
    END SUBROUTINE STPNT

    SUBROUTINE BCND
    END SUBROUTINE BCND
    SUBROUTINE ICND
    END SUBROUTINE ICND
    SUBROUTINE FOPT
    END SUBROUTINE FOPT
    SUBROUTINE PVLS
    END SUBROUTINE PVLS
    """).format(w0=W0, zeta=ZETA, beta=BETA)

# the orbit at F = 0 is exact (x = 0 and the forcing oscillator's cycle); first F is
# raised to its value at w0, then w is continued with folds (LP) detected
CONSTANTS = textwrap.dedent("""\
    NDIM=4, IPS=2, IRS=0, ILP=0
    ICP=[2, 11]
    NTST=60, NCOL=4, IAD=3, ISP=2, ISW=1, IPLT=0, NBC=0, NINT=0
    NMX=300, NPR=1000, MXBF=0, IID=2, ITMX=9, ITNW=7, NWTN=3, JAC=0
    EPSL=1e-09, EPSU=1e-09, EPSS=1e-07
    DS=0.01, DSMIN=1e-06, DSMAX=0.05, IADS=1
    UZSTOP={{2: {F}}}
    """).format(F=F)

SCRIPT = textwrap.dedent("""\
    import auto
    r1 = auto.run(e='duf', c='duf')
    r2 = auto.run(r1('UZ')[-1], ICP=[1, 11], ILP=1, UZSTOP={{1: [{w0}, {w1}]}}, DSMAX=0.02,
                  NMX=2000)
    for s in r2('LP'):
        print("LP", repr(float(s['PAR(1)'])))
    """).format(w0=W0, w1=W1)


def _missing() -> str | None:
    if not (AUTO_DIR / "python" / "auto").is_dir():
        return f"AUTO-07p is not installed (no {AUTO_DIR}/python/auto; Debian: apt install auto-07p)"
    if shutil.which("gfortran") is None:
        return "gfortran is missing: AUTO-07p compiles the equations (Debian: apt install gfortran)"
    return None


def _auto_folds(tmp_path) -> list[float]:
    (tmp_path / "duf.f90").write_text(EQUATIONS)
    (tmp_path / "c.duf").write_text(CONSTANTS)
    (tmp_path / "run.py").write_text(SCRIPT)
    env = {**os.environ, "AUTO_DIR": str(AUTO_DIR),
           "PYTHONPATH": os.pathsep.join([str(AUTO_DIR / "python"),
                                          os.environ.get("PYTHONPATH", "")])}
    p = subprocess.run([sys.executable, "run.py"], cwd=tmp_path, env=env, capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    return sorted(float(line.split()[1]) for line in p.stdout.splitlines()
                  if line.startswith("LP "))


def _rhs(t, y, w):
    return [y[1], -2 * ZETA * y[1] - y[0] - BETA * y[0] ** 3 + F * np.cos(w * t)]


def _duffing_problem(rtol=1e-10):
    def P(X, w):
        X = np.atleast_2d(X)
        shape = X.T.shape
        s = solve_ivp(lambda t, y: np.asarray(_rhs(t, y.reshape(shape), w)).ravel(),
                      (0.0, 2 * math.pi / w), X.T.ravel(), method="DOP853", rtol=rtol,
                      atol=1e-13)
        return s.y[:, -1].reshape(shape).T
    return cont.MapProblem(P, 2, p_scale=0.3)


@pytest.fixture(scope="module")
def our_branch():
    prob = _duffing_problem()
    x0, _, _ = cont.fixed_point(prob, [0.0, 0.0], W0)
    return prob, cont.continue_branch(prob, x0, W0, W1, ds=0.05, ds_max=0.2, max_points=300,
                                      max_dp=0.1, locate_tol=1e-6)


def test_folds_where_auto_07p_puts_them(tmp_path, our_branch):
    why = _missing()
    if why:
        pytest.skip(why)
    auto = _auto_folds(tmp_path)
    assert len(auto) == 2, auto
    _, b = our_branch
    ours = sorted(x.point.p for x in b.bifurcations if x.kind == "fold")
    assert len(ours) == 2, (b.bifurcations, b.stop)
    # measured: 1.0984249 and 1.1008117 (AUTO) against ours to about 1e-7
    assert ours == pytest.approx(auto, rel=2e-6)


def test_the_time_response_jumps_at_the_upper_fold(our_branch):
    """Past the upper fold the upper branch is gone: a time response started on the upper
    branch just below the fold stays there, one started at the same state just above it
    falls to the lower branch (an independent integration over 400 forcing periods)."""
    prob, b = our_branch
    upper = max((x for x in b.bifurcations if x.kind == "fold"), key=lambda x: x.point.p)
    w_f, x_f = upper.point.p, upper.point.x

    def settled_amplitude(w, x):
        T = 2 * math.pi / w
        s = solve_ivp(_rhs, (0.0, 400 * T), x, args=(w,), method="DOP853", rtol=1e-9,
                      atol=1e-12, t_eval=np.linspace(398 * T, 400 * T, 400))
        return float(np.max(np.abs(s.y[0])))

    def orbit_amplitude(w, x):
        T = 2 * math.pi / w
        s = solve_ivp(_rhs, (0.0, T), x, args=(w,), method="DOP853", rtol=1e-10, atol=1e-12,
                      dense_output=True)
        return float(np.max(np.abs(s.sol(np.linspace(0.0, T, 400))[0])))

    w_below, w_above = w_f * (1 - 2e-3), w_f * (1 + 2e-3)
    a_fold = orbit_amplitude(w_f, x_f)
    below, above = settled_amplitude(w_below, x_f), settled_amplitude(w_above, x_f)
    # the lower branch at w_above: shooting from the branch's first point past the fold
    lower = next(p for p in b.points if p.p > w_f)
    x_low, _, _ = cont.fixed_point(prob, lower.x, w_above)
    a_low = orbit_amplitude(w_above, x_low)
    # stays on the upper branch (hardening: it rises towards the fold, above a_fold below it)
    assert below > 0.99 * a_fold
    assert a_low < 0.8 * a_fold  # the lower branch is well below the fold (measured 0.63)
    assert above == pytest.approx(a_low, rel=1e-3)  # jumped onto it
