"""Data files for mazelab: maze YAMLs, the robot URDF and parameters, surface materials."""
