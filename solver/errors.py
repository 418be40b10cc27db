"""The two errors a user of the solver can meet."""


class ConfigError(ValueError):
    """A configuration (or case file) that is refused before any work.

    The message is one line and names the offending field."""


class SimulationError(RuntimeError):
    """A run that went unstable: says when, where, what happened and what to change.

    Attributes: ``t`` (time), ``step``, ``particle`` (index), ``x`` (position),
    ``layer`` (body name), ``cause`` (short tag)."""

    def __init__(self, message, *, t, step, particle, x, layer, cause):
        super().__init__(message)
        self.t, self.step, self.particle = t, step, particle
        self.x, self.layer, self.cause = x, layer, cause
