"""The ARK 2024 paper's studies (and the poster's rigid comparison) through the PCR FMUs.

Modules: geometry (model.md layout, rigid closed form), fmu (fmpy drivers),
cli (rod centre lines from `pcr`), draw, output, and one module per study:
trajectories, stiffness, rotation, workspace, rigid, pybullet (the poster's
rigid PKM in PyBullet, from `pcr urdf`). Entry point:
scripts/run_studies.py.
"""

STUDIES = ("trajectories", "stiffness", "rotation", "workspace", "rigid", "pybullet")
