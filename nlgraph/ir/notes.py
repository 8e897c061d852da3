"""What one built sentence says that a reader may not take from it: the warnings (and the errors
E208 and E219) that `build` adds to a sentence's items, each a function of the items alone."""

from __future__ import annotations

from nlgraph.diagnostics import Diagnostic, Source, fail, warn
from nlgraph.ir import nodes as ir
from nlgraph.ir.explain import condition as condition_text
from nlgraph.ir.items import RECEDING, Head, Keep, Sep, bounded, follows_its_action
from nlgraph.vocabulary import DISTANCES


def notes(items: list, source: Source) -> list[Diagnostic]:
    """Every note on one sentence's items, in a fixed order."""
    return _implied_comparisons(items) + _unitless_distances(items) + _counts_after_several(items, source) + \
        _conditions_after_several(items, source) + _and_within_or(items) + _semicolons_in_bodies(items, source) + \
        _then_inside_otherwise(items, source) + _second_conditions_in_a_branch(items, source)


def _implied_comparisons(items) -> list[Diagnostic]:
    """A condition with no comparison word: W104 for the reading taken, E203 after `while`."""
    found = []
    for item in items:
        for condition in ir.leaves(getattr(item, "condition", None)):
            if not (isinstance(condition, ir.Compare) and condition.implied):
                continue
            if getattr(item, "kind", None) == "while" and condition.op in ("less_equal", "greater"):
                # "while the car is 40 inches from the wall": go on while nearer, or while farther?
                found.append(fail("E203", "missing information: how long should this go on — while the "
                                  "distance is more than the number, or less?", condition.span,
                                  "say `more than` or `less than`, e.g. `while the car is more than 40 inches "
                                  "from the wall`"))
                continue
            found.append(implied_comparison(condition))
    return found


def implied_comparison(condition: ir.Compare) -> Diagnostic:
    """W104: the comparison a condition with no comparison word is read as, and why when a drive
    away from the thing measured turned it around."""
    shown = {"less_equal": "at most", "greater": "more than", "equal": "equal to",
             "not_equal": "not equal to", "greater_equal": "at least"}.get(condition.op, condition.op)
    why = ""
    if condition.op == "greater_equal":  # (only items.receding reads a bare distance so)
        drive = next(d for d, away in RECEDING.items() if away == condition.left.name)
        why = (f": driving {drive} takes the rover away from what the {condition.left.name.replace('_', ' ')} "
               "measures, so it grows to the number")
    return warn("W104", f"no comparison word: read as `{shown}`{why}", condition.span,
                "say `less than`, `greater than` or `equal to` to be explicit")


def _unitless_distances(items) -> list[Diagnostic]:
    """W108 for a number with no unit compared with (or stored as) a distance: it is read in the
    rover's inches (the thesis's `units`), which a reader may not take from `less than 30`."""
    pairs = [(c.left, c.right) for item in items for c in ir.leaves(getattr(item, "condition", None))
             if isinstance(c, ir.Compare)] + [(item.var, item.value) for item in items if isinstance(item, ir.SetVar)]
    return [warn("W108", f"no unit: `{value.value:g}` is read as {value.value:g} inches, the unit the rover measures "
                 "in", value.span, f"say the unit, e.g. `{value.value:g} inches` (or `feet`, `cm`, …)")
            for var, value in pairs if var.name in DISTANCES and isinstance(value, ir.Number) and value.unit is None]


def _semicolons_in_bodies(items, source: Source) -> list[Diagnostic]:
    """E219 for a semicolon between two actions after `if C,` `while C,` (any head): the body runs to
    the sentence's end (thesis §4.2.1), but a semicolon reads as the end of a clause, so the action
    after it may be meant to run after the loop or the choice. Either reading would be a guess."""
    found = []
    head, acted, pending = None, False, None
    for item in items:
        if isinstance(item, Sep):
            if head is not None and acted and _semicolon(item, source):
                pending = item
            continue
        if pending is not None and head is not None and not (isinstance(item, Head) and item.kind in ("else", "elif")):
            # (a second `if` after it too: "if C, stop; if D, turn left" nests D in C unless it ends C)
            found.append(fail("E219", f"a semicolon inside `{source.text[head.span.start:head.span.end]}`: does "
                                      f"`{source.text[item.span.start:item.span.end]}` belong to it?", pending.span,
                              "keep it in with a comma (`…, A, B`: the body runs to the sentence's end), or end "
                              "the sentence with a full stop to run it afterwards (`…, A. B`)"))
            head = None
        if isinstance(item, Head):
            head, acted, pending = item, False, None
        else:
            pending, acted = None, True
    return found


def _second_conditions_in_a_branch(items, source: Source) -> list[Diagnostic]:
    """W112 for `if C, A, and if D, B` in one sentence: the branch runs to the sentence's end
    (thesis §4.2.1), so D is tested inside it, only when C held, where a reader may mean two tests
    of their own. (In a loop's body a test is plainly part of it: `while C, A, and if D, B`.)"""
    found = []
    branch, acted = None, False
    for k, item in enumerate(items):
        if isinstance(item, Sep):
            continue
        if isinstance(item, Head):
            if item.kind == "if" and branch is not None and acted and not _after_a_semicolon(items, k, source) \
                    and not follows_its_action(items, k):
                said, inner = (source.text[h.span.start:h.span.end] for h in (branch, item))
                found.append(warn("W112", f"`{inner}` is inside `{said}`: it is tested only when the first "
                                  "condition held, as the actions after a condition run to the sentence's end",
                                  item.span, f"to test it either way, end the sentence before it (`… . "
                                  f"{inner[0].upper()}{inner[1:]}, …`); to keep it inside, write the branch on "
                                  "lines indented under it"))
                return found
            branch, acted = (item if item.kind in ("if", "elif", "else") else None), False
        else:
            acted = True
    return found


def _after_a_semicolon(items, k: int, source: Source) -> bool:
    """Whether `items[k]` comes right after a semicolon (E219's, not W112's)."""
    return k > 0 and _semicolon(items[k - 1], source)


def _semicolon(item, source: Source) -> bool:
    return isinstance(item, Sep) and ";" in source.text[item.span.start:item.span.end]


def _then_inside_otherwise(items, source: Source) -> list[Diagnostic]:
    """E219 for `if C, A, otherwise B, then D` in one sentence (`otherwise if C2, B, then D` too):
    the body runs to the sentence's end, so D would be part of `otherwise`, but after a choice
    between actions `then` reads as what follows the choice, whichever way it went. Either reading
    would be a guess."""
    found = []
    chose, inside, last, pending = False, False, None, None
    for item in items:
        if isinstance(item, Head):
            inside = item.kind in ("else", "elif") and chose
            chose, last, pending = chose or item.kind == "if", None, None
        elif isinstance(item, Sep):
            pending = item if inside and last is not None and item.then else None
        else:
            if pending is not None and last is not None:
                said, then = (source.text[i.span.start:i.span.end] for i in (last, item))
                found.append(fail("E219", f"`{source.text[pending.span.start:pending.span.end].strip(' ,')}` after "
                                          f"`otherwise`: is `{then}` part of `otherwise`, or what follows the choice?",
                                  pending.span, f"to {then} whichever way the choice went, end the sentence before it "
                                  f"(`…, otherwise {said}. Then {then}.`); to {then} only otherwise, join it with "
                                  f"`and` (`…, otherwise {said} and {then}`)"))
                inside = False
            pending, last = None, item
    return found


def _conditions_after_several(items, source: Source) -> list[Diagnostic]:
    """A condition after several actions of one sentence ("move forward 10 inches and turn left if
    C", "… and turn left until C") belongs to the last one only (docs/language.md), where the user may
    have meant them all: W111 says so; set off by a comma ("…, unless C"), which reads as closing the
    whole sentence, the reading is the user's to choose (E208), as for a count."""
    found = []
    before: list = []  # the actions since the last head: a condition after them ends their clause
    for k, item in enumerate(items):
        if isinstance(item, Head):
            if item.kind in _BELONGS and not item.whichever and len(before) >= 2 and _changes(item, before) \
                    and not any(isinstance(b, Keep) for b in before) and follows_its_action(items, k):
                found.append(_belongs_to_last(items, k, before, source.text))
            before = []
        elif not isinstance(item, (Sep, ir.Get, ir.Pan, ir.SetVar)):  # measuring first is plainly for the test
            before.append(item)
    return found


# what a condition after an action does to it (asked, then said), and what putting it first does to them all
_BELONGS = {"if": ("guard", "the condition guards only", "guard them all"),
            "when": ("wait before", "the rover waits for the condition only before", "wait before them all"),
            "until": ("end", "the condition ends only", "repeat them all until it holds"),
            "while": ("end", "the condition ends only", "repeat them all while it holds")}


def _changes(head: Head, actions: list) -> bool:
    """Whether the condition written after the last of `actions` makes it something else than it
    says alone, the reading then hanging on which actions it belongs to: a guard, a wait before it
    (but not before a stop, "move forward and stop when C", nor one while a drive goes on, "move
    forward and turn left when you can"), or an end that turns it into a repeat or a turn that goes
    on (but not a drive or a follow already going on: "turn left and follow the wall until C"). A
    condition written first ("look for the ball by turning right 5 degrees") is not after it."""
    action = actions[-1]
    if head.span.start < action.span.end:
        return False
    if head.kind == "when":
        prior = actions[-2]
        going_on = isinstance(prior, (ir.Move, ir.Veer)) and not bounded(prior) or isinstance(prior, ir.Turn) and prior.continuous
        return not isinstance(action, ir.Stop) and not going_on
    if head.kind in ("until", "while"):
        return bounded(action) or isinstance(action, ir.UsePhrase) or isinstance(action, ir.Turn) and not action.continuous
    return True


def _belongs_to_last(items, k: int, before: list, text: str) -> Diagnostic:
    head = items[k]
    asked, said_of, all_of_them = _BELONGS[head.kind]
    # up to the condition: the last action's words after its span ("in 5 degree steps", "at a time") are its own
    end = before[-1].span.end + len(text[before[-1].span.end:head.span.start].rstrip(" \t\n,;"))
    said, last = text[before[0].span.start:before[0].span.end], text[before[-1].span.start:end]
    actions, condition = text[before[0].span.start:end], text[head.span.start:head.span.end]
    help_text = (f"to {all_of_them}, put the condition first (`{condition}, {actions[0].lower()}{actions[1:]}`); "
                 f"to keep it for `{last}` alone, give that a sentence of its own (`… {last} {condition}.`)")
    separator = items[k - 1]
    if isinstance(separator, Sep) and text[separator.span.start:separator.span.end].strip() == ",":
        return fail("E208", f"`{condition}` after `{actions}`: does it {asked} `{last}` only, or `{said}` too?",
                    head.span, help_text)
    return warn("W111", f"{said_of} `{last}`, not the actions before it in this sentence", head.span, help_text)


def _and_within_or(items) -> list[Diagnostic]:
    """W107 for `and` and `or` in one condition: `and` binds tighter ("A and B or C" is "(A and B)
    or C"), as in most languages, but a reader may mean "A and (B or C)"."""
    found = []
    for item in items:
        condition = getattr(item, "condition", None)
        if isinstance(condition, ir.AnyOf) and any(isinstance(t, ir.AllOf) for t in condition.terms):
            found.append(warn("W107", "`and` and `or` in one condition: each `and` joins the two conditions beside "
                              f"it first, then `or` joins the groups: {condition_text(condition)}", condition.span,
                              "to group differently, nest the tests: `if A, if B or C, …` is A and (B or C)"))
    return found


def _counts_after_several(items, source: Source) -> list[Diagnostic]:
    """W106 for a count that ends a sentence of several actions ("turn left and move forward 5
    inches twice"): it repeats the last action only, and the user may have meant them all."""
    found = []
    before: list = []  # the actions since the last `if …,` / `otherwise,`: they share the count's clause
    for item in items:
        if isinstance(item, Head):
            before = []
        elif isinstance(item, ir.Repeat) and before and item.span.end > item.body[0].span.end:
            action = item.body[0].span  # (a count inside the action's words, "make two left turns", is its own)
            actions = source.text[before[0].span.start:action.end]
            found.append(warn("W106", f"the count repeats only `{source.text[action.start:action.end]}`, not the "
                              "actions before it in this sentence", item.span,
                              f"to repeat them all, write `repeat {item.count} times, {actions}`; to repeat "
                              "this one alone, give it a sentence of its own"))
        elif not isinstance(item, Sep):
            before.append(item)
    return found
