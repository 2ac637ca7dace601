"""The checks of the cross-validation suite, one module each; importing the package
registers them in :data:`comparisons.check.CHECKS` in the order the report lists them.

A check is a function ``(case, out, quick) -> CheckResult`` decorated with
:func:`comparisons.check.check`; it runs its models (each comparison one machine,
:mod:`comparisons.machines`), judges by :mod:`comparisons.verdicts` with the tolerances of
:mod:`comparisons.tolerances`, and draws one figure (:mod:`comparisons.figures`)."""
# isort: skip_file

# the report's order (the registry keeps the order of registration)
from . import frequencies  # noqa: F401, I001
from . import kinematics  # noqa: F401
from . import growth  # noqa: F401
from . import angled_joint  # noqa: F401
from . import zone_edge  # noqa: F401
from . import nonlinear  # noqa: F401
from . import forced  # noqa: F401
from . import flutter  # noqa: F401
from . import driveline  # noqa: F401
