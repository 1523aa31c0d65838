#!/usr/bin/env python3
"""Run the paper's studies through the PCR FMUs: `python -m pcr_studies` (see its --help).

Usage: "$(scripts/venv.sh)" scripts/run_studies.py [STUDY ...] [--fast] [--out DIR] ...
"""

import sys

from pcr_studies.__main__ import main

if __name__ == "__main__":
    sys.exit(main())
