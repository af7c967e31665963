"""``python -m loglo_ros ...`` is the ``loglo-ros`` command."""

import sys

from .cli import main

sys.exit(main())
