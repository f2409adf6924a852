"""User errors the CLI turns into one line and exit status 2."""


class UsageError(ValueError):
    """Bad arguments or input that is not a scene file (those raise tracer.SceneError)."""
