"""flexdyn: dynamics and control of flexible aerospace vehicles.

The public API (everything here is stable; anything else is internal):

Structures
    :class:`ModalModel` -- tabulated bending modes (shapes, slopes, frequencies);
    :class:`Beam`, :class:`BeamModes`, :class:`LumpedMass`, :class:`Spring` -- free-free
    beam finite elements (Euler-Bernoulli, Timoshenko) producing a ModalModel.
Sensing
    :class:`Blender` -- processing functions that blend gyros or accelerometers
    into rigid-body motion; :func:`gyro_processing`, :func:`processing_functions`,
    :func:`slope_matrix`, :func:`accelerometer_matrix` -- the batched kernels behind it;
    :func:`error_coefficients`, :func:`grouped_table`, :func:`monte_carlo`,
    :func:`worst_case`, :func:`slope_bias` -- modal-data errors;
    :func:`place_sensors` -- sensor-location search; :class:`ModalSchedule` -- gains
    scheduled against flight time.
Control
    :class:`PitchLoop`, :class:`PitchLoopParameters` -- the launch-vehicle pitch
    autopilot with bending modes; :func:`batch_stability`, :func:`bending_branches`,
    :func:`sign_cases`; :func:`root_locus`, :func:`loop_margins`, :func:`frequency_grid`.
Time domain
    :func:`compare_extraction` -- blended against single and filtered gyros.
Errors
    :class:`FlexdynError` and its kinds :class:`InputError`,
    :class:`SingularLayoutError`, :class:`ConvergenceError`.
"""

from typing import TYPE_CHECKING

from flexdyn._version import __version__

#: Where each public name lives; it is imported on first use, so that ``import flexdyn``
#: (and the command line's ``--help`` and ``--version``) do not pay for python-control
#: and SciPy's signal module until an analysis needs them.
_WHERE = {
    "Beam": "flexdyn.structures.beam",
    "BeamModes": "flexdyn.structures.beam_modes",
    "Blender": "flexdyn.sensing.blending",
    "ConvergenceError": "flexdyn.exceptions",
    "FlexdynError": "flexdyn.exceptions",
    "InputError": "flexdyn.exceptions",
    "LumpedMass": "flexdyn.structures.beam",
    "ModalModel": "flexdyn.structures.modal",
    "ModalSchedule": "flexdyn.sensing.schedule",
    "PitchLoop": "flexdyn.control.autopilot",
    "PitchLoopParameters": "flexdyn.control.autopilot",
    "ProcessingFunctions": "flexdyn.sensing.processing",
    "RootLocus": "flexdyn.control.rootlocus",
    "SingularLayoutError": "flexdyn.exceptions",
    "SlopeGroup": "flexdyn.sensing.modal_errors",
    "Spring": "flexdyn.structures.beam",
    "accelerometer_matrix": "flexdyn.sensing.processing",
    "batch_stability": "flexdyn.control.bending_stability",
    "bending_branches": "flexdyn.control.bending_stability",
    "compare_extraction": "flexdyn.sim.extraction",
    "error_coefficients": "flexdyn.sensing.modal_errors",
    "frequency_grid": "flexdyn.control.frequency",
    "grouped_table": "flexdyn.sensing.modal_errors",
    "gyro_processing": "flexdyn.sensing.processing",
    "loop_margins": "flexdyn.control.frequency",
    "monte_carlo": "flexdyn.sensing.error_bounds",
    "place_sensors": "flexdyn.sensing.placement",
    "processing_functions": "flexdyn.sensing.processing",
    "root_locus": "flexdyn.control.rootlocus",
    "sign_cases": "flexdyn.control.bending_stability",
    "slope_bias": "flexdyn.sensing.error_bounds",
    "slope_matrix": "flexdyn.sensing.processing",
    "worst_case": "flexdyn.sensing.error_bounds",
}

if TYPE_CHECKING:  # the names as type checkers and IDEs see them
    from flexdyn.control.autopilot import PitchLoop, PitchLoopParameters
    from flexdyn.control.bending_stability import batch_stability, bending_branches, sign_cases
    from flexdyn.control.frequency import frequency_grid, loop_margins
    from flexdyn.control.rootlocus import RootLocus, root_locus
    from flexdyn.exceptions import ConvergenceError, FlexdynError, InputError, SingularLayoutError
    from flexdyn.sensing.blending import Blender
    from flexdyn.sensing.error_bounds import monte_carlo, slope_bias, worst_case
    from flexdyn.sensing.modal_errors import SlopeGroup, error_coefficients, grouped_table
    from flexdyn.sensing.placement import place_sensors
    from flexdyn.sensing.processing import (
        ProcessingFunctions,
        accelerometer_matrix,
        gyro_processing,
        processing_functions,
        slope_matrix,
    )
    from flexdyn.sensing.schedule import ModalSchedule
    from flexdyn.sim.extraction import compare_extraction
    from flexdyn.structures.beam import Beam, LumpedMass, Spring
    from flexdyn.structures.beam_modes import BeamModes
    from flexdyn.structures.modal import ModalModel


def __getattr__(name: str) -> object:
    if name in _WHERE:
        import importlib

        value = getattr(importlib.import_module(_WHERE[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'flexdyn' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)


__all__ = [
    "Beam",
    "BeamModes",
    "Blender",
    "ConvergenceError",
    "FlexdynError",
    "InputError",
    "LumpedMass",
    "ModalModel",
    "ModalSchedule",
    "PitchLoop",
    "PitchLoopParameters",
    "ProcessingFunctions",
    "RootLocus",
    "SingularLayoutError",
    "SlopeGroup",
    "Spring",
    "__version__",
    "accelerometer_matrix",
    "batch_stability",
    "bending_branches",
    "compare_extraction",
    "error_coefficients",
    "frequency_grid",
    "grouped_table",
    "gyro_processing",
    "loop_margins",
    "monte_carlo",
    "place_sensors",
    "processing_functions",
    "root_locus",
    "sign_cases",
    "slope_bias",
    "slope_matrix",
    "worst_case",
]
