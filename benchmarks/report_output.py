"""The benchmarks' one way of giving their report: printed, and written only where
``--report`` names a file (a tracked report keeps its history unless asked)."""

from pathlib import Path


def emit_report(lines, path=None):
    """Print the report ``lines`` (joined, one per line); write them to ``path`` if given."""
    text = "\n".join(lines) + "\n"
    print(text)
    if path:
        Path(path).write_text(text)
    return text


def add_report_option(parser):
    """The ``--report FILE`` option of :func:`emit_report`."""
    parser.add_argument("--report", default=None,
                        help="also write the report to this Markdown file (default: print "
                             "only)")
