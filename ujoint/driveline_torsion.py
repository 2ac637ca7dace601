"""The torsional machine of a driveline: lumped inertias and shaft springs, the one
definition that every torsional model builds (:mod:`reduced_models.torsion`,
:mod:`reduced_models.torsion_exact`, :mod:`multibody.driveline`); they differ in how they move
it, not in what it is."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InputError


@dataclass(frozen=True)
class LumpedTorsion:
    """The driveline's torsion as lumped inertias and springs: the machine that every
    torsional model of the driveline builds (the models differ in how they move it, not in
    what it is).

    ``nodes``: (name, inertia kg m^2, shaft index: 0 the driver, j the shaft after joint
    j, axial station m along that shaft); ``springs``: (p, q, stiffness N m / rad, joint,
    compliance from the source to p): p and q node indices or None for a prescribed end
    (the source at p, a constant-speed load at q); ``joint`` j > 0 when the spring starts
    at joint j's massless output yoke (its p is then joint j's input node), else None.
    ``load_node``: the node the load's inertia, damping and torque act on (None: the load
    turns at the driving speed); ``source_node``: a torque-driven source's node (node 0, the
    mean torque acts on it; None: the source is prescribed, p = None);
    ``coupling_damping`` (N m s / rad): the driver's coupling's damper, across
    ``springs[0]`` (0 without a coupling)."""

    nodes: tuple
    springs: tuple
    load_node: int | None
    source_node: int | None = None
    coupling_damping: float = 0.0

    @property
    def inertia(self) -> np.ndarray:
        return np.array([n[1] for n in self.nodes])

    @property
    def shaft_of(self) -> np.ndarray:
        return np.array([n[2] for n in self.nodes], dtype=int)

    def static_twist(self, torque: float) -> tuple[np.ndarray, float]:
        """(each node's angle behind the source, the constant-speed load's) when the chain
        carries the mean ``torque`` (N m): ``-torque x`` the compliance from the source."""
        o, o_load = np.zeros(len(self.nodes)), 0.0
        for _, q, k, _, comp in self.springs:
            if q is None:
                o_load = -torque * (comp + 1.0 / k)
            else:
                o[q] = -torque * (comp + 1.0 / k)
        return o, o_load


def lumped_torsion(d, segments: int = 1) -> LumpedTorsion:
    """The lumped chain of the driveline ``d`` (:class:`ujoint.driveline_case.Driveline`)
    with ``segments`` elements per shaft. Each element's polar
    inertia goes half to each of its nodes, except that a joint's output yoke is massless
    and its share goes to the next node (so a joint relates two coordinates by its exact
    function and the mass matrix is constant); with one element a shaft's inertia sits at
    its far end. The far node of the last shaft carries the load's inertia; a torque-driven
    source is node 0, with its own inertia, at compliance zero (the twist is measured from
    it)."""
    if isinstance(segments, bool) or not isinstance(segments, (int, np.integer)) \
            or not 1 <= segments <= 200:
        raise InputError(f"segments must be an integer in 1..200, got {segments!r}")
    m = int(segments)
    nodes, springs = [], []
    prev, compliance = None, 0.0
    if d.driver.torque_driven:
        nodes.append(("source", d.driver.source_inertia, 0, 0.0))
        prev = 0
    if d.driver.elastic:
        nodes.append(("driver", d.driver.inertia, 0, 0.0))
        springs.append((prev, len(nodes) - 1, d.driver.stiffness, None, 0.0))
        prev = len(nodes) - 1
        compliance = 1.0 / d.driver.stiffness
    fixed = d.load.kind == "constant-speed"
    last = len(d.shafts)
    for i, s in enumerate(d.shafts, start=1):
        k, Ip = m * s.torsional_spring, s.polar_inertia
        share = [Ip / m] * m
        share[-1] = Ip / (2 * m)
        share[0] += Ip / (2 * m)  # the massless output yoke's half
        if m == 1:
            share[0] = Ip
        p = prev
        for e in range(m):
            far_load = i == last and e == m - 1
            q = None
            if not (far_load and fixed):
                nodes.append((f"{s.name}.{e + 1}",
                              share[e] + (d.load.inertia if far_load else 0.0), i,
                              s.length * (e + 1) / m))
                q = len(nodes) - 1
            springs.append((p, q, k, i if e == 0 else None, compliance))
            compliance += 1.0 / k
            p = q
        prev = p
    return LumpedTorsion(tuple(nodes), tuple(springs), None if fixed else len(nodes) - 1,
                         0 if d.driver.torque_driven else None,
                         d.driver.damping if d.driver.elastic else 0.0)


def model_chain(model: str, case, segments: int = 1) -> LumpedTorsion:
    """The lumped chain a torsional model named ``model`` builds on ``case``; refuses, in
    one line, a case that is not a driveline and a chain with no degree of freedom."""
    from .driveline_case import Driveline

    if not isinstance(case, Driveline):
        raise InputError(f"model {model} needs a driveline (a file with [[joint]] tables), "
                         f"got {type(case).__name__} {getattr(case, 'name', '')!r}".rstrip())
    chain = lumped_torsion(case, segments)
    if not chain.nodes:
        raise InputError(f"{case.source}: model {model}: the driveline has no torsional degree "
                         "of freedom (a rigid coupling, one element and a constant-speed load): "
                         "give [driver] a stiffness, the load an inertia or more segments")
    return chain


def model_bending(model: str, case, instead: str) -> tuple:
    """The shafts that bend (:attr:`Driveline.bending_shafts`) for the bending model named
    ``model``; refuses, in one line, a driveline where none does (``instead``: the model to
    use there)."""
    held = case.bending_shafts
    if not held:
        raise InputError(f"{case.source}: model {model}: no shaft is held by two crosses "
                         f"(support = \"joints\"): nothing bends; use {instead}")
    return held
