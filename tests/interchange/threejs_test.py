"""three.js plays an exported .glb as mocapdb computes it: headless Chromium (Debian's chromium,
driven over the DevTools protocol by tests/web/cdp.py) loads Debian's three.js r111 GLTFLoader
(libjs-three, an ES module under /usr/share/javascript/three), plays the file's animation with an
AnimationMixer and reports every joint's world position at frame times and between frames; each
equals mocapdb's forward kinematics (`get --positions`, `--at T --interpolate` between frames)
within 1e-4 m. The files also pass the Khronos glTF Validator.

Exit status: 0 pass, 1 fail, 77 skipped (no chromium or no three.js)."""

import argparse
import functools
import http.server
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import threading

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "web"))
from browser_test import Chromium, wait_for  # noqa: E402

THREE = pathlib.Path("/usr/share/javascript/three")
TOLERANCE_M = 1e-4

PAGE = """<!doctype html><meta charset="utf-8"><title>glb</title>
<script type="module">
import * as THREE from '/three/build/three.module.js';
import { GLTFLoader } from '/three/examples/jsm/loaders/GLTFLoader.js';
// World positions of glTF nodes 0..count-1 (mocapdb writes joint j as node j) at each time.
window.sample = async (url, count, times) => {
  const gltf = await new Promise((resolve, reject) =>
      new GLTFLoader().load(url, resolve, undefined, reject));
  const nodes = await Promise.all(
      Array.from({length: count}, (_, j) => gltf.parser.getDependency('node', j)));
  const mixer = new THREE.AnimationMixer(gltf.scene);
  const action = mixer.clipAction(gltf.animations[0]);
  action.setLoop(THREE.LoopOnce);
  action.clampWhenFinished = true;
  action.play();
  const result = [];
  const v = new THREE.Vector3();
  for (const t of times) {
    mixer.setTime(t);
    gltf.scene.updateMatrixWorld(true);
    result.push(nodes.map((node) => node.getWorldPosition(v).toArray()));
  }
  return {result, revision: THREE.REVISION, bones: nodes.filter((n) => n.isBone).length};
};
window.ready = true;
</script>"""


def run(*args):
    result = subprocess.run(args, capture_output=True, text=True, timeout=120)
    if result.returncode != 0:
        sys.exit(f"FAIL: {' '.join(map(str, args))}: {result.stderr}")
    return result.stdout


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def serve(directory):
    handler = functools.partial(QuietHandler, directory=directory)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def nominal_frame_time(frame_time):
    """spec/sampling.md 1.1, written again here: 1/N (or an NTSC 1001/(1000 k)) when exactly one
    lies within half a unit of the frame time's last decimal; the frame time itself otherwise."""
    decimals = len(repr(frame_time).split(".")[1]) if "." in repr(frame_time) else 0
    r = 0.5 * 10.0 ** -decimals * (1 + 1e-9)
    for candidates in ([1.0 / n for n in range(1, 100001)],
                       [1001.0 / (1000 * k) for k in range(1, 100001)]):
        near = [c for c in candidates if abs(c - frame_time) <= r]
        if len(near) == 1:
            return near[0]
    return frame_time


def reference(mocapdb, db, key, frames, mids, frame_time, scale):
    """mocapdb's world positions in metres: frames exactly, and mid-frame times interpolated."""
    out = []
    for f in frames:
        got = json.loads(run(mocapdb, "get", db, key, "--frames", f"{f}:{f + 1}", "--positions",
                             "--json"))
        out.append([[c * scale for c in p] for p in got["frames"][0]["positions"]])
    for f in mids:
        got = json.loads(run(mocapdb, "get", db, key, "--at", repr((f + 0.5) * frame_time),
                             "--interpolate", "--positions", "--json"))
        out.append([[c * scale for c in p] for p in got["frames"][0]["positions"]])
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--mocapdb", required=True)
    parser.add_argument("--data", default="")
    parser.add_argument("--chromium", default=shutil.which("chromium") or "")
    args = parser.parse_args()
    if not args.chromium or not os.path.exists(args.chromium):
        print("SKIP: chromium is not installed (scripts/install-deps installs Debian's chromium)")
        return 77
    if not (THREE / "examples/jsm/loaders/GLTFLoader.js").exists():
        print("SKIP: three.js is not installed (scripts/install-deps installs libjs-three)")
        return 77
    with tempfile.TemporaryDirectory(prefix="mocapdb-threejs-") as work:
        site = pathlib.Path(work) / "site"
        site.mkdir()
        (site / "three").symlink_to(THREE)
        (site / "index.html").write_text(PAGE)
        corpus = pathlib.Path(work) / "corpus"
        run(args.mocapdb, "generate", corpus, "--motions", "1", "--frames", "120", "--seed", "9")
        inputs = [(next(corpus.glob("*.bvh")), "cmu", 0.0254 / 0.45)]
        iclone = pathlib.Path(args.data) / "bvh/cmu-iclone/006/006_01.bvh"
        if args.data and iclone.exists():
            inputs.append((iclone, "cm", 0.01))
        db = str(pathlib.Path(work) / "db.mocap")
        run(args.mocapdb, "import", db, *[str(p) for p, _, _ in inputs], "--no-features")
        server = serve(str(site))
        failures = 0
        with Chromium(work, args.chromium) as devtools:
            devtools.call("Page.navigate", url=f"http://127.0.0.1:{server.server_port}/index.html")
            wait_for(devtools, "window.ready === true", "the page's modules")
            for path, unit, scale in inputs:
                key = path.stem
                run(args.mocapdb, "export", db, key, str(site / f"{key}.glb"), "--unit", unit)
                info = json.loads(run(args.mocapdb, "get", db, key, "--frames", "0:1", "--json"))
                # The glb's key times and `get --at` both use the nominal frame time.
                joints = len(info["joints"])
                frame_time = nominal_frame_time(info["frame_time"])
                count = int(run(args.mocapdb, "list", db).split(key + "\t")[1].split("\t")[0])
                frames = sorted({0, 1, count // 3, count // 2, count - 2})
                mids = sorted({0, count // 4, count - 3})
                times = [f * frame_time for f in frames] + [(f + 0.5) * frame_time for f in mids]
                played = devtools.evaluate(
                    f"window.sample('/{key}.glb', {joints}, {json.dumps(times)})")
                expected = reference(args.mocapdb, db, key, frames, mids, frame_time, scale)
                worst = max(abs(a - b) for got, want in zip(played["result"], expected)
                            for p, q in zip(got, want) for a, b in zip(p, q))
                print(f"{key}: three.js r{played['revision']}, {played['bones']} bones, "
                      f"{joints} joints x {len(times)} times, worst |three.js - mocapdb| = "
                      f"{worst:.3g} m")
                if worst > TOLERANCE_M:
                    print(f"FAIL: {key}: {worst} m > {TOLERANCE_M} m")
                    failures += 1
        server.shutdown()
        # Every file a test writes passes the glTF Validator too (when it is installed).
        validator = pathlib.Path(__file__).with_name("gltf_validate.js")
        checked = subprocess.run(["node", str(validator), *map(str, site.glob("*.glb"))],
                                 capture_output=True, text=True)
        if checked.returncode == 77:
            print(f"note: {checked.stderr.strip()}: the glb files were not validated")
        elif checked.returncode != 0:
            print(f"FAIL: the glTF Validator: {checked.stdout}{checked.stderr}")
            failures += 1
        return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
