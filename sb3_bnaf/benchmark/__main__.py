"""``python -m sb3_bnaf.benchmark``."""

from sb3_bnaf.benchmark.cli import main

main()
