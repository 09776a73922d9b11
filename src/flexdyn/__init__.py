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

from flexdyn._version import __version__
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
