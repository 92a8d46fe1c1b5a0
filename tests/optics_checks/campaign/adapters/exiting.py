"""Calls sys.exit from fresnel, as a script-turned-module might."""

import sys

from optics_checks.adapters.reference import ReferenceAdapter


class Adapter(ReferenceAdapter):
    name = "exiting"

    def fresnel(self, cos_i, eta):
        sys.exit(3)
