"""``python -m app.cli`` = the ``emd-lab`` command."""

import sys

from app.cli.main import main

sys.exit(main())
