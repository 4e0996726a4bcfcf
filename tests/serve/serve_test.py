"""`sweep serve` in headless Chromium on a study that is running:
    serve_test.py SWEEP [CHROMIUM]
starts `sweep run` on a small slow study in the background, `sweep serve --port 0` beside it,
loads the study page and the run table in Chromium (--dump-dom) and checks the DOM (the
study's name, a status count, run rows), fetches /api/status, a run's page and a figure, takes
a screenshot (a PNG of some size), then stops both. Exit 77 (skipped) without Chromium.
It took 22-40 s on a 2-core AMD EPYC VM shared with other builds (load 13-17, 2026-12-20),
most of it Chromium starting three times; once, beside the whole suite and a study, one page
load took over 40 s (2026-12-21)."""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

sweep = sys.argv[1]
chromium = sys.argv[2] if len(sys.argv) > 2 and sys.argv[2] else (
    shutil.which("chromium") or shutil.which("chromium-browser"))
if not chromium or not os.access(chromium, os.X_OK):
    print("chromium not found: skipped")
    sys.exit(77)

# Runs short enough to finish some within seconds, enough of them to keep `sweep run` busy
# for the whole test on one thread: 4000 runs of 7 s simulated, about 30 a second on a 2-core
# VM (the test stops it at the end). A study that moves on this fast once kept the study page
# from ever loading (its script swapped the figures every second while they still loaded).
STUDY = {
    "name": "serve-test", "kind": "hysteresis",
    "description": "sweep serve test: a slow loop",
    "model": {"density": 3, "beta": 0.01},
    "run": {"steady_state": False, "equilibration_time": 1, "measurement_time": 6,
            "sample_interval": 0.25},
    "R_over_d": [6],
    "Cv": {"from": 0.02, "to": 8, "step": 0.004},
}

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def get(url, timeout=20):
    try:
        with urllib.request.urlopen(url, timeout=timeout) as response:
            return response.status, response.read()
    except urllib.error.HTTPError as error:  # 404 and 500 are answers too
        return error.code, error.read()


def browser(workdir, *args):
    profile = tempfile.mkdtemp(dir=workdir, prefix="chromium-")
    command = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
               "--no-first-run", "--disable-background-networking",
               "--disable-component-update", "--disable-sync", "--user-data-dir=" + profile,
               *args]
    started = time.time()
    # The study page draws its figures (gnuplot) before it answers: on a loaded 2-core VM a
    # load took over 40 s, so the limit is generous.
    done = subprocess.run(command, capture_output=True, text=True, timeout=150)
    print(f"chromium {args[-2]}: {time.time() - started:.1f} s")
    return done.stdout


def main(workdir):
    study = os.path.join(workdir, "serve-test.json")
    with open(study, "w") as f:
        json.dump(STUDY, f)
    db = os.path.join(workdir, "sweep.db")
    run_log = os.path.join(workdir, "run.out")
    run = subprocess.Popen([sweep, "run", study, "--db", db, "--jobs", "1"],
                           stdout=open(run_log, "w"), stderr=subprocess.STDOUT)
    serve = None
    try:
        # The database and a first finished run.
        deadline = time.time() + 30
        while time.time() < deadline:
            if os.path.exists(db):
                out = subprocess.run([sweep, "query", "--db", db, "--csv",
                                      "SELECT COUNT(*) FROM runs WHERE status = 'done'"],
                                     capture_output=True, text=True).stdout.split()
                if len(out) == 2 and int(out[1]) >= 1:
                    break
            time.sleep(0.2)
        else:
            check(False, "no run finished within 30 s")
            return
        serve_log = os.path.join(workdir, "serve.out")
        serve = subprocess.Popen([sweep, "serve", "--db", db, "--port", "0", "--refresh", "1"],
                                 stdout=open(serve_log, "w"), stderr=subprocess.STDOUT)
        base = None
        for _ in range(100):
            match = re.search(r"serving (http://127\.0\.0\.1:\d+/)", open(serve_log).read())
            if match:
                base = match.group(1)
                break
            time.sleep(0.1)
        if not base and "built without cpp-httplib" in open(serve_log).read():
            print("sweep built without cpp-httplib: skipped")
            sys.exit(77)
        if not base:
            check(False, "sweep serve printed no address: " + open(serve_log).read())
            return

        status = json.loads(get(base + "api/status")[1])
        check(status["writer_active"], "/api/status: the study's `sweep run` is writing")
        s = status["studies"][0]
        check(s["name"] == "serve-test", "/api/status names the study")
        check(s["runs"]["done"] >= 1, "/api/status counts a done run")

        dom = browser(workdir, "--dump-dom", base + "study/serve-test")
        check('<h1 id="study-name">serve-test</h1>' in dom, "study page: its name")
        done = re.search(r'id="serve-test-done" class="count-done">(\d+)<', dom)
        check(done is not None and int(done.group(1)) >= 1, "study page: the done count")
        check("a sweep run is writing now" in dom, "study page: the writer is active")
        figures = re.findall(r'<img class="figure" data-name="([^"]+)"', dom)
        if shutil.which("gnuplot"):
            check("hysteresis_loops.svg" in figures, "study page: the loop figure " + str(figures))
            code, svg = get(base + "figure/serve-test/hysteresis_loops.svg", timeout=40)
            check(code == 200 and b"<svg" in svg, "the loop figure is an SVG")

        dom = browser(workdir, "--dump-dom", base + "runs?study=serve-test&status=done")
        rows = re.findall(r'<tr class="run-row status-(\w+)">', dom)
        check(len(rows) >= 1 and set(rows) == {"done"}, "run table: done rows only " + str(rows))
        ids = re.findall(r'<a href="/run/([0-9a-f]+)">', dom)
        check(len(ids) == len(rows), "run table: each row links its run")
        if ids:
            page = get(base + "run/" + ids[0])[1].decode()
            check('id="config"' in page and "&quot;model&quot;" in page, "run page: config_json")
            check("sweep_version" in page, "run page: its provenance")

        # What the database does not hold is "not found", not an empty page or a 500.
        for path in ("study/no-such-study", "run/0123456789abcdef",
                     "figure/serve-test/no-such-figure.svg", "figure/no-such-study/loops.svg"):
            code, body = get(base + path)
            check(code == 404, f"/{path}: 404, got {code} {body[:80]!r}")

        # A parameter filter: the two branches' runs at Cv = 0.02 (registered, any status).
        page = get(base + "runs?study=serve-test&Cv=0.02")[1].decode()
        cells = re.findall(r'<tr class="run-row status-\w+">(.*?)</tr>', page)
        check(len(cells) == 2 and all("<td>0.02</td>" in c for c in cells),
              "run table: Cv=0.02 gives the two branches' runs: " + str(len(cells)))

        png = os.path.join(workdir, "study.png")
        browser(workdir, "--window-size=1000,800", "--screenshot=" + png, base + "study/serve-test")
        check(os.path.exists(png) and os.path.getsize(png) > 5000, "a screenshot of some size")
        if os.path.exists(png):
            check(open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n", "the screenshot is a PNG")
        check(run.poll() is None, "the study still ran during the checks (make it slower): " +
              open(run_log).read()[-400:])
        # While it runs, the status moves on: more runs done, a later last activity.
        later = json.loads(get(base + "api/status")[1])["studies"][0]
        check(later["runs"]["done"] > s["runs"]["done"], "/api/status: more runs done later")
        check(later["updated"] > s["updated"], "/api/status: `updated` moves while runs finish")
    finally:
        for process in (serve, run):
            if process and process.poll() is None:
                process.send_signal(signal.SIGTERM)
        if serve:
            check(serve.wait(timeout=20) == 0, "sweep serve ends with 0 on SIGTERM")
        run.wait(timeout=60)


with tempfile.TemporaryDirectory(prefix="sweep-serve-test-") as workdir:
    started = time.time()
    main(workdir)
    print(f"{time.time() - started:.1f} s")
if failures:
    sys.exit(1)
print("ok")
