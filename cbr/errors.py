"""The errors visual-cbr raises to its users: one clear line each, one class per kind.

Catch ``VCBRError`` for all of them; the CLI prints the message and exits with status 2.

>>> try:
...     raise ConfigError("strategy mean-shift: parameter 'scale' must be > 0")
... except VCBRError as exc:
...     print(exc)
strategy mean-shift: parameter 'scale' must be > 0
"""


class VCBRError(Exception):
    """A user-facing error: bad input, bad library, bad configuration. One clear line."""


class InputError(VCBRError):
    """Bad input data: an image, a manifest, a trajectory, an argument."""


class ConfigError(VCBRError):
    """A bad configuration: an unknown key or plugin, a parameter out of range, a model file."""


class StoreError(VCBRError):
    """The representation cache or another file beside a library cannot be used."""


class UnreadableCase(InputError):
    """A case of a memory that cannot be encoded (its image undecodable, gone, refused): the
    memory sets it aside (``CaseMemory.skipped``) and goes on without it."""

    def __init__(self, case_id: str, message: str):
        super().__init__(message)
        self.case_id = case_id
