"""The HTML reports, looked at in a real headless browser (Debian's chromium): the report
`cfddem run` wrote when the programme test's strong run ended, and the one `cfddem
report` writes for the folder of the programme's runs as a campaign (after `cfddem
analyse`, as a campaign's). Each page loads with
no script error and no resource that failed to load; every image on it resolves and has
pixels; its tables hold the run's numbers (each stage, each shear's peak friction angle,
the check findings); the campaign's links reach each run's own report. Skipped, saying
so, where chromium is not installed (scripts/packages-test.txt installs it)."""
import json
import os
import re
import shutil
import subprocess
import sys

import harness

CHECKER = """<!DOCTYPE html><html><body><pre id="result">not loaded</pre>
<iframe id="page" src="index.html" style="width:1400px;height:900px"></iframe>
<script>
document.getElementById("page").addEventListener("load", () => {
  const d = document.getElementById("page").contentDocument;
  const images = [...d.images];
  document.getElementById("result").textContent = JSON.stringify({
    images: images.map(i => i.getAttribute("src")),
    broken: images.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.getAttribute("src")),
    tables: d.querySelectorAll("table").length,
    links: [...d.querySelectorAll("a[href]")].map(a => a.getAttribute("href")),
    text: d.body.innerText});
});
</script></body></html>"""


def browse(report_folder):
    """What the browser saw of report_folder/index.html, and the console's complaints."""
    checker = os.path.join(report_folder, "browser_check.html")
    with open(checker, "w") as f:
        f.write(CHECKER)
    try:
        p = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--allow-file-access-from-files",
                            "--enable-logging=stderr", "--v=0", "--virtual-time-budget=20000", "--dump-dom",
                            "file://" + os.path.abspath(checker)], capture_output=True, text=True, timeout=120)
    finally:
        os.remove(checker)
    found = re.search(r'<pre id="result">(.*?)</pre>', p.stdout, re.S)
    seen = json.loads(found.group(1).replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")) \
        if found and found.group(1) != "not loaded" else None
    complaints = [line for line in p.stderr.splitlines() if "CONSOLE" in line or "Failed to load" in line]
    return seen, complaints


def look(name, report_folder, numbers, words):
    seen, complaints = browse(report_folder)
    checks.true(f"{name}: the page loaded in chromium", seen is not None)
    if seen is None:
        return None
    checks.true(f"{name}: no script error or failed load in the console", not complaints, f"({complaints[:3]})")
    checks.true(f"{name}: every one of its {len(seen['images'])} images resolves", seen["images"] and not seen["broken"],
                f"({seen['broken'][:3]})")
    missing = [w for w in words if w not in seen["text"]]
    checks.true(f"{name}: it names {len(words)} things it should", not missing, f"(missing {missing[:5]})")
    absent = [f"{v:.4g}" for v in numbers if f"{v:.4g}" not in seen["text"]]
    checks.true(f"{name}: its tables hold the run's {len(numbers)} numbers", not absent, f"(missing {absent[:5]})")
    return seen


args = harness.arguments()
os.makedirs(args.work, exist_ok=True)
checks = harness.Checks()
browser = shutil.which("chromium")
if browser is None:
    print("SKIP: chromium is not installed (scripts/packages-test.txt has it; scripts/run_tests.sh installs it)")
    sys.exit(77)
programme = os.path.join(os.path.dirname(args.work), "programme")
strong = os.path.join(programme, "strong")
index = os.path.join(strong, "report", "index.html")
checks.true("cfddem run wrote the strong run's report when it ended", os.path.isfile(index))
if checks.failed:
    checks.finish()

summary = harness.summary(strong)
stages = summary["stages"]
peaks = [s["triaxial"]["peak_friction_angle"] for s in stages.values() if "triaxial" in s]
findings = [f["value"] for f in summary["stability"]]
checks.true("the strong run sheared twice", len(peaks) == 2)
look("run report", os.path.dirname(index), peaks + findings + [s["wall_time"] for s in stages.values()],
     list(stages) + ["completed", "Check findings", "Cost per stage", "Pictures", "The resolved case"])

# As a campaign ends: the paper's figures over its runs, then the report.
p = subprocess.run([args.cfddem, "analyse", programme], capture_output=True, text=True, timeout=300)
checks.true("cfddem analyse draws the figures of the programme's runs", p.returncode == 0, p.stderr[-800:])
p = subprocess.run([args.cfddem, "report", programme], capture_output=True, text=True, timeout=600)
checks.true("cfddem report writes the campaign's report", p.returncode == 0, p.stderr[-800:])
runs = sorted(d for d in os.listdir(programme) if os.path.isfile(os.path.join(programme, d, "summary.json")))
seen = look("campaign report", os.path.join(programme, "report"), peaks, runs)
if seen:
    links = [link for link in seen["links"] if link.endswith("report/index.html")]
    reached = [link for link in links if os.path.isfile(os.path.join(programme, "report", link))]
    checks.true("it links each run's own report, and every link reaches one",
                len(links) == len(runs) and reached == links, f"({len(reached)} of {len(links)} for {len(runs)} runs)")

p = subprocess.run([args.cfddem, "report", args.work], capture_output=True, text=True, timeout=60)
checks.true("a folder without runs is refused with exit 2, saying why",
            p.returncode == 2 and "neither a run folder" in p.stderr, f"(exit {p.returncode}: {p.stderr.strip()[:200]})")
checks.finish()
