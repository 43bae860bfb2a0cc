"""Lumped-parameter linear models: elements -> M, C, K -> state space -> modes, G(iw), responses.

The toolkit of the workbook (it knows nothing of engines, drivelines or vehicles):

==========================  =============================================================
:mod:`.elements`            :class:`Dof`, :class:`Spring`, :class:`Damper`, :class:`Coupling`,
                            :class:`Shaft` (distributed inertia), :class:`GearMesh` (rigid)
:mod:`.model`               :class:`LumpedModel` (M, C, K of Eq. (1), A, B of Eq. (5)-(6),
                            named states, :class:`EigenSolution`, :class:`Modes`)
:mod:`.reduction`           meshes and massless nodes eliminated (``x = T q + D F``),
                            :func:`zero_pole_count` (rigid-body poles)
:mod:`.damping`             :class:`ModalDamping`, :class:`RayleighDamping` (from ratios)
:mod:`.outputs`             :class:`Output`: element forces (shaft torque, mesh force,
                            tyre force), accelerations
:mod:`.frequency_response`  :class:`FrequencyResponse` (``G(iw)``, modal with deflation,
                            guarded), :func:`direct_response`
:mod:`.loading`             :class:`Loading`: sampled forces on named DOFs
:mod:`.responses`           :func:`forced_response` (Eq. (7)), :class:`ForcedResponse`,
                            :func:`periodic_steady_state`, :func:`simulate`,
                            :func:`simulate_rk4` (fixed-step RK4), :func:`free_response`
:mod:`.harmonic`            :func:`line_response` (harmonic balance, exact periodic steady
                            state), :class:`RandomResponse` (``G S_uu G^H``)
:mod:`.energy`              :func:`rigid_motion`, :func:`mode_energy`, :class:`ModeEnergy`
:mod:`.reference`           :func:`reference_response` (mpmath), :func:`relative_error`
==========================  =============================================================

``from ridelib.lumped import LumpedModel, Dof, ...`` imports from here; the submodules import
their siblings directly, never this package.
"""

from __future__ import annotations

from .damping import ModalDamping, RayleighDamping, undamped_modes
from .elements import KINDS, Coupling, Damper, Dof, GearMesh, ResolvedElement, Shaft, Spring
from .energy import ModeEnergy, mode_energy, rigid_motion
from .frequency_response import FrequencyResponse, direct_response
from .harmonic import LineResponse, RandomResponse, line_response
from .loading import Loading
from .model import STATE_KINDS, EigenSolution, LumpedModel, Modes
from .outputs import MOTION_KINDS, Output
from .reduction import Reduction, zero_pole_count
from .reference import reference_response, relative_error
from .responses import (
    ForcedResponse,
    forced_response,
    free_response,
    periodic_steady_state,
    rk4_recurrence,
    rk4_substeps,
    simulate,
    simulate_rk4,
)

__all__ = [
    "KINDS", "STATE_KINDS", "MOTION_KINDS",
    "Coupling", "Damper", "Dof", "GearMesh", "ResolvedElement", "Shaft", "Spring",
    "ModalDamping", "RayleighDamping", "undamped_modes", "Output", "Reduction",
    "zero_pole_count",
    "EigenSolution", "LumpedModel", "Modes",
    "FrequencyResponse", "direct_response",
    "Loading", "ForcedResponse", "forced_response", "free_response", "periodic_steady_state",
    "simulate", "simulate_rk4", "rk4_recurrence", "rk4_substeps",
    "LineResponse", "RandomResponse", "line_response",
    "ModeEnergy", "mode_energy", "rigid_motion",
    "reference_response", "relative_error",
]
