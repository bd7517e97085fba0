"""The one exception class a user's mistake raises."""


class SiftqualError(Exception):
    """A bad input file, option or configuration.

    The CLI prints ``siftqual: error: <message>`` on one line and exits with
    status 2; it never shows a traceback for this class.
    """
