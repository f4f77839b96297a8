"""One submission's feedback, rendered for where the student is: terminal text, HTML in Jupyter, Markdown files.

All three renderings show the same content, built from the report row:
per task its points and status, per check group what passed, and for a
failed group the first failing case (the call, what was expected, what
came back, why), the simplest input that still fails, and the
misconception the answers point to, with the book section that explains it.
A task that is not written yet takes one line. Status is always written in
words (PASS, PARTIAL, FAIL ...), never shown by colour alone.

What a student may see of the hidden tests is the instructor's choice
(``show_hidden_cases`` in course.toml, default false). Without it the
feedback never shows a hidden case's inputs or values, nor anything the
student's own code said while it ran on one (its exception messages, its
printed output): a failed hidden check is named by its group and its note
("gimbal lock"), with why it failed in the grader's own fixed words, and the
misconception and book section stay. The public checks of a release are
shown in full. The report row itself (``task.feedback``, the JSON report)
keeps everything, for the instructor.

Student text (file names, exception messages, printed output) is escaped for
where it lands: HTML-escaped in HTML; in Markdown, escaped outside code and
put inside fences longer than any run of backticks it holds, so it can close
no fence, open no heading and carry no raw HTML.
"""

import html
import re

from camtheory.grading.verify import STATUSES

_MARK = {"passed": "PASS", "partial": "PARTIAL", "not_implemented": "TODO", "missing": "MISSING",
         "flagged": "FLAGGED", "timeout": "TIMEOUT"}
#: Task statuses whose summary says all there is (no check group to show).
_ONE_LINE = ("flagged", "missing", "crashed", "not_run", "not_implemented")
#: Why a hidden case failed, in the grader's fixed words (nothing the case or the student's code wrote).
_FIXED_REASONS = ("it should raise ValueError for this input", "the expected outcome here is an error",
                  "it did not finish within the time limit",
                  "the result is right, but it should also warn (warnings.warn)",
                  "these input checks count once the function also gets valid input right (no other check group "
                  "passed)")


def _name(row):
    return str(row.get("submission", "")).replace("\\", "/").rsplit("/", 1)[-1]


def _points(x):
    return f"{x:g}" if isinstance(x, (int, float)) else str(x)


def _public(row):
    return row.get("mode") == "public"


#: How the grader's reason begins when the naming decided no exercise (its advice is for the instructor).
UNKNOWN_EXERCISE = "cannot tell which exercise this is"


def headline(row, student=False):
    """The first line: the notebook, its exercise and its score, or why it could not be graded.

    For a student (`student`), the reason that asks the instructor to pass
    ``--exercise`` says instead what happened and what the student may do.
    """
    if row["status"] != "graded":
        reason = row["reason"]
        if student and reason.startswith(UNKNOWN_EXERCISE):
            reason = ("the grader could not tell which exercise this notebook is, as it was handed in; your "
                      "instructor sees it in the report (hand it in under the exercise's name next time)")
        return f"{_name(row)}: could not be graded: {reason}"
    what = "public checks" if _public(row) else "points"
    return f"{_name(row)} ({row['exercise']}): {_points(row['score'])} of {_points(row['max_score'])} {what}"


def _notes(row):
    out = []
    if _public(row):
        out.append("These are the public checks of the examples. The hidden checks (random inputs and edge cases) "
                   "run when your instructor grades the notebook.")
    for flag in row.get("flags", []):
        out.append(f"flag: {flag}")
    for err in row.get("notebook_errors", []):
        if err["type"] == "NotImplementedError":
            continue  # an example cell calling a stub: the task lines say it already
        where = err.get("where") or f"cell {err['cell']}"
        message = f": {err['message'][:200]}" if err.get("message") else ""
        why = " (a check of an example cell failed)" if err["type"] == "AssertionError" else ""
        out.append(f"{where} raised {err['type']}{message}{why}")
    return out


class _View:
    """What one rendering may show of a row: everything, or nothing of the hidden cases."""

    def __init__(self, row, show_hidden):
        self.row = row
        self.show = bool(show_hidden) or _public(row)
        self.tasks = {t["task"] for t in row.get("tasks", [])}

    def hidden(self, detail):
        # A case the row does not mark public is treated as hidden.
        return not self.show and detail is not None and detail.get("hidden") is not False

    def case_lines(self, detail, label):
        if not detail.get("call"):  # a rule about the whole group, not one case
            return [detail.get("reason", "")]
        if self.hidden(detail):
            lines = [f"{label}: a hidden check" + (f"  [{detail['note']}]" if detail.get("note") else "")]
            return lines + [f"  why:      {_fixed_reason(detail)}"]
        lines = [f"{label}: {detail['call']}" + (f"  [{detail['note']}]" if detail.get("note") else "")]
        if detail.get("expected"):
            lines.append(f"  expected: {detail['expected']}")
        if detail.get("got"):
            lines.append(f"  got:      {detail['got']}")
        if detail.get("reason"):
            lines.append(f"  why:      {detail['reason']}")
        return lines

    def group_details(self, g):
        """Lines of explanation for a failed group: the misconception, the simplest failing case, the failure."""
        lines = []
        m = g.get("misconception")
        if m:
            lines.append(f"likely misconception: {m['name']}. {m['explain']}")
            lines.append(f"  read: {m['section']}" + (f" ({m['url']})" if m.get("url") else ""))
        simplest = g.get("simplest")
        if simplest and not self.hidden(simplest):
            lines += self.case_lines(simplest, "simplest failing case")
        if g.get("failure"):
            label = "found by" if simplest and not self.hidden(simplest) else "failing case"
            lines += self.case_lines(g["failure"], label)
        return lines

    def summary(self, t):
        """The task's summary line, without anything of a hidden case when those are not shown."""
        if self.show or t["status"] in ("passed", "partial", "flagged", "missing", "crashed", "not_run"):
            return t["summary"]
        name = t["task"]
        if t["status"] == "not_implemented":
            stubs = {(g.get("failure") or {}).get("stub") for g in t["groups"]} - {None, name}
            stub = next((s for s in sorted(stubs) if s in self.tasks), None)  # a task's name, never the child's text
            if stub:
                return f"{name} calls {stub}, which is not implemented yet (it raises NotImplementedError)"
            return f"{name} is not implemented yet: it raises NotImplementedError"
        if t["status"] == "timeout":
            return f"{name}: it did not finish within the time limit"
        return f"{name}: {STATUSES[t['status']]} on a hidden check"

    def todo(self, t):
        """The one line of a task not written yet: what raises NotImplementedError."""
        summary = self.summary(t)
        m = re.match(rf"{re.escape(t['task'])} calls (\w+), which is not implemented yet", summary)
        return f"not written yet: it calls {m.group(1)}, which is not written yet" if m else "not written yet"

    def output(self):
        """What the notebook printed, if this rendering may show it (it may echo a hidden case's inputs)."""
        head = (self.row.get("output") or {}).get("stdout_head")
        return head if head and self.show else None


def _fixed_reason(detail):
    reason = detail.get("reason") or ""
    if reason in _FIXED_REASONS:
        return reason
    if reason.startswith("it raised ") or detail.get("got", "").startswith(("SystemExit", "NotImplementedError")):
        return "it raised an exception"
    return "the result is not the expected one"


def group_details(g):
    """Lines of explanation for a failed group, everything shown (the report's and the instructor's view)."""
    return _View({}, True).group_details(g)


def task_text(t):
    """Feedback of one task as lines of text, everything shown: the row's ``feedback``, for the instructor."""
    lines = [t["summary"]]
    if t["status"] in ("passed", "flagged", "missing", "crashed", "not_run"):
        return "\n".join(lines)
    for g in t["groups"]:
        if not g["passed"]:
            lines.append(f"{g['name']}: {g['cases_passed']} of {g['cases_total']} checks passed")
            lines += [f"  {line}" for line in group_details(g)]
    return "\n".join(lines)


def _one_line(t):
    return t["status"] in _ONE_LINE or not any(g["cases_total"] for g in t["groups"])


def text(row, details=True, show_hidden=False):
    """Plain text, as ``camtheory check`` prints it."""
    view = _View(row, show_hidden)
    lines = [headline(row, student=True)]
    if row["status"] != "graded":
        return "\n".join(lines)
    lines += [f"  note: {n}" for n in _notes(row)]
    for t in row["tasks"]:
        mark = _MARK.get(t["status"], "FAIL")
        head = (f"  [{mark:>7}] {t['task']}: {_points(t['points'])}/{_points(t['max_points'])} "
                f"({STATUSES[t['status']]})")
        if t["status"] == "not_implemented":  # one line for a task not written yet
            lines.append(f"  [{mark:>7}] {t['task']}: {_points(t['points'])}/{_points(t['max_points'])}, "
                         f"{view.todo(t)}")
            continue
        lines.append(head)
        if not details or t["status"] == "passed":
            continue
        if _one_line(t):
            lines.append(f"            {view.summary(t)}")
            continue
        for g in t["groups"]:
            ok = "ok  " if g["passed"] else "FAIL"
            lines.append(f"            {ok} {g['name']}: {_points(g['points'])}/{_points(g['max_points'])} "
                         f"({g['cases_passed']} of {g['cases_total']} checks)")
            if not g["passed"]:
                lines += [f"                 {line}" for line in view.group_details(g)]
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------
# Markdown: student text escaped, fences it cannot close
# ---------------------------------------------------------------------------------------------

_MD_SPECIAL = re.compile(r"([\\`*_\[\]#!|~<>&])")
_MD_LINE_START = re.compile(r"^(\s*)(\d*)([-+=.)])")


def md_text(text):
    """`text` as literal Markdown inline text, on one line.

    Every character that could start emphasis, code, a link, a heading, a
    table cell or raw HTML is escaped (``<`` and ``&`` as entities), and so is
    what would make the line a list item or a heading underline.
    """
    text = str(text).replace("\r", " ").replace("\n", " ")
    text = _MD_SPECIAL.sub(lambda m: {"<": "&lt;", ">": "&gt;", "&": "&amp;"}.get(m.group(1), "\\" + m.group(1)),
                           text)
    return _MD_LINE_START.sub(lambda m: f"{m.group(1)}{m.group(2)}\\{m.group(3)}", text)


def md_fence(lines, info="text", indent=""):
    """A fenced code block of `lines` whose fence is longer than any run of backticks in them."""
    longest = max((len(run) for ln in lines for run in re.findall(r"`+", ln)), default=0)
    fence = "`" * max(3, longest + 1)
    return [f"{indent}{fence}{info}", *[f"{indent}{ln}" for ln in lines], f"{indent}{fence}"]


def markdown(row, show_hidden=False):
    """Markdown, as written to a feedback file."""
    view = _View(row, show_hidden)
    out = [f"# {md_text(headline(row, student=True))}", ""]
    if row["status"] != "graded":
        return "\n".join(out) + "\n"
    notes = _notes(row)
    out += [f"- {md_text(n)}" for n in notes] + ([""] if notes else [])
    out += ["| task | points | result |", "|---|---|---|"]
    for t in row["tasks"]:
        out.append(f"| `{t['task']}` | {_points(t['points'])} / {_points(t['max_points'])} | "
                   f"{_MARK.get(t['status'], 'FAIL')}: {STATUSES[t['status']]} |")
    for t in row["tasks"]:
        if t["status"] == "passed":
            continue
        out += ["", f"## `{t['task']}`: {_points(t['points'])} of {_points(t['max_points'])}", "",
                md_text(view.summary(t)), ""]
        if _one_line(t):
            continue
        for g in t["groups"]:
            ok = "passed" if g["passed"] else "failed"
            out.append(f"- **{md_text(g['name'])}** ({_points(g['points'])} of {_points(g['max_points'])}): {ok}, "
                       f"{g['cases_passed']} of {g['cases_total']} checks")
            if not g["passed"]:
                detail = view.group_details(g)
                if detail:
                    out += [""] + md_fence(detail, indent="  ")
    head = view.output()
    if head:
        out += ["", "## What the notebook printed (first 4 KiB)", ""] + md_fence(head.rstrip("\n").split("\n"))
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------------------------------------
# HTML: Jupyter (JupyterLab, Notebook, VS Code) and feedback files
# ---------------------------------------------------------------------------------------------

_INK = "color:inherit;background:transparent"
_BOX = "color:#111;background:#fff;padding:0.25em 0.5em;border:1px solid #767676"
# Every cell aligned and padded here: JupyterLab's and VS Code's output CSS right-align table cells.
_CELL = "text-align:left;vertical-align:top;padding:0.2em 0.6em 0.2em 0"
_PRE = (f"white-space:pre;overflow-x:auto;max-width:100%;margin:0.2em 0;text-align:left;font-family:monospace;"
        f"font-size:0.95em;line-height:1.35;{_INK}")


def _e(s):
    return html.escape(str(s), quote=True)


def _td(content, colspan=None):
    span = f' colspan="{colspan}"' if colspan else ""
    return f'<td style="{_CELL}"{span}>{content}</td>'


def to_html(row, show_hidden=False):
    """HTML fragment, as ``check()`` shows it in Jupyter and feedback files hold it."""
    view = _View(row, show_hidden)
    # Its own colours, so it reads the same on a light page, a dark theme and a feedback file (4.5:1 or more).
    parts = [f'<div class="camtheory-feedback" style="{_BOX};text-align:left">'
             f'<p><strong>{_e(headline(row, student=True))}</strong></p>']
    if row["status"] != "graded":
        return "".join(parts) + "</div>"
    notes = _notes(row)
    if notes:
        parts.append("<ul>" + "".join(f"<li>{_e(n)}</li>" for n in notes) + "</ul>")
    for t in row["tasks"]:
        mark = _MARK.get(t["status"], "FAIL")
        caption = (f"<code style=\"{_INK}\">{_e(t['task'])}</code>: {_points(t['points'])} of "
                   f"{_points(t['max_points'])} {'checks' if _public(row) else 'points'}, {mark} "
                   f"({_e(STATUSES[t['status']])})")
        if t["status"] == "not_implemented":  # one line for a task not written yet
            todo = (f"<code style=\"{_INK}\">{_e(t['task'])}</code>: {_points(t['points'])} of "
                    f"{_points(t['max_points'])} {'checks' if _public(row) else 'points'}, {mark}: {_e(view.todo(t))}")
            parts.append(f'<p style="margin:0.4em 0">{todo}</p>')
            continue
        parts.append('<table style="border-collapse:collapse;margin:0.4em 0">')
        parts.append(f'<caption style="text-align:left;white-space:nowrap;color:inherit">{caption}</caption>')
        parts.append("<thead><tr>" + "".join(f'<th scope="col" style="{_CELL}">{h}</th>'
                                             for h in ("check group", "points", "result")) + "</tr></thead><tbody>")
        details = []
        if _one_line(t):
            parts.append(f"<tr>{_td(_e(view.summary(t)), 3)}</tr>")
        else:
            for g in t["groups"]:
                result = "passed" if g["passed"] else "FAILED"
                score = f"{_points(g['points'])} / {_points(g['max_points'])}"
                checks = f"{result}, {g['cases_passed']} of {g['cases_total']} checks"
                parts.append(f"<tr>{_td(_e(g['name']))}{_td(score)}{_td(checks)}</tr>")
                if not g["passed"]:
                    details.append(_details_html(g, view))
        parts.append("</tbody></table>")
        # Below the table, not in it: a long call scrolls in its own box and never widens the table's columns.
        parts += details
    head = view.output()
    if head:
        parts.append(f"<details><summary>What the notebook printed (first 4 KiB)</summary>"
                     f'<pre style="{_PRE}">{_e(head)}</pre></details>')
    parts.append("</div>")
    return "".join(parts)


def _details_html(g, view):
    """A failed group's explanation: the misconception as prose (it wraps), then the cases in monospace (they don't)."""
    lines = view.group_details(g)
    m = g.get("misconception")
    body = ""
    if m:
        lines = lines[2:]  # the misconception's two lines, written here as a paragraph
        read = (f'<a style="color:#0645ad" href="{_e(m["url"])}">{_e(m["section"])}</a>' if m.get("url")
                else _e(m["section"]))
        body += (f'<p style="margin:0.2em 0;white-space:normal">likely misconception: <strong>{_e(m["name"])}'
                 f'</strong>. {_e(m["explain"])} Read: {read}.</p>')
    if lines:
        body += f'<pre style="{_PRE}">{_e(chr(10).join(lines))}</pre>'
    return (f'<div style="margin:0 0 0.6em 1em;max-width:100%;text-align:left">'
            f'<p style="margin:0.2em 0">{_e(g["name"])}: FAILED</p>{body}</div>')


def html_page(row, show_hidden=False):
    """A whole HTML page (a feedback file)."""
    title = _e(headline(row, student=True))
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{title}</title>'
            f'<meta name="viewport" content="width=device-width, initial-scale=1"></head>'
            f'<body style="font-family:sans-serif;max-width:60em;margin:1em auto;padding:0 1em;color:#111;'
            f'background:#fff">{to_html(row, show_hidden)}</body></html>\n')


class Feedback:
    """What ``check()`` returns: shown as HTML in Jupyter and as text elsewhere; ``.row`` is the report row.

    `show_hidden` is the course's ``show_hidden_cases``: whether a hidden
    case's inputs and values may be shown.
    """

    def __init__(self, row, show_hidden=False):
        self.row = row
        self.show_hidden = show_hidden

    @property
    def score(self):
        return self.row["score"]

    def __str__(self):
        return text(self.row, show_hidden=self.show_hidden)

    def __repr__(self):
        return text(self.row, show_hidden=self.show_hidden)

    def _repr_html_(self):
        return to_html(self.row, self.show_hidden)

    def _repr_markdown_(self):
        return markdown(self.row, self.show_hidden)
