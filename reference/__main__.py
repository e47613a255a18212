"""`python -m reference` is the `lhref` command."""

import sys

from reference.cli import main

sys.exit(main())
