"""``python -m fwmav.cli``: the ``fwmav`` command."""
import sys

from . import main

sys.exit(main())
