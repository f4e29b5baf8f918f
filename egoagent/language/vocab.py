"""ALFRED's object classes and the English names people use for them: the lexicon the parser finds mentions with.

Class names are exactly ALFRED's (``alfworld/gen/constants.py``, MIT licence). The surface names are general
knowledge of how people name household things, written here by hand; plurals are generated.
"""

from __future__ import annotations

import functools
import json
import re
from dataclasses import dataclass
from pathlib import Path

# Objects an ALFRED task can ask to pick up (object_target), movable receptacles (mrecep_target), receptacles a
# task can end in (parent_target) and the lamps of the look-at task (toggle_target); facts from ALFRED.
PICKUPABLE: frozenset[str] = frozenset(
    "AlarmClock Apple BaseballBat BasketBall Book Bowl Box Bread ButterKnife Candle CD CellPhone Cloth CreditCard "
    "Cup DishSponge Egg Fork Glassbottle HandTowel Kettle KeyChain Knife Ladle Laptop Lettuce Mug Newspaper Pan "
    "PaperTowelRoll Pen Pencil PepperShaker Pillow Plate Plunger Pot Potato RemoteControl SaltShaker ScrubBrush "
    "SoapBar SoapBottle Spatula Spoon SprayBottle Statue TeddyBear TennisRacket TissueBox ToiletPaper Tomato Towel "
    "Vase Watch WateringCan WineBottle".split()
)
MOVABLE_RECEPTACLES: frozenset[str] = frozenset("Bowl Box Cup Mug Plate Pan Pot".split())
RECEPTACLES: frozenset[str] = frozenset(
    "ArmChair BathtubBasin Bed Bowl Box Cabinet Cart CoffeeMachine CoffeeTable CounterTop Cup Desk DiningTable Drawer "
    "Dresser Fridge GarbageCan HandTowelHolder LaundryHamper Microwave Mug Ottoman Pan Plate Pot Safe Shelf SideTable "
    "SinkBasin Sofa StoveBurner TVStand Toaster Toilet ToiletPaperHanger TowelHolder".split()
)
LAMPS: frozenset[str] = frozenset({"DeskLamp", "FloorLamp"})
SLICEABLE: frozenset[str] = frozenset("Apple Bread Lettuce Potato Tomato".split())
HEATABLE: frozenset[str] = frozenset("Apple Bread Cup Egg Mug Plate Potato Tomato".split())
COOLABLE: frozenset[str] = frozenset(
    "Apple Bowl Bread Cup Egg Lettuce Mug Pan Plate Pot Potato Tomato WineBottle".split()
)
CLEANABLE: frozenset[str] = frozenset(
    "Apple Bowl ButterKnife Cloth Cup DishSponge Egg Fork Kettle Knife Ladle Lettuce Mug Pan Plate Pot Potato SoapBar "
    "Spatula Spoon Tomato".split()
)
# Appliances used on the way (not goal arguments of their task type): where heating, cooling, cleaning happen.
INSTRUMENTS: frozenset[str] = frozenset(
    {"Microwave", "Fridge", "SinkBasin", "StoveBurner", "Knife", "ButterKnife"}
)

# Class -> names, the first ones most usual. A name listed under two classes is ambiguous: the first class listed
# with it (in AMBIGUOUS) is the default reading, the others are alternatives.
NAMES: dict[str, tuple[str, ...]] = {
    "AlarmClock": ("alarm clock", "alarmclock", "clock", "alarm"),
    "Apple": ("apple",),
    "ArmChair": ("armchair", "arm chair", "chair", "recliner", "easy chair", "lounge chair"),
    "BaseballBat": ("baseball bat", "bat", "baseballbat"),
    "BasketBall": ("basketball", "basket ball", "ball"),
    "BathtubBasin": ("bathtub", "bath tub", "tub", "bath", "bathtub basin", "bathtubbasin", "bathtub drain"),
    "Bed": ("bed", "mattress"),
    "Book": ("book", "novel", "textbook", "notebook"),
    "Bowl": ("bowl", "container"),
    "Box": ("box", "cardboard box", "carton"),
    "Bread": ("bread", "loaf", "loaf of bread", "bread loaf"),
    "ButterKnife": ("butter knife", "butterknife", "dinner knife", "table knife"),
    "Cabinet": (
        "cabinet",
        "cupboard",
        "cabinets",
        "cupboards",
        "kitchen cabinet",
        "sink cabinet",
        "bathroom cabinet",
        "medicine cabinet",
        "vanity cabinet",
        "wall cabinet",
        "lower cabinet",
        "upper cabinet",
        "cabinet door",
        "pantry",
    ),
    "Candle": ("candle",),
    "Cart": (
        "cart",
        "trolley",
        "rolling cart",
        "metal rack",
        "wire rack",
        "rolling rack",
        "shelving cart",
        "rack",
    ),
    "CD": ("cd", "disc", "disk", "compact disc", "cd disc", "dvd"),
    "CellPhone": (
        "cell phone",
        "cellphone",
        "phone",
        "mobile phone",
        "smartphone",
        "smart phone",
        "cellular phone",
    ),
    "Cloth": (
        "cloth",
        "rag",
        "washcloth",
        "wash cloth",
        "dish cloth",
        "dishcloth",
        "cleaning cloth",
        "dish rag",
    ),
    "CoffeeMachine": ("coffee machine", "coffee maker", "coffeemaker", "coffee pot", "espresso machine"),
    "CoffeeTable": (
        "coffee table",
        "low table",
        "living room table",
        "coffeetable",
        "center table",
        "centre table",
        "tea table",
        "cocktail table",
    ),
    "CounterTop": (
        "counter",
        "countertop",
        "counter top",
        "kitchen counter",
        "worktop",
        "island",
        "kitchen island",
    ),
    "CreditCard": ("credit card", "creditcard", "card", "debit card", "bank card"),
    "Cup": (
        "cup",
        "glass",
        "drinking glass",
        "tumbler",
        "wine glass",
        "glass cup",
        "water glass",
        "drinking cup",
    ),
    "Desk": ("desk", "writing desk", "computer desk"),
    "DeskLamp": (
        "desk lamp",
        "desklamp",
        "lamp",
        "table lamp",
        "light",
        "reading lamp",
        "lamp light",
        "lamplight",
    ),
    "DiningTable": (
        "dining table",
        "table",
        "kitchen table",
        "dinner table",
        "diningtable",
        "dining room table",
    ),
    "DishSponge": ("sponge", "dish sponge", "dishsponge", "scrubber", "scrub sponge"),
    "Drawer": (
        "drawer",
        "desk drawer",
        "dresser drawer",
        "nightstand drawer",
        "kitchen drawer",
        "top drawer",
        "bottom drawer",
        "middle drawer",
        "counter drawer",
        "cabinet drawer",
    ),
    "Dresser": ("dresser", "chest of drawers", "bureau", "dresser top", "chest"),
    "Egg": ("egg",),
    "FloorLamp": (
        "floor lamp",
        "floorlamp",
        "standing lamp",
        "tall lamp",
        "lamp stand",
        "floor light",
        "standing light",
    ),
    "Fork": ("fork",),
    "Fridge": ("fridge", "refrigerator", "freezer", "icebox", "frig", "refridgerator", "fridge door"),
    "GarbageCan": (
        "garbage can",
        "trash can",
        "trash",
        "garbage",
        "bin",
        "trash bin",
        "garbage bin",
        "waste basket",
        "wastebasket",
        "waste bin",
        "rubbish bin",
        "dustbin",
        "trashcan",
        "garbagecan",
        "recycling bin",
        "trash container",
        "garbage pail",
        "throw away",
        "throw it away",
        "throw them away",
        "throw out",
        "throw it out",
        "dispose",
        "discard",
        "toss out",
        "toss it out",
    ),
    "Glassbottle": ("glass bottle", "glassbottle", "bottle", "jar"),
    "HandTowel": ("hand towel", "handtowel", "small towel"),
    "HandTowelHolder": ("hand towel holder", "towel ring", "hand towel rack", "hand towel bar", "towel hook"),
    "Kettle": ("kettle", "tea kettle", "teakettle", "tea pot", "teapot"),
    "KeyChain": ("keys", "key chain", "keychain", "key", "key ring", "set of keys", "keyring"),
    "Knife": ("knife", "kitchen knife", "large knife", "chef knife", "bread knife", "blade"),
    "Ladle": (
        "ladle",
        "scoop",
        "soup ladle",
        "serving spoon",
        "soup spoon",
        "big spoon",
        "large spoon",
        "dipper",
        "ice cream scoop",
    ),
    "Laptop": ("laptop", "lap top", "computer", "notebook computer", "laptop computer"),
    "LaundryHamper": (
        "laundry hamper",
        "hamper",
        "laundry basket",
        "clothes hamper",
        "laundry bin",
        "basket",
    ),
    "Lettuce": (
        "lettuce",
        "head of lettuce",
        "cabbage",
        "lettuce head",
        "green vegetable",
        "leafy vegetable",
        "leafy greens",
        "greens",
    ),
    "Microwave": ("microwave", "microwave oven", "oven"),
    "Mug": ("mug", "coffee mug", "coffee cup", "tea cup", "teacup"),
    "Newspaper": (
        "newspaper",
        "news paper",
        "paper",
        "magazine",
        "newsletter",
        "pamphlet",
        "brochure",
        "flyer",
    ),
    "Ottoman": (
        "ottoman",
        "footstool",
        "foot stool",
        "pouf",
        "footrest",
        "foot rest",
        "stool",
        "hassock",
        "bench",
    ),
    "Pan": ("pan", "frying pan", "skillet", "fry pan", "saute pan"),
    "PaperTowelRoll": ("paper towel roll", "paper towels", "paper towel", "roll of paper towels"),
    "Pen": ("pen", "ballpoint pen", "ink pen"),
    "Pencil": ("pencil",),
    "PepperShaker": (
        "pepper shaker",
        "peppershaker",
        "pepper",
        "pepper mill",
        "pepper grinder",
        "pepper container",
    ),
    "Pillow": ("pillow", "cushion", "throw pillow"),
    "Plate": ("plate", "dish", "saucer", "dinner plate"),
    "Plunger": ("plunger",),
    "Pot": ("pot", "saucepan", "sauce pan", "cooking pot", "stock pot", "stockpot"),
    "Potato": ("potato", "spud"),
    "RemoteControl": ("remote", "remote control", "remotecontrol", "tv remote", "controller", "clicker"),
    "Safe": ("safe", "lockbox", "safe box"),
    "SaltShaker": ("salt shaker", "saltshaker", "salt", "salt container"),
    "ScrubBrush": ("scrub brush", "scrubbrush", "brush", "toilet brush", "scrubber brush"),
    "Shelf": (
        "shelf",
        "shelving",
        "bookshelf",
        "shelves",
        "book shelf",
        "bookcase",
        "book case",
        "wall shelf",
        "shelving unit",
        "shelf unit",
        "top shelf",
        "bottom shelf",
        "middle shelf",
    ),
    "SideTable": (
        "side table",
        "end table",
        "nightstand",
        "night stand",
        "bedside table",
        "night table",
        "sidetable",
        "stand",
        "small table",
        "little table",
        "accent table",
        "lamp table",
    ),
    "SinkBasin": ("sink", "sink basin", "kitchen sink", "sinkbasin", "bathroom sink", "basin", "wash basin"),
    "SoapBar": ("soap", "bar of soap", "soap bar", "soapbar", "bar soap"),
    "SoapBottle": (
        "soap bottle",
        "soapbottle",
        "soap dispenser",
        "bottle of soap",
        "dish soap",
        "liquid soap",
        "lotion",
        "soap container",
        "soap pump",
        "pump bottle",
        "hand soap",
        "hand soap bottle",
        "dispenser",
    ),
    "Sofa": ("sofa", "couch", "loveseat", "love seat", "settee"),
    "Spatula": ("spatula", "turner", "flipper"),
    "Spoon": ("spoon", "tablespoon", "teaspoon"),
    "SprayBottle": (
        "spray bottle",
        "spraybottle",
        "spray",
        "spritzer",
        "cleaner bottle",
        "spray can",
        "cleaner",
        "glass cleaner",
        "spray cleaner",
        "cleaning spray",
        "cleaning bottle",
    ),
    "Statue": ("statue", "figurine", "sculpture", "statuette", "figure", "ornament"),
    "StoveBurner": (
        "stove",
        "burner",
        "stove burner",
        "stovetop",
        "stove top",
        "range",
        "cooktop",
        "gas stove",
        "gas cooker",
        "cooker",
        "hob",
    ),
    "TVStand": (
        "tv stand",
        "tvstand",
        "television stand",
        "tv table",
        "entertainment center",
        "tv cabinet",
        "media console",
    ),
    "TeddyBear": ("teddy bear", "teddybear", "teddy", "stuffed animal", "stuffed bear", "bear", "plush"),
    "TennisRacket": ("tennis racket", "racket", "racquet", "tennis racquet"),
    "TissueBox": ("tissue box", "tissuebox", "tissues", "box of tissues", "kleenex", "tissue"),
    "Toaster": ("toaster",),
    "Toilet": ("toilet", "commode", "toilet seat", "toilet tank", "toilet lid", "toilet bowl", "water tank"),
    "ToiletPaper": (
        "toilet paper",
        "toiletpaper",
        "roll of toilet paper",
        "toilet roll",
        "toilet paper roll",
        "tp",
    ),
    "ToiletPaperHanger": (
        "toilet paper holder",
        "toilet paper hanger",
        "toilet roll holder",
        "paper holder",
        "toilet paper dispenser",
        "holder",
    ),
    "Tomato": ("tomato",),
    "Towel": ("towel", "bath towel", "large towel"),
    "TowelHolder": ("towel holder", "towel rack", "towel bar", "towel rail", "towel hanger"),
    "Vase": ("vase", "flower vase", "pitcher", "urn", "jug"),
    "Watch": ("watch", "wristwatch", "wrist watch"),
    "WateringCan": ("watering can", "wateringcan", "watering pot", "water can"),
    "WineBottle": ("wine bottle", "winebottle", "bottle of wine", "wine"),
}

# Names several classes answer to: default reading first, then the alternatives.
AMBIGUOUS: dict[str, tuple[str, ...]] = {
    "lamp": ("DeskLamp", "FloorLamp"),
    "light": ("DeskLamp", "FloorLamp"),
    "lamp light": ("DeskLamp", "FloorLamp"),
    "lamplight": ("DeskLamp", "FloorLamp"),
    "table": ("DiningTable", "SideTable", "CoffeeTable"),
    "knife": ("Knife", "ButterKnife"),
    "towel": ("Towel", "HandTowel"),
    "bottle": ("Glassbottle", "WineBottle", "SoapBottle", "SprayBottle"),
    "glass": ("Cup", "Glassbottle"),
    "chair": ("ArmChair",),
    "box": ("Box", "TissueBox"),
    "cup": ("Cup", "Mug"),
    "paper": ("Newspaper", "ToiletPaper", "PaperTowelRoll"),
    "basket": ("LaundryHamper", "GarbageCan"),
    "brush": ("ScrubBrush",),
    "pot": ("Pot", "Kettle"),
    "dish": ("Plate", "Bowl"),
    "basin": ("SinkBasin", "BathtubBasin"),
    "oven": ("Microwave",),
    "notebook": ("Book", "Laptop"),
    "container": ("Bowl", "Box", "Pot", "Pan", "Cup", "Mug", "Plate"),
    "stand": ("SideTable", "TVStand"),
    "holder": ("ToiletPaperHanger", "TowelHolder", "HandTowelHolder"),
    # a ladle is a large spoon; a TV often stands on a dresser: alternatives a scene can settle
    "spoon": ("Spoon", "Ladle"),
    "tv stand": ("TVStand", "Dresser"),
    "television stand": ("TVStand", "Dresser"),
}

_IRREGULAR = {
    "knife": "knives",
    "loaf": "loaves",
    "shelf": "shelves",
    "potato": "potatoes",
    "tomato": "tomatoes",
    "leaf": "leaves",
    "keys": "keys",
    "tissues": "tissues",
    "paper towels": "paper towels",
    "shelves": "shelves",
    "pantry": "pantries",
    "cabinets": "cabinets",
    "cupboards": "cupboards",
    "lettuce": "lettuces",
    "bread": "breads",
    "greens": "greens",
}
_UNCOUNTABLE_PREFIX = ("chest of", "bar of", "box of", "roll of", "set of", "head of", "loaf of", "bottle of")


def plural(name: str) -> str:
    """English plural of a (possibly multi-word) name: ``butter knife`` -> ``butter knives``."""
    if name in _IRREGULAR:
        return _IRREGULAR[name]
    if name.startswith(_UNCOUNTABLE_PREFIX):
        head, _, rest = name.partition(" of ")
        return f"{plural(head)} of {rest}"
    words = name.split()
    last = words[-1]
    if last in _IRREGULAR:
        p = _IRREGULAR[last]
    elif re.search(r"(s|x|z|ch|sh)$", last):
        p = last + "es"
    elif re.search(r"[^aeiou]y$", last):
        p = last[:-1] + "ies"
    elif last.endswith("fe"):
        p = last[:-2] + "ves"
    else:
        p = last + "s"
    return " ".join(words[:-1] + [p])


@dataclass(frozen=True)
class Mention:
    """A name of a known class in the text: character span, the classes it may mean (default first), plural."""

    start: int
    end: int
    text: str
    classes: tuple[str, ...]
    plural: bool

    @property
    def cls(self) -> str:
        return self.classes[0]


def _build_lexicon() -> dict[tuple[str, ...], tuple[tuple[str, ...], bool]]:
    lex: dict[tuple[str, ...], tuple[tuple[str, ...], bool]] = {}
    for cls, names in NAMES.items():
        for name in names:
            classes = AMBIGUOUS.get(name, (cls,))
            for form, is_pl in ((name, False), (plural(name), True)):
                key = tuple(form.split())
                if key not in lex or (not is_pl and lex[key][1]):
                    lex[key] = (classes, is_pl and form != name)
    return lex


LEXICON = _build_lexicon()
_PICKABLE_FOR_MERGE = PICKUPABLE - MOVABLE_RECEPTACLES
_MAX_WORDS = max(len(k) for k in LEXICON)
_WORD = re.compile(r"([a-z0-9]+)(?:'[a-z]*)?")


def words(text: str) -> list[tuple[str, int, int]]:
    """Lower-case words with their character spans; a possessive or contraction ending ("toilet's") is dropped.

    The spans index ``text`` itself: a character whose lower case is longer ("İ" is "i" and a dot) is left as it
    is, so that lower-casing does not shift the spans after it.
    """
    lower = "".join(c if len(c.lower()) != 1 else c.lower() for c in text)
    return [(m.group(1), m.start(1), m.end(1)) for m in _WORD.finditer(lower)]


_KNOWN_WORDS = frozenset(w for key in LEXICON for w in key)
# Everyday words a typo corrector must leave alone (they are one letter away from a name: place/plate, pick/sink).
COMMON_WORDS = frozenset(
    """a an the and then than them they this that these those there their it its it's is are was were be been being
    to too two of off on onto in into inside out over under from with without by at for near next before after
    put puts place places placed placing set sets move moves moved take takes took get gets got bring brings
    carry carries drop leave lay store hold holds holding pick picks picked grab grabs turn turns turned switch
    look looks looked see sees view check examine inspect read study find found walk walks go goes going make
    makes made use used using open opens close closes shut back front top bottom left right side middle center
    room rooms kitchen bathroom bedroom living floor wall corner edge first second third last other another one
    some any each both all few many more most little small large big tall short long high low round white black
    red blue green yellow brown gray grey pink purple orange gold silver clear empty full dirty wooden metal
    plastic glass paper tissue light lights lamp lamps heat heats heated warm warms cool cools cooled cold chill
    chilled clean cleans cleaned wash washes washed rinse rinsed wet slice slices sliced piece pieces cut cuts
    chop chopped half halves sure please need needs want wants while when where which what who how here now just
    then also again away down up near nearby beside besides between behind across toward towards around through
    like cake face lace pace race rice nice mice dice hand band land sand fork work word cork pork park dark mark
    cane lane line fine mine nine wine pine dine shine spine pound round sound found mound wound ground turn burn
    sink link pink rink think drink wink stink pick tick sick lick kick trick brick thick stick quick slick
    bowl howl fowl soul foul boil coil foil soil toil cook took book look hook nook rook shook brook crook
    plant plank plane plans plate plates late later mate rate gate date hate fate skate state states crate grate
    shelf self pelf cape tape nape shape drape grape grapes ape apes apex sofa soda coda boda
    cart card care core cure dart part mart tart wart cars bars jars tars wars pan pen pin pun pot put pit pat
    bed bad bid bud bag beg big bog bug box fox cox lox mop top hop pop cop shop stop drop crop prop
    cup pup sup cap tap map lap nap rap sap gap egg eggs keg leg peg remove removes removed freeze freezes""".split()
)


def _edit1(a: str, b: str, limit: int) -> int:
    """Levenshtein distance of a and b, or limit + 1 if it exceeds limit."""
    if abs(len(a) - len(b)) > limit:
        return limit + 1
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i] + [0] * len(b)
        for j, cb in enumerate(b, 1):
            cur[j] = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb))
        if min(cur) > limit:
            return limit + 1
        prev = cur
    return prev[-1]


@functools.lru_cache(maxsize=8192)
def correct(word: str) -> str:
    """A misspelt name ("tomatoe", "refridgerator", "countertp") -> the known word it is closest to, else itself."""
    if word in _KNOWN_WORDS or word in COMMON_WORDS or len(word) < 5 or not word.isalpha():
        return word
    limit = 1 if len(word) < 8 else 2
    # a verb form ("scrubbed", "polishing") is not a misspelt name that lacks its ending ("scrubber")
    ending = next((e for e in ("ed", "ing") if word.endswith(e)), "")
    best: list[tuple[int, str]] = []
    for k in _KNOWN_WORDS:
        if len(k) >= 4 and k[0] == word[0] and k.endswith(ending):
            d = _edit1(word, k, limit)
            if d <= limit:
                best.append((d, k))
    if not best:
        return word
    best.sort()
    ties = {LEXICON.get((k,), ((k,), False))[0] for d, k in best if d == best[0][0]}
    if len(ties) > 1:
        return word  # names of different classes equally close: do not guess
    return best[0][1]


# Words that may stand between the words of a name without changing what it names: colours, materials, shapes
# ("the small black table" is a small table, "a large metal spoon" a large spoon). At most two are passed over.
INNER_MODIFIERS = frozenset(
    """black white red blue green yellow brown gray grey pink purple orange silver gold golden dark beige tan
    metal metallic steel stainless wooden wood plastic ceramic porcelain round square rectangular""".split()
)
_MAX_INNER = 2
MATERIAL_NAMES = frozenset({"glass", "paper"})


def _match_at(toks: list[tuple[str, int, int]], i: int) -> tuple[int, tuple[tuple[str, ...], bool]] | None:
    """The longest name starting at token ``i``: (index of its last token, lexicon entry), or None. A name's
    words are matched as they stand first; failing a name of two or more words, colour, material and shape words
    between its words are passed over."""
    for n in range(min(_MAX_WORDS, len(toks) - i), 0, -1):
        hit = LEXICON.get(tuple(t[0] for t in toks[i : i + n]))
        if hit is not None:
            if n > 1 or toks[i][0] in INNER_MODIFIERS:
                return i + n - 1, hit
            break
    else:
        hit = None
    # the words of the name with the modifiers inside it left out: "small [black] table"
    seq, j, skipped = [i], i + 1, 0
    while j < len(toks) and len(seq) < _MAX_WORDS:
        if toks[j][0] in INNER_MODIFIERS and skipped < _MAX_INNER:
            skipped += 1
        else:
            seq.append(j)
        j += 1
    for n in range(len(seq), 1, -1):
        if seq[n - 1] - i + 1 == n:
            break  # no modifier passed over: tried above
        loose = LEXICON.get(tuple(toks[k][0] for k in seq[:n]))
        if loose is not None:
            return seq[n - 1], loose
    return (i, hit) if hit is not None else None


def find_mentions(text: str) -> list[Mention]:
    """Every known name in ``text`` (typos of names corrected), longest match first, left to right, not overlapping."""
    toks = [(correct(w), a, b) for w, a, b in words(text)]
    out: list[Mention] = []
    i = 0
    while i < len(toks):
        found = _match_at(toks, i)
        if found is None:
            i += 1
            continue
        last, hit = found
        # a material that is also a name ("glass", "paper") right before another name is what that thing is made
        # of: "a glass bowl" is a bowl, "a paper plate" a plate
        if last == i and toks[i][0] in MATERIAL_NAMES and i + 1 < len(toks) and _match_at(toks, i + 1):
            i += 1
            continue
        start, end = toks[i][1], toks[last][2]
        out.append(Mention(start, end, text[start:end], hit[0], hit[1]))
        i = last + 1
    return _merge_containers(text, out)


# Words for a generic container that people name by what it holds ("a bottle of lotion", "a can of spray"): the
# content names the class. A bowl, box, cup or plate "of" something is a movable receptacle carrying it instead.
_CONTAINER_HEADS = frozenset(
    {"bottle", "bottles", "can", "cans", "jar", "jars", "container", "containers", "tube"}
)
_OF = re.compile(r"^\s+of\s+(the\s+|some\s+)?$")


def _merge_containers(text: str, ms: list[Mention]) -> list[Mention]:
    """ "<bottle|can|jar|container> of <name>" -> one mention of the named content's classes (when it is a thing
    one picks up), spanning both names: "a bottle of cleaning spray" is a SprayBottle, not a glass bottle."""
    out: list[Mention] = []
    i = 0
    while i < len(ms):
        a = ms[i]
        b = ms[i + 1] if i + 1 < len(ms) else None
        if (
            b is not None
            and a.text.lower().split()[-1] in _CONTAINER_HEADS
            and _OF.match(text[a.end : b.start].lower())
            and b.cls in _PICKABLE_FOR_MERGE
        ):
            out.append(Mention(a.start, b.end, text[a.start : b.end], b.classes, a.plural))
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def without_names(text: str, mentions: list[Mention]) -> str:
    """``text`` with the named things blanked out, so that a cue word inside a name ("cleaning spray", "ice
    cream scoop") does not count as said."""
    out = list(text)
    for m in mentions:
        out[m.start : m.end] = " " * (m.end - m.start)
    return "".join(out)


_COMPAT = Path(__file__).resolve().parent.parent / "data" / "language" / "receptacle_objects.json"


@functools.lru_cache(maxsize=1)
def receptacle_objects() -> dict[str, frozenset[str]]:
    """Which object classes each receptacle class may hold in ALFRED (its ``VAL_RECEPTACLE_OBJECTS``, MIT)."""
    d = json.loads(_COMPAT.read_text())["receptacle_objects"]
    return {r: frozenset(v) for r, v in d.items()}


def fits(obj: str, recep: str) -> bool:
    """Can ``obj`` be put in or on ``recep`` in ALFRED (true for classes the table does not list)."""
    table = receptacle_objects()
    return recep not in table or obj in table[recep]


def all_classes() -> frozenset[str]:
    """Every class the lexicon can name."""
    return frozenset(NAMES)
