"""How the motion is seen: sensor blending, modal-data errors, sensor placement."""
