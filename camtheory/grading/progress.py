"""Progress of a grading run: a bar on a terminal, one line per finished submission elsewhere.

On a terminal the bar (tqdm, on standard error) shows the running count, the
rate and the time left, and the one-line-per-submission summary follows at the
end. Anywhere else (a log file, CI, a pipe) a line is printed as each submission
finishes, with the running count and the elapsed time, so that a run of
hundreds is never silent. ``--quiet`` keeps only the run's last line.
"""

import sys
import time

from camtheory.grading.sanitize import clean_text


def _elapsed(seconds):
    seconds = int(seconds)
    return f"{seconds // 3600}:{seconds % 3600 // 60:02d}:{seconds % 60:02d}" if seconds >= 3600 else \
        f"{seconds // 60}:{seconds % 60:02d}"


def row_line(row):
    """The summary of one row: its score (or ERROR), the submission and the reason, cleaned for a terminal."""
    status = f"{row['score']:g}/{row['max_score']:g}" if row["status"] == "graded" else "ERROR"
    return clean_text(f"{status:>8}  {row['submission']}  {row['reason'][:100]}")


class Progress:
    """Reports each finished submission of a run of `total`.

    Parameters
    ----------
    total : int
    quiet : bool
        Print nothing per submission.
    out, err : file
        Where lines (out) and the bar (err) go; the bar only when `err` is a terminal.
    """

    def __init__(self, total, quiet=False, out=None, err=None):
        self.total = total
        self.quiet = quiet
        self.out = out or sys.stdout
        self.err = err or sys.stderr
        self.done = 0
        self.start = time.monotonic()
        self.bar = None
        if not quiet and total and _is_terminal(self.err):
            try:
                from tqdm import tqdm
            except ImportError:  # tqdm is a dependency of the grading install; without it, lines
                tqdm = None
            if tqdm is not None:
                self.bar = tqdm(total=total, unit="submission", desc="grading", file=self.err, mininterval=0.5,
                                dynamic_ncols=True)

    @property
    def lines_at_the_end(self):
        """Whether the per-submission lines are still to be printed (they were not printed as they came)."""
        return not self.quiet and (self.bar is not None or not self.total)

    def finished(self, row):
        self.done += 1
        if self.quiet:
            return
        if self.bar is not None:
            self.bar.update(1)
            return
        print(f"[{self.done}/{self.total} {_elapsed(time.monotonic() - self.start)}] {row_line(row).lstrip()}",
              file=self.out, flush=True)

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _is_terminal(stream):
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False
