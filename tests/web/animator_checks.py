"""The animator's tools of the page (issue 28), checked in the browser test's
Chromium: keys, the view in the URL, the floor, contacts, trail, follow and
hover, a path result, compare, the matching debugger and the BVH download. Each function takes the DevTools client,
the page's URL and `check(condition, message)`; screenshots go to `out`."""

import json
import urllib.request
import os

from browser_test import screenshot, wait_for  # noqa: E402

# key -> (code, windowsVirtualKeyCode) for Input.dispatchKeyEvent.
KEYS = {" ": ("Space", 32), "ArrowLeft": ("ArrowLeft", 37), "ArrowRight": ("ArrowRight", 39),
        "Home": ("Home", 36), "End": ("End", 35), "[": ("BracketLeft", 219),
        "]": ("BracketRight", 221)}
SHIFT = 8


def press(devtools, key, shift=False):
    code, virtual = KEYS[key]
    common = dict(key=key, code=code, windowsVirtualKeyCode=virtual, modifiers=SHIFT if shift else 0)
    text = {"text": key} if len(key) == 1 else {}
    devtools.call("Input.dispatchKeyEvent", type="keyDown", **common, **text)
    devtools.call("Input.dispatchKeyEvent", type="keyUp", **common)


def page(devtools, name):
    return devtools.evaluate(f"window.mocapdbPage.{name}")


def frame_after(devtools, key, shift=False):
    press(devtools, key, shift)
    return page(devtools, "frame")


def check_keys(devtools, check, phase_frames):
    """Space, the arrows, Shift+arrows, Home/End and the speed keys."""
    devtools.evaluate("document.activeElement && document.activeElement.blur(); true")
    playing = page(devtools, "playing")
    press(devtools, " ")
    check(page(devtools, "playing") != playing, f"Space toggles play (playing was {playing})")
    if page(devtools, "playing"):
        press(devtools, " ")
    home = frame_after(devtools, "Home")
    check(home == 0, f"Home goes to frame 0: {home}")
    end = frame_after(devtools, "End")
    last = page(devtools, "motion.frame_count") - 1
    check(end == last, f"End goes to the last frame {last}: {end}")
    devtools.evaluate("document.activeElement && document.activeElement.blur(); true")
    frame_after(devtools, "Home")
    right = frame_after(devtools, "ArrowRight")
    right2 = frame_after(devtools, "ArrowRight")
    left = frame_after(devtools, "ArrowLeft")
    check((right, right2, left) == (1, 2, 1), f"Right, Right, Left step one frame: {right}, {right2}, {left}")
    boundaries = sorted(set(f for f in phase_frames if f > 1))
    marked = frame_after(devtools, "ArrowRight", shift=True)
    check(boundaries and marked == boundaries[0],
          f"Shift+Right jumps to the next phase boundary {boundaries[:1]}: {marked}")
    marked2 = frame_after(devtools, "ArrowRight", shift=True)
    back = frame_after(devtools, "ArrowLeft", shift=True)
    check(len(boundaries) > 1 and marked2 == boundaries[1] and back == boundaries[0],
          f"Shift+Right again {boundaries[1:2]}, Shift+Left back {boundaries[:1]}: {marked2}, {back}")
    speed = page(devtools, "speed")
    press(devtools, "]")
    faster = page(devtools, "speed")
    press(devtools, "[")
    press(devtools, "[")
    slower = page(devtools, "speed")
    check(faster > speed > slower, f"] and [ step the speed: {speed} -> {faster}, then {slower}")
    press(devtools, "]")


def check_url(devtools, url, check, key, frame, query_text, out):
    """The URL follows the view, and loading it restores the view."""
    devtools.call("Page.navigate", url=f"{url}?key={key}")
    wait_for(devtools, "window.mocapdbPage && window.mocapdbPage.ready === true", "the page")
    devtools.evaluate("window.mocapdbPage.playing && document.getElementById('play').click(); true")
    devtools.evaluate(f"""(() => {{ const scrub = document.getElementById('scrub');
        scrub.value = {frame}; scrub.dispatchEvent(new Event('input')); return true; }})()""")
    devtools.evaluate(f"""document.getElementById('query-input').value = {json.dumps(query_text)};
        document.getElementById('query-form').requestSubmit(); true""")
    shared = wait_for(devtools, f"""(p => p.get('frame') === '{frame}' && p.get('q') ===
        {json.dumps(query_text)} && p.get('key') === {json.dumps(key)} ? location.href : '')
        (new URLSearchParams(location.search))""", "the view in the URL", timeout=5)
    check(bool(shared), f"the URL names the view: {shared}")
    devtools.call("Page.navigate", url="about:blank")
    devtools.call("Page.navigate", url=shared)
    wait_for(devtools, "window.mocapdbPage && window.mocapdbPage.ready === true", "the shared page")
    restored = devtools.evaluate("""({key: window.mocapdbPage.key, frame: window.mocapdbPage.frame,
        playing: window.mocapdbPage.playing, q: document.getElementById('query-input').value,
        hits: document.querySelectorAll('#hits li').length})""")
    check(restored["key"] == key and restored["frame"] == frame and not restored["playing"]
          and restored["q"] == query_text and restored["hits"] > 0,
          f"loading the URL restores {key}@{frame} paused with the query's hits: {restored}")
    screenshot(devtools, os.path.join(out, "shared-url.png"))


def check_url_toggles(devtools, url, check, key, other_key):
    """A URL with the compared motion, the camera's following and the debugger restores them."""
    devtools.call("Page.navigate", url=f"{url}?key={key}&frame=100&follow=0&ck={other_key}&cs=5&dbg=1")
    wait_for(devtools, "window.mocapdbPage && window.mocapdbPage.ready === true", "the page")
    restored = devtools.evaluate("""({follow: window.mocapdbPage.follow,
        compare: window.mocapdbPage.compare && [window.mocapdbPage.compare.key, window.mocapdbPage.compare.frame],
        debug: document.getElementById('match-debug').checked})""")
    check(restored == {"follow": False, "compare": [other_key, 105], "debug": True},
          f"the URL restores follow off, {other_key} compared 5 frames ahead and the debugger: {restored}")
    drawn = wait_for(devtools, "window.mocapdbDebugger.shown.length", "the debugger from the URL", timeout=10)
    check(drawn == 3, f"the debugger from the URL draws the top 3 matches: {drawn}")


def color_pixels(devtools, rgb, tolerance=40):
    """How many pixels of the main view are within `tolerance` of `rgb`."""
    return devtools.evaluate("""(() => {
      const canvas = document.querySelector('#viewport canvas');
      const copy = document.createElement('canvas');
      copy.width = canvas.width; copy.height = canvas.height;
      const context = copy.getContext('2d');
      context.drawImage(canvas, 0, 0);
      const data = context.getImageData(0, 0, copy.width, copy.height).data;
      let n = 0;
      for (let i = 0; i < data.length; i += 4) {
        if (Math.abs(data[i] - %d) + Math.abs(data[i + 1] - %d) + Math.abs(data[i + 2] - %d) <= %d) n++;
      }
      return n; })()""" % (*rgb, tolerance))


def seek(devtools, frame):
    devtools.evaluate(f"""(() => {{ const scrub = document.getElementById('scrub');
        scrub.value = {frame}; scrub.dispatchEvent(new Event('input')); return true; }})()""")


TRAIL = (0x59, 0xD6, 0x5F)  # web/ground_marks.js TRAIL_COLOR
LEFT_FOOT = (0x4E, 0xA7, 0xFF)  # FOOT_COLORS[0]


def bvh_root_positions(path):
    """The first three channel values of every frame of a BVH whose root's
    channels start Xposition Yposition Zposition (as `mocapdb` writes them)."""
    with open(path) as bvh:
        lines = bvh.read().split("MOTION", 1)[1].strip().splitlines()[2:]
    return [[float(v) for v in line.split()[:3]] for line in lines]


def check_ground(devtools, check, evaluation, bvh, out):
    """On a result shown (from `bvh`): the floor, the feet's contacts as
    `mocapdb evaluate` counts them, the root's trail, the follow toggle and
    joint names on hover."""
    devtools.evaluate("window.mocapdbPage.playing && document.getElementById('play').click(); true")
    feet = devtools.evaluate("""window.mocapdbPage.motion.track.feet.map(f => ({role: f.role,
        contacts: f.contact.reduce((a, b) => a + b, 0)}))""")
    want = {f["role"]: f["contact_frames"] for f in evaluation["feet"]}
    check(len(feet) == 2 and all(abs(f["contacts"] - want[f["role"]]) <= 2 for f in feet),
          f"the contact frames per foot are `mocapdb evaluate`'s (within 2 frames of float32): "
          f"{feet} vs {want}")
    floor = devtools.evaluate("window.mocapdbPage.motion.track.floor")
    grid = devtools.evaluate("window.mocapdbView.gridHeight()")
    check(floor <= evaluation["ground"] + 1e-3 and abs(grid - floor) < 1e-6,
          f"the floor ({grid}) is at the lowest point {floor}, at or below the feet's lowest "
          f"height {evaluation['ground']}")
    planted = devtools.evaluate("""window.mocapdbPage.motion.track.feet[0].contact.indexOf(1)""")
    seek(devtools, planted)
    disc = color_pixels(devtools, LEFT_FOOT)
    state = devtools.evaluate("window.mocapdbPage.planted")
    check("left_foot" in state and disc > 30,
          f"at frame {planted} the left foot is planted and its disc is drawn: {state}, {disc} px")
    trail = devtools.evaluate("window.mocapdbView.trail()")
    roots = bvh_root_positions(bvh)
    far = max(abs(t[0] - r[0]) + abs(t[2] - r[2]) for t, r in zip(trail, roots))
    check(len(trail) == len(roots) and far < 1e-3 and all(abs(t[1] - floor) < 1 for t in trail),
          f"the trail has the root's ground position at every frame of the BVH, on the floor: "
          f"{len(trail)} points of {len(roots)}, largest difference {far:.2g}")
    screenshot(devtools, os.path.join(out, "ground.png"))

    devtools.evaluate("document.activeElement && document.activeElement.blur(); true")
    camera = devtools.evaluate("window.mocapdbView.camera()")
    press_char(devtools, "f")
    frame_after(devtools, "End")
    still = devtools.evaluate("window.mocapdbView.camera()")
    follow = page(devtools, "follow")
    check(not follow and still == camera, f"f stops following: the camera stays at {still}")
    press_char(devtools, "f")
    frame_after(devtools, "Home")
    moved = devtools.evaluate("window.mocapdbView.camera()")
    check(page(devtools, "follow") and moved != still,
          f"f follows again: the camera moves with the root ({still} -> {moved})")

    head = devtools.evaluate("window.mocapdbPage.motion.names.indexOf('Head')")
    at = devtools.evaluate(f"window.mocapdbView.pointOnScreen({head})")
    devtools.call("Input.dispatchMouseEvent", type="mouseMoved", x=at["x"], y=at["y"])
    label = wait_for(devtools, "(e => !e.hidden && e.textContent)(document.getElementById('joint-label'))",
                     "the joint label", timeout=5)
    check(label == "Head", f"hovering the head's sphere names it: {label}")
    screenshot(devtools, os.path.join(out, "hover.png"))


def press_char(devtools, char):
    devtools.call("Input.dispatchKeyEvent", type="keyDown", key=char, text=char,
                  code=f"Key{char.upper()}", windowsVirtualKeyCode=ord(char.upper()))
    devtools.call("Input.dispatchKeyEvent", type="keyUp", key=char, code=f"Key{char.upper()}",
                  windowsVirtualKeyCode=ord(char.upper()))


PATH_COLOR = (0xFF, 0xD8, 0x4D)  # web/ground_marks.js PATH_COLOR


def check_path_result(devtools, url, check, evaluation, out):
    """A path-synthesis result: its path drawn, and its error as `mocapdb evaluate` gives it."""
    devtools.call("Page.navigate", url=url + "?result=path.bvh&frame=0")
    wait_for(devtools, "window.mocapdbPage && window.mocapdbPage.ready === true && "
             "window.mocapdbPage.result === 'path.bvh'", "the path result")
    status = devtools.evaluate("document.getElementById('status').textContent")
    error = evaluation["path_error"]
    want = f"error mean {error['mean']:.3f}, max {error['max']:.3f}, end {error['end']:.3f}"
    check(want in status, f"the path result says its path error as `mocapdb evaluate`: '{status}' (want '{want}')")
    drawn = color_pixels(devtools, PATH_COLOR)
    check(drawn > 100, f"the requested path is drawn: {drawn} pixels of its color")
    screenshot(devtools, os.path.join(out, "path-result.png"))


def grouped(ranked, window, k):
    """spec/http.md's `group` over a ranked match list: each match farther than
    `window` frames from every better one kept of its motion, at most k."""
    kept = []
    for match in ranked:
        if len(kept) == k:
            break
        if not any(m["key"] == match["key"] and abs(m["frame"] - match["frame"]) <= window
                   for m in kept):
            kept.append(match)
    return kept


def check_not_own(check, status, key):
    """The selection status 'KEY frames a:b -> CHOSEN frames c:d ...' chose no
    segment of KEY overlapping frames b - (b - a) to b + (b - a), the current
    motion's own."""
    before, after = status.split(" -> ")
    a, b = (int(f) for f in before.split(" frames ")[1].split(":"))
    chosen_key, chosen = after.split(" frames ", 1)
    c, d = (int(f) for f in chosen.split()[0].split(":"))
    own = chosen_key == key and c < b + (b - a) and d > a
    check(not own, f"the selection is not the motion's own segment: {chosen_key} frames {c}:{d}")


COMPARE = (0xF2, 0x8E, 0x2B)  # web/compare.js COMPARE_COLOR


def check_compare(devtools, check, other_key, first_match, out):
    """A second motion in the view, in step; then a match of the current frame."""
    frame = page(devtools, "frame")
    devtools.evaluate(f"""(() => {{ const s = document.getElementById('compare-key');
        s.value = {json.dumps(other_key)}; s.dispatchEvent(new Event('change')); return true; }})()""")
    shown = wait_for(devtools, f"(c => c && c.key === {json.dumps(other_key)} ? c : null)"
                     "(window.mocapdbPage.compare)", "the compared motion")
    check(shown["frame"] == frame, f"{other_key} is compared at the page's frame {frame}: {shown}")
    devtools.evaluate("document.activeElement && document.activeElement.blur(); true")
    press(devtools, "ArrowRight")
    stepped = page(devtools, "compare.frame")
    check(stepped == frame + 1, f"the compared motion steps with the page: {stepped}")
    drawn = color_pixels(devtools, COMPARE)
    lane = devtools.evaluate("(e => e && e.textContent)(document.querySelector('.compare-lane .lane-label'))")
    check(drawn > 300 and lane == f"compare {other_key}",
          f"the compared figure is drawn ({drawn} pixels of its color) with its lane '{lane}'")
    screenshot(devtools, os.path.join(out, "compare.png"))
    press(devtools, "ArrowLeft")
    here = f"{page(devtools, 'key')}@{frame}:"
    wait_for(devtools, f"document.getElementById('match-status').textContent.startsWith({json.dumps(here)})"
             " && !window.mocapdbMatches.busy", "the matches of the frame again")
    devtools.evaluate("document.querySelector('#matches li button.compare').click(); true")
    candidate = wait_for(devtools, f"(c => c && c.key === {json.dumps(first_match['key'])} && "
                         f"c.frame === {first_match['frame']} ? c : null)(window.mocapdbPage.compare)",
                         "the compared match", timeout=10)
    check(bool(candidate), f"a match's compare button shows {first_match['key']}@{first_match['frame']} "
          f"in step with frame {frame}: {candidate}")


SNAPSHOT = """(() => {
  const canvas = document.querySelector('#viewport canvas');
  const copy = document.createElement('canvas');
  copy.width = canvas.width; copy.height = canvas.height;
  const context = copy.getContext('2d');
  context.drawImage(canvas, 0, 0);
  const data = context.getImageData(0, 0, copy.width, copy.height).data;
  const before = window.__snapshot;
  window.__snapshot = data;
  if (!before) return 0;
  let changed = 0;
  for (let i = 0; i < data.length; i += 4) {
    if (Math.abs(data[i] - before[i]) + Math.abs(data[i + 1] - before[i + 1]) +
        Math.abs(data[i + 2] - before[i + 2]) > 30) changed++;
  }
  return changed; })()"""


def check_debugger(devtools, check, listed, out):
    """The debug box draws the top matches (the best as a ghost) in the main view."""
    devtools.evaluate("window.__snapshot = null; true")
    devtools.evaluate(SNAPSHOT)
    devtools.evaluate("document.getElementById('match-debug').click(); true")
    want = [{"key": k, "frame": f} for k, f in listed[:3]]
    shown = wait_for(devtools, f"(s => JSON.stringify(s) === {json.dumps(json.dumps(want, separators=(',', ':')))}"
                     " ? s : null)(window.mocapdbDebugger.shown)", "the debugger's candidates", timeout=10)
    changed = devtools.evaluate(SNAPSHOT)
    check(bool(shown) and changed > 200,
          f"the debugger draws the top 3 matches {want} over the figure: {changed} pixels changed")
    bars = devtools.evaluate("[...document.querySelectorAll('#matches li .cost-bars')]"
                             ".map(b => b.children.length)")
    check(bool(bars) and all(n >= 1 for n in bars),
          f"each listed match shows its cost per feature as bars: {bars}")
    screenshot(devtools, os.path.join(out, "debugger.png"))
    devtools.evaluate("document.getElementById('match-debug').click(); true")
    wait_for(devtools, "window.mocapdbDebugger.shown.length === 0", "the debugger cleared", timeout=10)
    check(devtools.evaluate(SNAPSHOT) > 200, "unticking debug removes the candidates")


def check_download(devtools, check, mocapdb_export):
    """The BVH link downloads what `mocapdb export` writes for the motion shown."""
    href = devtools.evaluate("document.getElementById('download').href")
    direct = urllib.request.build_opener(urllib.request.ProxyHandler({}))
    body = direct.open(href).read()
    want = mocapdb_export(page(devtools, "key"))
    check(body == want, f"the BVH link ({href}) is `mocapdb export`'s file: {len(body)} of {len(want)} bytes")
