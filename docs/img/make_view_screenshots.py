"""Make the README's screenshots of `soccerlog view`: the real Rerun viewer, rendered headless.

Run: ``.venv/bin/python docs/img/make_view_screenshots.py [--log GAME.mcap] [--tick 5339]``.
Needs Xvfb and a software Vulkan driver (Debian: ``apt-get install xvfb mesa-vulkan-drivers``); the project
itself does not. Without ``--log`` it records the default game of ``soccerlog record`` (sibhetero v kechze,
10 minutes, seed 0). The view is cut at ``--tick`` and opened with the time panel "following", so the
time cursor stands at that moment of the game; then ``rerun --screenshot-to`` writes one PNG per metric
tab shown (``view.png``: vicinity occupancy, ``view-separation.png``: pairwise separation), downscaled to
1600 px wide.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from PIL import Image

from analysis.view.game import open_log
from analysis.view.layout import game_blueprint
from analysis.view.outputs import save_rrd
from analysis.view.viewer import viewer_executable

HERE = Path(__file__).resolve().parent
SHOTS = {"view.png": 0, "view-separation.png": 1}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--log", type=Path)
    ap.add_argument("--tick", type=int, default=5339, help="the moment shown (default 5339, 4:27 of the game)")
    ap.add_argument("--size", default="1920x1080", help="viewer window size (default 1920x1080)")
    ap.add_argument("--width", type=int, default=1600, help="width of the saved PNGs (default 1600)")
    args = ap.parse_args()
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        raise SystemExit("needs Xvfb (apt-get install xvfb mesa-vulkan-drivers)")
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        log = args.log
        if log is None:
            from soccerlog.logs.recording import RecordingSink
            from soccerlog.play.game import GameConfig, play_game

            log = tmp / "game.mcap"
            play_game(GameConfig("sibhetero", "kechze", seconds=600.0, seed=0), sinks=[RecordingSink(log)])
        data = open_log(log).before(args.tick)
        display = ":97"
        server = subprocess.Popen(
            [xvfb, display, "-screen", "0", f"{args.size}x24"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )
        try:
            time.sleep(2)
            for name, tab in SHOTS.items():
                rrd = tmp / f"{name}.rrd"
                save_rrd(data, rrd, blueprint=game_blueprint(data, play_state="following", metrics_tab=tab))
                png = tmp / name
                subprocess.run(
                    [
                        viewer_executable() or "rerun",
                        "--window-size",
                        args.size,
                        "--screenshot-to",
                        str(png),
                        str(rrd),
                    ],
                    env={**os.environ, "DISPLAY": display},
                    check=True,
                    timeout=300,
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                )
                img = Image.open(png).convert("RGB")
                img = img.resize((args.width, round(img.height * args.width / img.width)), Image.LANCZOS)
                img.save(HERE / name, optimize=True)
                print(f"wrote {HERE / name} ({(HERE / name).stat().st_size / 1e3:.0f} kB)")
        finally:
            server.terminate()
            server.wait()


if __name__ == "__main__":
    main()
