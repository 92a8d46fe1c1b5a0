"""Calls sys.exit as soon as it is imported, as a script turned module might."""

import sys

from optics_checks.adapters.reference import ReferenceAdapter

sys.exit(3)


class Adapter(ReferenceAdapter):  # never reached
    name = "exiting"
