"""User-facing errors of bladegen."""


class CaseError(ValueError):
    """A problem with a case file; the message names the file, the key, the value and the fix.

    The command line prints the message as-is, without a traceback.
    """
