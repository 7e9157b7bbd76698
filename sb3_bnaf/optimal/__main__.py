"""``python -m sb3_bnaf.optimal``: see :func:`sb3_bnaf.optimal.cli.main`."""

from __future__ import annotations

import sys

from sb3_bnaf.optimal.cli import main

if __name__ == "__main__":
    sys.exit(main())
