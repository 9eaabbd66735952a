#!/usr/bin/python3
"""`cfddem report FOLDER`: an HTML report of a run folder, or of a campaign's folder of
runs, into FOLDER/report/ (index.html and the pictures it shows; open it from the file
system, nothing is fetched). `cfddem run` and `cfddem resume` write it when the run ends,
`cfddem campaign` when its specimens have run.

A run's report: its status and any error, the stability and accuracy findings of
`cfddem check`, each stage's cost expected before the run against what it took, a table
of the stages, the tables the applications add (the suffusion programme's triaxial
figures; cfddem.applications.report_table), every warning the stages and the coupler's log
raised, the pictures (`cfddem render`, drawn here when the run has snapshots and no
pictures yet), the application's figures and tables in the folder (`cfddem analyse`),
each stage's own figure and its last row, and the resolved case.
A campaign's: its table (campaign.csv) with a link to each specimen's report, and its
figures and tables."""
import html
import math
import os
import shutil
import sys

import matplotlib
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

import cfddem  # noqa: E402
import cfddem.applications as applications  # noqa: E402
import cfddem_render as render  # noqa: E402  (beside this script, as the other subcommands)

applications.load()

STYLE = """
body { font-family: sans-serif; margin: 2em auto; max-width: 75em; color: #222; }
h1 .status { font-size: 0.6em; padding: 0.1em 0.5em; border-radius: 0.3em; color: white; }
.completed { background: #2a7d2a; } .failed, .interrupted { background: #b02a2a; } .running { background: #a07000; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: right; }
th { background: #f0f0f0; } td.text, th.text { text-align: left; }
tr.bad td { background: #fbe3e3; }
figure { display: inline-block; margin: 0.5em; } figure img { max-width: 36em; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #555; }
pre { background: #f7f7f7; padding: 1em; overflow-x: auto; font-size: 0.85em; }
nav a { margin-right: 1em; } .wide { overflow-x: auto; }
"""
RAW_GROUPS = ("dem", "fluid", "particles")  # the processes' own values: every stage has them (and time, wall_time)


def wanted():
    """Whether runs and campaigns write their reports (CFDDEM_REPORT=off: not)."""
    return os.environ.get("CFDDEM_REPORT") != "off"


def fail(message):
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def text(value):
    """A cell's text: numbers to four significant digits, nothing for what is missing."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def table(header, rows, bad=None):
    """An HTML table; numbers right-aligned, text left; rows where bad(row) shaded."""
    def cell(tag, v):
        raw = v if isinstance(v, Markup) else html.escape(text(v))
        kind = "" if isinstance(v, (int, float)) and not isinstance(v, bool) else ' class="text"'
        return f"<{tag}{kind}>{raw}</{tag}>"
    head = "".join(f'<th class="text">{html.escape(h)}</th>' for h in header)
    body = "".join(f'<tr{" class=bad" if bad and bad(r) else ""}>' + "".join(cell("td", v) for v in r) + "</tr>"
                   for r in rows)
    return f'<div class="wide"><table><tr>{head}</tr>{body}</table></div>'


class Markup(str):
    """HTML written here, put into a table as it is."""


def frame_table(frame, index_name):
    return table([index_name, *frame.columns], [[i, *(row.tolist())] for i, row in frame.iterrows()])


def markdown_table(path):
    """A Markdown file's pipe tables as HTML tables, its other lines as paragraphs."""
    parts, rows = [], []
    for line in path.read_text().splitlines() + [""]:
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if not all(set(c) <= set("-: ") for c in cells):
                rows.append(cells)
            continue
        if rows:
            parts.append(table(rows[0], [[number(c) for c in r] for r in rows[1:]]))
            rows = []
        if line.strip():
            parts.append(f"<p>{html.escape(line.lstrip('# '))}</p>")
    return "\n".join(parts)


def number(cell):
    try:
        return float(cell)
    except ValueError:
        return cell


def figure(out, source, caption):
    """The picture copied into the report's folder, shown with its caption."""
    target = out / source.name
    if source.resolve() != target.resolve():
        shutil.copyfile(source, target)
    return (f'<figure><img src="{html.escape(target.name)}" alt="{html.escape(caption)}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def page(title, top, sections):
    nav = "".join(f'<a href="#{anchor}">{html.escape(name)}</a>' for anchor, name, _ in sections)
    body = "".join(f'<section id="{anchor}"><h2>{html.escape(name)}</h2>{content}</section>'
                   for anchor, name, content in sections)
    return (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>{html.escape(title)}</title>'
            f"<style>{STYLE}</style></head><body>{top}<nav>{nav}</nav>{body}</body></html>")


def same_scale(series, columns, units):
    """The columns in panels that share a unit and a scale (within a factor of 20), the
    largest panels first."""
    size = {c: float(series[c].abs().max()) for c in columns}
    panels = []
    for c in sorted(columns, key=lambda c: (units[c], -size[c])):
        last = panels[-1] if panels else None
        if last and units[last[0]] == units[c] and size[c] * 20 >= size[last[0]]:
            last.append(c)
        else:
            panels.append([c])
    return sorted(panels, key=len, reverse=True)


def stage_figure(stage, path):
    """Panels of each group of the stage's own columns (its actions' and the specimen's:
    up to three per group, each of columns of one unit and scale), and the grains'
    kinetic energy; False when it has no rows."""
    series = stage.series
    if series.empty:
        return False
    units = series.attrs["units"]
    groups = {}
    for column in series.columns:
        group = column.split(".")[0]
        if "." in column and group not in RAW_GROUPS and ".layer." not in column and series[column].notna().any():
            groups.setdefault(group, []).append(column)
    panels = [(["dem.kinetic_energy"], "log")] if "dem.kinetic_energy" in series else []
    for columns in groups.values():
        panels += [(same[:5], "linear") for same in same_scale(series, columns, units)[:3]]
    cols = 2 if len(panels) > 1 else 1
    rows = math.ceil(len(panels) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5.5 * cols, 3.2 * rows), squeeze=False)
    for ax, (columns, scale) in zip(axes.flat, panels):
        for c in columns:
            values = series[c].dropna()
            ax.plot(values.index, values.to_numpy(), label=c)
        ax.set_yscale(scale)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"[{units[columns[0]]}]")
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    fig.suptitle(f"stage {stage.label}")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return True


def findings_section(run):
    rows = [[f.get("name"), f.get("value"), f.get("limit"), f.get("ok"), f.get("kind"), f.get("explanation")]
            for f in run.summary.get("stability", [])]
    if not rows:
        return "<p>none recorded</p>"
    return table(["finding", "value", "limit", "ok", "kind", "what it means"], rows, bad=lambda r: r[3] is False)


def cost_section(run):
    rows = []
    for label in run.labels:
        cost = run.stage(label).summary.get("cost", {})
        measured, expected = cost.get("core_hours"), cost.get("expected_core_hours")
        ratio = measured / expected if measured is not None and expected else None
        rows.append([label, cost.get("expected_length"), cost.get("length"), cost.get("expected_from"),
                     expected, cost.get("upper_bound_core_hours"), measured, ratio])
    if not rows:
        return "<p>no stage finished</p>"
    return (table(["stage", "expected length [s]", "length [s]", "expected from", "expected core-hours",
                   "at most core-hours", "core-hours", "measured / expected"], rows) +
            "<p>Expected: from the stage lengths and DEM rates of earlier runs (scripts/measure_rates.py); "
            "at most: the whole planned duration.</p>")


def warnings_section(run):
    items = [f"{label}: {w}" for label, w in run.warnings()]
    log = run.folder / "logs" / "coupler.log"
    if log.is_file():
        items += [line for line in log.read_text(errors="replace").splitlines() if " warning " in line
                  or " error " in line]
    if not items:
        return "<p>none</p>"
    return "<ul>" + "".join(f"<li><code>{html.escape(i)}</code></li>" for i in items) + "</ul>"


PICTURE_ORDER = ("specimen", "strong_contacts", "fluid")  # the grains, then what is in them, then the applications'


def pictures(run):
    """The run's pictures, drawn first when it has snapshots and none yet."""
    if not run.pictures() and any(s.snapshots for s in map(run.stage, run.labels)):
        render.render(run.folder)
    rank = lambda p: next((k for k, start in enumerate(PICTURE_ORDER) if p.stem.startswith(start)), len(PICTURE_ORDER))  # noqa: E731
    return sorted(run.pictures(), key=lambda p: (rank(p), "after" in p.stem, p.stem))


def application_figures(folder, out):
    """The figures and tables an application's analysis wrote into the folder (cfddem analyse)."""
    parts = [figure(out, png, png.stem.replace("_", " ")) for png in sorted(folder.glob("*.png"))]
    parts += [f"<h3>{html.escape(md.name)}</h3>{markdown_table(md)}" for md in sorted(folder.glob("*.md"))]
    return "".join(parts)


def stage_sections(run, out):
    parts = []
    for label in run.labels:
        stage = run.stage(label)
        drawn = out / f"stage_{label}.png"
        picture = figure(out, drawn, f"{label}: its own columns over time") if stage_figure(stage, drawn) else ""
        final, tail = stage.summary.get("final", {}), stage.summary.get("mean_last_fifth", {})
        rows = [[c, cfddem.unit_of(c), final.get(c), tail.get(c)] for c in final if ".layer." not in c]
        parts.append(f'<h3 id="stage-{html.escape(label)}">{html.escape(label)}</h3>{picture}'
                     f"<details><summary>its last row ({len(rows)} columns)</summary>"
                     + table(["column", "unit", "last row", "mean over its last fifth"], rows) + "</details>")
    return "".join(parts) or "<p>no stage finished</p>"


def heading(title, status, lines):
    items = "".join(f"<li>{html.escape(k)}: {html.escape(text(v))}</li>" for k, v in lines if v not in (None, ""))
    return f'<h1>{html.escape(title)} <span class="status {html.escape(str(status))}">{html.escape(str(status))}</span></h1><ul>{items}</ul>'


def run_report(run):
    out = run.folder / "report"
    out.mkdir(exist_ok=True)
    stages = run.stages
    sections = [
        ("findings", "Check findings", findings_section(run)),
        ("cost", "Cost per stage", cost_section(run)),
        ("stages", "Stages", frame_table(stages, "label") if not stages.empty else "<p>no stage finished</p>"),
    ]
    for k, (title, frame, index_name) in enumerate(applications.tables_of(run)):
        sections.append((f"application-{k}", title, frame_table(frame, index_name)))
    sections.append(("warnings", "Warnings", warnings_section(run)))
    shown = "".join(figure(out, p, p.stem.replace("_", " ")) for p in pictures(run))
    sections.append(("pictures", "Pictures", shown or "<p>none (the run wrote no snapshots)</p>"))
    analysis = application_figures(run.folder, out)
    if analysis:
        sections.append(("analysis", "Figures and tables of the analysis", analysis))
    sections.append(("each-stage", "Each stage", stage_sections(run, out)))
    case = yaml.safe_dump(run.case, sort_keys=False)
    sections.append(("case", "The resolved case", f"<pre>{html.escape(case)}</pre>"))
    started = run.summary.get("started_from") or {}
    top = heading(run.name, run.status, [("folder", str(run.folder.resolve())), ("error", run.summary.get("error")),
                                         ("wall time [s]", run.summary.get("wall_time")),
                                         ("started from", f"{started.get('run')} after {started.get('stage')}"
                                          if started else None)])
    path = out / "index.html"
    path.write_text(page(run.name, top, sections))
    return path


def campaign_report(campaign):
    out = campaign.folder / "report"
    out.mkdir(exist_ok=True)
    for name, run in campaign.runs.items():
        if not (run.folder / "report" / "index.html").is_file():
            run_report(run)
    specimens = campaign.specimens
    rows = [[Markup(f'<a href="../{html.escape(name)}/report/index.html">{html.escape(name)}</a>'), *row.tolist()]
            for name, row in specimens.iterrows()]
    status = 1 + list(specimens.columns).index("status")
    sections = [("specimens", "Specimens",
                 table(["specimen", *specimens.columns], rows, bad=lambda r: r[status] != "completed"))]
    analysis = application_figures(campaign.folder, out)
    if analysis:
        sections.append(("analysis", "Figures and tables", analysis))
    done = sum(r.status == "completed" for r in campaign.runs.values())
    top = heading(campaign.folder.name, "completed" if done == len(campaign.runs) else "failed",
                  [("folder", str(campaign.folder.resolve())), ("runs completed", f"{done} of {len(campaign.runs)}")])
    path = out / "index.html"
    path.write_text(page(campaign.folder.name, top, sections))
    return path


def main():
    if len(sys.argv) != 2:
        fail("usage: cfddem report FOLDER (a run's folder or a campaign's)")
    try:
        opened = cfddem.open(sys.argv[1])
    except cfddem.RunError as e:
        fail(str(e))
    print(run_report(opened) if isinstance(opened, cfddem.Run) else campaign_report(opened))


if __name__ == "__main__":
    main()
