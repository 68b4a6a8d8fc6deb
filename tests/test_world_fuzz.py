"""Fuzzed worlds: every mutant of a valid world either runs or is refused in one line.

Hypothesis mutates the hand-written worlds of ``tests/data`` and the generated
``office_06``: it drops, duplicates or renames their region, prior, spawn and floor
elements; writes NaN, infinite, negative and huge sizes and positions; gives priors as
text; makes regions of zero area, regions that overlap and regions off the floor; and
puts a fixed target inside a wall.
Each mutant goes the way a user's world goes, through ``mjsearch world info`` and
``mjsearch run --sim graph`` in this process, and must either run (exit 0, a
``result.json``) or be refused with exit status 2 and one line on stderr,
``mjsearch: error: <file>: <element>: <rule>``, that names the element it broke. Never
a traceback, never a hang: each mutant has ``EXAMPLE_LIMIT_S``.
"""

from __future__ import annotations

import contextlib
import copy
import json
import signal
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from mjsearch.cli import main
from mjsearch.paths import WORLDS_DIR
from mjsearch.sim import runner  # noqa: F401  (imported here: an example's 10 s excludes imports)

DATA = Path(__file__).parent / "data"
SEEDS = {
    name: (DATA / f"{name}.xml").read_text() for name in ("hand_two_rooms", "hand_three_rooms")
}
SEEDS["office_06"] = (WORLDS_DIR / "office_06.xml").read_text()  # a generated world
EXAMPLE_LIMIT_S = 10
KINDS = ("region", "prior", "spawn", "floor")
BAD_NUMBERS = ("nan", "NaN", "inf", "-inf", "1e999", "-1e9", "1e9", "-2.5", "0", "-0")
ID_ALPHABET = st.characters(
    categories=("L", "N", "P", "Zs"), max_codepoint=0x2FFFF, exclude_characters="/"
)
"""Characters of a region ID a user may type (no control characters: XML has none)."""
PRIOR_TEXTS = ("abc", "", " ", "nan", "inf", "-inf", "0.5 0.5", "1e9", "-0.3", "0.3abc", "1,0")


# -- a mutant: the XML tree, the names an error may give, what was done --------------------
@dataclass
class Mutant:
    root: ET.Element
    names: set[str] = field(default_factory=set)
    log: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        # ElementTree writes a CDATA section (the generator's mjsearch/info) as plain
        # text, which MuJoCo does not read: keep it as the equivalent data attribute.
        for e in self.root.iter("text"):
            if e.text and e.text.strip():
                e.set("data", e.text)
                e.text = None

    def parent(self, element: ET.Element) -> ET.Element:
        return next(p for p in self.root.iter() if element in list(p))

    def named(self, kind: str) -> list[ET.Element]:
        """The elements of a semantic kind (region, prior, spawn, floor, target, entry),
        or the collidable geoms other than floor and targets ("obstacle")."""
        tag = {"prior": "numeric", "floor": "geom", "target": "geom", "obstacle": "geom"}
        out = []
        for e in self.root.iter(tag.get(kind, "site")):
            name = e.get("name", "")
            if kind == "floor":
                ok = name == "floor"
            elif kind == "obstacle":
                ok = name != "floor" and not name.startswith("target/")
                ok = ok and self.parent(e).tag in ("worldbody", "body")
            else:
                ok = name.startswith(f"{kind}/")
            if ok:
                out.append(e)
        return out

    def note(self, element: ET.Element, what: str, *renamed: str) -> None:
        """Record an edit of ``element``: an error may name it, its region's other
        elements, its kind's summary element, or any name it was given."""
        for name in (element.get("name", f"<{element.tag}>"), *renamed):
            self.names.add(name)
            kind, _, rest = name.partition("/")
            ident = rest.split("/")[0]
            if kind in ("region", "prior", "entry") and ident:
                self.names |= {f"region/{ident}", f"prior/{ident}", f"entry/{ident}"}
            self.names |= {
                "region": {"regions"},
                "prior": {"priors"},
                "spawn": {"spawn sites"},
            }.get(kind, set())
            if kind == "spawn":  # a gap in the numbers is named by the spawn after it
                self.names |= {e.get("name") for e in self.named("spawn")}
        self.log.append(f"{what} {element.get('name') or element.tag}")

    def text(self) -> str:
        return ET.tostring(self.root, encoding="unicode")


def _numbers(element: ET.Element, attr: str, default: str) -> list[str]:
    return (element.get(attr) or default).split()


def _wall_like(mutant: Mutant) -> list[ET.Element]:
    """Boxes and cylinders that stand on the floor and reach above a target's top."""
    out = []
    for g in mutant.named("obstacle"):
        size = [float(v) for v in _numbers(g, "size", "0 0 0")]
        if g.get("pos") and len(size) >= 2 and max(size[:2]) >= 0.2 and size[-1] >= 0.3:
            out.append(g)
    return out


# -- the mutations: each draws its choices and edits the tree ------------------------------
def pick(draw, items):
    """One of ``items``, or None when an earlier mutation left none."""
    items = list(items)
    return draw(st.sampled_from(items)) if items else None


def drop(m: Mutant, draw) -> None:
    kind = draw(st.sampled_from(KINDS))
    element = pick(draw, m.named(kind))
    if element is None:
        return
    m.parent(element).remove(element)
    m.note(element, "drop")


def duplicate(m: Mutant, draw) -> None:
    kind = draw(st.sampled_from(KINDS))
    element = pick(draw, m.named(kind))
    if element is None:
        return
    twin = copy.deepcopy(element)
    name = element.get("name")
    new = draw(st.sampled_from([name, *_new_names(kind, name)]))
    twin.set("name", new)
    parent = m.parent(element)
    parent.insert(list(parent).index(element) + 1, twin)
    m.note(element, f"duplicate as {new!r}", new)


def _new_names(kind: str, name: str) -> list[str]:
    rest = name.partition("/")[2]
    ident = rest.split("/")[0]
    return {
        "region": [
            f"region/{ident}/9",
            "region/annex",
            "region/",
            f"region/{ident}/a/b",
            f"Region/{ident}",
            f"region//{ident}",
            "region/ünï côde",
        ],
        "prior": ["prior/annex", "prior/", f"prior/{ident}/1", f"Prior/{ident}"],
        "spawn": ["spawn/2", "spawn/7", "spawn/x", "spawn/-1", "spawn/01", "spawn/", "spawn/1.0"],
        "floor": ["Floor", "floor/0", "ground", "floor "],
    }[kind]


def rename(m: Mutant, draw) -> None:
    kind = draw(st.sampled_from(KINDS))
    element = pick(draw, m.named(kind))
    if element is None:
        return
    new = draw(st.sampled_from(_new_names(kind, element.get("name"))))
    m.note(element, f"rename to {new!r}", new)
    element.set("name", new)


def rename_region_everywhere(m: Mutant, draw) -> None:
    """A valid edit: one region's ID changes in all its elements."""
    old = pick(draw, sorted({e.get("name").split("/")[1] for e in m.named("region")}))
    if not old:
        return
    new = draw(st.text(ID_ALPHABET, min_size=1, max_size=12)).strip() or "x"
    taken = {e.get("name").split("/")[1] for e in m.named("region")}
    if new in taken:
        new = f"{new}_"
    for e in m.root.iter():
        kind, _, rest = e.get("name", "").partition("/")
        if kind in ("region", "prior", "entry") and rest.split("/")[0] == old:
            e.set("name", f"{kind}/{new}{rest[len(old) :]}")
    m.names |= {f"region/{old}", f"prior/{old}", f"region/{new}", f"prior/{new}", f"entry/{new}"}
    m.log.append(f"rename region {old!r} to {new!r} everywhere")


def bad_number(m: Mutant, draw) -> None:
    """NaN, infinite, negative, zero or huge numbers in a size, position or orientation."""
    kind = draw(st.sampled_from([*KINDS[:1], "spawn", "floor", "target", "entry", "obstacle"]))
    candidates = m.named(kind)
    element = pick(draw, candidates)
    if element is None:
        return
    attr = draw(st.sampled_from(["pos", "size", "euler"] if kind != "entry" else ["pos"]))
    values = _numbers(element, attr, "0.1 0.1 0.1" if attr == "size" else "0 0 0")
    bad = draw(st.sampled_from(BAD_NUMBERS))
    which = draw(st.sampled_from(["one", "all", "negate"]))
    if which == "negate":
        values = [v[1:] if v.startswith("-") else f"-{v}" for v in values]
        bad = "negated"
    elif which == "all":
        values = [bad] * len(values)
    else:
        values[draw(st.integers(0, len(values) - 1))] = bad
    element.set(attr, " ".join(values))
    m.note(element, f"{attr}={element.get(attr)!r} ({bad}) on")


def prior_text(m: Mutant, draw) -> None:
    element = pick(draw, m.named("prior"))
    if element is None:
        return
    element.set("data", draw(st.sampled_from(PRIOR_TEXTS)))
    m.note(element, f"data={element.get('data')!r} on")


def zero_area(m: Mutant, draw) -> None:
    """A region box of no area, or one too small to hold a grid cell or a target."""
    element = pick(draw, m.named("region"))
    if element is None:
        return
    x, y, z = _numbers(element, "size", "0.5 0.5 0.01")
    sizes = [("0", y), (x, "0"), ("0", "0"), ("1e-9", y), ("0.01", "0.01"), ("0.06", "0.06")]
    x, y = draw(st.sampled_from([*sizes, ("0.3", "0.05")]))
    element.set("size", f"{x} {y} {z}")
    m.note(element, f"size={element.get('size')!r} on")


def overlap(m: Mutant, draw) -> None:
    """Move a region box onto another region's box, or onto a box of its own region."""
    boxes = m.named("region")
    if len(boxes) < 2:
        return
    a = draw(st.sampled_from(boxes))
    b = draw(st.sampled_from([e for e in boxes if e is not a]))
    dx, dy = draw(st.sampled_from([(0, 0), (0.3, 0), (0, -0.4), (0.25, 0.25)]))
    x, y, z = (float(v) for v in _numbers(b, "pos", "0 0 0"))
    a.set("pos", f"{x + dx:g} {y + dy:g} {z:g}")
    m.note(a, f"overlap with {b.get('name')}:")
    m.note(b, "overlapped by")


def off_floor(m: Mutant, draw) -> None:
    """Move a region box, or a spawn, beyond the floor and the walls."""
    kind = draw(st.sampled_from(["region", "spawn"]))
    element = pick(draw, m.named(kind))
    if element is None:
        return
    x, y, z = (float(v) for v in _numbers(element, "pos", "0 0 0"))
    dx, dy = draw(st.sampled_from([(20, 0), (0, -20), (-50, 0), (30, 30), (-12, 0), (0, 15)]))
    element.set("pos", f"{x + dx:g} {y + dy:g} {z:g}")
    m.note(element, "off the floor:")


def target_in_wall(m: Mutant, draw) -> None:
    """Put a fixed target inside a wall, the pillar or the crate (adding one if needed)."""
    wall = pick(draw, _wall_like(m))
    if wall is None:
        return
    x, y = _numbers(wall, "pos", "0 0 0")[:2]
    targets = m.named("target")
    if targets:
        target = draw(st.sampled_from(targets))
    else:
        target = ET.SubElement(m.root.find("worldbody"), "geom")
        target.attrib.update(
            {"name": "target/red", "type": "cylinder", "size": "0.15 0.25", "rgba": "1 0 0 1"}
        )
    target.set("pos", f"{x} {y} 0.25")
    m.note(target, f"into {wall.get('name')}:")
    m.note(wall, "holds a target:")


MUTATIONS: dict[str, Callable] = {
    "drop": drop,
    "duplicate": duplicate,
    "rename": rename,
    "rename_region_everywhere": rename_region_everywhere,
    "bad_number": bad_number,
    "prior_text": prior_text,
    "zero_area": zero_area,
    "overlap": overlap,
    "off_floor": off_floor,
    "target_in_wall": target_in_wall,
}


@st.composite
def mutants(draw, kinds=tuple(MUTATIONS), most: int = 3) -> Mutant:
    seed = draw(st.sampled_from(sorted(SEEDS)))
    m = Mutant(ET.fromstring(SEEDS[seed]))
    m.log.append(seed)
    for kind in draw(st.lists(st.sampled_from(kinds), min_size=1, max_size=most)):
        MUTATIONS[kind](m, draw)
        event(f"mutation: {kind}")
    return m


# -- the user's path: world info, then a graph run ----------------------------------------
class Hang(Exception):
    pass


@contextlib.contextmanager
def time_limit(seconds: float):
    def alarm(signum, frame):
        raise Hang(f"no answer in {seconds} s")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def cli(capfd, *args: str) -> tuple[int, str, str]:
    capfd.readouterr()
    code = main(list(args))
    out, err = capfd.readouterr()
    return code, out, err


def check_outcome(mutant: Mutant, path: Path, code: int, err: str) -> str:
    """Exit 0, or exit 2 with one line that names the file and a mutated element.

    Returns ``"ran"`` or the refusal (the line without ``mjsearch: error: <file>: ``).
    """
    story = " / ".join(mutant.log)
    assert "Traceback" not in err, f"{story}: {err}"
    if code == 0:
        assert not [line for line in err.splitlines() if "warning" not in line], f"{story}: {err}"
        return "ran"
    assert code == 2, f"{story}: exit {code}: {err}"
    assert err.count("\n") == 1 and err.endswith("\n"), f"{story}: not one line: {err!r}"
    head = f"mjsearch: error: {path}: "
    assert err.startswith(head), f"{story}: {err}"
    refusal = err[len(head) :].rstrip("\n")
    element, sep, rule = refusal.partition(": ")
    assert sep and element and rule.strip(), f"{story}: not <element>: <rule>: {err}"
    where = rule if element == "mujoco" else element  # MuJoCo's quoted message names it
    assert any(name and name in where for name in mutant.names), (
        f"{story}: the refusal names none of {sorted(mutant.names)}: {err}"
    )
    return refusal


def try_mutant(mutant: Mutant, capfd) -> tuple[str, str]:
    """Run ``world info`` and ``run --sim graph`` on the mutant; their outcomes."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "world.xml"
        path.write_text(mutant.text())
        out_dir = Path(tmp) / "out"
        with time_limit(EXAMPLE_LIMIT_S):
            info = check_outcome(mutant, path, *cli(capfd, "world", "info", str(path))[::2])
            args = ("run", "--sim", "graph", "--world", str(path), "--max-time", "60")
            code, _, err = cli(capfd, *args, "--out", str(out_dir))
            run = check_outcome(mutant, path, code, err)
        story = " / ".join(mutant.log)
        if run == "ran":
            assert info == "ran", f"{story}: world info refuses what runs: {info}"
            result = json.loads((out_dir / "result.json").read_text())
            assert result["config"]["world"] == str(path)
        elif info == "ran":  # a run checks where targets can stand as well
            assert run.startswith("target/") or "keeps a target" in run, (
                f"{story}: world info passes what fails: {run}"
            )
        else:
            assert run == info, f"{story}: info and run disagree"
    return info, run


FUZZ = settings(
    max_examples=150,
    deadline=EXAMPLE_LIMIT_S * 1000,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


@FUZZ
@given(mutant=mutants())
def test_a_mutated_world_runs_or_is_refused_in_one_line(mutant, capfd):
    _, run = try_mutant(mutant, capfd)
    event("outcome: ran" if run == "ran" else f"outcome: refused, {run.split(': ')[1][:40]}")


# -- one mutant of each kind, with what it must do ---------------------------------------
def _set(kind: str, attr: str, value: str, index: int = 0):
    def edit(m: Mutant) -> None:
        element = m.named(kind)[index] if kind != "option" else m.root.find("option")
        element.set(attr, value)
        m.note(element, f"{attr}={value!r} on")

    return edit


def _drop(kind: str, index: int = 0):
    def edit(m: Mutant) -> None:
        element = m.named(kind)[index]
        m.parent(element).remove(element)
        m.note(element, "drop")

    return edit


def _rename(kind: str, new: str, index: int = 0):
    def edit(m: Mutant) -> None:
        element = m.named(kind)[index]
        m.note(element, f"rename to {new!r}", new)
        element.set("name", new)

    return edit


def _duplicate(kind: str, index: int = 0, name: str | None = None):
    def edit(m: Mutant) -> None:
        element = m.named(kind)[index]
        parent = m.parent(element)
        twin = copy.deepcopy(element)
        twin.set("name", name or element.get("name"))
        parent.insert(list(parent).index(element) + 1, twin)
        m.note(element, "duplicate", twin.get("name"))

    return edit


def _rename_region(old: str, new: str):
    def edit(m: Mutant) -> None:
        for e in m.root.iter():
            kind, _, rest = e.get("name", "").partition("/")
            if kind in ("region", "prior", "entry") and rest.split("/")[0] == old:
                e.set("name", f"{kind}/{new}{rest[len(old) :]}")
        m.names |= {f"region/{new}", f"prior/{new}"}
        m.log.append(f"rename region {old!r} to {new!r} everywhere")

    return edit


def _move(kind: str, pos: str, index: int = 0):
    return _set(kind, "pos", pos, index)


def _both(*edits):
    def edit(m: Mutant) -> None:
        for e in edits:
            e(m)

    return edit


# seed, edit, what it does: "ran" or a piece of the refusal
EACH_KIND = {
    "drop a region box of three": ("hand_two_rooms", _drop("region", 0), "ran"),
    "drop a region": ("hand_two_rooms", _drop("region", 3), "prior/side: prior names no region"),
    "drop a prior": ("hand_three_rooms", _drop("prior", 1), "region/west_office: region has no"),
    "drop spawn 0": ("hand_two_rooms", _drop("spawn", 0), "spawn/1: there is no spawn/0"),
    "a spawn number with a leading zero": (
        "hand_two_rooms",
        _duplicate("spawn", 1, "spawn/01"),
        "site 'spawn/01': spawn sites are named spawn/0, spawn/1, … (a number, no sign",
    ),
    "drop the floor": ("hand_three_rooms", _drop("floor"), "floor: no floor"),
    "duplicate a region": (
        "hand_two_rooms",
        _duplicate("region", 3),
        "repeated name 'region/side'",
    ),
    "duplicate a prior": ("hand_three_rooms", _duplicate("prior", 0), "repeated name 'prior/hall'"),
    "duplicate the floor": ("hand_two_rooms", _duplicate("floor"), "repeated name 'floor'"),
    "rename a region": ("hand_three_rooms", _rename("region", "region/lab"), "region/lab: region"),
    "rename a prior": ("hand_two_rooms", _rename("prior", "prior/", 1), "region/side: region has"),
    "rename a spawn": ("hand_two_rooms", _rename("spawn", "spawn/x", 1), "'spawn/x': spawn sites"),
    "rename the floor": ("hand_two_rooms", _rename("floor", "Floor"), "floor: no floor"),
    "rename a region everywhere": ("hand_two_rooms", _rename_region("side", "côté 2"), "ran"),
    "duplicate a spawn as a new one": ("hand_two_rooms", _duplicate("spawn", 1, "spawn/2"), "ran"),
    "NaN position": (
        "hand_two_rooms",
        _move("spawn", "nan 1 0"),
        """site 'spawn/0' (line 26): pos="nan 1 0" holds a number that is not finite""",
    ),
    "NaN where no world rule looks": (
        "hand_three_rooms",
        _set("option", "timestep", "nan"),
        '<option> (line 3): timestep="nan" holds a number that is not finite',
    ),
    "infinite size": ("hand_three_rooms", _set("region", "size", "inf 1 0.01"), "region/hall"),
    "negative size": (
        "hand_two_rooms",
        _set("floor", "size", "-6 4 0.05"),
        'mujoco: MuJoCo cannot compile this file: "Error: size 0 must be positive in geom '
        "Element name 'floor'",
    ),
    "huge size": ("hand_three_rooms", _set("obstacle", "size", "1e9 0.05 0.6"), "wall_south"),
    "huge position": ("hand_two_rooms", _move("region", "1e9 2 0", 3), "region/side: it spans"),
    "prior as text": ("hand_two_rooms", _set("prior", "data", "abc"), 'prior/hall: data="abc"'),
    "prior of two numbers": (
        "office_06",
        _set("prior", "data", "0.1 0.2"),
        'prior/room_01: data="0.1 0.2" holds 2 numbers',
    ),
    "zero-area region": ("hand_two_rooms", _set("region", "size", "0 2 0.01", 3), "region/side"),
    "tiny region": (
        "hand_three_rooms",
        _set("region", "size", "0.01 0.01 0.01"),
        "region/hall: its boxes (0.0004 m²) hold the centre of no cell",
    ),
    "overlapping regions": ("hand_three_rooms", _move("region", "5 1.5 0", 1), "ran"),
    "region off the floor": (
        "hand_two_rooms",
        _move("region", "25 2 0", 3),
        "region/side: its box",
    ),
    "region off a plane floor": ("hand_three_rooms", _move("region", "5 -30 0", 3), "region/store"),
    "spawn off the floor": ("hand_two_rooms", _move("spawn", "-20 1 0", 0), "spawn/0"),
    "the floor away from the regions": (
        "hand_two_rooms",
        _move("floor", "-1e9 2 -0.05"),
        "geom 'floor': it covers x -1e+09 … -1e+09 m, y -2 … 6 m, but no region stands on it",
    ),
    "a region where no target fits": (  # a strip by the south wall, with its prior of 0.25
        "hand_three_rooms",
        _both(_set("region", "size", "0.3 0.05 0.01", 3), _move("region", "5 -3.5 0", 3)),
        "region/store",
    ),
    "spawn off a plane floor": ("hand_three_rooms", _move("spawn", "-20 1 0", 0), "ran"),
    "a region reached in two parts": (  # the store overlaps the offices and the outside
        "hand_three_rooms",
        _both(_move("region", "2.5 4 0", 3), _move("spawn", "20.7 1 0", 0)),
        "region/store: its free floor lies in 2 parts that no path joins (reached from spawn/0 "
        "and spawn/1)",
    ),
    "entry outside its region": (
        "hand_two_rooms",
        _move("entry", "1 1 0"),
        "entry/side: the entry point (1, 1) lies outside region/side",
    ),
    "entry in a wall": (
        "hand_two_rooms",
        _move("entry", "4 1 0"),
        "entry/side: the entry point (4.00, 1.00) is inside an obstacle",
    ),
}


@pytest.mark.parametrize("case", sorted(EACH_KIND))
def test_each_kind_of_mutant_runs_or_is_refused_as_expected(case, capfd):
    seed, edit, expected = EACH_KIND[case]
    mutant = Mutant(ET.fromstring(SEEDS[seed]))
    mutant.log.append(f"{seed}: {case}")
    edit(mutant)
    info, run = try_mutant(mutant, capfd)
    if expected == "ran":
        assert run == "ran", run
    else:
        assert expected in run, run


def test_a_target_inside_a_wall_is_refused_before_the_run(capfd):
    mutant = Mutant(ET.fromstring(SEEDS["hand_two_rooms"]))
    (target,) = mutant.named("target")
    target.set("pos", "4 1 0.25")  # inside split_a, the wall between the rooms
    mutant.note(target, "into split_a:")
    info, run = try_mutant(mutant, capfd)
    assert info == "ran"  # world info checks colours and regions, not clearance
    assert run.startswith("target/red: the target at (4.00, 1.00) stands"), run
