"""The ARK 2024 paper's studies (and the poster's rigid comparison) through the PCR FMUs.

Modules: fmi (the one FMU wrapper, FMI 2.0 and 3.0, by the model
description's names), fmu (PcrForward / PcrInverse: solves and input
tables), geometry (model.md layout, rigid closed form; the default
parameters from `pcr params --json`), reference (the paths of
reference_paths.json), cli (rod centre lines from `pcr`), draw, output, and
one module per study: trajectories, stiffness, rotation, workspace, rigid,
pybullet (the poster's rigid PKM in PyBullet, from `pcr urdf`), wrench
(wrench sensing along the helix with PcrWrench); design,
design_space, design_table, design_plots and cluster (the design sweep on
Dask); coupling (the FMUs in a closed loop). Entry point: python -m
pcr_studies (scripts/run_studies.py).
"""

STUDIES = ("trajectories", "stiffness", "rotation", "workspace", "rigid", "pybullet", "wrench")
