"""MuJoCo plants written by the project (MJCF with stated contact settings). A plant
steps the physics and exposes ground truth to sensors and judges, never to controllers."""
