#!/usr/bin/env python3
"""Browser test of `mocapdb serve`: a generated corpus is imported and
annotated with the real command, the real server serves it, and headless
Chromium (Debian's `chromium`) loads the page, driven over the DevTools
protocol. Checks: no console errors; the canvas shows the skeleton (pixels
differ from the background) and changes as frames advance; the timeline has one
lane per annotated channel with the phases; a query shows the command's hit
count; a click on a hit moves the playhead there; a selection shows its DTW
distance; the matches of the current frame are `mocapdb match`'s, and a click
on one shows that motion at that frame; a result of `mocapdb synthesize` given
to `serve --result` plays with one timeline segment per source segment of its
transitions sidecar and a mark at each transition, and a double click on a
segment opens its source motion at its source frame. Then the animator's
tools (animator_checks.py): the keys, the view in the URL, the floor, foot
contacts as `mocapdb evaluate` counts them, the root's trail, follow and joint
names on hover, a path result's path and error, matches grouped and the
selection without its own segment, compare, the matching debugger and the BVH
download. Screenshots go to --out (the build directory).

Exit status: 0 pass, 1 fail, 77 skipped (no chromium)."""

import argparse
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cdp import DevTools  # noqa: E402

BACKGROUND = (0x1D, 0x22, 0x30)  # web/stage.js BACKGROUND
QUERY = "Dribble=ForwardD"
PATH = "0,0 30,0 30,20"
GROUP = 15  # web/index.html #match-group


def run(*args):
    result = subprocess.run(args, capture_output=True, text=True, timeout=60)
    if result.returncode != 0:
        sys.exit(f"FAIL: {' '.join(args)}: {result.stderr}")
    return result.stdout


def wait_for(devtools, expression, what, timeout=20):
    deadline = time.time() + timeout
    while time.time() < deadline:
        value = devtools.evaluate(expression)
        if value:
            return value
        time.sleep(0.1)
    sys.exit(f"FAIL: timed out waiting for {what} ({expression})")


# Counts the viewport canvas's pixels that differ from the background, and
# returns a coarse fingerprint of where they are (for "the picture changed").
CANVAS_PIXELS = """(() => {
  const canvas = document.querySelector('%s canvas');
  const copy = document.createElement('canvas');
  copy.width = canvas.width; copy.height = canvas.height;
  const context = copy.getContext('2d');
  context.drawImage(canvas, 0, 0);
  const data = context.getImageData(0, 0, copy.width, copy.height).data;
  let differing = 0; const cells = new Array(64).fill(0);
  for (let i = 0; i < data.length; i += 4) {
    if (Math.abs(data[i] - %d) + Math.abs(data[i + 1] - %d) + Math.abs(data[i + 2] - %d) > 60) {
      differing++;
      const p = i / 4, x = p %% copy.width, y = Math.floor(p / copy.width);
      cells[Math.floor(8 * y / copy.height) * 8 + Math.floor(8 * x / copy.width)]++;
    }
  }
  return {differing, cells, total: data.length / 4};
})()"""


def canvas_pixels(devtools, container):
    return devtools.evaluate(CANVAS_PIXELS % ((container,) + BACKGROUND))


def screenshot(devtools, path):
    data = devtools.call("Page.captureScreenshot", format="png")["data"]
    with open(path, "wb") as out:
        out.write(base64.b64decode(data))
    print(f"screenshot: {path}")


def click(devtools, selector):
    rect = devtools.evaluate(f"""(() => {{ const r = document.querySelector({json.dumps(selector)})
        .getBoundingClientRect(); return {{x: r.x + r.width / 2, y: r.y + r.height / 2}}; }})()""")
    for kind in ("mousePressed", "mouseReleased"):
        devtools.call("Input.dispatchMouseEvent", type=kind, x=rect["x"], y=rect["y"],
                      button="left", clickCount=1)


def console_errors(events):
    errors = []
    for event in events:
        method, params = event["method"], event.get("params", {})
        if method == "Runtime.exceptionThrown":
            errors.append(params["exceptionDetails"].get("exception", {}).get("description")
                          or params["exceptionDetails"].get("text"))
        elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            errors.append(" ".join(str(a.get("value", a.get("description"))) for a in params["args"]))
        elif method == "Log.entryAdded" and params["entry"]["level"] == "error":
            errors.append(f"{params['entry'].get('text')} {params['entry'].get('url', '')}")
    return errors


class Chromium:
    """Headless Chromium with a fresh profile in `work`, as a context manager
    whose value is a DevTools client of its page (Runtime, Log and Page on)."""

    def __init__(self, work, chromium=None):
        self.work, self.chromium, self.process = work, chromium or shutil.which("chromium"), None

    def __enter__(self):
        profile = os.path.join(self.work, "profile")
        self.process = subprocess.Popen(
            [self.chromium, "--headless=new", "--no-sandbox", "--use-angle=swiftshader",
             "--enable-unsafe-swiftshader", "--window-size=1280,900",
             "--remote-debugging-port=0", f"--user-data-dir={profile}", "--no-first-run",
             "--no-default-browser-check", "--no-proxy-server", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = os.path.join(profile, "DevToolsActivePort")
        deadline = time.time() + 20
        while not os.path.exists(port_file) or not open(port_file).read().strip():
            if time.time() > deadline:
                sys.exit("FAIL: chromium did not open its DevTools port")
            time.sleep(0.1)
        devtools_port = open(port_file).read().split()[0]
        # Straight to the loopback port, whatever proxy the environment names.
        direct = urllib.request.build_opener(urllib.request.ProxyHandler({}))
        targets = json.load(direct.open(f"http://127.0.0.1:{devtools_port}/json/list"))
        page = next(t for t in targets if t["type"] == "page")
        devtools = DevTools(page["webSocketDebuggerUrl"])
        for domain in ("Runtime", "Log", "Page"):
            devtools.call(f"{domain}.enable")
        return devtools

    def __exit__(self, *exc):
        self.process.terminate()
        self.process.wait(timeout=10)
        return False


def main():
    import animator_checks  # here: it imports this module's helpers
    parser = argparse.ArgumentParser()
    parser.add_argument("--mocapdb", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--chromium", default=shutil.which("chromium") or "")
    args = parser.parse_args()
    if not args.chromium or not os.path.exists(args.chromium):
        print("SKIP: chromium is not installed (scripts/install-deps installs Debian's chromium)")
        return 77
    os.makedirs(args.out, exist_ok=True)
    started = time.time()

    with tempfile.TemporaryDirectory() as work:
        corpus, db = os.path.join(work, "corpus"), os.path.join(work, "motions.mocap")
        run(args.mocapdb, "generate", corpus, "--motions", "3", "--frames", "600", "--seed", "5")
        run(args.mocapdb, "import", db, corpus)
        run(args.mocapdb, "annotate", db, *sorted(os.path.join(corpus, f)
                                                  for f in os.listdir(corpus) if f.endswith(".eaf")))
        expected_hits = [json.loads(line) for line in
                         run(args.mocapdb, "query", db, QUERY, "--json").splitlines()]
        first_key = sorted(f[:-4] for f in os.listdir(corpus) if f.endswith(".bvh"))[0]
        channels = json.loads(run(args.mocapdb, "phases", db, first_key, "--json"))["channels"]
        expected_segments = sum(sum(c["values"].values()) for c in channels)

        synthesized = os.path.join(work, "synth.bvh")
        run(args.mocapdb, "synthesize", db, "--start", first_key, "--queries", QUERY, QUERY,
            "--out", synthesized)
        with open(synthesized + ".transitions.json") as sidecar_file:
            sidecar = json.load(sidecar_file)
        path_result = os.path.join(work, "path.bvh")
        run(args.mocapdb, "synthesize", db, "--start", first_key, "--path", PATH,
            "--max-frames", "600", "--out", path_result)

        server = subprocess.Popen([args.mocapdb, "serve", db, "--port", "0",
                                   "--result", synthesized, "--result", path_result],
                                  stdout=subprocess.PIPE, text=True)
        browser = None
        try:
            line = server.stdout.readline()
            if "http://" not in line:
                sys.exit(f"FAIL: the server did not say where it listens: {line!r}")
            url = line[line.index("http://"):].strip()
            browser = Chromium(work, args.chromium)
            devtools = browser.__enter__()
            print(f"[{time.time() - started:5.1f} s] database made, server and chromium started")
            devtools.call("Page.navigate", url=url)
            wait_for(devtools, "window.mocapdbPage && window.mocapdbPage.ready === true", "the page")
            print(f"[{time.time() - started:5.1f} s] the page is ready")
            failures = []

            def check(condition, message):
                elapsed = time.time() - started
                print(("ok   " if condition else "FAIL ") + f"[{elapsed:5.1f} s] " + message)
                if not condition:
                    failures.append(message)

            # The skeleton is drawn and moves as frames advance.
            time.sleep(0.5)
            first = canvas_pixels(devtools, "#viewport")
            frame_a = devtools.evaluate("window.mocapdbPage.frame")
            screenshot(devtools, os.path.join(args.out, "page.png"))
            check(first["differing"] > 800,
                  f"the canvas shows the skeleton: {first['differing']} of {first['total']} "
                  "pixels differ from the background")
            time.sleep(1.0)
            second = canvas_pixels(devtools, "#viewport")
            frame_b = devtools.evaluate("window.mocapdbPage.frame")
            moved = sum(abs(a - b) for a, b in zip(first["cells"], second["cells"]))
            check(frame_b != frame_a, f"frames advance while playing ({frame_a} -> {frame_b})")
            check(moved > 50, f"the picture changes as frames advance ({moved} pixels moved cells)")

            # The timeline shows the annotated phases: a lane per channel.
            lanes = devtools.evaluate(
                "[...document.querySelectorAll('.phase-lane .lane-label')].map(e => e.textContent)")
            segments = devtools.evaluate(
                "[...document.querySelectorAll('.phase-lane .segment')].map(e => e.textContent)")
            check(lanes == [c["name"] for c in channels],
                  f"one timeline lane per channel: {lanes}")
            check(len(segments) == expected_segments and "ForwardD" in segments,
                  f"the timeline has every phase of {first_key}: {len(segments)} of {expected_segments}")

            # A query shows the command's hit count, listed and marked.
            devtools.evaluate(f"""document.getElementById('query-input').value = {json.dumps(QUERY)};
                document.getElementById('query-form').requestSubmit(); true""")
            status = wait_for(devtools, "(t => t.endsWith('hits') || t.endsWith('hit') ? t : '')"
                              "(document.getElementById('query-status').textContent)", "the hits")
            listed = devtools.evaluate("document.querySelectorAll('#hits li').length")
            marked = devtools.evaluate("document.querySelectorAll('.hit-lane .segment').length")
            in_motion = [h for h in expected_hits if h["key"] == first_key]
            check(status == f"{len(expected_hits)} hits" and listed == len(expected_hits),
                  f"the query shows {len(expected_hits)} hits: '{status}', {listed} listed")
            check(marked == len(in_motion), f"{len(in_motion)} hits marked on the timeline: {marked}")

            # A click on a hit moves the playhead there.
            click(devtools, "#play")  # pause
            target = max(in_motion, key=lambda h: h["start_frame"])
            index = expected_hits.index(target)
            playhead_before = devtools.evaluate("document.querySelector('.playhead').style.left")
            click(devtools, f"#hits li:nth-child({index + 1})")
            wait_for(devtools, f"window.mocapdbPage.frame === {target['start_frame']}",
                     "the playhead at the hit", timeout=5)
            playhead_after = devtools.evaluate("document.querySelector('.playhead').style.left")
            check(playhead_after != playhead_before,
                  f"a click on a hit moves the playhead to frame {target['start_frame']} "
                  f"({playhead_before} -> {playhead_after})")
            screenshot(devtools, os.path.join(args.out, "query.png"))

            # A selection after the playhead shows the chosen segment and its distance.
            devtools.evaluate(f"""document.getElementById('select-query').value = {json.dumps(QUERY)};
                document.getElementById('select-form').requestSubmit(); true""")
            selected = wait_for(devtools, "(t => t.includes('DTW distance') || t.includes('no candidate')"
                                " ? t : '')(document.getElementById('select-status').textContent)",
                                "the selection")
            check("DTW distance" in selected, f"the selection names its distance: {selected}")
            animator_checks.check_not_own(check, selected, first_key)
            time.sleep(0.3)
            chosen = canvas_pixels(devtools, "#select-view")
            check(chosen["differing"] > 300,
                  f"the selection view shows both skeletons: {chosen['differing']} pixels")
            screenshot(devtools, os.path.join(args.out, "selection.png"))

            # The keys, on the first motion: its phase boundaries and the query's hits are the marks.
            phases = json.load(urllib.request.build_opener(urllib.request.ProxyHandler({})).open(
                f"{url}api/phases?key={first_key}"))
            frame_time = devtools.evaluate("window.mocapdbPage.motion.frame_time")
            marks = [round(ms / 1000 / frame_time) for c in phases["channels"]
                     for s in c["segments"] for ms in (s["start_ms"], s["end_ms"])]
            marks += [f for h in in_motion for f in (h["start_frame"], h["end_frame"])]
            animator_checks.check_keys(devtools, check, marks)

            # The matches of the current frame are listed as the command finds them, and a
            # click on one shows that motion at that frame.
            match_frame = 100
            ranked = json.loads(run(args.mocapdb, "match", db, "--after",
                                    f"{first_key}@{match_frame}", "--k", "100",
                                    "--json"))["matches"]
            expected_matches = animator_checks.grouped(ranked, GROUP, 5)
            devtools.evaluate(f"""(() => {{ const scrub = document.getElementById('scrub');
                scrub.value = {match_frame}; scrub.dispatchEvent(new Event('input')); return true; }})()""")
            wait_for(devtools, f"document.getElementById('match-status').textContent"
                     f".startsWith({json.dumps(f'{first_key}@{match_frame}:')})", "the matches")
            listed_matches = devtools.evaluate(
                "[...document.querySelectorAll('#matches li')].map(e => [e.dataset.key, Number(e.dataset.frame)])")
            check(listed_matches == [[m["key"], m["frame"]] for m in expected_matches],
                  f"the matches of {first_key}@{match_frame} are the command's, runs within "
                  f"{GROUP} frames counted once: {listed_matches}")
            animator_checks.check_debugger(devtools, check, listed_matches, args.out)

            def export(key):
                exported = os.path.join(work, f"{key}.export.bvh")
                run(args.mocapdb, "export", db, key, exported, "--force")
                with open(exported, "rb") as file:
                    return file.read()
            animator_checks.check_download(devtools, check, export)
            other_key = sorted(f[:-4] for f in os.listdir(corpus) if f.endswith(".bvh"))[1]
            animator_checks.check_compare(devtools, check, other_key, expected_matches[0], args.out)
            others = [i for i, m in enumerate(expected_matches) if m["key"] != first_key]
            pick = others[0] if others else len(expected_matches) - 1
            chosen_match = expected_matches[pick]
            click(devtools, f"#matches li:nth-child({pick + 1})")
            wait_for(devtools, f"window.mocapdbPage.key === {json.dumps(chosen_match['key'])} && "
                     f"window.mocapdbPage.frame === {chosen_match['frame']}",
                     "the clicked match shown", timeout=10)
            followed = wait_for(devtools, f"document.getElementById('match-status').textContent"
                                f".startsWith({json.dumps(chosen_match['key'] + '@' + str(chosen_match['frame']) + ':')})",
                                "the matches of the new frame")
            check(followed, f"a click on a match shows {chosen_match['key']}@{chosen_match['frame']} "
                  "and the list follows it")
            screenshot(devtools, os.path.join(args.out, "matches.png"))
            # The last second of a 600-frame motion at 120 fps has no complete features: the
            # panel says so without asking (a 400 would be a console error, checked below).
            devtools.evaluate("""(() => { const scrub = document.getElementById('scrub');
                scrub.value = 590; scrub.dispatchEvent(new Event('input')); return true; })()""")
            late = wait_for(devtools, "(t => t.includes('not matchable') ? t : '')"
                            "(document.getElementById('match-status').textContent)",
                            "the unmatchable frame's note", timeout=5)
            check("frames 0:480 are" in late, f"an incomplete frame is not asked for: {late}")

            # A synthesized result: its source segments and transitions on the timeline.
            devtools.call("Page.navigate", url=url + "?result=synth.bvh")
            wait_for(devtools, "window.mocapdbPage && window.mocapdbPage.ready === true && "
                     "window.mocapdbPage.result === 'synth.bvh'", "the result page")
            labels = devtools.evaluate(
                "[...document.querySelectorAll('.source-lane .segment')].map(e => e.textContent)")
            want_labels = [f"{g['key']} frames {g['source'][0]}:{g['source'][1]}" for g in sidecar["segments"]]
            check(labels == want_labels and len(labels) >= 2,
                  f"one source segment per sidecar segment: {labels} (want {want_labels})")
            marks = devtools.evaluate(
                "[...document.querySelectorAll('.transition-lane .transition')].map(e => Number(e.dataset.frame))")
            check(marks == sidecar["transitions"] and len(marks) >= 1,
                  f"a mark at each transition: {marks} (want {sidecar['transitions']})")
            played = devtools.evaluate("window.mocapdbPage.motion.frame_count")
            check(played == sidecar["frame_count"],
                  f"the result plays its {sidecar['frame_count']} frames: {played}")
            time.sleep(0.5)
            result_pixels = canvas_pixels(devtools, "#viewport")
            check(result_pixels["differing"] > 800,
                  f"the result's skeleton is drawn: {result_pixels['differing']} pixels")
            screenshot(devtools, os.path.join(args.out, "result.png"))
            evaluation = json.loads(run(args.mocapdb, "evaluate", synthesized, "--json"))
            animator_checks.check_ground(devtools, check, evaluation, synthesized, args.out)
            last = sidecar["segments"][-1]
            rect = devtools.evaluate("""(() => { const r = [...document.querySelectorAll(
                '.source-lane .segment')].pop().getBoundingClientRect();
                return {x: r.x + r.width / 2, y: r.y + r.height / 2}; })()""")
            for kind, count in (("mousePressed", 1), ("mouseReleased", 1),
                                ("mousePressed", 2), ("mouseReleased", 2)):
                devtools.call("Input.dispatchMouseEvent", type=kind, x=rect["x"], y=rect["y"],
                              button="left", clickCount=count)
            opened = wait_for(devtools, f"window.mocapdbPage.key === {json.dumps(last['key'])} && "
                              f"window.mocapdbPage.frame === {last['source'][0]} && "
                              "window.mocapdbPage.result === null",
                              "the source motion of the last segment", timeout=10)
            check(opened, f"a double click on the last segment opens {last['key']}@{last['source'][0]}")

            path_evaluation = json.loads(run(args.mocapdb, "evaluate", path_result, "--json"))
            animator_checks.check_path_result(devtools, url, check, path_evaluation, args.out)
            animator_checks.check_url(devtools, url, check, first_key, 123, QUERY, args.out)
            animator_checks.check_url_toggles(devtools, url, check, first_key, other_key)

            errors = console_errors(devtools.events)
            check(not errors, f"no console errors: {errors}")
            return 1 if failures else 0
        finally:
            if browser:
                browser.__exit__(None, None, None)
            server.terminate()
            server.wait(timeout=10)


if __name__ == "__main__":
    sys.exit(main())
