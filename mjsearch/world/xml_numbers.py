"""Check a world file's numbers before MuJoCo reads it.

MuJoCo takes ``nan`` and ``inf`` in a position or a size without an error (for a
NaN it prints a warning to stderr and to ``MUJOCO_LOG.TXT`` in the current folder,
naming no element), and its message for a prior that is not a number names the
XML tag and line, not the prior. This pass reads the XML with line numbers and
refuses both in one line that names the element (see design/WORLD_FORMAT.md,
"Errors"). Anything it cannot parse is left to MuJoCo, whose message is quoted.
"""

from __future__ import annotations

import math
import xml.parsers.expat
from pathlib import Path

from mjsearch.world.errors import WorldError

GEOMETRY_ATTRIBUTES = ("pos", "size", "euler", "quat", "axisangle", "xyaxes", "zaxis", "fromto")
"""Attributes whose numbers place or size an element, m (or its orientation)."""
OTHER_NUMBER_ATTRIBUTES = ("rgba", "dir")
_PRIOR_EXAMPLE = 'a prior is one number ≥ 0, e.g. data="0.25"'


def _floats(value: str) -> list[float | None]:
    out: list[float | None] = []
    for token in value.split():
        try:
            out.append(float(token))
        except ValueError:
            out.append(None)
    return out


def _label(tag: str, attrs: dict[str, str], line: int, in_default: bool) -> str:
    name = attrs.get("name")
    if name is not None:
        return f"{tag} {name!r} (line {line})"
    where = " of a <default>" if in_default else ""
    return f"<{tag}>{where} (line {line})"


def _check_element(
    path: Path, tag: str, attrs: dict[str, str], line: int, in_default: bool, every: bool
):
    name = attrs.get("name", "")
    if tag == "numeric" and name.startswith("prior/") and not in_default:
        data = attrs.get("data", "")
        numbers = _floats(data)
        if not numbers:
            raise WorldError(path, name, f'data="{data}" holds no number; {_PRIOR_EXAMPLE}')
        if None in numbers:
            raise WorldError(path, name, f'data="{data}" is not a number; {_PRIOR_EXAMPLE}')
        if not all(math.isfinite(v) for v in numbers):
            raise WorldError(path, name, f'data="{data}" is not a finite number; {_PRIOR_EXAMPLE}')
        if len(numbers) > 1:
            raise WorldError(
                path, name, f'data="{data}" holds {len(numbers)} numbers; {_PRIOR_EXAMPLE}'
            )
    attributes = (*GEOMETRY_ATTRIBUTES, *OTHER_NUMBER_ATTRIBUTES)
    if tag == "numeric":
        attributes = (*attributes, "data")
    if every:
        attributes = tuple(a for a in attrs if a != "name")
    for attr in attributes:
        value = attrs.get(attr)
        if value is None:
            continue
        if any(v is not None and not math.isfinite(v) for v in _floats(value)):
            unit = " (m)" if attr in ("pos", "size", "fromto") else ""
            raise WorldError(
                path,
                _label(tag, attrs, line, in_default),
                f'{attr}="{value}" holds a number that is not finite; give finite numbers{unit}',
            )


def check_numbers(path: Path, *, every_attribute: bool = False) -> None:
    """Refuse NaN and infinite numbers, and priors that are not one number.

    Only the attributes that place, size or colour an element are read, unless
    ``every_attribute`` (for a file MuJoCo warned about): then every one but ``name``.

    Raises:
        WorldError: naming the element (its tag, name and line) and the attribute.
    """
    try:
        text = path.read_bytes()
    except OSError:
        return  # MuJoCo says why it cannot read the file
    parser = xml.parsers.expat.ParserCreate()
    stack: list[str] = []

    def start(tag: str, attrs: dict[str, str]) -> None:
        line = parser.CurrentLineNumber
        _check_element(path, tag, attrs, line, "default" in stack, every_attribute)
        stack.append(tag)

    def end(tag: str) -> None:
        stack.pop()

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(text, True)
    except xml.parsers.expat.ExpatError:
        return  # not well-formed XML: MuJoCo's parser says where
