"""``python -m colav_explain`` runs the command-line interface."""

import sys

from colav_explain.cli import main

sys.exit(main())
