"""The PCR FMUs in a closed loop with motor, PID and reference FMUs (docs/coupling.md).

wiring (the components and connections, and the Gauss-Seidel order derived
from them), drive_math (the motor, PID and reference maths, shared with the
pythonfmu FMUs of scripts/coupling/fmus/), cosim (the Python masters), ssp (the SSP
file and fmpy's SSP run), ssp_master (an SSP master that reads the file as
the standard says), run (the driver: python -m pcr_studies.coupling.run).
"""
