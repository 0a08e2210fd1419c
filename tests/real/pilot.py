"""The pilot: Active Motion in a windowed Blender, as an animator uses it, with xdotool.

    real-blender x11 python3 tests/real/pilot.py --user out/real/user

Starts Blender with the installed extension and the driver (tests/real/driver.py), then:
  sidebar    the driver opens the 3D viewport's sidebar and reports the regions' geometry
  tab        click down the sidebar's tab strip until the driver reports the "Active Motion" tab open
  sections   hover down the sidebar, page by page (mouse wheel), and ask the driver what is under the
             pointer (hovering changes nothing), to find every task's fields and its "Simulate ..."
             button; screenshots of the sidebar (sidebar.png) and of all its sections (sidebar-all.png)
  settings   the driver sets swing settings, as typing in the fields would (one undo step); the run
             to be cancelled is long (ESC_SECONDS)
  progress   click "Simulate Swing"; mid-run screenshot; the driver reads back the status text
  esc        Esc cancels; the scene is exactly as before (objects, actions, frame range)
  rehearsal  click "Simulate Juggle" for a siteswap rehearsed at its default tempo: the status bar shows
             "Juggle: rehearsing tempo K of M"; Esc leaves the scene as it was
  bake       seconds back to 40, click "Simulate Swing" again and let it run to the end: the rig is baked
  undo       one Ctrl+Z removes the whole bake; Ctrl+Shift+Z brings it back
  save-quit  save (the driver: File > Save As), quit with Ctrl+Q
  reopen     a new Blender opens the file: settings and animation (keys, evaluated bones) as saved
  viewport   a frame of the baked swing in the viewport (swing-viewport.png)
  log        no Python traceback in Blender's output

Each step prints "ok" or "FAIL" with what was seen; a step whose prerequisite failed prints FAIL too,
saying which. Exit status 1 when any step failed. Nothing waits a fixed time where a condition can be
polled: every wait polls a file the driver writes.
"""
import argparse
import json
import os
import re
import sys
import time
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from blender_ui import Blender, Failure, Screen, mean_abs_diff, stack, wait_until  # noqa: E402

TASK_SETTINGS = {"start_angle": 15.0, "seed": 3, "seconds": 40.0}  # for the bake; must survive save, reopen
ESC_SECONDS = 240.0   # the run cancelled with Esc is long, so that Esc lands well before its end
REHEARSED = "71"      # a siteswap whose rehearsal tries every tempo (each drops a ball): 40 s of it
POSE_FRAMES = [1, 60, 240, 480, 961]              # evaluated bone positions compared after reopening


class Pilot:
    def __init__(self, args):
        self.args = args
        self.out = args.out            # JSON, logs and the saved .blend
        self.shots = args.shots        # the screenshots
        os.makedirs(self.out, exist_ok=True)
        os.makedirs(self.shots, exist_ok=True)
        self.env = {"BLENDER_USER_RESOURCES": args.user}
        self.blender = None
        self.screen = None
        self.geo = None
        self.found = {}
        self.results = []

    # ------------------------------------------------------------ bookkeeping

    def run(self, steps):
        failed = set()
        for name, fn, needs in steps:
            start = time.time()
            missing = [n for n in needs if n in failed]
            if missing:
                failed.add(name)
                self.report(name, False, f"not run: it needs step {', '.join(missing)}, which failed", 0.0)
                continue
            try:
                detail = fn()
                self.report(name, True, detail, time.time() - start)
            except Failure as e:
                failed.add(name)
                self.report(name, False, str(e), time.time() - start)
                self._evidence(name)
            except Exception:  # noqa: BLE001 - a bug in the test itself is a failure too, with its traceback
                failed.add(name)
                self.report(name, False, "error in the pilot:\n" + traceback.format_exc(), time.time() - start)
                self._evidence(name)
        if self.blender is not None:
            self.blender.kill()
        with open(os.path.join(self.out, "results.json"), "w") as f:
            json.dump(self.results, f, indent=1)
        return not failed

    def report(self, name, ok, detail, seconds):
        self.results.append({"step": name, "ok": ok, "detail": detail, "seconds": round(seconds, 2)})
        print(f"{'ok  ' if ok else 'FAIL'} ui/{name} ({seconds:.1f} s): {detail}", flush=True)

    def _evidence(self, name):
        """After a failure: a screenshot and the end of Blender's log, for whoever reads the report."""
        try:
            print(f"     screenshot: {Screen.shot(os.path.join(self.out, f'failed-{name}.png'))}")
        except Exception as e:  # noqa: BLE001
            print(f"     (no screenshot: {e})")
        if self.blender is not None:
            print("     Blender's log ends:\n" + "\n".join("       " + line for line in
                                                       self.blender.tail(15).splitlines()))

    def save_json(self, name, data):
        path = os.path.join(self.out, name)
        with open(path, "w") as f:
            json.dump(data, f, indent=1, sort_keys=True)
        return path

    # ------------------------------------------------------------ helpers on the live Blender

    def launch(self, tag, blend=None):
        self.blender = Blender(os.path.join(self.out, f"io-{tag}"), os.path.join(self.out, f"blender-{tag}.log"),
                               self.env, blend=blend, extra=["--hide-splash"])
        hello = self.blender.ask("hello", timeout=120)
        # drawn twice: the window is on the screen (the first start compiles shaders for a while)
        self.blender.wait_state("Blender's first frames on the screen", lambda s: s["draws"]["WINDOW"] >= 2, 120)
        self.geo = self.blender.ask("geometry")
        self.screen = Screen(self.geo["window"])
        return hello

    def redrawn(self, frames=2, timeout=20):
        """Wait until the viewport has drawn `frames` more times (what was changed is on the screen)."""
        for _ in range(frames):
            n = self.blender.ask("redraw")["draws"]
            self.blender.wait_state("a redraw", lambda s: s["draws"]["WINDOW"] > n, timeout)

    def settle(self):
        """One round trip: Blender has handled every X event sent so far (xdotool returns after sending)."""
        return self.blender.ask("state")

    def viewport_point(self):
        r = self.geo["view3d"]["window_region"]
        return r["x"] + r["width"] * 0.35, r["y"] + r["height"] * 0.5

    def status_bar_box(self):
        """The status bar: the window's strip below the lowest area (a global area, not in screen.areas)."""
        bottom = min(a["y"] for a in self.geo["areas"])
        if bottom < 10:
            raise Failure(f"no status bar below the areas (lowest area starts at y={bottom})")
        return self.screen.region_box({"x": 0, "y": 0, "width": self.geo["window"]["width"], "height": bottom})

    def click_button(self, task):
        """Click a task's "Simulate ..." button, after checking by hovering that it is under the pointer."""
        sec = self.found["sections"][task]
        x, y = self.found["x"], self.scroll_into_view(sec["view_y"])
        self.screen.move(x, y)
        self.settle()
        under = self.blender.ask("under_pointer")
        if under["command"] != sec["command"]:
            raise Failure(f"before clicking, the pointer at ({x:.0f}, {y:.0f}) is over {under}, "
                          f"not the {sec['command']} button")
        self.screen.click(x, y)

    def dump(self, name, poses=False):
        data = self.blender.ask("dump", poses=POSE_FRAMES if poses else None)
        self.save_json(name, data)
        return data

    # ------------------------------------------------------------ the steps

    def step_start(self):
        hello = self.launch("first")
        mine = [a for a in hello["addons"] if a.endswith(".active_motion")]
        if not mine:
            raise Failure(f"the extension is not enabled in the windowed Blender; add-ons: {hello['addons']}")
        return (f"Blender {hello['version']} (Python {hello['python']}) on the screen after "
                f"{time.time() - self.blender.started:.1f} s, {mine[0]} enabled")

    def step_sidebar(self):
        self.blender.ask("open_sidebar")
        wait_until("the sidebar to get a size",
                   lambda: (self.blender.ask("geometry")["view3d"]["sidebar"] or {}).get("width", 0) > 1, 10)
        self.redrawn()
        self.geo = self.blender.ask("geometry")
        side = self.geo["view3d"]["sidebar"]
        self.save_json("geometry.json", self.geo)
        return (f"sidebar region {side['width']}x{side['height']} at ({side['x']}, {side['y']}), "
                f"aligned {side['alignment']}, tab {side['active_panel_category']!r}, UI scale "
                f"{self.geo['ui_scale']:.3f} (widget unit {self.geo['widget_unit']} px); geometry.json")

    def step_tab(self):
        """Click down the tab strip (on the sidebar's outer edge) until "Active Motion" is the open tab."""
        side, unit = self.geo["view3d"]["sidebar"], self.geo["widget_unit"]
        edge = side["x"] + side["width"] - 0.6 * unit if side["alignment"] == "RIGHT" else side["x"] + 0.6 * unit
        top = side["y"] + side["height"]
        seen = []
        for dy in range(int(0.3 * unit), side["height"], max(4, int(unit / 2))):
            x, y = edge, top - dy
            for attempt in range(2):  # a click that lands while Blender is busy drawing may need a second
                self.screen.move(x, y)
                before = self.settle()["active_panel_category"]
                self.screen.click(x, y)
                now = self.settle()["active_panel_category"]
                if now != before or now == "Active Motion" or attempt:
                    break
            if not seen or seen[-1][0] != now:
                seen.append((now, round(y)))
            if now == "Active Motion":
                self.found["tab"] = (x, y)
                self.redrawn()
                geo = self.blender.ask("geometry")
                self.save_json("geometry.json", dict(geo, tab_click={"x": x, "y": y, "tabs_seen": seen}))
                return (f"clicked the tab strip at x={x:.0f} from the top; tabs met (name, y): {seen}; "
                        f"driver: active_panel_category = {geo['view3d']['sidebar']['active_panel_category']!r}")
        raise Failure(f"no 'Active Motion' tab on the sidebar's tab strip; tabs met (name, y): {seen}")

    def step_sections(self):
        """Hover down the sidebar, page by page (the mouse wheel scrolls it), and ask the driver what is under
        the pointer at each height: every task's fields and its "Simulate ..." button. Screenshots: the
        first page with the tabs (sidebar.png), and all pages stacked (sidebar-all.png)."""
        side, unit = self.geo["view3d"]["sidebar"], self.geo["widget_unit"]
        x = side["x"] + side["width"] * 0.45
        top = side["y"] + side["height"]
        rows = []   # [view y (top..bottom), what] runs of the same thing under the pointer
        pages = []  # (screenshot of the panels, the view's top)
        self.sidebar_to_top()
        while True:
            view = self.blender.ask("sidebar_view")
            for dy in range(2, side["height"], max(3, int(unit / 4))):
                y = top - dy
                self.screen.move(x, y)
                self.settle()
                under = self.blender.ask("under_pointer")
                what = (f"command {under['command']}" if under["command"] else
                        f"field {under['property']['path']}" if under["property"] else None)
                vy = view["top"] - dy
                if rows and rows[-1][1] == what and rows[-1][0][-1] >= vy:
                    rows[-1][0].append(vy)
                elif not rows or vy < rows[-1][0][-1]:   # below what the earlier pages covered
                    rows.append(([vy], what))
            self.screen.move(*self.viewport_point())  # no hover highlight in the screenshot
            self.redrawn()
            n = len(pages)
            if n == 0:
                Screen.shot(os.path.join(self.shots, "sidebar.png"))
            panels = dict(side, width=side["width"] - int(round(1.1 * unit)))
            if side["alignment"] != "RIGHT":
                panels["x"] = side["x"] + int(round(1.1 * unit))
            pages.append((Screen.shot(os.path.join(self.out, f"sidebar-page-{n}.png"),
                                      self.screen.region_box(panels)), view["top"]))
            if not self.scroll_sidebar(0.8 * side["height"]):
                break
        stacked = stack([(png, int(round(pages[0][1] - vtop))) for png, vtop in pages],
                        os.path.join(self.shots, "sidebar-all.png"))
        sections, fields = [], []
        for ys, what in rows:
            m = re.fullmatch(r"command bpy\.ops\.active_motion\.simulate_(\w+)\(\)", what or "")
            if what and what.startswith("field ") and what[6:] not in fields:
                fields.append(what[6:])
            if m:
                sections.append({"task": m.group(1), "command": what.split(" ", 1)[1],
                                 "view_y": sum(ys) / len(ys), "fields": fields})
                fields = []
        self.found["sections"] = {sec["task"]: sec for sec in sections}
        self.found["x"] = x
        self.save_json("sidebar-rows.json", {"rows": [{"view_y": [max(ys), min(ys)], "under_pointer": w}
                                                     for ys, w in rows], "sections": sections,
                                            "pages": [{"png": p, "view_top": t} for p, t in pages]})
        self.sidebar_to_top()
        if "swing" not in self.found["sections"]:
            raise Failure(f"no 'Simulate Swing' button found by hovering; sections found: {sections}")
        fields = self.found["sections"]["swing"]["fields"]
        missing = [f for f in ("schedule", "start_angle", "seconds") if f not in fields]
        if missing:
            raise Failure(f"the Swing section lacks the fields {missing}: {self.found['sections']['swing']}")
        tasks = self.args.tasks.split(",") if self.args.tasks else []
        without = [t for t in tasks if t not in self.found["sections"]]
        return ("task sections (fields, then the Simulate button), top to bottom: "
                + "; ".join(f"{sec['task']}: {len(sec['fields'])} fields {sec['fields']}" for sec in sections)
                + (f"; command-line tasks with no section yet: {without}" if without else "")
                + f"; {len(pages)} sidebar page(s); screenshots {self.shots}/sidebar.png, {stacked}")

    def sidebar_to_top(self):
        while self.scroll_sidebar(-10_000):
            pass

    def scroll_sidebar(self, pixels):
        """Scroll the sidebar with the mouse wheel by about `pixels` (negative: up); False if it did not move."""
        side = self.geo["view3d"]["sidebar"]
        x, y = side["x"] + side["width"] * 0.45, side["y"] + side["height"] * 0.5
        start = last = self.blender.ask("sidebar_view")["top"]
        while abs(last - start) < abs(pixels):
            self.screen.wheel(x, y, down=pixels > 0)
            self.settle()
            now = self.blender.ask("sidebar_view")["top"]
            if now == last:
                break
            last = now
        return last != start

    def scroll_into_view(self, view_y):
        """Scroll the sidebar until the view's height view_y is well inside it; its window y then."""
        side = self.geo["view3d"]["sidebar"]
        top = side["y"] + side["height"]
        margin = self.geo["widget_unit"] * 0.6  # half a button, and a little
        for _ in range(50):
            view = self.blender.ask("sidebar_view")
            y = top - (view["top"] - view_y)
            if side["y"] + margin <= y <= top - margin:
                return y
            # below the middle: scroll down (positive) by the distance to the middle; above: up
            if not self.scroll_sidebar((side["y"] + side["height"] / 2) - y):
                break
        raise Failure(f"could not scroll the sidebar to show view height {view_y}")

    def step_settings(self):
        values = dict(TASK_SETTINGS, seconds=ESC_SECONDS)
        got = self.blender.ask("set", task="swing", values=values)
        if any(abs(got[k] - v) > 1e-6 for k, v in values.items()):
            raise Failure(f"settings asked {values}, the scene has {got}")
        self.before = self.dump("before.json")
        self.screen.move(*self.viewport_point())
        self.redrawn()
        self.idle_bar = Screen.shot(os.path.join(self.out, "statusbar-idle.png"), self.status_bar_box())
        return (f"swing settings {got} (one undo step); scene dumped to before.json: "
                f"{len(self.before['objects'])} objects, {len(self.before['actions'])} actions, "
                f"frames {self.before['frame_start']}-{self.before['frame_end']}")

    def step_progress(self):
        self.click_button("swing")
        self.blender.wait_state("the Simulate Swing operator to run (modal)", lambda s: s["simulating"], 20)
        first = self.blender.wait_state(
            "progress of at least 10% shown in the status bar",
            lambda s: not s["simulating"] or ((s["operator"]["fraction"] or 0) >= 0.1
                                             and (s["status_text"] or "").startswith("Simulating swing:")), 60)
        if not first["simulating"]:
            raise Failure("the run ended before a mid-run screenshot could be taken")
        shot = Screen.shot(os.path.join(self.shots, "progress.png"))
        bar = Screen.shot(os.path.join(self.shots, "progress-statusbar.png"), self.status_bar_box())
        after = self.settle()
        if not after["simulating"]:
            raise Failure("the run had ended by the time the screenshot was taken")
        self.mid_run = after
        diff = mean_abs_diff(self.idle_bar, bar)
        if diff < 0.002:
            raise Failure(f"the status bar in the screenshot looks as when idle (difference {diff:.4f})")
        f0, f1 = first["operator"]["fraction"], after["operator"]["fraction"]
        if not f1 > f0:
            raise Failure(f"no progress across the screenshot: {f0:.3f} then {f1:.3f}")
        return (f"running modally: {after['running']}; status text before/after the screenshot "
                f"{first['status_text']!r} / {after['status_text']!r}; status bar differs from idle by "
                f"{diff:.3f} (MAE); screenshots {shot}, {bar}")

    def step_esc(self):
        self.screen.key("Escape", *self.viewport_point())
        end = self.blender.wait_state("the run to stop after Esc", lambda s: not s["simulating"], 20)
        history = self.blender.ask("status_history")["history"]
        if end["status_text"] is not None:
            raise Failure(f"the status bar still says {end['status_text']!r} after Esc")
        after = self.dump("after-esc.json")
        diffs = compare(self.before, after, ("objects", "actions", "collections", "frame_start", "frame_end",
                                             "fps", "settings"))
        if diffs:
            raise Failure("Esc changed the scene: " + "; ".join(diffs))
        last = [t for _, t in history if t][-1:]
        return (f"cancelled at {self.mid_run['operator']['fraction']:.0%} or later (last status {last}); "
                f"after-esc.json equals before.json (objects, actions, collections, frame range, settings)")

    def step_rehearsal(self):
        """Simulate Juggle at a default tempo its rehearsal does not keep (REHEARSED): the status bar shows
        each tempo tried before the simulation, and Esc leaves the scene as it was."""
        values = {"mode": "PATTERN", "pattern": REHEARSED, "seconds": ESC_SECONDS}
        got = self.blender.ask("set", task="juggle", values=values)
        if got != values:
            raise Failure(f"juggle settings asked {values}, the scene has {got}")
        before = self.dump("before-rehearsal.json")
        self.click_button("juggle")
        seen = self.blender.wait_state(
            "the status bar to show the juggler rehearsing",
            lambda s: not s["simulating"] or (s["status_text"] or "").startswith("Juggle: rehearsing tempo"), 60)
        bar = Screen.shot(os.path.join(self.shots, "rehearsal-statusbar.png"), self.status_bar_box())
        self.screen.key("Escape", *self.viewport_point())
        end = self.blender.wait_state("the run to stop after Esc", lambda s: not s["simulating"], 20)
        texts = [t for _, t in self.blender.ask("status_history")["history"] if t]
        rehearsed = [t for t in texts if t.startswith("Juggle: rehearsing tempo")]
        if not seen["simulating"] or not rehearsed:
            raise Failure(f"no rehearsal in the status bar while Simulate Juggle ran: {texts[-5:]}")
        if end["status_text"] is not None:
            raise Failure(f"the status bar still says {end['status_text']!r} after Esc")
        diffs = compare(before, self.dump("after-rehearsal-esc.json"),
                        ("objects", "actions", "collections", "frame_start", "frame_end", "fps", "settings"))
        if diffs:
            raise Failure("Esc changed the scene: " + "; ".join(diffs))
        tempos = sorted({t.partition(",")[0].rpartition(": ")[0] for t in rehearsed})   # less the percent
        return (f"{REHEARSED}: status bar showed {tempos} (e.g. {rehearsed[-1]!r}), then Esc "
                f"(last status {texts[-1]!r}); the scene as before; {bar}")

    def step_bake(self):
        self.blender.ask("set", task="swing", values={"seconds": TASK_SETTINGS["seconds"]})
        self.before_bake = self.dump("before-bake.json")
        start = time.time()
        self.click_button("swing")
        self.blender.wait_state("the run to start", lambda s: s["simulating"], 20)
        self.blender.wait_state("the run to finish", lambda s: not s["simulating"], 300)
        seconds = time.time() - start
        self.baked = self.dump("baked.json", poses=True)
        problems, summary = judge_bake(self.before_bake, self.baked)
        if problems:
            raise Failure("the bake is incomplete: " + "; ".join(problems))
        return f"seconds = {TASK_SETTINGS['seconds']:g}; full run in {seconds:.1f} s; {summary}; baked.json"

    def step_undo(self):
        self.screen.key("ctrl+z", *self.viewport_point())

        restored = ("objects", "actions", "frame_start", "frame_end")

        def undone():
            now = self.blender.ask("dump")
            return now if not compare(self.before_bake, now, restored) else None
        try:
            undone_dump = wait_until("one Ctrl+Z to restore the scene of before the bake", undone, 20, 0.2)
        except Failure:
            now = self.dump("after-undo.json")
            raise Failure("after one Ctrl+Z the scene is not as before the bake: "
                          + "; ".join(compare(self.before_bake, now, restored)))
        self.save_json("after-undo.json", undone_dump)
        diffs = compare(self.before_bake, undone_dump, ("collections", "settings"))
        if diffs:
            raise Failure("after Ctrl+Z the objects are back, but: " + "; ".join(diffs))
        self.screen.key("ctrl+shift+z", *self.viewport_point())

        def redone():
            now = self.blender.ask("dump")
            return now if not compare(self.baked, now, ("objects", "actions", "frame_start", "frame_end")) else None
        wait_until("Ctrl+Shift+Z to bring the bake back", redone, 20, 0.2)
        return ("one Ctrl+Z: objects, actions, collections, frame range and settings as before the bake "
                "(after-undo.json); Ctrl+Shift+Z: the bake is back")

    def step_save_quit(self):
        path = os.path.join(self.out, "swing-ui.blend")
        if os.path.exists(path):
            os.unlink(path)
        self.saved_dump = self.dump("saved.json", poses=True)
        saved = self.blender.ask("save", path=path)
        if not os.path.isfile(path) or saved["filepath"] != path:
            raise Failure(f"saving to {path} failed: {saved}")
        # the window manager marks the file saved by the next event loop turn
        self.blender.wait_state("the file to be marked saved", lambda s: not s["is_dirty"], 10)
        self.screen.key("ctrl+q", *self.viewport_point())
        try:
            code = self.blender.wait_exit(30)
        except Failure:
            Screen.shot(os.path.join(self.out, "quit-blocked.png"))
            raise Failure("Ctrl+Q did not quit Blender within 30 s (a confirmation?); see quit-blocked.png")
        self.blender.log.close()
        self.blender = None
        return f"saved {path} ({os.path.getsize(path) / 1e6:.1f} MB), Ctrl+Q quit Blender (status {code})"

    def step_reopen(self):
        self.launch("reopen", blend=os.path.join(self.out, "swing-ui.blend"))
        again = self.dump("reopened.json", poses=True)
        diffs = compare(self.saved_dump, again, ("settings", "objects", "actions", "collections", "frame_start",
                                                 "frame_end", "fps", "poses"))
        if diffs:
            raise Failure("after reopening, not as saved: " + "; ".join(diffs))
        swing = again["settings"].get("swing", {})
        wrong = {k: swing.get(k) for k, v in TASK_SETTINGS.items() if abs(swing.get(k, 1e9) - v) > 1e-6}
        if wrong:
            raise Failure(f"the settings changed before the save came back as {wrong}, not {TASK_SETTINGS}")
        arm = [n for n, o in again["objects"].items() if o["type"] == "ARMATURE" and o["action"]]
        return (f"settings {dict((k, swing[k]) for k in TASK_SETTINGS)}, {len(again['objects'])} objects, "
                f"{len(again['actions'])} actions (same keyframe digests), bone positions at frames "
                f"{POSE_FRAMES} equal; rigs {arm}; reopened.json")

    def step_viewport(self):
        frame = self.blender.ask("frame", frame=self.args.frame, shading="SOLID")["frame"]
        self.screen.move(*self.viewport_point())
        self.redrawn(3)
        shot = Screen.shot(os.path.join(self.shots, "swing-viewport.png"))
        area = self.geo["view3d"]["area"]
        crop = Screen.shot(os.path.join(self.shots, "swing-viewport-area.png"), self.screen.region_box(area))
        self.blender.ask("quit")
        self.blender.wait_exit(30)
        self.blender.log.close()
        self.blender = None
        return f"frame {frame} of the baked swing (the baked objects, framed): {shot}, {crop}"

    def step_log(self):
        """Python errors in Blender's own output are failures too (an add-on's draw() can fail silently)."""
        bad = []
        for name in sorted(os.listdir(self.out)):
            if name.startswith("blender-") and name.endswith(".log"):
                with open(os.path.join(self.out, name), errors="replace") as f:
                    text = f.read()
                for m in re.finditer(r"Traceback \(most recent call last\):.*?(?=\n\S|\Z)", text, re.S):
                    bad.append(f"{name}: " + text[m.start():m.end() + 200].strip()[:1200])
        if bad:
            raise Failure("Python errors in Blender's output:\n" + "\n".join(bad))
        return "no Python tracebacks in blender-*.log"


# ---------------------------------------------------------------- judging dumps

def compare(a, b, keys):
    """Differences between two scene dumps, as readable lines (empty: the same)."""
    out = []
    for key in keys:
        x, y = a.get(key), b.get(key)
        if x == y:
            continue
        if isinstance(x, dict) and isinstance(y, dict):
            added = sorted(set(y) - set(x))
            removed = sorted(set(x) - set(y))
            changed = sorted(k for k in set(x) & set(y) if x[k] != y[k])
            parts = [f"added {added[:6]}{'...' if len(added) > 6 else ''}" if added else "",
                     f"removed {removed[:6]}" if removed else "",
                     f"changed {changed[:6]}" + (f" e.g. {changed[0]}: {diff_one(x[changed[0]], y[changed[0]])}"
                                                 if changed else "") if changed else ""]
            out.append(f"{key}: " + ", ".join(p for p in parts if p))
        else:
            out.append(f"{key}: {x!r} -> {y!r}")
    return out


def diff_one(x, y):
    if isinstance(x, dict) and isinstance(y, dict):
        return {k: (x.get(k), y.get(k)) for k in set(x) | set(y) if x.get(k) != y.get(k)}
    return (x, y)


def judge_bake(before, baked):
    problems = []
    new = sorted(set(baked["objects"]) - set(before["objects"]))
    rigs = {n: o for n, o in baked["objects"].items() if o["type"] == "ARMATURE" and o["active_motion"]}
    if not rigs:
        problems.append(f"no armature carrying 'active_motion'; new objects {new}")
    swing = baked["settings"].get("swing", {})
    expect_end = baked["frame_start"] + round(swing.get("seconds", 0) * swing.get("fps", 0))
    if baked["frame_end"] != expect_end:
        problems.append(f"frame range {baked['frame_start']}-{baked['frame_end']}, expected end {expect_end} "
                        f"for {swing.get('seconds')} s at {swing.get('fps')} fps")
    for name, ob in rigs.items():
        meta = json.loads(ob["active_motion"])
        if meta.get("task") != "swing":
            problems.append(f"{name} carries task {meta.get('task')!r}")
        for k, v in TASK_SETTINGS.items():
            got = meta.get("params", {}).get(k, meta.get(k))
            if got is None or abs(float(got) - v) > 1e-6:
                problems.append(f"{name} was baked with {k}={got}, the settings say {v}")
        act = baked["actions"].get(ob["action"] or "")
        if not act or not act["keyframes"]:
            problems.append(f"{name} has no keyframed action ({ob['action']})")
        elif act["frame_range"] != [baked["frame_start"], baked["frame_end"]]:
            problems.append(f"{name}'s action {ob['action']} keys frames {act['frame_range']}, "
                            f"the scene {baked['frame_start']}-{baked['frame_end']}")
    first, last = f"{POSE_FRAMES[0]}:", f"{POSE_FRAMES[2]}:"
    poses = baked.get("poses", {})
    moved = sorted({k.split(":")[2] for k in poses
                    if k.startswith(first) and poses[k] != poses.get(k.replace(first, last, 1))})
    if rigs and not moved:
        problems.append(f"no bone moves between frames {POSE_FRAMES[0]} and {POSE_FRAMES[2]}")
    animated = [n for n in new if baked["objects"][n]["action"]]
    summary = (f"{len(new)} new objects ({len(animated)} animated), rigs "
               + ", ".join(f"{n} ({o['bones']} bones, action {o['action']}: "
                           f"{baked['actions'][o['action']]['keyframes']} keys)"
                           for n, o in rigs.items() if o["action"])
               + f", frames {baked['frame_start']}-{baked['frame_end']}, {len(moved)} bones move")
    return problems, summary


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--user", required=True, help="BLENDER_USER_RESOURCES with the extension installed")
    ap.add_argument("--out", default="/work/out/real/ui", help="JSON, logs and the saved .blend")
    ap.add_argument("--shots", default="/work/out/ui", help="the screenshots")
    ap.add_argument("--tasks", default="", help="the command line's tasks, comma-separated (for the report)")
    ap.add_argument("--frame", default="peak", type=lambda v: v if v == "peak" else int(v),
                    help='the baked frame in the viewport screenshot ("peak": the widest swing)')
    p = Pilot(ap.parse_args())
    steps = [
        ("start", p.step_start, []),
        ("sidebar", p.step_sidebar, ["start"]),
        ("tab", p.step_tab, ["sidebar"]),
        ("sections", p.step_sections, ["tab"]),
        ("settings", p.step_settings, ["start"]),
        ("progress", p.step_progress, ["sections", "settings"]),
        ("esc", p.step_esc, ["progress"]),
        ("rehearsal", p.step_rehearsal, ["sections", "settings"]),
        ("bake", p.step_bake, ["sections", "settings"]),  # runs after a failed Esc step too
        ("undo", p.step_undo, ["bake"]),
        ("save-quit", p.step_save_quit, ["bake"]),
        ("reopen", p.step_reopen, ["save-quit"]),
        ("viewport", p.step_viewport, ["reopen"]),
        ("log", p.step_log, []),
    ]
    sys.exit(0 if p.run(steps) else 1)


if __name__ == "__main__":
    main()
