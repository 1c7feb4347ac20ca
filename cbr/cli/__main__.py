"""``python -m cbr.cli``: the same as the ``vcbr`` command."""

import sys

from cbr.cli import main

sys.exit(main())
