"""Rows of the results table, targets and their verdicts, Markdown output.

Every figure that has a reference is stored as the two times measured in the
same run, and the ratio is always ``speedup = reference time / camtheory
time`` (above 1: camtheory is faster). A target is a smallest acceptable
speedup:

* "at least 20 times OpenCV's throughput" is ``speedup >= 20``;
* "no slower than scipy" is ``speedup >= 1``;
* "at most 5 times the copy floor" is ``speedup >= 1/5``;
* "import at most 1.5 times numpy's" is ``speedup >= 1/1.5``.

A missed target is reported with the factor by which camtheory would have to
get faster to meet it, ``min_speedup / speedup``.
"""

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Target:
    """A smallest acceptable speedup and how to say it in the table.

    Parameters
    ----------
    min_speedup : float
        Reference time / camtheory time must be at least this (positive).
    text : str
        The target as the issue states it, e.g. ``">= 20x throughput"``.
    """

    min_speedup: float
    text: str

    def __post_init__(self):
        if not self.min_speedup > 0:
            raise ValueError(f"min_speedup must be positive, got {self.min_speedup!r}")


#: The issue's targets.
VS_OPENCV = Target(20.0, ">= 20x OpenCV's throughput")
VS_COPY = Target(1 / 8, "<= 8x the copy's time")
VS_SCIPY = Target(1 / 2, "<= 2x scipy's time")
VS_NUMPY_IMPORT = Target(1 / 1.5, "<= 1.5x numpy's import")


def speedup(subject_s, reference_s):
    """``reference_s / subject_s``: above 1 when the subject (camtheory) is faster.

    Raises
    ------
    ValueError
        If either time is not positive (a zero time means the clock did not
        resolve the call, and the ratio would mean nothing).
    """
    for name, value in (("subject_s", subject_s), ("reference_s", reference_s)):
        if not value > 0:
            raise ValueError(f"{name} must be a positive time in seconds, got {value!r}")
    return reference_s / subject_s


@dataclass
class Row:
    """One line of the results table.

    Parameters
    ----------
    section : str
        Group of the figure, e.g. ``"projection, perspective"``.
    subject : str
        What camtheory ran, e.g. ``"Camera.project"``.
    subject_s : float or None
        Its time in seconds (None when it could not be measured).
    reference : str
        What it is compared with ("" for a figure without reference).
    reference_s : float or None
        The reference's time in seconds, measured in the same run.
    target : Target or None
        None for a figure that is measured only.
    note : str
        Free text shown in the status column (e.g. a failure or an unmeasured figure).
    extra : dict
        Not shown: ``"fn"`` (the timed camtheory callable) or ``"import"`` (the timed
        statement), for ``--profile``.
    """

    section: str
    subject: str
    subject_s: float | None
    reference: str = ""
    reference_s: float | None = None
    target: Target | None = None
    note: str = ""
    extra: dict = field(default_factory=dict)

    @property
    def speedup(self):
        """float or None: reference time / camtheory time."""
        if self.subject_s is None or self.reference_s is None:
            return None
        return speedup(self.subject_s, self.reference_s)

    @property
    def met(self):
        """bool or None: whether the target is met (None without target or figure)."""
        if self.target is None or self.speedup is None:
            return None
        return self.speedup >= self.target.min_speedup

    @property
    def shortfall(self):
        """float or None: how many times faster camtheory must get to meet the target (1 if met)."""
        if self.met is None:
            return None
        return max(1.0, self.target.min_speedup / self.speedup)

    def status(self):
        """Text of the status column."""
        parts = []
        if self.met is True:
            parts.append("met")
        elif self.met is False:
            parts.append(f"**missed**: needs {self.shortfall:.2f}x faster")
        elif self.target is None and self.subject_s is not None:
            parts.append("measured")
        if self.note:
            parts.append(self.note)
        return "; ".join(parts) if parts else "not measured"


def format_time(seconds):
    """Seconds as a short human string: 812 us, 41.3 ms, 2.41 s, 1 min 32 s."""
    if seconds is None:
        return "n/a"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.0f} us"
    if seconds < 1:
        return f"{seconds * 1e3:.3g} ms"
    if seconds < 60:
        return f"{seconds:.3g} s"
    minutes, rest = divmod(seconds, 60)
    return f"{int(minutes)} min {rest:.0f} s"


def format_ratio(row):
    """Ratio column: the speedup, and for slow-downs the multiple of the reference's time."""
    s = row.speedup
    if s is None:
        return ""
    if s >= 1:
        return f"{s:.3g}x faster"
    return f"{1 / s:.3g}x the time"


def markdown_table(rows):
    """The results as one Markdown table (a string ending in a newline)."""
    head = ["Figure", "camtheory", "Reference", "Ratio", "Target", "Status"]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for row in rows:
        subject = f"{row.subject} {format_time(row.subject_s)}" if row.subject_s is not None else row.subject
        reference = f"{row.reference} {format_time(row.reference_s)}" if row.reference_s is not None else row.reference
        cells = [
            row.section,
            subject,
            reference,
            format_ratio(row),
            row.target.text if row.target else "",
            row.status(),
        ]
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(lines) + "\n"


def machine_lines(info):
    """Markdown bullet lines describing the machine (from benchmarks._timing.machine_info)."""
    def load_text(load):
        return ", ".join(f"{x:.2f}" for x in load) if load else "n/a"

    mem = info.get("memory_gib")
    mem_text = f", {mem:.0f} GiB RAM" if mem else ""
    return [
        f"- Machine: {info['cpu']}, {info['cores']} cores{mem_text}, {info['os']}",
        f"- Load average (1, 5, 15 min) at the start: {load_text(info.get('load_average'))}"
        + (f"; at the end: {load_text(info['load_average_end'])}" if info.get("load_average_end") else ""),
        f"- Python {info['python']}, numpy {info['numpy']}, scipy {info['scipy']}, "
        f"opencv {info['cv2']}; OPENBLAS_NUM_THREADS={info['blas_threads']}",
    ] + ([f"- camtheory from {info['camtheory_source']}"] if info.get("camtheory_source") else [])
