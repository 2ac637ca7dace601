"""The checks of a driveline (``ujoint validate --case <driveline>``), one module each;
importing the package registers them after the single-joint checks, in the report's order.
Every check here compares models of one machine, the driveline's lumped torsion
(:func:`ujoint.driveline_torsion.lumped_torsion`, one element a shaft in every family) or its
rigid kinematic chain, and says which it ran."""
# isort: skip_file

from . import kinematics  # noqa: F401, I001
from . import residual  # noqa: F401
from . import frequencies  # noqa: F401
from . import growth  # noqa: F401
from . import zones  # noqa: F401
from . import flutter  # noqa: F401
from . import combination  # noqa: F401
