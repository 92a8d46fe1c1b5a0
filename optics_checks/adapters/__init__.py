"""Built-in adapters, reachable by short names on the command line (``--impl reference``).

Adapters are resolved when a run starts, never when :mod:`optics_checks` is imported.
"""

#: Short name -> ``module:attribute`` (a class is instantiated without arguments).
SHORT_NAMES: dict[str, str] = {
    "reference": "optics_checks.adapters.reference:ReferenceAdapter",
    "reference32": "optics_checks.adapters.reference32:Reference32Adapter",
    "mitsuba": "optics_checks.adapters.mitsuba:MitsubaAdapter",
    "povray": "optics_checks.adapters.povray:PovrayAdapter",
    "cycles": "optics_checks.adapters.cycles:CyclesAdapter",
    "luxcore": "optics_checks.adapters.luxcore:LuxCoreAdapter",
    "luxcore-raster-fix": "optics_checks.adapters.luxcore:LuxCoreRasterFixAdapter",
}
