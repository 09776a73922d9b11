"""How the vehicle is acted on: autopilots, feedback laws, filters."""
