"""The thesis report as Markdown and as one self-contained HTML page.

:mod:`braitenberg.thesis` fills a :class:`Report` with one :class:`Experiment` per result of
the thesis (what the thesis says, what we measured, a verdict, the pictures and the command
that replays each run) and calls :func:`write_markdown` and :func:`write_html`. The HTML
page embeds every image as a ``data:`` URI and links nothing outside itself, so it can be
mailed or archived as one file.
"""

from __future__ import annotations

import base64
import dataclasses
import html
from collections.abc import Sequence
from pathlib import Path

__all__ = [
    "VERDICTS",
    "Added",
    "Experiment",
    "Figure",
    "Report",
    "Row",
    "write_html",
    "write_markdown",
]

#: The verdicts an experiment or a row may have, best first:
#:
#: - ``reproduced``: with the thesis's own settings and our documented choices for what the
#:   thesis leaves open (world geometry, lost membership figures);
#: - ``reproduced with added settings``: only with settings the thesis does not give, each
#:   listed (:class:`Added`) with why it is needed and what happens without it;
#: - ``partly reproduced`` and ``not reproduced`` (the mechanism is stated);
#: - ``shown``: no claim to check (a picture, a calibrated number, an addition of ours).
VERDICTS = ("reproduced", "reproduced with added settings", "partly reproduced",
            "not reproduced", "shown")


@dataclasses.dataclass
class Row:
    """One line of an experiment's table: a quantity, the thesis's value, ours, the verdict."""

    quantity: str
    thesis: str
    measured: str
    verdict: str


@dataclasses.dataclass
class Added:
    """A setting the thesis does not give that a result needs: what it is, why it is needed,
    and what the run shows without it (measured, not assumed)."""

    setting: str
    why: str
    without: str


@dataclasses.dataclass
class Figure:
    """A picture of the report: its file (relative to the report's folder) and caption."""

    path: str
    caption: str


@dataclasses.dataclass
class Experiment:
    """One result of the thesis set beside ours."""

    key: str
    title: str
    reference: str
    thesis_says: str
    we_found: str
    verdict: str
    rows: list[Row] = dataclasses.field(default_factory=list)
    figures: list[Figure] = dataclasses.field(default_factory=list)
    replay: list[tuple[str, str]] = dataclasses.field(default_factory=list)
    scenario: str | None = None
    notes: list[str] = dataclasses.field(default_factory=list)
    #: Settings the thesis does not give that the result needs (see :data:`VERDICTS`).
    added: list[Added] = dataclasses.field(default_factory=list)
    #: For each tuned or chosen quantity: the result at the thesis's value (or the default)
    #: and how far the choice can move before the verdict changes.
    sensitivity: list[str] = dataclasses.field(default_factory=list)

    def __post_init__(self) -> None:
        for v in [self.verdict, *(r.verdict for r in self.rows)]:
            if v not in VERDICTS:
                raise ValueError(f"experiment {self.key!r}: verdict {v!r} is not one of "
                                 f"{', '.join(VERDICTS)}")
        if self.verdict == "reproduced with added settings" and not self.added:
            raise ValueError(f"experiment {self.key!r}: 'reproduced with added settings' "
                             "needs the added settings listed (added=[Added(...)])")


@dataclasses.dataclass
class Report:
    """The whole report: a title, an introduction, the experiments and a closing note."""

    title: str
    intro: list[str]
    experiments: list[Experiment]
    footer: list[str] = dataclasses.field(default_factory=list)

    def counts(self) -> dict[str, int]:
        """How many experiments have each verdict."""
        out = dict.fromkeys(VERDICTS, 0)
        for e in self.experiments:
            out[e.verdict] += 1
        return out


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def write_markdown(report: Report, path: Path) -> Path:
    """Writes ``report`` as Markdown to ``path`` (images referenced by relative path)."""
    lines = [f"# {report.title}", ""]
    for paragraph in report.intro:
        lines += [paragraph, ""]
    lines += ["| Experiment | Thesis | Verdict |", "|---|---|---|"]
    for e in report.experiments:
        lines.append(f"| [{_md_cell(e.title)}](#{e.key}) | {_md_cell(e.reference)} | "
                     f"{e.verdict} |")
    lines.append("")
    for e in report.experiments:
        lines += [f'<a id="{e.key}"></a>', "", f"## {e.title} ({e.reference})", ""]
        if e.scenario:
            lines += [f"Scenario: `{e.scenario}`", ""]
        lines += [f"**Thesis:** {e.thesis_says}", "", f"**Here:** {e.we_found}", "",
                  f"**Verdict:** {e.verdict}", ""]
        if e.rows:
            lines += ["| Quantity | Thesis says | We measured | Verdict |", "|---|---|---|---|"]
            for r in e.rows:
                lines.append(f"| {_md_cell(r.quantity)} | {_md_cell(r.thesis)} | "
                             f"{_md_cell(r.measured)} | {r.verdict} |")
            lines.append("")
        if e.added:
            lines += ["Added settings (not in the thesis):", "",
                      "| Setting | Why it is needed | Without it |", "|---|---|---|"]
            lines += [f"| {_md_cell(a.setting)} | {_md_cell(a.why)} | {_md_cell(a.without)} |"
                      for a in e.added]
            lines.append("")
        if e.sensitivity:
            lines += ["Sensitivity:", ""]
            lines += [f"- {x}" for x in e.sensitivity]
            lines.append("")
        for n in e.notes:
            lines += [n, ""]
        for f in e.figures:
            lines += [f"![{f.caption}]({f.path})", "", f"*{f.caption}*", ""]
        if e.replay:
            lines += ["Replay:", "", "```sh"]
            lines += [f"{cmd}    # {label}" for label, cmd in e.replay]
            lines += ["```", ""]
    if report.footer:
        lines += ["---", "", *report.footer]
    path.write_text("\n".join(lines).rstrip() + "\n", encoding="utf-8")
    return path


_CSS = """
body { font-family: system-ui, -apple-system, Segoe UI, Helvetica, Arial, sans-serif;
       max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; line-height: 1.45; }
h1 { border-bottom: 2px solid #444; padding-bottom: .2em; }
h2 { margin-top: 2.2em; border-bottom: 1px solid #bbb; }
table { border-collapse: collapse; margin: .8em 0; width: 100%; }
th, td { border: 1px solid #ccc; padding: .35em .6em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
.v { font-weight: 600; white-space: nowrap; }
.reproduced { color: #17653a; } .added { color: #3d6b17; } .partly { color: #a35c00; }
.not { color: #a11; }
.shown { color: #345; }
figure { display: inline-block; margin: .6em 1em .6em 0; max-width: 100%; vertical-align: top; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: .9em; color: #555; }
pre { background: #f6f6f6; padding: .6em; overflow-x: auto; }
code { font-family: ui-monospace, Menlo, Consolas, monospace; }
"""

_MIME = {".png": "image/png", ".svg": "image/svg+xml", ".jpg": "image/jpeg",
         ".jpeg": "image/jpeg", ".gif": "image/gif"}


def _verdict_class(v: str) -> str:
    return {"reproduced": "reproduced", "reproduced with added settings": "added",
            "partly reproduced": "partly",
            "not reproduced": "not", "shown": "shown"}.get(v, "")


def _data_uri(path: Path) -> str:
    mime = _MIME.get(path.suffix.lower())
    if mime is None:
        raise ValueError(f"cannot embed {str(path)!r}: unknown image type {path.suffix!r}")
    return f"data:{mime};base64,{base64.b64encode(path.read_bytes()).decode('ascii')}"


def _p(lines: Sequence[str]) -> str:
    return "".join(f"<p>{html.escape(x)}</p>\n" for x in lines if x.strip())


def write_html(report: Report, path: Path, base: Path | None = None) -> Path:
    """Writes ``report`` as one self-contained HTML page to ``path``; images (relative to
    ``base``, default ``path``'s folder) are embedded as base64 ``data:`` URIs."""
    base = path.parent if base is None else base
    e = html.escape
    out = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
           '<meta name="viewport" content="width=device-width, initial-scale=1">',
           f"<title>{e(report.title)}</title><style>{_CSS}</style></head><body>",
           f"<h1>{e(report.title)}</h1>", _p(report.intro),
           "<table><tr><th>Experiment</th><th>Thesis</th><th>Verdict</th></tr>"]
    for x in report.experiments:
        out.append(f'<tr><td><a href="#{e(x.key)}">{e(x.title)}</a></td>'
                   f"<td>{e(x.reference)}</td><td class=\"v {_verdict_class(x.verdict)}\">"
                   f"{e(x.verdict)}</td></tr>")
    out.append("</table>")
    for x in report.experiments:
        out.append(f'<h2 id="{e(x.key)}">{e(x.title)} <small>({e(x.reference)})</small></h2>')
        if x.scenario:
            out.append(f"<p>Scenario: <code>{e(x.scenario)}</code></p>")
        out.append(f"<p><b>Thesis:</b> {e(x.thesis_says)}</p>")
        out.append(f"<p><b>Here:</b> {e(x.we_found)}</p>")
        out.append(f'<p><b>Verdict:</b> <span class="v {_verdict_class(x.verdict)}">'
                   f"{e(x.verdict)}</span></p>")
        if x.rows:
            out.append("<table><tr><th>Quantity</th><th>Thesis says</th><th>We measured</th>"
                       "<th>Verdict</th></tr>")
            for r in x.rows:
                out.append(f"<tr><td>{e(r.quantity)}</td><td>{e(r.thesis)}</td>"
                           f"<td>{e(r.measured)}</td><td class=\"v {_verdict_class(r.verdict)}\">"
                           f"{e(r.verdict)}</td></tr>")
            out.append("</table>")
        if x.added:
            out.append("<p>Added settings (not in the thesis):</p><table><tr><th>Setting</th>"
                       "<th>Why it is needed</th><th>Without it</th></tr>")
            out += [f"<tr><td>{e(a.setting)}</td><td>{e(a.why)}</td><td>{e(a.without)}</td></tr>"
                    for a in x.added]
            out.append("</table>")
        if x.sensitivity:
            out.append("<p>Sensitivity:</p><ul>" + "".join(f"<li>{e(t)}</li>"
                                                           for t in x.sensitivity) + "</ul>")
        out.append(_p(x.notes))
        for f in x.figures:
            out.append(f'<figure><img alt="{e(f.caption)}" src="{_data_uri(base / f.path)}">'
                       f"<figcaption>{e(f.caption)}</figcaption></figure>")
        if x.replay:
            cmds = "\n".join(f"{cmd}    # {label}" for label, cmd in x.replay)
            out.append(f"<p>Replay:</p><pre><code>{e(cmds)}</code></pre>")
    out.append(_p(report.footer))
    out.append("</body></html>")
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path
