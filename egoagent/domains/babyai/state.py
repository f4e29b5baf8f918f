"""The BabyAI mental state, built from the egocentric observation alone: seen cells, objects, doors, the pose.

Each observation is the 7x7x3 ``image`` (object, colour, state of each cell the agent sees; walls and closed doors
occlude), the absolute ``direction`` and the ``mission``. The pose is dead-reckoned in a frame whose origin is the
start cell: a forward step moves the agent exactly when the cell ahead (always in view) can be entered. Each new
view is checked against the walls already known; a disagreement is counted in ``conflicts``. Objects keep their
identity from where they were first seen; the agent's own pick-ups and drops move them; a box that is opened is
replaced by what it held (flagged ``from_box``: it was not in the grid when the mission was generated). Nothing
here reads the environment's grid, its agent state or the verifier.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from egoagent import graphs
from egoagent.domains.babyai.api import Observation

Cell = tuple[int, int]
DIRS: tuple[Cell, ...] = ((1, 0), (0, 1), (-1, 0), (0, -1))  # minigrid's directions 0..3 (x right, y down)
OBJECT_NAMES = {
    1: "empty",
    2: "wall",
    3: "floor",
    4: "door",
    5: "key",
    6: "ball",
    7: "box",
    8: "goal",
    9: "lava",
}
COLOR_NAMES = {0: "red", 1: "green", 2: "blue", 3: "purple", 4: "yellow", 5: "grey"}
DOOR_STATES = {0: "open", 1: "closed", 2: "locked"}
ITEMS = ("key", "ball", "box")  # what can be picked up
VIEW = 7
LEFT, RIGHT, FORWARD, PICKUP, DROP, TOGGLE, DONE = range(7)  # minigrid's action indices


def add(a: Cell, b: Cell, k: int = 1) -> Cell:
    return (a[0] + k * b[0], a[1] + k * b[1])


def neighbours(c: Cell) -> list[Cell]:
    return [add(c, d) for d in DIRS]


@dataclass(frozen=True)
class Event:
    """What one action did, as the agent perceived it."""

    step: int
    facing: str | None = None  # the thing in front after the action
    picked: str | None = None
    opened: str | None = None
    dropped: str | None = None
    next_to: tuple[str, ...] = ()  # things 4-adjacent to the dropped item, where it landed


@dataclass
class Thing:
    """An object or door the agent has seen."""

    id: str  # its PDDL name: "red_ball_1", "door_2"
    type: str
    color: str
    pos: Cell | None  # None while held (or gone: an opened box)
    origin: Cell  # where it was first seen (where it stood when the mission was generated, unless from_box)
    state: str = ""  # doors: open / closed / locked
    from_box: bool = False


@dataclass
class MentalState:
    """What the agent knows of the grid, in its own start-centred frame."""

    cells: dict[Cell, str] = field(
        default_factory=dict
    )  # empty / wall / door / key / ball / box (/ floor ...)
    things: dict[str, Thing] = field(default_factory=dict)
    at: dict[Cell, str] = field(default_factory=dict)  # cell -> thing id
    pos: Cell = (0, 0)
    dir: int = 0
    start_dir: int = 0
    held: str | None = None
    mission: str = ""
    step: int = 0
    conflicts: int = 0  # views that disagreed with known walls (a dead-reckoning check; 0 when all is well)
    events: list[Event] = field(default_factory=list)  # per action: what it did, as perceived
    # learned from a drop refused with nothing left to explore: an item may go beside a door or in a corridor,
    # where it cuts no known floor in two (skills._out_of_the_way)
    loose_drop: bool = False
    _counts: dict[str, int] = field(default_factory=dict)
    _box_opened_at: Cell | None = None

    # -- perception -----------------------------------------------------------------------------------------------
    def update(self, obs: Observation) -> None:
        """Fold one observation in: the first one starts the frame; later ones carry the action that led to them."""
        if obs.action is None:
            self.dir = self.start_dir = int(obs.direction)
            self.mission = obs.mission
            self._see(obs)
            return
        self._act(obs.action, obs)
        self.step = obs.step

    @property
    def front(self) -> Cell:
        return add(self.pos, DIRS[self.dir])

    def passable(self, c: Cell) -> bool:
        kind = self.cells.get(c)
        if c == self.pos:
            return True
        if kind == "empty":
            return c not in self.at
        if kind == "door":
            t = self.things.get(self.at.get(c, ""))
            return t is not None and t.state == "open"
        return False

    def _act(self, action: int, obs: Observation) -> None:
        """The effect of ``action`` (predicted from what the agent knew), then the new view, then what it did."""
        front = self.front
        picked = dropped = opened = None
        was_closed = (t := self.thing_at(front)) is not None and t.type == "door" and t.state != "open"
        if action == LEFT:
            self.dir = (self.dir - 1) % 4
        elif action == RIGHT:
            self.dir = (self.dir + 1) % 4
        elif action == FORWARD and self.passable(front):
            self.pos = front
        elif action == PICKUP and self.held is None and self.cells.get(front) in ITEMS and front in self.at:
            if _carried(obs) is not None:
                tid = self.at.pop(front)
                self.things[tid].pos = None
                self.held = picked = tid
                self.cells[front] = "empty"
        elif (
            action == DROP
            and self.held is not None
            and self.cells.get(front) == "empty"
            and front not in self.at
        ):
            if _carried(obs) is None:
                t = self.things[self.held]
                dropped, t.pos, self.held = t.id, front, None
                self.at[front] = t.id
                self.cells[front] = t.type
        elif action == TOGGLE and self.cells.get(front) == "box":
            self._box_opened_at = front
        if int(obs.direction) != self.dir:
            self.conflicts += 1
            self.dir = int(obs.direction)
        self._see(obs)
        self._box_opened_at = None
        if action == TOGGLE and was_closed and (d := self.thing_at(front)) is not None and d.state == "open":
            opened = d.id
        ahead = self.thing_at(self.front)
        near: tuple[str, ...] = ()
        if dropped is not None:
            near = tuple(x.id for n in neighbours(front) if (x := self.thing_at(n)) is not None)
        self.events.append(Event(obs.step, ahead.id if ahead else None, picked, opened, dropped, near))

    def _see(self, obs: Observation) -> None:
        img = obs.image
        f, r = DIRS[self.dir], DIRS[(self.dir + 1) % 4]
        for i in range(VIEW):
            for j in range(VIEW):
                code = int(img[i][j][0])
                if code == 0 or (i == VIEW // 2 and j == VIEW - 1):
                    continue
                c = add(add(self.pos, f, VIEW - 1 - j), r, i - VIEW // 2)
                self._see_cell(
                    c, OBJECT_NAMES.get(code, "wall"), COLOR_NAMES[int(img[i][j][1])], int(img[i][j][2])
                )
        if self.cells.get(self.pos) != "door":  # the agent stands here (an open door's cell stays a door)
            self.cells[self.pos] = "empty"

    def _see_cell(self, c: Cell, kind: str, color: str, state: int) -> None:
        old = self.cells.get(c)
        if old == "wall" and kind != "wall":
            self.conflicts += 1
        self.cells[c] = kind
        tid = self.at.get(c)
        t = self.things.get(tid) if tid else None
        if kind in ITEMS or kind == "door":
            if t is not None and (t.type != kind or t.color != color):
                t.pos = None
                del self.at[c]
                t = None
            if t is None:
                t = self._new(kind, color, c, from_box=self._box_opened_at == c)
            if kind == "door":
                t.state = DOOR_STATES.get(state, "closed")
        elif t is not None:  # the thing that was here is gone (an opened box)
            t.pos = None
            del self.at[c]

    def _new(self, kind: str, color: str, c: Cell, from_box: bool) -> Thing:
        stem = "door" if kind == "door" else f"{color}_{kind}"
        n = self._counts.get(stem, 0) + 1
        self._counts[stem] = n
        t = Thing(f"{stem}_{n}", kind, color, c, c, from_box=from_box)
        self.things[t.id] = t
        self.at[c] = t.id
        return t

    # -- queries ------------------------------------------------------------------------------------------------
    def thing_at(self, c: Cell) -> Thing | None:
        tid = self.at.get(c)
        return self.things.get(tid) if tid else None

    def door_sides(self, d: Thing) -> list[Cell]:
        """The two cells a door joins (its neighbours that are not wall)."""
        assert d.pos is not None
        x, y = d.pos
        horiz = [(x - 1, y), (x + 1, y)]
        vert = [(x, y - 1), (x, y + 1)]
        if any(self.cells.get(c) == "wall" for c in horiz):
            return vert
        if any(self.cells.get(c) == "wall" for c in vert):
            return horiz
        return [c for c in horiz + vert if self.cells.get(c) not in (None, "wall")]

    def start_room(self) -> set[Cell]:
        """The room the agent started in, as far as seen: its floor, reached from the start without crossing a door,
        plus the wall and door cells around it (minigrid counts a room's walls as inside it)."""

        def floor(c: Cell) -> list[Cell]:
            return [n for n in neighbours(c) if self.cells.get(n) not in (None, "wall", "door")]

        inside = set(graphs.distances([(0, 0)], floor))
        border = {n for c in inside for n in neighbours(c) if self.cells.get(n) in ("wall", "door")}
        return inside | border

    def unknown(self, c: Cell) -> bool:
        return c not in self.cells


def _carried(obs: Observation) -> int | None:
    code = int(obs.image[VIEW // 2][VIEW - 1][0])
    return code if code in (5, 6, 7) else None


def render(ms: MentalState) -> str:
    """The known map as text (for debugging and traces): # wall, . floor, D/d/L door open/closed/locked,
    k b x key ball box, ? unseen, ^>v< the agent."""
    if not ms.cells:
        return ""
    xs = [c[0] for c in ms.cells]
    ys = [c[1] for c in ms.cells]
    rows = []
    for y in range(min(ys), max(ys) + 1):
        row = []
        for x in range(min(xs), max(xs) + 1):
            c = (x, y)
            kind = ms.cells.get(c)
            t = ms.thing_at(c)
            if c == ms.pos:
                row.append(">v<^"[ms.dir])
            elif kind is None:
                row.append("?")
            elif t is not None and t.type == "door":
                row.append({"open": "D", "closed": "d", "locked": "L"}.get(t.state, "d"))
            elif t is not None:
                row.append({"key": "k", "ball": "b", "box": "x"}[t.type])
            else:
                row.append({"wall": "#", "empty": "."}.get(kind, "~"))
        rows.append("".join(row))
    return "\n".join(rows)
