"""The target palette: far-apart saturated hues, HSV bands, and nothing else target-like."""

from __future__ import annotations

# isort: off
import mjsearch  # noqa: F401  (MUJOCO_GL=egl before MuJoCo loads its GL bindings)
# isort: on

import itertools

import cv2
import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mjsearch.paths import P3DX_XML, WORLDS_DIR
from mjsearch.perception.detector import classify
from mjsearch.world import palette
from mjsearch.world.palette import (
    HSV_RANGES,
    TARGET_COLORS,
    TARGET_HUES_DEG,
    color_of,
    hsv,
    is_target_like,
)


def _pixel(rgb: tuple[float, float, float]) -> np.ndarray:
    """A 1 x 1 uint8 image of an RGB colour in [0, 1] (clipped)."""
    return np.clip(np.round(np.array(rgb) * 255.0), 0, 255).astype(np.uint8).reshape(1, 1, 3)


def _class_name(rgb: tuple[float, float, float]) -> str | None:
    index = int(classify(_pixel(rgb))[0, 0])
    return palette.COLOR_NAMES[index - 1] if index else None


def test_at_least_six_saturated_colors_as_rgba_floats() -> None:
    assert len(TARGET_COLORS) >= 6
    for name, rgba in TARGET_COLORS.items():
        assert len(rgba) == 4 and rgba[3] == 1.0, name
        assert all(isinstance(c, float) and 0.0 <= c <= 1.0 for c in rgba), name
        _, s, v = hsv(rgba)
        assert s >= 0.8 and v >= 0.8, name
        assert is_target_like(rgba)
        assert color_of(rgba) == name


def test_hues_are_at_least_60_degrees_apart() -> None:
    for (a, ha), (b, hb) in itertools.combinations(TARGET_HUES_DEG.items(), 2):
        gap = abs((ha - hb + 180.0) % 360.0 - 180.0)
        assert gap >= 60.0 - 1e-9, (a, b, gap)
    for name, rgba in TARGET_COLORS.items():
        h, _, _ = hsv(rgba)
        assert abs((h - TARGET_HUES_DEG[name] + 180) % 360 - 180) < 0.5


def test_hsv_ranges_hold_their_own_color_only() -> None:
    for name, rgba in TARGET_COLORS.items():
        h, s, v = cv2.cvtColor(_pixel(rgba[:3]), cv2.COLOR_RGB2HSV)[0, 0]
        inside = [
            other
            for other, ranges in HSV_RANGES.items()
            if any(all(lo[i] <= (h, s, v)[i] <= hi[i] for i in range(3)) for lo, hi in ranges)
        ]
        assert inside == [name]


def test_red_wraps_round_zero() -> None:
    assert len(HSV_RANGES["red"]) == 2
    assert _class_name((0.85, 0.13, 0.25)) == "red"  # hue about 350 deg
    assert _class_name((0.85, 0.25, 0.13)) == "red"  # hue about 10 deg


def _scene_colors() -> list[tuple[str, tuple[float, ...]]]:
    """Every geom and material colour of the bundled worlds and of the robot."""
    out = []
    paths = sorted(WORLDS_DIR.glob("*.xml")) + [P3DX_XML]
    assert len(paths) > 1, "no bundled worlds found"
    for path in paths:
        model = mujoco.MjModel.from_xml_path(str(path))
        for g in range(model.ngeom):
            name = model.geom(g).name
            if name.startswith("target/"):
                continue
            rgba = model.mat_rgba[model.geom_matid[g]] if model.geom_matid[g] >= 0 else None
            out.append((f"{path.name}:{name}", tuple(model.geom_rgba[g])))
            if rgba is not None:
                out.append((f"{path.name}:{name} material", tuple(rgba)))
    return out


def test_no_world_or_robot_color_is_target_like() -> None:
    offenders = [(n, c) for n, c in _scene_colors() if is_target_like(c)]
    assert not offenders, f"target-like colours outside the targets: {offenders[:5]}"


def test_is_target_like_thresholds() -> None:
    assert not is_target_like((0.5, 0.5, 0.5, 1.0))  # MuJoCo's default geom colour
    assert not is_target_like((0.82, 0.80, 0.76, 1.0))  # office wall
    assert not is_target_like((0.07, 0.02, 0.02, 1.0))  # near-black, however saturated
    assert is_target_like((0.4, 0.2, 0.2, 1.0))  # dull red: saturation 0.5
    assert is_target_like((0.9, 0.5, 0.1, 1.0))  # orange, between bands: still unsafe


_names = st.sampled_from(list(TARGET_COLORS))


@settings(max_examples=300, deadline=None)
@given(name=_names, gain=st.floats(0.17, 1.6), highlight=st.floats(0.0, 0.15))
def test_shading_keeps_a_palette_color_in_its_band(name, gain, highlight) -> None:
    """White light scales RGB (gain: from an ambient-only face to over-exposure; the
    office worlds reach 1.35) and adds a white specular highlight (targets have
    specular 0.2 under lights of specular <= 0.5: at most 0.1, and only on lit faces)."""
    rgb = np.array(TARGET_COLORS[name][:3]) * gain + highlight * min(gain, 1.0)
    assert _class_name(tuple(rgb)) == name


@settings(max_examples=300, deadline=None)
@given(
    hue=st.floats(0.0, 1.0),
    sat=st.floats(0.0, palette.TARGET_LIKE_MIN_SATURATION - 1e-3),
    val=st.floats(0.0, 1.0),
    gain=st.floats(0.1, 2.5),
)
def test_safe_colors_never_classify_under_any_gain(hue, sat, val, gain) -> None:
    import colorsys

    rgb = np.array(colorsys.hsv_to_rgb(hue, sat, val)) * gain
    assert not is_target_like((*np.clip(rgb, 0, 1), 1.0)) or sat >= 0.35
    assert _class_name(tuple(rgb)) is None


@pytest.mark.parametrize("name", list(TARGET_COLORS))
def test_ambient_only_face_still_classifies(name) -> None:
    """A face lit by an ambient of 0.15 only (the dimmest set-up the detector tests use)."""
    assert _class_name(tuple(np.array(TARGET_COLORS[name][:3]) * 0.15)) == name
