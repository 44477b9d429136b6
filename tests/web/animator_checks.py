"""The animator's tools of the page (issue 28), checked in the browser test's
Chromium: keys, the view in the URL. Each function takes the DevTools client,
the page's URL and `check(condition, message)`; screenshots go to `out`."""

import json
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
