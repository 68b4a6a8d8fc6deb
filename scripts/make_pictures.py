"""Regenerate the README's pictures in docs/.

- ``office_25.png``: ``mjsearch world render office_25``.
- ``run_frame.png``: the last frame of a full run's video (DPE, 2 robots, seed 0): the
  final state as the video holds it, drawn from the run's ``run.mcap`` exactly as
  ``mjsearch video`` draws it, before H.264 encoding.

Usage: ``python scripts/make_pictures.py [--out docs] [--world office_25] [--run DIR]``;
``--run`` reuses a run folder holding ``run.mcap`` instead of running one (about 2 min
for office_25, 15 s for office_10).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import cv2
import numpy as np

from mjsearch.record import VideoFeed
from mjsearch.record.plain_data import METADATA_NAME
from mjsearch.record.readback import iter_written, read_metadata
from mjsearch.robot.model import ROBOT_RADIUS_M
from mjsearch.sim.config import RunConfig
from mjsearch.sim.full_run import run_full
from mjsearch.world.picture import render_world
from mjsearch.world.semantics import load_world


def final_frame(mcap: Path, scratch: Path) -> np.ndarray:
    """The last (held) frame of ``mcap``'s video, as ``render_video`` draws it, RGB."""
    feed = VideoFeed(scratch / "video.mp4", robot_radius_m=ROBOT_RADIUS_M)
    with feed:
        meta = read_metadata(mcap)
        if METADATA_NAME in meta:
            feed.add_metadata(METADATA_NAME, meta[METADATA_NAME])
        for message in iter_written(mcap, feed.decoder):
            feed.receive(message)
    return feed.writer.render_frame(feed.writer.end_time, final=True)


def run_frame(out: Path, world: str, run_dir: Path | None) -> Path:
    """Write ``out`` (PNG): the final frame of a run of ``world`` (run now unless given)."""
    with tempfile.TemporaryDirectory() as tmp:
        scratch = Path(tmp)
        if run_dir is None:
            run_dir = scratch / "run"
            result = run_full(RunConfig(world=world, robots=2, seed=0, video=False), run_dir)
            print(f"{world}: {result['outcome']} in {result['search_time_s']:.1f} s sim time")
        frame = final_frame(run_dir / "run.mcap", scratch)
    out.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(out), cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path(__file__).parents[1] / "docs")
    ap.add_argument("--world", default="office_25", help="the run's world (default office_25)")
    ap.add_argument("--run", type=Path, help="a run folder with run.mcap to draw instead")
    args = ap.parse_args()
    print(render_world(load_world("office_25"), args.out / "office_25.png"))
    print(run_frame(args.out / "run_frame.png", args.world, args.run))


if __name__ == "__main__":
    main()
