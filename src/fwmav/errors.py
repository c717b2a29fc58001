"""Exceptions raised for bad input."""


class ConfigError(ValueError):
    """A vehicle or scenario file (or a value in it) is invalid.

    The message names the file and the offending field; the command line prints it
    without a traceback.
    """
