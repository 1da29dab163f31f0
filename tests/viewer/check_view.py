#!/usr/bin/env python3
"""Browser test of a graspga view.html page.

Opens the page from disk in headless Chromium (Debian's package) and drives it over the
DevTools protocol on a pipe (--remote-debugging-pipe: no server, no port, no npm), through
the page's own controls: it waits for the page to report that it has drawn, clicks each
entry of its list, and takes a screenshot after each. It checks that

  * the page loaded and drew with no console error and no uncaught exception;
  * the page's first view is the camera's projection: for an input with a camera, its data
    says K and an identity camera pose, and K equals the one given (--expect-k);
  * the object shows where the camera projects it (the model's blue inside the projected
    box of the object, from grasps.json or segments.json, not from the page);
  * for a plan, each grasp's closed hand (green) shows near where the camera projects that
    grasp's palm, and switching grasps changes the picture, near the hand;
  * the file is under 5 MB.

Standard library only. Exit 0 when every check passed; the report says what was measured.

  check_view.py OUT_DIR [--chromium PATH] [--shots DIR] [--expect-k fx,fy,cx,cy]
"""
import argparse
import base64
import fcntl
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib


# --- a PNG decoder (8-bit RGB/RGBA, not interlaced: what Chromium writes) ---------------
def decode_png(data):
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, width = 8, [], None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise ValueError("unexpected PNG format")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    out = bytearray(height * stride)
    prev = bytearray(stride)
    at = 0
    for y in range(height):
        f = raw[at]
        line = bytearray(raw[at + 1:at + 1 + stride])
        at += 1 + stride
        if f == 1:
            for i in range(channels, stride):
                line[i] = (line[i] + line[i - channels]) & 255
        elif f == 2:
            line = bytearray((a + b) & 255 for a, b in zip(line, prev))
        elif f == 3:
            for i in range(stride):
                left = line[i - channels] if i >= channels else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                a = line[i - channels] if i >= channels else 0
                b = prev[i]
                c = prev[i - channels] if i >= channels else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out[y * stride:(y + 1) * stride] = line
        prev = line
    return width, height, channels, out


class Image:
    def __init__(self, png):
        self.w, self.h, self.ch, self.px = decode_png(png)

    def rgb(self, x, y):
        i = (y * self.w + x) * self.ch
        return self.px[i], self.px[i + 1], self.px[i + 2]


def near_hue(ref):
    """A test for pixels of `ref`'s hue, shaded (any brightness from dark to light)."""
    s = float(sum(ref))
    cr = [c / s for c in ref]

    def test(r, g, b):
        t = r + g + b
        return t > 150 and t < 720 and sum(abs(c / t - q) for c, q in zip((r, g, b), cr)) < 0.09
    return test


# The page's colours (apps/view_page.cpp): the model (90, 140, 230), and in segment's page
# each object in the overlay's palette (perception/src/scene_view.cpp).
is_model_blue = near_hue((90, 140, 230))
PALETTE = [(230, 60, 60), (60, 200, 60), (240, 200, 40), (200, 60, 220), (40, 220, 220), (250, 130, 30),
           (140, 90, 250), (120, 120, 120)]


def is_hand_green(r, g, b):  # the closed hand (60, 190, 90), shaded
    return g > 100 and g > r + 45 and g > b + 25


def count(img, box, test, step=1):
    x0, y0, x1, y1 = [int(round(v)) for v in box]
    x0, y0, x1, y1 = max(0, x0), max(0, y0), min(img.w - 1, x1), min(img.h - 1, y1)
    hits = total = 0
    for y in range(y0, y1 + 1, step):
        for x in range(x0, x1 + 1, step):
            total += 1
            hits += test(*img.rgb(x, y))
    return hits, total


# --- Chromium over the DevTools protocol, on a pipe --------------------------------------
class Browser:
    def __init__(self, chromium, width, height):
        self.profile = tempfile.mkdtemp(prefix="graspga-view-")
        to_chrome_r, to_chrome_w = os.pipe()
        from_chrome_r, from_chrome_w = os.pipe()
        # Chromium reads commands on fd 3 and writes replies on fd 4.
        hi = [fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 10) for fd in (to_chrome_r, from_chrome_w)]
        for fd in (to_chrome_r, from_chrome_w):
            os.close(fd)

        def child():
            os.dup2(hi[0], 3)
            os.dup2(hi[1], 4)

        args = [chromium, "--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                "--remote-debugging-pipe", "--no-first-run", "--no-default-browser-check", "--hide-scrollbars",
                "--mute-audio", "--disable-dev-shm-usage", "--user-data-dir=" + self.profile,
                "--window-size=%d,%d" % (width, height)]
        self.proc = subprocess.Popen(args, preexec_fn=child, close_fds=False, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        for fd in hi:
            os.close(fd)
        self.w = os.fdopen(to_chrome_w, "wb", buffering=0)
        self.r = os.fdopen(from_chrome_r, "rb", buffering=0)
        self.buf = b""
        self.next_id = 0
        self.events = []
        self.session = None

    def _read_message(self, deadline):
        while b"\0" not in self.buf:
            if time.time() > deadline:
                raise TimeoutError("Chromium did not answer in time")
            chunk = self.r.read(65536)
            if not chunk:
                raise RuntimeError("Chromium closed the pipe (exit %s)" % self.proc.poll())
            self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def call(self, method, params=None, session=True, timeout=60):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session and self.session:
            msg["sessionId"] = self.session
        self.w.write(json.dumps(msg).encode() + b"\0")
        deadline = time.time() + timeout
        while True:
            m = self._read_message(deadline)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError("%s: %s" % (method, m["error"]))
                return m.get("result", {})
            self.events.append(m)

    def evaluate(self, expr):
        r = self.call("Runtime.evaluate", {"expression": expr, "returnByValue": True})
        if "exceptionDetails" in r:
            raise RuntimeError("page script failed: %s" % r["exceptionDetails"])
        return r["result"].get("value")

    def wait_for(self, expr, timeout=90):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.evaluate(expr):
                return True
            time.sleep(0.1)
        return False

    def errors(self):
        out = []
        for e in self.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.exceptionThrown":
                out.append("exception: " + json.dumps(p.get("exceptionDetails", {}))[:400])
            elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console.error: " + json.dumps(p.get("args", []))[:400])
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                out.append("log: " + p["entry"].get("text", "")[:400])
        return out

    def close(self):
        try:
            self.call("Browser.close", session=False, timeout=10)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        shutil.rmtree(self.profile, ignore_errors=True)


def page_data(html):
    m = re.search(r'<script id="graspga-data" type="application/json">(.*?)</script>', html, re.S)
    if not m:
        raise ValueError("view.html holds no graspga-data script")
    return json.loads(m.group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("page", help="a graspga plan or segment output folder (its view.html), or a page of "
                                 "evaluate --pictures (OUT/pictures/*.html)")
    ap.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    ap.add_argument("--shots", help="write the screenshots there (view_<k>.jpg or .png)")
    ap.add_argument("--shots-format", choices=("jpeg", "png"), default="jpeg")
    ap.add_argument("--expect-k", help="fx,fy,cx,cy the page's first view must use (the input's camera)")
    ap.add_argument("--width", type=int, default=1280)
    ap.add_argument("--height", type=int, default=800)
    args = ap.parse_args()

    page = args.page if args.page.endswith(".html") else os.path.join(args.page, "view.html")
    out_dir = os.path.dirname(page)
    failures = []

    def check(ok, what):
        print(("ok    " if ok else "FAIL  ") + what)
        if not ok:
            failures.append(what)

    size = os.path.getsize(page)
    check(size < 5 * 1024 * 1024, "view.html is %.2f MB (under 5 MB)" % (size / 1048576))
    with open(page, encoding="utf-8") as f:
        data = page_data(f.read())
    v = data["view"]
    X = v["X_CV"]  # column-major 4 x 4: V (the view's optical frame) in C
    R = [[X[c * 4 + r] for c in range(3)] for r in range(3)]
    t = [X[12], X[13], X[14]]
    if args.expect_k:
        k = [float(s) for s in args.expect_k.split(",")]
        ident = all(abs(R[i][j] - (i == j)) < 1e-6 for i in range(3) for j in range(3)) and max(map(abs, t)) < 1e-6
        check(v["real_camera"] and ident, "the first view is the input's camera (identity pose)")
        check(all(abs(a - b) < 1e-6 for a, b in zip([v["fx"], v["fy"], v["cx"], v["cy"]], k)),
              "the first view's K is the camera's: %s" % args.expect_k)

    grasps_path = os.path.join(out_dir, "grasps.json")
    segments_path = os.path.join(out_dir, "segments.json")
    plan = json.load(open(grasps_path)) if os.path.basename(page) == "view.html" and os.path.exists(grasps_path) \
        else None
    evaluation = not plan and not (os.path.basename(page) == "view.html" and os.path.exists(segments_path))
    if evaluation:  # evaluate --pictures: frame O, the truth blue, the view the page's own data gives
        is_target = near_hue((120, 170, 230))
        truth = [m for m in data["meshes"] if m["layer"] == "ground truth"][0]
        raw = base64.b64decode(truth["positions"])
        truth_vertices = [struct.unpack_from("<3f", raw, 12 * i) for i in range(len(raw) // 12)]
        centre_C = v["orbit_target_C"]
        radius = 0.03
    elif plan:
        is_target = is_model_blue
        X_CO = plan["object"]["X_CO"]["matrix"]
        ext = plan["object"]["extent_O_m"]
        radius = plan["object"]["radius_m"]
        centre_C = [X_CO[i][3] + X_CO[i][2] * 0.5 * ext[2] for i in range(3)]
    else:
        seg = json.load(open(segments_path))
        o = seg["objects"][seg["target"]]
        is_target = near_hue(PALETTE[seg["target"] % 8])
        lo, hi = o["bbox_min_m"], o["bbox_max_m"]
        centre_C = [(a + b) / 2 for a, b in zip(lo, hi)]
        radius = 0.5 * math.hypot(hi[0] - lo[0], hi[2] - lo[2])

    browser = Browser(args.chromium, args.width, args.height)
    try:
        browser.call("Target.setDiscoverTargets", {"discover": True}, session=False)
        target = browser.call("Target.createTarget", {"url": "about:blank"}, session=False)["targetId"]
        browser.session = browser.call("Target.attachToTarget", {"targetId": target, "flatten": True},
                                       session=False)["sessionId"]
        for domain in ("Runtime", "Log", "Page"):
            browser.call(domain + ".enable")
        browser.call("Emulation.setDeviceMetricsOverride",
                     {"width": args.width, "height": args.height, "deviceScaleFactor": 1, "mobile": False})
        t0 = time.time()
        browser.call("Page.navigate", {"url": "file://" + os.path.abspath(page)})
        drawn = browser.wait_for("window.graspgaView !== undefined && window.graspgaView.drawn === true")
        check(drawn, "the page reported it had drawn (%.1f s)" % (time.time() - t0))
        if not drawn:
            raise SystemExit(1)
        rect = browser.evaluate("(() => { const r = document.getElementById('view').getBoundingClientRect();"
                                " return [r.left, r.top, r.width, r.height]; })()")
        scale = rect[2] / v["width"]

        def project(p_C):  # the camera's projection, in screenshot pixels
            d = [p_C[i] - t[i] for i in range(3)]
            q = [sum(R[r][i] * d[r] for r in range(3)) for i in range(3)]  # R^T (p - t): in V
            u = v["fx"] * q[0] / q[2] + v["cx"]
            w = v["fy"] * q[1] / q[2] + v["cy"]
            return rect[0] + scale * u, rect[1] + scale * w, q[2]

        def shot(name):
            png = base64.b64decode(browser.call("Page.captureScreenshot", {"format": "png"})["data"])
            if args.shots:  # for docs: JPEG by default, a half of the PNG's size
                if args.shots_format == "jpeg":
                    name = name.replace(".png", ".jpg")
                    png_or_jpg = base64.b64decode(
                        browser.call("Page.captureScreenshot", {"format": "jpeg", "quality": 85})["data"])
                else:
                    png_or_jpg = png
                os.makedirs(args.shots, exist_ok=True)
                with open(os.path.join(args.shots, name), "wb") as f:
                    f.write(png_or_jpg)
            return Image(png)

        def click(js_element):  # a real mouse click on an element the expression returns
            xy = browser.evaluate("(() => { const e = %s; e.scrollIntoView({block: 'center'});"
                                  " const r = e.getBoundingClientRect();"
                                  " return [r.left + r.width / 2, r.top + r.height / 2]; })()" % js_element)
            for kind in ("mousePressed", "mouseReleased"):
                browser.call("Input.dispatchMouseEvent",
                             {"type": kind, "x": xy[0], "y": xy[1], "button": "left", "clickCount": 1})

        items = len(data["items"])
        first = data["selected_item"]
        img = shot("view_%d.png" % max(first, 0))
        if evaluation:  # the truth alone: every other layer switched off through its checkbox
            frames = browser.evaluate("window.graspgaView.frames")
            for layer in [l["name"] for l in data["layers"] if l["visible"] and l["name"] != "ground truth"]:
                click("document.querySelector('#layers input[data-layer=\"%s\"]')" % layer)
            ok = browser.wait_for("window.graspgaView.frames > %d && !Array.from(document.querySelectorAll("
                                  "'#layers input')).some(b => b.checked && b.dataset.layer !== 'ground truth')" % frames)
            check(ok, "the layer checkboxes switched every layer but the truth off")
            time.sleep(0.3)
            img = shot("truth_alone.png")
        cu, cv, cz = project(centre_C)
        r_px = max(6.0, scale * v["fx"] * radius / cz)
        box = (cu - r_px, cv - r_px, cu + r_px, cv + r_px)
        if evaluation:  # the box the truth's vertices project into
            uv = [project(p)[:2] for p in truth_vertices]
            box = (min(p[0] for p in uv), min(p[1] for p in uv), max(p[0] for p in uv), max(p[1] for p in uv))
            cu, cv, r_px = (box[0] + box[2]) / 2, (box[1] + box[3]) / 2, max(box[2] - box[0], box[3] - box[1]) / 2
        hits, total = count(img, box, is_target)
        check(hits > 0.08 * total,
              "the target's model shows where the camera projects it: %d of %d pixels of its colour in the %.0f px "
              "box around (%.0f, %.0f)" % (hits, total, 2 * r_px, cu, cv))
        inside = count(img, box, is_target, step=2)[0]
        far = count(img, (rect[0], rect[1], rect[0] + rect[2] - 1, rect[1] + rect[3] - 1), is_target, step=2)
        check(far[0] - inside < max(inside, 50), "and not elsewhere: %d sampled pixels of its colour outside the box, "
                                                 "%d inside (every 2nd pixel)" % (far[0] - inside, inside))
        if evaluation:  # and back on, for the hands
            for layer in [l["name"] for l in data["layers"] if l["visible"] and l["name"] != "ground truth"]:
                click("document.querySelector('#layers input[data-layer=\"%s\"]')" % layer)
            time.sleep(0.3)
            img = shot("view_%d.png" % max(first, 0))
        previous = img
        order = [first] + [k for k in range(items) if k != first]
        for n, k in enumerate(order):
            if n > 0:
                click("document.querySelectorAll('#items button')[%d]" % k)
                ok = browser.wait_for("window.graspgaView.item === %d" % k, timeout=30)
                check(ok, "clicking list entry %d selected it" % k)
                img = shot("view_%d.png" % k)
                changed = 0
                for y in range(int(rect[1]), int(rect[1] + rect[3]), 2):
                    for x in range(int(rect[0]), int(rect[0] + rect[2]), 2):
                        changed += img.rgb(x, y) != previous.rgb(x, y)
                check(changed > 20, "switching to entry %d changed the picture (%d sampled pixels)" % (k, changed))
                previous = img
            if plan:
                g = plan["pregrasps"][k]
                palm = g["closed_grasp"]["pose_camera"]["position_m"]
                hu, hv, hz = project(palm)
                reach = scale * v["fx"] * 0.16 / hz  # the hand reaches about 16 cm from its palm
                hits, total = count(img, (hu - reach, hv - reach, hu + reach, hv + reach), is_hand_green)
                check(hits > 30, "grasp %d: the closed hand shows near its projected palm (%.0f, %.0f): %d green "
                                 "pixels within %.0f px" % (k, hu, hv, hits, reach))
            if evaluation:
                hits, total = count(img, (rect[0], rect[1], rect[0] + rect[2] - 1, rect[1] + rect[3] - 1),
                                    lambda r, g, b: is_hand_green(r, g, b) or (r > 150 and r > g + 60 and r > b + 60),
                                    step=2)
                check(hits > 30, "entry %d: the closed hand (green: holds, red: fails) shows: %d sampled pixels"
                      % (k, hits))
        errors = browser.errors()
        check(not errors, "no console errors or exceptions" + ("" if not errors else ": " + "; ".join(errors[:5])))
    finally:
        browser.close()
    print("%d check(s) failed" % len(failures) if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
