"""One submission's feedback, rendered for where the student is: terminal text, HTML in Jupyter, Markdown files.

All three renderings show the same content, built from the report row:
per task its points and status, per check group what passed, and for a
failed group the first failing case (the call, what was expected, what
came back, why), the simplest input that still fails, and the
misconception the answers point to, with the book section that explains it.
Status is always written in words (PASS, PARTIAL, FAIL ...), never shown by
colour alone.
"""

import html

from camtheory.grading.verify import STATUSES

_MARK = {"passed": "PASS", "partial": "PARTIAL", "not_implemented": "TODO", "missing": "MISSING",
         "flagged": "FLAGGED", "timeout": "TIMEOUT"}


def _name(row):
    return str(row.get("submission", "")).replace("\\", "/").rsplit("/", 1)[-1]


def _points(x):
    return f"{x:g}" if isinstance(x, (int, float)) else str(x)


def headline(row):
    if row["status"] != "graded":
        return f"{_name(row)}: could not be graded: {row['reason']}"
    what = "public checks" if row.get("mode") == "public" else "points"
    return f"{_name(row)} ({row['exercise']}): {_points(row['score'])} of {_points(row['max_score'])} {what}"


def _notes(row):
    out = []
    if row.get("mode") == "public":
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


def _case_lines(detail, label):
    if not detail.get("call"):  # a rule about the whole group, not one case
        return [detail.get("reason", "")]
    lines = [f"{label}: {detail['call']}" + (f"  [{detail['note']}]" if detail.get("note") else "")]
    if detail.get("expected"):
        lines.append(f"  expected: {detail['expected']}")
    if detail.get("got"):
        lines.append(f"  got:      {detail['got']}")
    if detail.get("reason"):
        lines.append(f"  why:      {detail['reason']}")
    return lines


def group_details(g):
    """Lines of explanation for a failed group (shared by the three renderings).

    The misconception first (what the answers point to), then the simplest
    input that still fails, then the random case that found the failure.
    """
    lines = []
    m = g.get("misconception")
    if m:
        lines.append(f"likely misconception: {m['name']}. {m['explain']}")
        lines.append(f"  read: {m['section']}" + (f" ({m['url']})" if m.get("url") else ""))
    if g.get("simplest"):
        lines += _case_lines(g["simplest"], "simplest failing case")
    if g.get("failure"):
        label = "found by" if g.get("simplest") else "failing case"
        lines += _case_lines(g["failure"], label)
    return lines


def task_text(t):
    """Feedback of one task as lines of text: its summary, then each failed group's explanation."""
    lines = [t["summary"]]
    if t["status"] in ("passed", "flagged", "missing", "crashed", "not_run"):
        return "\n".join(lines)
    for g in t["groups"]:
        if not g["passed"]:
            lines.append(f"{g['name']}: {g['cases_passed']} of {g['cases_total']} checks passed")
            lines += [f"  {line}" for line in group_details(g)]
    return "\n".join(lines)


def text(row, details=True):
    """Plain text, as ``camtheory check`` prints it."""
    lines = [headline(row)]
    if row["status"] != "graded":
        return "\n".join(lines)
    lines += [f"  note: {n}" for n in _notes(row)]
    for t in row["tasks"]:
        mark = _MARK.get(t["status"], "FAIL")
        lines.append(f"  [{mark:>7}] {t['task']}: {_points(t['points'])}/{_points(t['max_points'])} "
                     f"({STATUSES[t['status']]})")
        if not details or t["status"] == "passed":
            continue
        if t["status"] in ("flagged", "missing", "crashed", "not_run") or not any(g["cases_total"] for g in t["groups"]):
            lines.append(f"            {t['summary']}")
            continue
        for g in t["groups"]:
            ok = "ok  " if g["passed"] else "FAIL"
            lines.append(f"            {ok} {g['name']}: {_points(g['points'])}/{_points(g['max_points'])} "
                         f"({g['cases_passed']} of {g['cases_total']} checks)")
            if not g["passed"]:
                lines += [f"                 {line}" for line in group_details(g)]
    return "\n".join(lines)


def markdown(row):
    """Markdown, as written to a feedback file."""
    out = [f"# {headline(row)}", ""]
    if row["status"] != "graded":
        return "\n".join(out) + "\n"
    for n in _notes(row):
        out.append(f"- {n}")
    if _notes(row):
        out.append("")
    out += ["| task | points | result |", "|---|---|---|"]
    for t in row["tasks"]:
        out.append(f"| `{t['task']}` | {_points(t['points'])} / {_points(t['max_points'])} | "
                   f"{_MARK.get(t['status'], 'FAIL')}: {STATUSES[t['status']]} |")
    for t in row["tasks"]:
        if t["status"] == "passed":
            continue
        out += ["", f"## `{t['task']}`: {_points(t['points'])} of {_points(t['max_points'])}", "", t["summary"], ""]
        for g in t["groups"]:
            ok = "passed" if g["passed"] else "failed"
            out.append(f"- **{g['name']}** ({_points(g['points'])} of {_points(g['max_points'])}): {ok}, "
                       f"{g['cases_passed']} of {g['cases_total']} checks")
            if not g["passed"]:
                detail = group_details(g)
                if detail:
                    out.append("")
                    out.append("  ```text")
                    out += [f"  {line}" for line in detail]
                    out.append("  ```")
    out += _output_md(row)
    return "\n".join(out) + "\n"


def _output_md(row):
    head = (row.get("output") or {}).get("stdout_head")
    if not head:
        return []
    fence = "````" if "```" in head else "```"
    return ["", "## What the notebook printed (first 4 KiB)", "", f"{fence}text", head.rstrip("\n"), fence]


_INK = "color:inherit;background:transparent"
_BOX = "color:#111;background:#fff;padding:0.25em 0.5em;border:1px solid #767676"


def _e(s):
    return html.escape(str(s), quote=True)


def to_html(row):
    """HTML fragment, as ``check()`` shows it in Jupyter and feedback files hold it."""
    # Its own colours, so it reads the same on a light page, a dark theme and a feedback file (4.5:1 or more).
    parts = [f'<div class="camtheory-feedback" style="{_BOX}"><p><strong>{_e(headline(row))}</strong></p>']
    if row["status"] != "graded":
        return "".join(parts) + "</div>"
    notes = _notes(row)
    if notes:
        parts.append("<ul>" + "".join(f"<li>{_e(n)}</li>" for n in notes) + "</ul>")
    for t in row["tasks"]:
        mark = _MARK.get(t["status"], "FAIL")
        parts.append('<table style="border-collapse:collapse;margin:0.4em 0;text-align:left">')
        parts.append(f"<caption style=\"text-align:left;color:inherit\"><code style=\"{_INK}\">{_e(t['task'])}</code>: "
                     f"{_points(t['points'])} of {_points(t['max_points'])} points, {mark} "
                     f"({_e(STATUSES[t['status']])})</caption>")
        parts.append('<thead><tr><th scope="col">check group</th><th scope="col">points</th>'
                     '<th scope="col">result</th></tr></thead><tbody>')
        if t["status"] in ("flagged", "missing", "crashed", "not_run"):
            parts.append(f'<tr><td colspan="3">{_e(t["summary"])}</td></tr>')
        else:
            for g in t["groups"]:
                result = "passed" if g["passed"] else "FAILED"
                parts.append(f"<tr><td>{_e(g['name'])}</td><td>{_points(g['points'])} / "
                             f"{_points(g['max_points'])}</td><td>{result}, {g['cases_passed']} of "
                             f"{g['cases_total']} checks</td></tr>")
                if not g["passed"]:
                    body = "\n".join(group_details(g))
                    link = ""
                    m = g.get("misconception")
                    if m and m.get("url"):
                        link = f'<br><a style="color:#0645ad" href="{_e(m["url"])}">Read: {_e(m["section"])}</a>'
                    parts.append(f'<tr><td colspan="3"><pre style="white-space:pre-wrap;margin:0;{_INK}">{_e(body)}</pre>'
                                 f"{link}</td></tr>")
        parts.append("</tbody></table>")
    head = (row.get("output") or {}).get("stdout_head")
    if head:
        parts.append(f"<details><summary>What the notebook printed (first 4 KiB)</summary>"
                     f"<pre style='{_INK}'>{_e(head)}</pre>"
                     f"</details>")
    parts.append("</div>")
    return "".join(parts)


def html_page(row):
    """A whole HTML page (a feedback file)."""
    title = _e(headline(row))
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{title}</title>'
            f'<meta name="viewport" content="width=device-width, initial-scale=1"></head>'
            f'<body style="font-family:sans-serif;max-width:60em;margin:1em auto;padding:0 1em;color:#111;'
            f'background:#fff">{to_html(row)}</body></html>\n')


class Feedback:
    """What ``check()`` returns: shown as HTML in Jupyter and as text elsewhere; ``.row`` is the report row."""

    def __init__(self, row):
        self.row = row

    @property
    def score(self):
        return self.row["score"]

    def __str__(self):
        return text(self.row)

    def __repr__(self):
        return text(self.row)

    def _repr_html_(self):
        return to_html(self.row)

    def _repr_markdown_(self):
        return markdown(self.row)
