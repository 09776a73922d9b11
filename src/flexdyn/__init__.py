"""flexdyn: dynamics and control of flexible aerospace vehicles.

The public API (everything here is stable; anything else is internal):

Structures
    :class:`ModalModel` -- tabulated bending modes (shapes, slopes, frequencies).
Sensing
    :class:`Blender` -- processing functions that blend gyros or accelerometers
    into rigid-body motion; :func:`gyro_processing`, :func:`processing_functions`,
    :func:`slope_matrix`, :func:`accelerometer_matrix` -- the batched kernels behind it.
Control
    :class:`PitchLoop`, :class:`PitchLoopParameters` -- the launch-vehicle pitch
    autopilot with bending modes; :func:`root_locus`, :func:`loop_margins`,
    :func:`frequency_grid`.
Time domain
    :func:`compare_extraction` -- blended against single and filtered gyros.
Errors
    :class:`FlexdynError` and its kinds :class:`InputError`,
    :class:`SingularLayoutError`, :class:`ConvergenceError`.
"""

from flexdyn._version import __version__
from flexdyn.control.autopilot import PitchLoop, PitchLoopParameters
from flexdyn.control.frequency import frequency_grid, loop_margins
from flexdyn.control.rootlocus import RootLocus, root_locus
from flexdyn.exceptions import ConvergenceError, FlexdynError, InputError, SingularLayoutError
from flexdyn.sensing.blending import Blender
from flexdyn.sensing.processing import (
    ProcessingFunctions,
    accelerometer_matrix,
    gyro_processing,
    processing_functions,
    slope_matrix,
)
from flexdyn.sim.extraction import compare_extraction
from flexdyn.structures.modal import ModalModel

__all__ = [
    "Blender",
    "ConvergenceError",
    "FlexdynError",
    "InputError",
    "ModalModel",
    "PitchLoop",
    "PitchLoopParameters",
    "ProcessingFunctions",
    "RootLocus",
    "SingularLayoutError",
    "__version__",
    "accelerometer_matrix",
    "compare_extraction",
    "frequency_grid",
    "gyro_processing",
    "loop_margins",
    "processing_functions",
    "root_locus",
    "slope_matrix",
]
